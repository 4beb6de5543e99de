/* rattle: AUTOSAR E2E Profile 2 protection of CAN payloads (CRC8H2F + 4-bit alive counter).
 *
 * Layout (every message of can-dbc/rattle.dbc): byte 0 = CRC, byte 1 bits 0..3 = counter 0..15.
 * CRC = CRC8H2F over bytes 1 .. len-1, then over one data-ID byte data_id_list[counter]
 * (a per-message 16-entry list, so a frame of one message never passes as another).
 * No state is kept in the library: the sender owns its counter, the receiver owns one
 * rattle_e2e_p2_rx_t per message. No heap, no statics; all loops are bounded by len <= 8. */
#ifndef RATTLE_E2E_H
#define RATTLE_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* CRC8 SAE-J1850: poly 0x1D; start and xorout chosen by the caller. AUTOSAR Crc_CalculateCRC8
 * uses start 0xFF and xorout 0xFF (check value over "123456789" = 0x4B); E2E Profile 1 uses
 * start 0x00, xorout 0x00. `crc` is the running value BEFORE the final xor (chainable):
 * pass RATTLE_CRC8_J1850_INIT for the first block and xor the result with 0xFF at the end, or use
 * rattle_crc8_j1850() for one-shot. len may be 0 (data may then be NULL). */
uint8_t rattle_crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len);

/* One-shot AUTOSAR CRC8 (J1850, start 0xFF, xorout 0xFF) over len bytes. */
uint8_t rattle_crc8_j1850(const uint8_t *data, size_t len);

/* CRC8H2F: poly 0x2F (chainable running value, as rattle_crc8_j1850_update). */
uint8_t rattle_crc8h2f_update(uint8_t crc, const uint8_t *data, size_t len);

/* One-shot AUTOSAR CRC8H2F (poly 0x2F, start 0xFF, xorout 0xFF); check value 0xDF. */
uint8_t rattle_crc8h2f(const uint8_t *data, size_t len);

#define RATTLE_CRC8_J1850_INIT 0xFFu /* AUTOSAR start value (both polynomials) */
#define RATTLE_CRC8_XOROUT     0xFFu /* AUTOSAR final xor (both polynomials) */

#define RATTLE_E2E_P2_COUNTER_MOD 16u /* counter runs 0..15 */

/* Static description of one protected message (const; tables generated from the DBC). */
typedef struct rattle_e2e_p2_config {
    uint8_t data_id_list[16]; /* data-ID byte appended to the CRC for each counter value */
    uint8_t data_length;      /* protected payload length, bytes, 2 .. 8 (CRC + counter + data) */
} rattle_e2e_p2_config_t;

/* Receiver status of one check, with AUTOSAR E2E_P02STATUS_* values. */
typedef enum rattle_e2e_p2_status {
    RATTLE_E2E_P2_OK = 0x00,            /* CRC good, counter advanced by exactly 1 */
    RATTLE_E2E_P2_NO_NEW_DATA = 0x01,   /* check called without a frame (data == NULL) */
    RATTLE_E2E_P2_WRONG_CRC = 0x02,     /* CRC mismatch (or wrong length); state unchanged */
    RATTLE_E2E_P2_INITIAL = 0x04,       /* first good frame after init / resync: counter taken */
    RATTLE_E2E_P2_REPEATED = 0x08,      /* CRC good, same counter as last: do not use */
    RATTLE_E2E_P2_OK_SOME_LOST = 0x20,  /* CRC good, counter jumped by 2 .. max_delta */
    RATTLE_E2E_P2_WRONG_SEQUENCE = 0x40 /* CRC good, jump > max_delta: do not use; resynced */
} rattle_e2e_p2_status_t;

/* Receiver state, one per received message; caller-owned. Initialise with rattle_e2e_p2_rx_init. */
typedef struct rattle_e2e_p2_rx {
    uint8_t max_delta; /* largest accepted counter jump (1 .. 15); 1 = no loss tolerated */
    uint8_t last;      /* last accepted counter 0..15 (meaningless while waiting) */
    uint8_t lost;      /* frames lost before the last checked frame (delta - 1 on OK/SOME_LOST) */
    bool waiting;      /* true until the first good frame (INITIAL) */
    rattle_e2e_p2_status_t status; /* result of the last check */
} rattle_e2e_p2_rx_t;

/* Initialise a receiver. max_delta 1..15 (RATTLE_ERR_BELOW_MIN / ABOVE_MAX otherwise, rx
 * untouched). */
rattle_err_t rattle_e2e_p2_rx_init(rattle_e2e_p2_rx_t *rx, uint8_t max_delta);

/* Fill byte 1 bits 0..3 with counter (0..15) and byte 0 with the CRC. Bits 4..7 of byte 1 and
 * bytes 2.. are left as the caller wrote them. len must equal cfg->data_length.
 * Errors: RATTLE_ERR_NULL, RATTLE_ERR_LENGTH, RATTLE_ERR_ABOVE_MAX (counter > 15). */
rattle_err_t rattle_e2e_p2_protect(const rattle_e2e_p2_config_t *cfg, uint8_t counter,
                                   uint8_t *data, uint8_t len);

/* CRC that byte 0 must hold for data[0..len-1] (byte 0 itself is not read). len 2..8. */
uint8_t rattle_e2e_p2_crc(const rattle_e2e_p2_config_t *cfg, const uint8_t *data, uint8_t len);

/* Check one received payload and advance the receiver state machine:
 *   data == NULL                     -> NO_NEW_DATA (state kept)
 *   len != data_length or bad CRC    -> WRONG_CRC (state kept)
 *   first good frame                 -> INITIAL (counter taken as reference)
 *   delta = (counter - last) mod 16:  0 -> REPEATED, 1 -> OK, 2..max_delta -> OK_SOME_LOST,
 *                                     else WRONG_SEQUENCE (the counter becomes the new reference).
 * Returns the status (also stored in rx->status); rx->lost = delta - 1 for OK / OK_SOME_LOST, else
 * 0. Use rattle_e2e_p2_usable() to decide whether the data may be used. cfg and rx must not be NULL
 * (returns WRONG_CRC if they are). */
rattle_e2e_p2_status_t rattle_e2e_p2_check(const rattle_e2e_p2_config_t *cfg,
                                           rattle_e2e_p2_rx_t *rx, const uint8_t *data,
                                           uint8_t len);

/* true for OK, OK_SOME_LOST and INITIAL: the payload passed E2E and may be used. */
bool rattle_e2e_p2_usable(rattle_e2e_p2_status_t st);

/* Map a status to the error enum: usable -> RATTLE_OK, WRONG_CRC -> RATTLE_ERR_CRC,
 * REPEATED / WRONG_SEQUENCE -> RATTLE_ERR_SEQUENCE, NO_NEW_DATA -> RATTLE_ERR_STALE. */
rattle_err_t rattle_e2e_p2_err(rattle_e2e_p2_status_t st);

/* Short constant name ("OK_SOME_LOST"); never NULL. */
const char *rattle_e2e_p2_status_str(rattle_e2e_p2_status_t st);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_E2E_H */
