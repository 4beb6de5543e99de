/* callgrind driver: instructions per pinion speed sample in rattle_est_push() (fixed point)
 * against rattle_ref_est_push() (the double twin), on the same samples.
 * Usage: bench_est FS CHUNK   e.g. bench_est 1000 3 (one CAN frame of 3 samples per call).
 * The signal is the paper's idle point: 83.78 rad/s + 12.57 rad/s at order 3 (6 cylinders,
 * 4-stroke), drifting at +-5.24 rad/s^2 (a triangle of period 4 s), quantized to 0.01 rad/s,
 * with noise of 0.5 % of dw. BENCH_SAMPLES samples are prepared first; the per-period fit is
 * included in the count, so the figure is the amortized cost per sample.
 *        bench_est fit   calls rattle_est_fit_block() (the per-period part alone) on
 * BENCH_BLOCKS prepared blocks of 20..29 samples (no baseline). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../lib/src/estimator_internal.h"
#include "bench_support.h"
#include "rattle/estimator.h"
#include "rattle_ref/estimator.h"

#define BENCH_SAMPLES 30000u
#define BENCH_BLOCKS  2000u

static rattle_q16_t q16[BENCH_SAMPLES];
static double dbl[BENCH_SAMPLES];
static rattle_est_block_t blocks[BENCH_BLOCKS];

/* one period of 3 rad/s + 0.5 rad/s offset, demodulated exactly as the hot path does */
static void prepare_blocks(void)
{
    for (unsigned b = 0u; b < BENCH_BLOCKS; b++) {
        rattle_est_block_t *k = &blocks[b];
        const double len = 20.0 + (double)(b % 10u) + 0.37;
        k->dphi = (uint32_t)(4294967296.0 / len);
        k->phase0 = (uint32_t)((double)k->dphi * (double)(b % 7u) / 7.0);
        k->n = (uint32_t)((4294967296.0 - (double)k->phase0) / (double)k->dphi) + 1u;
        k->base0 = (int64_t)80 << 48;
        uint32_t ph = k->phase0;
        for (uint32_t i = 0u; i < k->n; i++, ph += k->dphi) {
            const double phi = 6.283185307179586 * (double)ph / 4294967296.0;
            const int32_t x = (int32_t)lround((3.0 * cos(phi + 0.1 * b) + 0.5) * 65536.0);
            const uint32_t bin = ph >> RATTLE_EST_TABLE_SHIFT;
            k->sum_x += x;
            k->sum_px += k->sum_x;
            k->sum_xc += (int64_t)x * rattle_est_table_sin(bin + RATTLE_EST_TABLE_COS);
            k->sum_xs += (int64_t)x * rattle_est_table_sin(bin);
            k->sum_xx += (uint64_t)((int64_t)x * x) >> 6;
        }
    }
}

static int bench_fit(void)
{
    prepare_blocks();
    uint64_t acc = 0u;
    for (unsigned b = 0u; b < BENCH_BLOCKS; b++) {
        rattle_q16_t mean = 0;
        rattle_q16_t amp = 0;
        uint16_t q = 0u;
        acc += (uint64_t)rattle_est_fit_block(&blocks[b], &mean, &amp, &q);
        acc += (uint32_t)amp;
    }
    rattle_bench_sink_u64(acc);
    printf("bench_est fit: %u blocks of 20..29 samples\n", BENCH_BLOCKS);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "fit") == 0) {
        return bench_fit();
    }
    const unsigned fs = (argc > 1) ? (unsigned)strtoul(argv[1], NULL, 10) : 1000u;
    const unsigned chunk = (argc > 2) ? (unsigned)strtoul(argv[2], NULL, 10) : 3u;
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
    for (unsigned k = 0u; k < BENCH_SAMPLES; k += chunk) {
        const unsigned n = (BENCH_SAMPLES - k < chunk) ? BENCH_SAMPLES - k : chunk;
        (void)rattle_est_push(&est, &q16[k], n);
    }
    rattle_bench_phase_end();
    for (unsigned k = 0u; k < BENCH_SAMPLES; k += chunk) {
        const unsigned n = (BENCH_SAMPLES - k < chunk) ? BENCH_SAMPLES - k : chunk;
        (void)rattle_ref_est_push(&ref, &dbl[k], n);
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
