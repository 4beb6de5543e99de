/* rattle: pack and unpack the frames of the bus contract, can-dbc/rattle.dbc.
 *
 * The DBC is the single source: lib/src/codec_layout.h (bit positions, scalings, ranges, cycle
 * times, E2E data-ID lists) is generated from it by tools/dbcgen/dbcgen.py and a unit test fails
 * when the two differ. docs/bus.md describes every signal.
 *
 * Conventions for every message: classic CAN, 11-bit ID, DLC 8, Intel (little-endian) signals,
 * AUTOSAR E2E Profile 2 (rattle/advanced/e2e.h): byte 0 CRC8H2F, byte 1 bits 0..3 alive counter.
 * Physical values are integers or Q15.16 (rattle_q16_t). Encoders check ranges: a field outside
 * its range is flagged in *sat (bit n = n-th numeric field, see each message) and the encoder
 * returns RATTLE_ERR_OVERFLOW with a complete, protected frame; the input messages saturate it
 * to the limit, the status messages send it as not available (the contract's rule). A value that
 * cannot be represented at all (enum out of range, counter > 15, pair > 7) returns an error and
 * sets frame->len = 0. Decoders check ID, length, CRC and ranges; a value outside its DBC range is
 * rejected (RATTLE_ERR_BELOW_MIN / RATTLE_ERR_ABOVE_MAX), never returned as valid.
 * Rounding: encode rounds to the nearest wire LSB (ties away from zero); decode rounds to the
 * nearest Q16 LSB, so decode(encode(x)) is within 0.5 wire LSB + 0.5 Q16 LSB of x.
 * No heap, no statics, no stdio; every loop is bounded by the frame length. */
#ifndef RATTLE_CODEC_H
#define RATTLE_CODEC_H

#include <limits.h>
#include <stdbool.h>
#include <stdint.h>

#include "rattle/can.h"
#include "rattle/advanced/e2e.h"
#include "rattle/error.h"
#include "rattle/advanced/fix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Marks a missing / invalid pinion speed sample (same value as in rattle/advanced/estimator.h). */
#ifndef RATTLE_SAMPLE_MISSING
#define RATTLE_SAMPLE_MISSING ((rattle_q16_t)INT32_MIN)
#endif

/* CAN identifiers of the bus contract. */
#define RATTLE_CAN_ID_PINION_SPEED       0x0C0u /* cycle 3 ms, Powertrain -> RattleMon */
#define RATTLE_CAN_ID_GEARBOX_STATE      0x0C1u /* cycle 100 ms, Powertrain -> RattleMon */
#define RATTLE_CAN_ID_ESTIMATOR_STATUS   0x3B0u /* cycle 100 ms, RattleMon -> bus */
#define RATTLE_CAN_ID_DIAGNOSTICS        0x3B1u /* cycle 1000 ms, RattleMon -> bus */
#define RATTLE_CAN_ID_RATTLE_STATUS_BASE 0x3C0u /* + pair 0..7, cycle 100 ms, RattleMon -> bus */

#define RATTLE_CODEC_PAIRS         8u /* RattleStatus_0 .. RattleStatus_7 */
#define RATTLE_CODEC_SPEED_SAMPLES 3u /* pinion speed samples per PinionSpeed frame */
#define RATTLE_CODEC_DLC           8u /* every frame of the contract has 8 bytes */

/* One slot per message of the contract (index into rattle_codec_rx_t and the layout tables). */
typedef enum rattle_codec_slot {
    RATTLE_CODEC_SLOT_PINION_SPEED = 0,
    RATTLE_CODEC_SLOT_GEARBOX_STATE = 1,
    RATTLE_CODEC_SLOT_ESTIMATOR_STATUS = 2,
    RATTLE_CODEC_SLOT_DIAGNOSTICS = 3,
    RATTLE_CODEC_SLOT_RATTLE_STATUS_0 = 4, /* pair i is slot 4 + i, i = 0..7 */
    RATTLE_CODEC_SLOT_COUNT = 12
} rattle_codec_slot_t;

