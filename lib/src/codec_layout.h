/* GENERATED from can-dbc/rattle.dbc by tools/dbcgen/dbcgen.py -- do not edit.
 * Change the DBC, then run `python3 tools/dbcgen/dbcgen.py`; the unit test dbcgen_up_to_date
 * fails while this file is stale. Private to lib/src/codec_*.c. */
#ifndef RATTLE_CODEC_LAYOUT_H
#define RATTLE_CODEC_LAYOUT_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/codec.h"

/* One signal: Intel bit position, physical = raw * num / den (offset 0), DBC [min|max] in raw
 * units, and the not-available code (VAL_ Missing / Invalid / NotAvailable) if any. Widest
 * members first: no padding. */
typedef struct rattle_codec_sig {
    int32_t num;     /* factor numerator */
    int32_t den;     /* factor denominator */
    int32_t raw_min; /* DBC minimum / factor */
    int32_t raw_max; /* DBC maximum / factor */
    int32_t na;      /* not-available raw code (valid if has_na) */
    uint8_t start;   /* first (least significant) bit, 0..63 */
    uint8_t len;     /* bits, 1..32 */
    bool is_signed;  /* two's complement */
    bool has_na;
} rattle_codec_sig_t;

/* One message: ID, GenMsgCycleTime, E2EMaxDeltaCounter, name, E2E Profile 2 data-ID list.
 * Widest members first: no padding. */
typedef struct rattle_codec_slot_info {
    const char *name;
    uint32_t id;
    uint16_t cycle_ms;
    uint8_t max_delta;
    rattle_e2e_p2_config_t e2e;
} rattle_codec_slot_info_t;

/* Helpers in codec_bits.c. */
/* Write raw (two's complement for signed signals) into its bits; other bits untouched. */
void rattle_codec_put(uint8_t *data, const rattle_codec_sig_t *s, int32_t raw);
/* The same on the 8 data bytes as one little-endian word (byte 0 in bits 0..7): an encoder
 * puts every signal into a word and stores it once. */
void rattle_codec_put_word(uint64_t *w, const rattle_codec_sig_t *s, int32_t raw);
/* Store a data word into the 8 data bytes. */
void rattle_codec_store_word(uint8_t *data, uint64_t w);
/* Read a signal's raw value (sign-extended for signed signals). */
int32_t rattle_codec_get(const uint8_t *data, const rattle_codec_sig_t *s);
/* Physical Q15.16 -> raw, rounded to nearest (ties away from 0), clamped to [raw_min, raw_max];
 * *sat |= bit if clamped. */
int32_t rattle_codec_q16_to_raw(rattle_q16_t v, const rattle_codec_sig_t *s, uint32_t *sat,
                                uint32_t bit);
/* Raw -> physical Q15.16, rounded to nearest. raw must be within [raw_min, raw_max]. */
rattle_q16_t rattle_codec_raw_to_q16(int32_t raw, const rattle_codec_sig_t *s);
/* RATTLE_OK if raw is within [raw_min, raw_max], else RATTLE_ERR_BELOW_MIN / ABOVE_MAX. */
rattle_err_t rattle_codec_range(int32_t raw, const rattle_codec_sig_t *s);
/* Table of every slot, in rattle_codec_slot_t order (codec_meta.c); NULL if slot invalid. */
const rattle_codec_slot_info_t *rattle_codec_slot_info(rattle_codec_slot_t slot);
/* Start an encode: zero the frame, set ID and length. */
void rattle_codec_frame_begin(rattle_can_frame_t *frame, rattle_codec_slot_t slot);
/* Finish an encode: write the counter (0..15) and the E2E CRC. */
rattle_err_t rattle_codec_frame_end(rattle_can_frame_t *frame, rattle_codec_slot_t slot,
                                    uint8_t counter);
/* Check a received frame against a slot: ID (RATTLE_ERR_UNKNOWN_ID), length
 * (RATTLE_ERR_LENGTH) and CRC (RATTLE_ERR_CRC). */
rattle_err_t rattle_codec_frame_check(const rattle_can_frame_t *frame, rattle_codec_slot_t slot);
/* Unpack a frame already checked (ID, length, E2E) into its message: range checks only. */
rattle_err_t rattle_codec_unpack_pinion_speed(const rattle_can_frame_t *frame,
                                              rattle_msg_pinion_speed_t *m);
rattle_err_t rattle_codec_unpack_gearbox_state(const rattle_can_frame_t *frame,
                                               rattle_msg_gearbox_state_t *m);
rattle_err_t rattle_codec_unpack_rattle_status(const rattle_can_frame_t *frame, uint8_t pair,
                                               rattle_msg_rattle_status_t *m);
rattle_err_t rattle_codec_unpack_estimator_status(const rattle_can_frame_t *frame,
                                                  rattle_msg_estimator_status_t *m);
rattle_err_t rattle_codec_unpack_diagnostics(const rattle_can_frame_t *frame,
                                             rattle_msg_diagnostics_t *m);

