/* libFuzzer target: the streaming estimator fed arbitrary configurations and sample streams.
 * Input: 16 bytes of configuration, then records {op, 4-byte sample}. Invariants: no crash or
 * UB, init rejects bad configurations with a field, outputs are zero unless VALID, a valid
 * delta_omega is non-negative and omega_m lies within the configured plausible range. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/advanced/estimator.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int32_t rd32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
                     ((uint32_t)p[3] << 24));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 16u) {
        return 0;
    }
    rattle_est_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sample_rate_hz = (uint16_t)(data[0] | (data[1] << 8));
    cfg.cylinders = data[2];
    cfg.strokes = data[3];
    cfg.speed_min = rd32(&data[4]);
    cfg.speed_max = rd32(&data[8]);
    cfg.step_max = (rattle_q16_t)((uint32_t)data[12] << 16 | (uint32_t)data[13] << 8);
    cfg.avg_periods = data[14];
    cfg.settle_periods = data[15];
    rattle_est_t est;
    rattle_diag_t diag;
    rattle_err_t e = rattle_est_init(&est, &cfg, &diag);
    if (e != RATTLE_OK) {
        if (diag.field == RATTLE_FIELD_NONE || diag.why == RATTLE_OK) {
            abort();
        }
        rattle_q16_t s = 0;
        if (rattle_est_push(&est, &s, 1) != RATTLE_ERR_STATE) {
            abort();
        }
        return 0;
    }
    rattle_q16_t buf[64];
    size_t nbuf = 0;
    for (size_t off = 16; off + 5u <= size; off += 5u) {
        uint8_t op = data[off];
        int32_t v = rd32(&data[off + 1]);
        if (op < 0xF0u) {
            /* mostly plausible samples: map into the configured range */
            uint32_t span = (uint32_t)(cfg.speed_max - cfg.speed_min);
            buf[nbuf++] =
                (op & 1u) ? v
                          : (rattle_q16_t)(cfg.speed_min + (int32_t)((uint32_t)v % (span + 1u)));
            if (nbuf == 64u) {
                (void)rattle_est_push(&est, buf, (uint32_t)nbuf);
                nbuf = 0;
            }
        } else if (op == 0xF0u) {
            (void)rattle_est_gap(&est, (uint32_t)v & 0xFFFFu);
        } else if (op == 0xF1u) {
            (void)rattle_est_reset(&est);
        } else {
            rattle_est_out_t out;
            rattle_err_t g = rattle_est_get(&est, &out);
            if (g == RATTLE_OK) {
                if (out.state != RATTLE_EST_VALID || out.delta_omega < 0 ||
                    out.omega_m < cfg.speed_min || out.omega_m > cfg.speed_max) {
                    abort();
                }
            } else if (out.omega_m != 0 || out.delta_omega != 0) {
                abort();
            }
        }
    }
    if (nbuf > 0u) {
        (void)rattle_est_push(&est, buf, (uint32_t)nbuf);
    }
    return 0;
}