/* ---- 0x0C0 PinionSpeed ------------------------------------------------------------------- */
/* Three consecutive pinion speed samples at the configured sensor rate.
 * Wire: 0.01 rad/s per bit, 0 .. 655.34 rad/s, 0xFFFF = missing. Saturation bits 0..2 = speed[i]
 * (negative speeds saturate to 0, > 655.34 to 655.34). */
typedef struct rattle_msg_pinion_speed {
    uint8_t seq; /* 8-bit frame sequence 0..255: low nibble = E2E counter, high nibble = SpeedSeq */
    rattle_q16_t speed[3]; /* rad/s Q15.16, 0 .. 655.34, or RATTLE_SAMPLE_MISSING; [0] oldest */
} rattle_msg_pinion_speed_t;

/* ---- 0x0C1 GearboxState ------------------------------------------------------------------ */
/* Transmission state (signal TransState). */
typedef enum rattle_codec_trans {
    RATTLE_CODEC_TRANS_NEUTRAL = 0,
    RATTLE_CODEC_TRANS_IN_GEAR = 1,
    RATTLE_CODEC_TRANS_SHIFTING = 2,
    RATTLE_CODEC_TRANS_INVALID = 3
} rattle_codec_trans_t;

/* Wire: oil temperature int16 0.1 degC, -40 .. 150 degC, 0x7FFF = invalid. Saturation bit 0 =
 * oil_temp. */
typedef struct rattle_msg_gearbox_state {
    rattle_q16_t oil_temp; /* degC Q15.16, -40 .. 150 (ignored on encode if !oil_temp_valid) */
    bool oil_temp_valid;   /* false <-> 0x7FFF on the wire */
    uint8_t trans_state;   /* rattle_codec_trans_t, 0..3 */
    bool clutch_engaged;   /* clutch closed (engine connected to the input shaft) */
    bool idle;             /* engine at idle */
} rattle_msg_gearbox_state_t;

/* ---- 0x3C0 + i RattleStatus_i ------------------------------------------------------------ */
/* Impact class (signal ImpactClass); 3 travels when the status is not valid. */
typedef enum rattle_codec_impact {
    RATTLE_CODEC_IMPACT_NONE = 0,
    RATTLE_CODEC_IMPACT_SINGLE = 1, /* single-sided: pinion catches the wheel on the drive flank */
    RATTLE_CODEC_IMPACT_DOUBLE = 2, /* double-sided: the wheel hits the coast flank */
    RATTLE_CODEC_IMPACT_NA = 3      /* not available (wire only) */
} rattle_codec_impact_t;

/* Validity bits of rattle_msg_rattle_status_t.valid. On the wire STATUS is the StatusValid bit,
 * the others are "value != not-available code". */
#define RATTLE_CODEC_RS_VALID_STATUS 0x01u /* rattle flag and impact class */
#define RATTLE_CODEC_RS_VALID_RMS    0x02u /* rms_level */
#define RATTLE_CODEC_RS_VALID_INDEX  0x04u /* index */
#define RATTLE_CODEC_RS_VALID_DB     0x08u /* level_db */
#define RATTLE_CODEC_RS_VALID_VD     0x10u /* v_d */
#define RATTLE_CODEC_RS_VALID_ALL    0x1Fu

/* The wording every readout uses for a severity flagged uncertain (rattle_msg_rattle_status_t
 * .uncertain, RATTLE_REPORT_S_UNCERTAIN in rattle/advanced/report.h), one per reason
 * (rattle_codec_uncertain_text() picks it): rattlemon, rattle-analyze, rattle-calib and the demo
 * print these strings, so they say the same thing. */
