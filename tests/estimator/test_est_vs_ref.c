/* Accuracy: the fixed-point estimator against the same algorithm in double (ref/), on random
 * cases over the envelope omega_m 50..300 rad/s, delta_omega 0..50 rad/s, orders 1..6 (2- and
 * 4-stroke), sample rates 500..5000 Hz, with 0.01 rad/s quantization and a drift of up to
 * +-5.24 rad/s^2. Both estimators see the same quantized samples. A case is
 * redrawn when the configuration is impossible (excitation above fs/4 at omega_m + dw, or
 * omega_m - dw < 30 rad/s, room for the drift); the count of redraws is printed.
 * The double twin demodulates at the same 12-bit phase bins as the fixed-point table (that
 * quantization is part of the algorithm; its effect on the true amplitude is measured by
 * test_est_synthetic). A second twin with exact trigonometry is run for information.
 * Budget (issue 2): delta_omega within 0.1 % of the double result, at p99 and at worst; for
 * dw_ref < 1 rad/s the error is taken relative to 1 rad/s.
 * For information (not held to the budget) every case is run again with white noise of 0.5 % of
 * dw: with few samples per period and avg_periods 1, rounding differences of 1e-5 rad/s in the
 * tracked speed can move a period boundary by one sample, and the two implementations then fit
 * slightly different windows of noisy data; that figure shows the size of this effect.
 * Usage: test_est_vs_ref [cases] (default 10000). */
#include <stdio.h>
#include <stdlib.h>

#include "est_signal.h"
#include "rattle/advanced/estimator.h"
#include "rattle_ref/estimator.h"

#define OUTPUTS_PER_CASE 3u
#define BUDGET_REL       1e-3

typedef struct stats {
    double *v;
    size_t n, cap;
} stats_t;

static void push_stat(stats_t *s, double x)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? 2u * s->cap : 1024u;
        s->v = realloc(s->v, s->cap * sizeof *s->v);
        if (!s->v) {
            abort();
        }
    }
    s->v[s->n++] = x;
}

static double pct(stats_t *s, double p)
{
    if (s->n == 0u) {
        return 0.0;
    }
    qsort(s->v, s->n, sizeof *s->v, est_cmp_double);
    size_t k = (size_t)(p * (double)(s->n - 1u) + 0.5);
    return s->v[k];
}

