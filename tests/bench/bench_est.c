/* callgrind driver: instructions per pinion speed sample in rattle_est_push() (fixed point)
 * against rattle_ref_est_push() (the double twin), on the same samples.
 * Usage: bench_est FS CHUNK   e.g. bench_est 1000 3 (one CAN frame of 3 samples per call).
 * The signal is the paper's idle point: 83.78 rad/s + 12.57 rad/s at order 3 (6 cylinders,
 * 4-stroke), drifting at +-5.24 rad/s^2 (a triangle of period 4 s), quantized to 0.01 rad/s,
 * with noise of 0.5 % of dw. BENCH_SAMPLES samples are prepared first; the per-period fit is
 * included in the count, so the figure is the amortized cost per sample.
 *        bench_est FS period   feeds the same signal one sample at a time until exactly
 * BENCH_PERIODS excitation periods have closed, for counting rattle_est_period_end() (the
 * per-period part alone: edge sums, ring, windows, tracker) per call. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_support.h"
#include "rattle/advanced/estimator.h"
#include "rattle_ref/estimator.h"

#define BENCH_SAMPLES 30000u
#define BENCH_PERIODS 1000u

static rattle_q16_t q16[BENCH_SAMPLES];
static double dbl[BENCH_SAMPLES];

int main(int argc, char **argv)
{
    const unsigned fs = (argc > 1) ? (unsigned)strtoul(argv[1], NULL, 10) : 1000u;
    const int period_mode = (argc > 2) && (strcmp(argv[2], "period") == 0);
    const unsigned chunk = (argc > 2 && !period_mode) ? (unsigned)strtoul(argv[2], NULL, 10) : 3u;
    if (fs < 500u || fs > 5000u || chunk < 1u || chunk > BENCH_SAMPLES) {
        fprintf(stderr, "usage: bench_est FS(500..5000) CHUNK(1..%u)\n", BENCH_SAMPLES);
        return 2;
    }
    const rattle_est_config_t cfg = {
        .sample_rate_hz = (uint16_t)fs,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = 20 * 65536,
        .speed_max = 400 * 65536,
        .step_max = 20 * 65536,
        .avg_periods = 8u,
        .settle_periods = 4u,
    };
    uint64_t s = 88172645463325252u;
    double theta = 0.0;
    for (unsigned k = 0u; k < BENCH_SAMPLES; k++) {
        const double t = (double)k / fs;
        const double tri = fmod(t, 4.0);
        const double wm = 83.78 + 5.24 * ((tri < 2.0) ? tri : 4.0 - tri);
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        const double u = ((double)(s >> 11) + 0.5) / 9007199254740992.0 - 0.5;
        const double w = wm + 12.57 * cos(3.0 * theta) + 0.063 * 3.4641 * u; /* sigma 0.063 */
        q16[k] = (rattle_q16_t)lround(round(w / 0.01) * 0.01 * 65536.0);
        dbl[k] = (double)q16[k] / 65536.0;
        theta += wm / fs; /* the drift is slow: rectangle rule error < 1e-5 rad per sample */
    }
    rattle_est_t est;
    rattle_ref_est_t ref;
    rattle_diag_t d;
    if (rattle_est_init(&est, &cfg, &d) != RATTLE_OK ||
        rattle_ref_est_init(&ref, &cfg, &d) != RATTLE_OK) {
        fprintf(stderr, "config rejected: %s\n", rattle_field_str(d.field));
        return 1;
    }
    if (period_mode) {
        unsigned k = 0u;
        while (est.periods < BENCH_PERIODS && k < BENCH_SAMPLES) {
            if (rattle_est_push(&est, &q16[k++], 1u) != RATTLE_OK) {
                return 1;
            }
        }
        rattle_est_out_t o;
        (void)rattle_est_get(&est, &o);
        printf("bench_est fs %u Hz: %u periods in %u samples, %u outputs, dw %.4f rad/s\n", fs,
               est.periods, k, o.counters.outputs, o.delta_omega / 65536.0);
        return (est.periods == BENCH_PERIODS && o.counters.resets == 0u) ? 0 : 1;
    }
    for (unsigned k = 0u; k < BENCH_SAMPLES; k += chunk) {
        const unsigned n = (BENCH_SAMPLES - k < chunk) ? BENCH_SAMPLES - k : chunk;
        if (rattle_est_push(&est, &q16[k], n) != RATTLE_OK) {
            return 1;
        }
    }
    rattle_bench_phase_end();
    for (unsigned k = 0u; k < BENCH_SAMPLES; k += chunk) {
        const unsigned n = (BENCH_SAMPLES - k < chunk) ? BENCH_SAMPLES - k : chunk;
        if (rattle_ref_est_push(&ref, &dbl[k], n) != RATTLE_OK) {
            return 1;
        }
    }
    rattle_est_out_t o;
    rattle_ref_est_out_t ro;
    const rattle_err_t e1 = rattle_est_get(&est, &o);
    const rattle_err_t e2 = rattle_ref_est_get(&ref, &ro);
    rattle_bench_sink_u64((uint64_t)(uint32_t)o.delta_omega);
    printf("bench_est fs %u Hz, %u samples per call: fixed dw %.4f rad/s (%s), double dw %.4f "
           "rad/s (%s), %u outputs; sizeof(rattle_est_t) = %zu bytes\n",
           fs, chunk, o.delta_omega / 65536.0, rattle_err_str(e1), ro.delta_omega,
           rattle_err_str(e2), o.counters.outputs, sizeof(rattle_est_t));
    return (e1 == RATTLE_OK && e2 == RATTLE_OK) ? 0 : 1;
}