/* the rebound model: an irregular impact orbit (RATTLE_REPORT_S_IRREGULAR) */
#define RATTLE_CODEC_UNCERTAIN_TEXT "uncertain (irregular rattle; may be off by more than 10 %)"
/* harmonics of the firing order the single-order model does not take (RATTLE_REPORT_S_HARMONICS) */
#define RATTLE_CODEC_UNCERTAIN_HARMONICS_TEXT                                                      \
    "uncertain (harmonics of the firing order; may be off by more than 10 %)"
/* both reasons */
#define RATTLE_CODEC_UNCERTAIN_BOTH_TEXT                                                           \
    "uncertain (irregular rattle, harmonics of the firing order; may be off by more than 10 %)"
/* a flag whose reason is not known: decoded from the bus, which carries the one Uncertain bit */
#define RATTLE_CODEC_UNCERTAIN_UNKNOWN_TEXT                                                        \
    "uncertain (reason not on the bus; may be off by more than 10 %)"

/* Reasons of a severity flagged uncertain (rattle_msg_rattle_status_t.uncertain_why, bits). */
#define RATTLE_CODEC_WHY_IRREGULAR 0x01u /* RATTLE_REPORT_S_IRREGULAR */
#define RATTLE_CODEC_WHY_HARMONICS 0x02u /* RATTLE_REPORT_S_HARMONICS */

/* The readouts' text for a flag of reasons why (RATTLE_CODEC_WHY_* bits; 0 = not known):
 * RATTLE_CODEC_UNCERTAIN_TEXT, _HARMONICS_TEXT, _BOTH_TEXT or _UNKNOWN_TEXT (never NULL). */
const char *rattle_codec_uncertain_text(uint8_t why);

/* The same as one word for machine readouts (rattlemon --json "reason", rattle-analyze's
 * updates.csv): "irregular", "harmonics", "irregular+harmonics" or "unknown" (never NULL). */
const char *rattle_codec_uncertain_reason(uint8_t why);

/* Severity of one gear pair. A field whose valid bit is clear is sent as not available and
 * decodes as 0. Saturation bits: 0 rms_level, 1 index, 2 level_db, 3 v_d.
 * The contract's rules (can-dbc/rattle.dbc), applied by the encoder:
 *   - a valid status without rattle (StatusValid 1, RattleFlag 0) means RMS = 0: RmsLevel 0
 *     ("RMS <= 1e-6 m/s^2"), Index 0, LevelDb -204.8 ("also means RMS = 0") and Vd 0 are sent
 *     valid, whatever the numeric fields and their valid bits hold;
 *   - rms_level below 0 dB is sent as 0 (RMS <= 1e-6 m/s^2) and level_db below -204.8 dB as
 *     -204.8: the DBC's floors, not saturation;
 *   - any other value outside its range is not representable: it is sent as not available
 *     (never a clamped number flagged valid), its saturation bit is set and the encoder returns
 *     RATTLE_ERR_OVERFLOW with a complete, protected frame;
 *   - Uncertain is sent as 1 only with a valid status, rattle and a valid RmsLevel on the wire;
 *     otherwise uncertain is ignored (sent 0). A decoder refuses a frame whose Uncertain is 1
 *     without them (RATTLE_ERR_INCONSISTENT). */