int main(int argc, char **argv)
{
    const unsigned cases = (argc > 1) ? (unsigned)strtoul(argv[1], NULL, 10) : 10000u;
    est_rng_t rng = {0x9E3779B97F4A7C15u};
    stats_t dw_err = {0};
    stats_t om_err = {0};
    stats_t q_err = {0};
    stats_t x_err = {0};
    stats_t dw_noisy = {0};
    unsigned redraws = 0u;
    unsigned missing_outputs = 0u;
    unsigned judged = 0u, disagree = 0u;
    double q_disagree = 0.0;
    unsigned long long samples = 0u;
    double worst_case[6] = {0};
    double worst = -1.0;
    for (unsigned c = 0u; c < cases; c++) {
        rattle_est_config_t cfg;
        est_signal_t g0 = {0};
        for (;;) {
            const unsigned order = 1u + (unsigned)(est_urand(&rng) * 6.0);
            const unsigned strokes = (est_urand(&rng) < 0.5) ? 2u : 4u;
            const unsigned fs = 500u + (unsigned)(est_urand(&rng) * 4501.0);
            const double w0 = 50.0 + 250.0 * est_urand(&rng);
            const double dw = 50.0 * est_urand(&rng);
            double smax = floor(EST_TWO_PI * fs / (4.0 * order)) - 1.0;
            smax = (smax > 1000.0) ? 1000.0 : smax;
            /* room for the drift over a case (< 5 s): +-25 rad/s */
            if (w0 + dw + 30.0 > smax || w0 - dw < 30.0) {
                redraws++;
                continue;
            }
            cfg = (rattle_est_config_t){
                .sample_rate_hz = (uint16_t)fs,
                .cylinders = (uint8_t)(order * strokes / 2u),
                .strokes = (uint8_t)strokes,
                .speed_min = est_to_q16(1.0),
                .speed_max = est_to_q16(smax),
                .step_max = est_to_q16(fmin(smax - 1.0, 2.0 * dw * order * (w0 + dw) / fs + 5.0)),
                .avg_periods = (uint8_t)(1u + (unsigned)(est_urand(&rng) * 8.0)),
                .settle_periods = (uint8_t)(3u + (unsigned)(est_urand(&rng) * 4.0)),
            };
            g0.fs = fs;
            g0.order = order;
            g0.w0 = w0;
            g0.dw = dw;
            g0.drift = 5.24 * (2.0 * est_urand(&rng) - 1.0);
            g0.noise = 0.005 * dw;
            g0.quant = 0.01;
            g0.phi0 = EST_TWO_PI * est_urand(&rng);
            g0.rng.s = rng.s ^ 0x5555u;
            break;
        }
        for (int pass = 0; pass < 2; pass++) {
            est_signal_t g = g0;
            if (pass == 0) {
                g.noise = 0.0; /* the asserted comparison: quantized, drifting, no noise */
            }
            stats_t *const dws = pass ? &dw_noisy : &dw_err;
            rattle_est_t fx;
            rattle_ref_est_t rf;
            rattle_ref_est_t rx; /* exact trigonometry: shows what the 12-bit table costs */
            rattle_diag_t d;
            if (rattle_est_init(&fx, &cfg, &d) != RATTLE_OK ||
                rattle_ref_est_init(&rf, &cfg, &d) != RATTLE_OK ||
                rattle_ref_est_init(&rx, &cfg, &d) != RATTLE_OK) {
                printf("FAIL: case %u: config rejected: field %s (%s)\n", c,
                       rattle_field_str(d.field), rattle_err_str(d.why));
                return 1;
            }
            rattle_ref_est_set_exact_trig(&rx, 1);
            /* generous limit: settling and 3 windows (in cycles of `cylinders` periods) + 3
             * periods at the lowest speed of the case */
            const double period = EST_TWO_PI / (g.order * (g.w0 - 25.0));
            const unsigned blocks = (rattle_est_settle_cycles(&cfg) +
                                     OUTPUTS_PER_CASE * rattle_est_window_cycles(&cfg)) *
                                        cfg.cylinders +
                                    3u;
            const unsigned long limit = (unsigned long)(blocks * period * g.fs);
            uint8_t fx_st[OUTPUTS_PER_CASE] = {0}, rf_st[OUTPUTS_PER_CASE] = {0};
            double fx_dw[OUTPUTS_PER_CASE] = {0}, rf_dw[OUTPUTS_PER_CASE] = {0};
            double fx_om[OUTPUTS_PER_CASE] = {0}, rf_om[OUTPUTS_PER_CASE] = {0};
            double fx_q[OUTPUTS_PER_CASE] = {0}, rf_q[OUTPUTS_PER_CASE] = {0};
            double rx_dw[OUTPUTS_PER_CASE] = {0};
            unsigned nf = 0u, nr = 0u, nx = 0u;
            for (unsigned long k = 0u;
                 k < limit && (nf < OUTPUTS_PER_CASE || nr < OUTPUTS_PER_CASE); k++) {
                const double w = est_signal_next(&g);
                const rattle_q16_t wq = est_to_q16(w);
                const double wd = (double)wq / 65536.0;
                (void)rattle_est_push(&fx, &wq, 1u);
                (void)rattle_ref_est_push(&rf, &wd, 1u);
                (void)rattle_ref_est_push(&rx, &wd, 1u);
                samples++;
                rattle_est_out_t of;
                rattle_ref_est_out_t orf;
                /* every window output, valid or refused for its quality */
                (void)rattle_est_get(&fx, &of);
                if (of.counters.outputs > nf && nf < OUTPUTS_PER_CASE) {
                    fx_dw[nf] = of.delta_omega / 65536.0;
                    fx_om[nf] = of.omega_m / 65536.0;
                    fx_q[nf] = of.quality / 65536.0;
                    fx_st[nf] = of.state;
                    nf++;
                }
                (void)rattle_ref_est_get(&rf, &orf);
                if (orf.counters.outputs > nr && nr < OUTPUTS_PER_CASE) {
                    rf_dw[nr] = orf.delta_omega;
                    rf_om[nr] = orf.omega_m;
                    rf_q[nr] = orf.quality;
                    rf_st[nr] = orf.state;
                    nr++;
                }
                if (rattle_ref_est_get(&rx, &orf) == RATTLE_OK && orf.counters.outputs > nx &&
                    nx < OUTPUTS_PER_CASE) {
                    rx_dw[nx++] = orf.delta_omega;
                }
            }
            if (pass == 0 && (nf != OUTPUTS_PER_CASE || nr != OUTPUTS_PER_CASE)) {
                missing_outputs++;
            }
            const unsigned m = nf < nr ? nf : nr;
            for (unsigned k = 0u; k < m; k++) {
                if (pass == 0) {
                    push_stat(&q_err, fabs(fx_q[k] - rf_q[k]));
                    judged++;
                }
                if (fx_st[k] != rf_st[k]) {
                    /* one passed the quality gate, the other did not: a quality at the
                     * threshold */
                    if (pass == 0) {
                        disagree++;
                        q_disagree = fmax(q_disagree, fabs(fx_q[k] - 0.5));
                        if (getenv("EST_VERBOSE")) {
                            printf("  case %u output %u: omega_m %.2f dw %.3f order %.0f fs %.0f "
                                   "drift %.2f: states %u / %u, quality %.4f / %.4f\n",
                                   c, k, g.w0, g.dw, g.order, g.fs, g.drift, fx_st[k], rf_st[k],
                                   fx_q[k], rf_q[k]);
                        }
                    }
                    continue;
                }
                if (fx_st[k] != RATTLE_EST_VALID) {
                    continue;
                }
                const double e = fabs(fx_dw[k] - rf_dw[k]) / fmax(rf_dw[k], 1.0);
                push_stat(dws, e);
                if (pass) {
                    continue;
                }
                push_stat(&om_err, fabs(fx_om[k] - rf_om[k]));
                if (getenv("EST_VERBOSE") && (fabs(fx_q[k] - rf_q[k]) > 0.01 || e > BUDGET_REL)) {
                    printf(
                        "  case %u output %u: omega_m %.2f dw %.3f order %.0f fs %.0f drift %.2f "
                        "avg %u settle %u: dw %.5f / %.5f, quality %.4f / %.4f, omega %.4f / "
                        "%.4f\n",
                        c, k, g.w0, g.dw, g.order, g.fs, g.drift, cfg.avg_periods,
                        cfg.settle_periods, fx_dw[k], rf_dw[k], fx_q[k], rf_q[k], fx_om[k],
                        rf_om[k]);
                }
                if (k < nx) {
                    push_stat(&x_err, fabs(fx_dw[k] - rx_dw[k]) / fmax(rx_dw[k], 1.0));
                }
                if (e > worst) {
                    worst = e;
                    worst_case[0] = g.w0;
                    worst_case[1] = g.dw;
                    worst_case[2] = g.order;
                    worst_case[3] = g.fs;
                    worst_case[4] = g.drift;
                    worst_case[5] = cfg.avg_periods;
                }
            }
        }
    }
    const size_t n = dw_err.n;
    const double dw_max = pct(&dw_err, 1.0), dw_p99 = pct(&dw_err, 0.99),
                 dw_p50 = pct(&dw_err, 0.5);
    const double om_max = pct(&om_err, 1.0), om_p99 = pct(&om_err, 0.99);
    const double q_max = pct(&q_err, 1.0), q_p99 = pct(&q_err, 0.99);
    printf("estimator fixed vs double: %u cases (%u redrawn), %zu outputs compared, %llu samples\n",
           cases, redraws, n, samples);
    printf("  delta_omega rel. error (vs max(dw_ref, 1 rad/s)): p50 %.3e  p99 %.3e  max %.3e "
           "(budget %.1e)\n",
           dw_p50, dw_p99, dw_max, BUDGET_REL);
    printf("  worst at omega_m %.2f rad/s, dw %.3f rad/s, order %.0f, fs %.0f Hz, drift %.2f "
           "rad/s^2, avg %.0f\n",
           worst_case[0], worst_case[1], worst_case[2], worst_case[3], worst_case[4],
           worst_case[5]);
    const double x_p99 = pct(&x_err, 0.99), x_max = pct(&x_err, 1.0);
    printf("  for information, vs the double with exact trigonometry instead of the 12-bit phase "
           "table: p99 %.3e  max %.3e\n",
           x_p99, x_max);
    printf("  for information, the same cases with white noise of 0.5 %% of dw: p99 %.3e  max "
           "%.3e (not held to the budget, see the header)\n",
           pct(&dw_noisy, 0.99), pct(&dw_noisy, 1.0));
    printf("  omega_m abs. error: p99 %.3e  max %.3e rad/s\n", om_p99, om_max);
    printf("  quality abs. error: p99 %.3e  max %.3e\n", q_p99, q_max);
    printf("  cases with fewer than %u outputs from either: %u\n", OUTPUTS_PER_CASE,
           missing_outputs);
    printf("  quality gate: %u of %u windows judged differently (all within %.4f of the "
           "threshold)\n",
           disagree, judged, q_disagree);
    int fail = 0;
    if (n < (size_t)cases * OUTPUTS_PER_CASE * 9u / 10u || missing_outputs > cases / 100u) {
        printf("FAIL: too few outputs compared\n");
        fail = 1;
    }
    if (dw_p99 > BUDGET_REL || dw_max > BUDGET_REL) {
        printf("FAIL: delta_omega error over budget\n");
        fail = 1;
    }
    if (disagree * 200u > judged || q_disagree > 0.02) {
        printf("FAIL: the quality gate judges differently away from its threshold\n");
        fail = 1;
    }
    if (om_max > 0.01) {
        printf("FAIL: omega_m error over 0.01 rad/s\n");
        fail = 1;
    }
    free(dw_err.v);
    free(om_err.v);
    free(q_err.v);
    free(x_err.v);
    free(dw_noisy.v);
    printf("%s\n", fail ? "FAILED" : "PASSED");
    return fail;
}