// clang-format off
/* PinionSpeed 0x0C0, cycle 3 ms */
#define RATTLE_L_PINION_SPEED_ID 0x0C0u
#define RATTLE_L_PINION_SPEED_CRC {1, 1, 0, 255, 0, 0u, 8u, false, false}
#define RATTLE_L_PINION_SPEED_COUNTER {1, 1, 0, 15, 0, 8u, 4u, false, false}
#define RATTLE_L_PINION_SPEED_SPEED_SEQ {1, 1, 0, 15, 0, 12u, 4u, false, false}
#define RATTLE_L_PINION_SPEED_SPEED0 {1, 100, 0, 65534, 65535, 16u, 16u, false, true}
#define RATTLE_L_PINION_SPEED_SPEED1 {1, 100, 0, 65534, 65535, 32u, 16u, false, true}
#define RATTLE_L_PINION_SPEED_SPEED2 {1, 100, 0, 65534, 65535, 48u, 16u, false, true}

/* GearboxState 0x0C1, cycle 100 ms */
#define RATTLE_L_GEARBOX_STATE_ID 0x0C1u
#define RATTLE_L_GEARBOX_STATE_CRC {1, 1, 0, 255, 0, 0u, 8u, false, false}
#define RATTLE_L_GEARBOX_STATE_COUNTER {1, 1, 0, 15, 0, 8u, 4u, false, false}
#define RATTLE_L_GEARBOX_STATE_TRANS_STATE {1, 1, 0, 3, 0, 12u, 2u, false, false}
#define RATTLE_L_GEARBOX_STATE_CLUTCH_ENGAGED {1, 1, 0, 1, 0, 14u, 1u, false, false}
#define RATTLE_L_GEARBOX_STATE_IDLE {1, 1, 0, 1, 0, 15u, 1u, false, false}
#define RATTLE_L_GEARBOX_STATE_OIL_TEMP {1, 10, -400, 1500, 32767, 16u, 16u, true, true}

/* EstimatorStatus 0x3B0, cycle 100 ms */
#define RATTLE_L_ESTIMATOR_STATUS_ID 0x3B0u
#define RATTLE_L_ESTIMATOR_STATUS_CRC {1, 1, 0, 255, 0, 0u, 8u, false, false}
#define RATTLE_L_ESTIMATOR_STATUS_COUNTER {1, 1, 0, 15, 0, 8u, 4u, false, false}
#define RATTLE_L_ESTIMATOR_STATUS_EST_STATE {1, 1, 0, 4, 0, 12u, 4u, false, false}
#define RATTLE_L_ESTIMATOR_STATUS_OMEGA_M {1, 100, 0, 65534, 65535, 16u, 16u, false, true}
#define RATTLE_L_ESTIMATOR_STATUS_DELTA_OMEGA {1, 100, 0, 65534, 65535, 32u, 16u, false, true}
#define RATTLE_L_ESTIMATOR_STATUS_QUALITY {1, 250, 0, 250, 255, 48u, 8u, false, true}
#define RATTLE_L_ESTIMATOR_STATUS_PERIODS {1, 1, 0, 255, 0, 56u, 8u, false, false}

/* Diagnostics 0x3B1, cycle 1000 ms */
#define RATTLE_L_DIAGNOSTICS_ID 0x3B1u
#define RATTLE_L_DIAGNOSTICS_CRC {1, 1, 0, 255, 0, 0u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_COUNTER {1, 1, 0, 15, 0, 8u, 4u, false, false}
#define RATTLE_L_DIAGNOSTICS_STALE_EVENTS {1, 1, 0, 15, 0, 12u, 4u, false, false}
#define RATTLE_L_DIAGNOSTICS_REJ_LENGTH {1, 1, 0, 255, 0, 16u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_REJ_UNKNOWN_ID {1, 1, 0, 255, 0, 24u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_REJ_CRC {1, 1, 0, 255, 0, 32u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_REJ_SEQUENCE {1, 1, 0, 255, 0, 40u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_REJ_RANGE {1, 1, 0, 255, 0, 48u, 8u, false, false}
#define RATTLE_L_DIAGNOSTICS_GAPS {1, 1, 0, 255, 0, 56u, 8u, false, false}

/* RattleStatus_0..7 (0x3C0 + pair): one layout, checked identical */
#define RATTLE_L_RATTLE_STATUS_CRC {1, 1, 0, 255, 0, 0u, 8u, false, false}
#define RATTLE_L_RATTLE_STATUS_COUNTER {1, 1, 0, 15, 0, 8u, 4u, false, false}
#define RATTLE_L_RATTLE_STATUS_RATTLE_FLAG {1, 1, 0, 1, 0, 12u, 1u, false, false}
#define RATTLE_L_RATTLE_STATUS_IMPACT_CLASS {1, 1, 0, 3, 0, 13u, 2u, false, false}
#define RATTLE_L_RATTLE_STATUS_STATUS_VALID {1, 1, 0, 1, 0, 15u, 1u, false, false}
#define RATTLE_L_RATTLE_STATUS_RMS_LEVEL {1, 16, 0, 4094, 4095, 16u, 12u, false, true}
#define RATTLE_L_RATTLE_STATUS_INDEX {1, 100, 0, 4094, 4095, 28u, 12u, false, true}
#define RATTLE_L_RATTLE_STATUS_LEVEL_DB {1, 10, -2048, 2046, 2047, 40u, 12u, true, true}
#define RATTLE_L_RATTLE_STATUS_VD {1, 200, 0, 2046, 2047, 52u, 11u, false, true}
#define RATTLE_L_RATTLE_STATUS_UNCERTAIN {1, 1, 0, 1, 0, 63u, 1u, false, false}