typedef struct rattle_msg_rattle_status {
    uint8_t pair;           /* gear pair 0..7 (CAN ID = 0x3C0 + pair) */
    uint8_t valid;          /* RATTLE_CODEC_RS_VALID_* bits */
    bool rattle;            /* rattle condition (Eq. 8: A > a_w) */
    uint8_t impact_class;   /* rattle_codec_impact_t 0..2 */
    rattle_q16_t rms_level; /* RMS impact acceleration as a level, dB re 1 um/s^2 (ISO 1683):
                             * 20 log10(RMS / 1e-6 m/s^2), Q15.16, 0 .. 255.875 (1e-6 .. 6.2e6
                             * m/s^2), wire LSB 0.0625 dB */
    rattle_q16_t index;     /* RMS / RMS_ref, Q15.16, 0 .. 40.94, wire LSB 0.01 */
    rattle_q16_t level_db;  /* 20 log10(RMS / RMS_ref), dB Q15.16, -204.7 .. 204.6, LSB 0.1 */
    rattle_q16_t v_d;       /* impact speed, m/s Q15.16, 0 .. 10.23, wire LSB 0.005 m/s */
    bool uncertain;         /* severity uncertain (signal Uncertain): the impact orbit near the
                             * point is irregular (rebound model), v_d and the RMS levels may be
                             * off by more than 10 %; true only with a valid status, rattle and a
                             * valid rms_level (see above) */
    uint8_t uncertain_why;  /* why it is uncertain, RATTLE_CODEC_WHY_* bits, set by the node from
                             * its report (RATTLE_REPORT_S_IRREGULAR, _S_HARMONICS); not on the
                             * wire: 0 (not known) in a decoded frame; the encoder's "sent" copy
                             * keeps the sender's with a flag that went out */
} rattle_msg_rattle_status_t;

/* ---- 0x3B0 EstimatorStatus --------------------------------------------------------------- */
/* Estimator state (signal EstState); same meaning as the estimator's own state. */
typedef enum rattle_codec_est_state {
    RATTLE_CODEC_EST_SETTLING = 0,    /* not enough clean periods yet */
    RATTLE_CODEC_EST_VALID = 1,       /* outputs valid */
    RATTLE_CODEC_EST_GAP = 2,         /* input gap: outputs held invalid */
    RATTLE_CODEC_EST_IMPLAUSIBLE = 3, /* input implausible: outputs invalid */
    RATTLE_CODEC_EST_UNEXPLAINED = 4  /* quality below the gate: outputs invalid, quality sent */
} rattle_codec_est_state_t;

#define RATTLE_CODEC_ES_VALID_OMEGA_M 0x01u /* omega_m */
#define RATTLE_CODEC_ES_VALID_DELTA   0x02u /* delta_omega */
#define RATTLE_CODEC_ES_VALID_QUALITY 0x04u /* quality */
#define RATTLE_CODEC_ES_VALID_ALL     0x07u

/* Saturation bits: 0 omega_m, 1 delta_omega, 2 quality. A value outside its range is sent as not
 * available (contract rule, as for RattleStatus), its bit set, RATTLE_ERR_OVERFLOW returned. */
typedef struct rattle_msg_estimator_status {
    uint8_t state;            /* rattle_codec_est_state_t 0..4 */
    uint8_t valid;            /* RATTLE_CODEC_ES_VALID_* bits; clear -> not-available code */
    rattle_q16_t omega_m;     /* mean pinion speed, rad/s Q15.16, 0 .. 655.34, LSB 0.01 */
    rattle_q16_t delta_omega; /* order-n_o speed amplitude, rad/s Q15.16, 0 .. 655.34, LSB 0.01 */
    rattle_q16_t quality;     /* estimate quality, Q15.16, 0 .. 1, wire LSB 0.004 */
    uint8_t periods;          /* excitation periods since reset, saturating 0..255 */
} rattle_msg_estimator_status_t;

/* ---- 0x3B1 Diagnostics ------------------------------------------------------------------- */
/* Free-running event counters of the monitor. Only the low bits travel (8 bits, stale 4 bits):
 * receivers take differences modulo 256 (16). Encode never saturates; decode returns 0..255. */
typedef struct rattle_msg_diagnostics {
    uint32_t rej_length;     /* frames rejected: wrong length */
    uint32_t rej_unknown_id; /* frames rejected: unknown ID */
    uint32_t rej_crc;        /* frames rejected: E2E CRC error */
    uint32_t rej_sequence;   /* frames rejected: E2E repeated / wrong sequence */
    uint32_t rej_range;      /* frames rejected: value outside its DBC range */
    uint32_t gaps;           /* speed sample gaps (lost frames or missing samples) */
    uint32_t stale;          /* input timeouts (stale events); 4 bits on the wire */
} rattle_msg_diagnostics_t;

