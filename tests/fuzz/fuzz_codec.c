/* libFuzzer target: the dispatching decoder with the E2E receiver state machine, over every
 * message of the contract. Input: a sequence of records {id_lo, id_hi, len, data[8]} (11 bytes).
 * Invariants checked: decode never crashes; RATTLE_OK implies a usable E2E status and in-range
 * values; an error never leaves a "valid" field set. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/codec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_ok(const rattle_codec_msg_t *m)
{
    if (m->e2e != RATTLE_E2E_P2_OK && m->e2e != RATTLE_E2E_P2_OK_SOME_LOST &&
        m->e2e != RATTLE_E2E_P2_INITIAL) {
        abort();
    }
    if (m->slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
            rattle_q16_t s = m->u.pinion_speed.speed[i];
            if (s != RATTLE_SAMPLE_MISSING && (s < 0 || s > 655 * 65536 + 22283)) {
                abort();
            }
        }
    }
}

static void check_err(const rattle_codec_msg_t *m)
{
    if (m->slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
            if (m->u.pinion_speed.speed[i] != RATTLE_SAMPLE_MISSING) {
                abort();
            }
        }
    } else if (m->slot >= RATTLE_CODEC_SLOT_RATTLE_STATUS_0 && m->slot < RATTLE_CODEC_SLOT_COUNT) {
        if ((m->u.rattle_status.valid != 0u) || m->u.rattle_status.uncertain) {
            abort();
        }
    } else if (m->slot == RATTLE_CODEC_SLOT_ESTIMATOR_STATUS) {
        if (m->u.estimator_status.valid != 0u) {
            abort();
        }
    } else if (m->slot == RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        if (m->u.gearbox_state.oil_temp_valid) {
            abort();
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rattle_codec_rx_t rx;
    if (rattle_codec_rx_init(&rx) != RATTLE_OK) {
        abort();
    }
    for (size_t off = 0; off + 11u <= size; off += 11u) {
        rattle_can_frame_t f;
        f.id = (uint32_t)data[off] | ((uint32_t)data[off + 1] << 8);
        f.len = data[off + 2];
        memcpy(f.data, &data[off + 3], 8);
        rattle_codec_msg_t m;
        rattle_err_t e = rattle_codec_decode(&rx, &f, &m);
        if (e == RATTLE_OK) {
            check_ok(&m);
        } else {
            check_err(&m);
        }
        /* The stateless path (no receiver): a refused frame sets no validity bit. */
        rattle_codec_msg_t m2;
        if (rattle_codec_decode(NULL, &f, &m2) != RATTLE_OK) {
            check_err(&m2);
        }
    }
    return 0;
}