/* Every slot in rattle_codec_slot_t order: {name, id, cycle_ms, max_delta, {data IDs, len}} */
#define RATTLE_L_SLOTS \
    { \
    {"PinionSpeed", 192u, 3u, 4u, {{0x5Au, 0x7Fu, 0xA4u, 0xC9u, 0xEEu, 0x13u, 0x38u, 0x5Du, 0x82u, 0xA7u, 0xCCu, 0xF1u, 0x16u, 0x3Bu, 0x60u, 0x85u}, 8u}}, \
    {"GearboxState", 193u, 100u, 2u, {{0xAAu, 0xCFu, 0xF4u, 0x19u, 0x3Eu, 0x63u, 0x88u, 0xADu, 0xD2u, 0xF7u, 0x1Cu, 0x41u, 0x66u, 0x8Bu, 0xB0u, 0xD5u}, 8u}}, \
    {"EstimatorStatus", 944u, 100u, 2u, {{0xFAu, 0x1Fu, 0x44u, 0x69u, 0x8Eu, 0xB3u, 0xD8u, 0xFDu, 0x22u, 0x47u, 0x6Cu, 0x91u, 0xB6u, 0xDBu, 0x00u, 0x25u}, 8u}}, \
    {"Diagnostics", 945u, 1000u, 2u, {{0x4Au, 0x6Fu, 0x94u, 0xB9u, 0xDEu, 0x03u, 0x28u, 0x4Du, 0x72u, 0x97u, 0xBCu, 0xE1u, 0x06u, 0x2Bu, 0x50u, 0x75u}, 8u}}, \
    {"RattleStatus_0", 960u, 100u, 2u, {{0x9Au, 0xBFu, 0xE4u, 0x09u, 0x2Eu, 0x53u, 0x78u, 0x9Du, 0xC2u, 0xE7u, 0x0Cu, 0x31u, 0x56u, 0x7Bu, 0xA0u, 0xC5u}, 8u}}, \
    {"RattleStatus_1", 961u, 100u, 2u, {{0xEAu, 0x0Fu, 0x34u, 0x59u, 0x7Eu, 0xA3u, 0xC8u, 0xEDu, 0x12u, 0x37u, 0x5Cu, 0x81u, 0xA6u, 0xCBu, 0xF0u, 0x15u}, 8u}}, \
    {"RattleStatus_2", 962u, 100u, 2u, {{0x3Au, 0x5Fu, 0x84u, 0xA9u, 0xCEu, 0xF3u, 0x18u, 0x3Du, 0x62u, 0x87u, 0xACu, 0xD1u, 0xF6u, 0x1Bu, 0x40u, 0x65u}, 8u}}, \
    {"RattleStatus_3", 963u, 100u, 2u, {{0x8Au, 0xAFu, 0xD4u, 0xF9u, 0x1Eu, 0x43u, 0x68u, 0x8Du, 0xB2u, 0xD7u, 0xFCu, 0x21u, 0x46u, 0x6Bu, 0x90u, 0xB5u}, 8u}}, \
    {"RattleStatus_4", 964u, 100u, 2u, {{0xDAu, 0xFFu, 0x24u, 0x49u, 0x6Eu, 0x93u, 0xB8u, 0xDDu, 0x02u, 0x27u, 0x4Cu, 0x71u, 0x96u, 0xBBu, 0xE0u, 0x05u}, 8u}}, \
    {"RattleStatus_5", 965u, 100u, 2u, {{0x2Au, 0x4Fu, 0x74u, 0x99u, 0xBEu, 0xE3u, 0x08u, 0x2Du, 0x52u, 0x77u, 0x9Cu, 0xC1u, 0xE6u, 0x0Bu, 0x30u, 0x55u}, 8u}}, \
    {"RattleStatus_6", 966u, 100u, 2u, {{0x7Au, 0x9Fu, 0xC4u, 0xE9u, 0x0Eu, 0x33u, 0x58u, 0x7Du, 0xA2u, 0xC7u, 0xECu, 0x11u, 0x36u, 0x5Bu, 0x80u, 0xA5u}, 8u}}, \
    {"RattleStatus_7", 967u, 100u, 2u, {{0xCAu, 0xEFu, 0x14u, 0x39u, 0x5Eu, 0x83u, 0xA8u, 0xCDu, 0xF2u, 0x17u, 0x3Cu, 0x61u, 0x86u, 0xABu, 0xD0u, 0xF5u}, 8u}} \
    }

// clang-format on

#endif /* RATTLE_CODEC_LAYOUT_H */