/* ---- Per-message encode / decode (stateless: CRC checked, no sequence state) -------------- */
/* Encoders: counter 0..15 is the E2E alive counter (PinionSpeed takes it from seq). sat may be
 * NULL. Return RATTLE_OK, RATTLE_ERR_OVERFLOW (frame complete, *sat says which field),
 * RATTLE_ERR_NULL, RATTLE_ERR_ABOVE_MAX (counter / enum / pair out of range; frame->len = 0). */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_pinion_speed(const rattle_msg_pinion_speed_t *m,
                                                                 rattle_can_frame_t *frame,
                                                                 uint32_t *sat);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_gearbox_state(
    const rattle_msg_gearbox_state_t *m, uint8_t counter, rattle_can_frame_t *frame, uint32_t *sat);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_rattle_status(
    const rattle_msg_rattle_status_t *m, uint8_t counter, rattle_can_frame_t *frame, uint32_t *sat);
RATTLE_CHECKRETURN rattle_err_t
rattle_codec_encode_estimator_status(const rattle_msg_estimator_status_t *m, uint8_t counter,
                                     rattle_can_frame_t *frame, uint32_t *sat);
/* The status encoders above, also returning in *sent (may be NULL) the message exactly as a
 * receiver decodes the frame: values rounded to the wire LSB, validity bits as on the wire after
 * the contract's rules. *sent is written on RATTLE_OK and RATTLE_ERR_OVERFLOW. */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_rattle_status_sent(
    const rattle_msg_rattle_status_t *m, uint8_t counter, rattle_can_frame_t *frame, uint32_t *sat,
    rattle_msg_rattle_status_t *sent);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_estimator_status_sent(
    const rattle_msg_estimator_status_t *m, uint8_t counter, rattle_can_frame_t *frame,
    uint32_t *sat, rattle_msg_estimator_status_t *sent);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_encode_diagnostics(const rattle_msg_diagnostics_t *m,
                                                                uint8_t counter,
                                                                rattle_can_frame_t *frame,
                                                                uint32_t *sat);

/* Decoders: check the ID (RATTLE_ERR_UNKNOWN_ID), the length (RATTLE_ERR_LENGTH), the E2E CRC
 * (RATTLE_ERR_CRC), every range (RATTLE_ERR_BELOW_MIN / RATTLE_ERR_ABOVE_MAX) and, for
 * RattleStatus, an Uncertain bit without its conditions (RATTLE_ERR_INCONSISTENT). On error *m
 * is cleared: zero, every validity flag false, speeds RATTLE_SAMPLE_MISSING, trans_state
 * RATTLE_CODEC_TRANS_INVALID. *counter (may be NULL) gets the alive counter. */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode_pinion_speed(const rattle_can_frame_t *frame,
                                                                 rattle_msg_pinion_speed_t *m);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode_gearbox_state(const rattle_can_frame_t *frame,
                                                                  rattle_msg_gearbox_state_t *m,
                                                                  uint8_t *counter);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode_rattle_status(const rattle_can_frame_t *frame,
                                                                  rattle_msg_rattle_status_t *m,
                                                                  uint8_t *counter);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode_estimator_status(
    const rattle_can_frame_t *frame, rattle_msg_estimator_status_t *m, uint8_t *counter);
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode_diagnostics(const rattle_can_frame_t *frame,
                                                                rattle_msg_diagnostics_t *m,
                                                                uint8_t *counter);

/* ---- Dispatching decoder with the E2E receiver state machine ------------------------------ */
/* Receiver state for every message of the contract; caller-owned, one per bus. */
typedef struct rattle_codec_rx {
    rattle_e2e_p2_rx_t e2e[RATTLE_CODEC_SLOT_COUNT]; /* indexed by rattle_codec_slot_t */
} rattle_codec_rx_t;

/* One decoded frame. */
typedef struct rattle_codec_msg {
    rattle_codec_slot_t slot;   /* which message (RattleStatus_i: slot 4 + i) */
    uint8_t counter;            /* E2E alive counter 0..15 */
    rattle_e2e_p2_status_t e2e; /* E2E receiver status of this frame */
    uint8_t lost;               /* frames lost just before this one per the E2E counter */
    /* tagged by slot: only the member of that message is written or read */
    /* cppcheck-suppress misra-c2012-19.2 ; DEV-011 */
    union {
        rattle_msg_pinion_speed_t pinion_speed;
        rattle_msg_gearbox_state_t gearbox_state;
        rattle_msg_rattle_status_t rattle_status;
        rattle_msg_estimator_status_t estimator_status;
        rattle_msg_diagnostics_t diagnostics;
        /* cppcheck-suppress misra-c2012-19.2 ; DEV-011 */
    } u;
} rattle_codec_msg_t;

/* Initialise every slot's E2E receiver with the DBC's E2EMaxDeltaCounter for that message.
 * Override one slot with rattle_e2e_p2_rx_init(&rx->e2e[slot], d). */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_rx_init(rattle_codec_rx_t *rx);

/* Decode any frame of the contract: ID -> slot (RATTLE_ERR_UNKNOWN_ID), length
 * (RATTLE_ERR_LENGTH), E2E check against rx (RATTLE_ERR_CRC; REPEATED or WRONG_SEQUENCE ->
 * RATTLE_ERR_SEQUENCE), then the message decoder (range errors, RATTLE_ERR_INCONSISTENT for an
 * Uncertain bit without its conditions). rx == NULL checks the CRC only
 * (out->e2e = OK when it matches). RATTLE_OK means out->u holds a usable message
 * (out->e2e is OK, OK_SOME_LOST or INITIAL). On any error out->u is cleared as by the message
 * decoder; out->slot / e2e / counter are filled as far as the checks got. */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_decode(rattle_codec_rx_t *rx,
                                                    const rattle_can_frame_t *frame,
                                                    rattle_codec_msg_t *out);

/* ---- Helpers ------------------------------------------------------------------------------ */
/* RMS acceleration rms = x * 2^-frac m/s^2 (x any uint64, frac 0..63) as the RmsLevel signal:
 * 20 log10(rms / 1e-6 m/s^2), dB Q15.16. Error <= 3e-6 dB + 0.5 LSB (1.1e-5 dB). Levels below 0 dB
 * are returned as computed (the encoder saturates them to 0). x == 0 returns RATTLE_ERR_DOMAIN with
 * *level = 0 (the wire floor, read as "RMS <= 1 um/s^2"); frac > 63 returns RATTLE_ERR_ABOVE_MAX.
 */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_rms_level(uint64_t x, unsigned frac,
                                                       rattle_q16_t *level);

/* ---- Contract metadata (from the DBC) ----------------------------------------------------- */
/* Slot of a CAN ID; RATTLE_ERR_UNKNOWN_ID if the ID is not in the contract. */
RATTLE_CHECKRETURN rattle_err_t rattle_codec_slot_of(uint32_t id, rattle_codec_slot_t *slot);
/* CAN ID of a slot; 0xFFFFFFFF for an invalid slot. */
uint32_t rattle_codec_id_of(rattle_codec_slot_t slot);
/* GenMsgCycleTime of a slot in ms (3, 100 or 1000); 0 for an invalid slot. */
uint16_t rattle_codec_cycle_ms(rattle_codec_slot_t slot);
/* E2E Profile 2 configuration (data-ID list) of a slot; NULL for an invalid slot. */
const rattle_e2e_p2_config_t *rattle_codec_e2e_config(rattle_codec_slot_t slot);
/* DBC message name ("RattleStatus_3"); never NULL ("?" for an invalid slot). */
const char *rattle_codec_name(rattle_codec_slot_t slot);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_CODEC_H */
