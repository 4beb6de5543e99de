/* Accuracy: delta_omega from the fixed-point estimator against the TRUE amplitude of synthetic
 * pinion speed signals, and the measured settling time in engine cycles.
 * Signals (est_signal.h): sensor quantization 0.01 rad/s (the DBC resolution), white Gaussian
 * noise of 0.5 % of dw, and the idle speed drifting +-50 rpm/s: constant ramps of -5.24, 0 and
 * +5.24 rad/s^2 and a wander 1.67 sin(2 pi t / 2 s) rad/s (peak slope 5.24 rad/s^2).
 * Grid: omega_m 50, 83.78, 150, 300 rad/s; orders 1, 1.5, 2, 3, 4, 6; fs 500, 1000, 2000,
 * 5000 Hz; dw 2, 5, 12.57, 25, 50 rad/s; skipped where the excitation exceeds fs/4 or
 * omega_m - dw < 30 rad/s. Configuration: settle_periods 4, avg_periods 8.
 * Budget (issue 2): every output within 1 % of the true dw (including the first valid one),
 * inside the envelope dw <= 0.5 omega_m at every instant of the case (the paper's idle point has
 * dw / omega_m = 0.15). Cases beyond it (the speed swinging below half its mean) are run and
 * printed, not held to the budget.
 * Settling: from the first sample to the first valid output, in engine cycles (one cycle =
 * strokes / 2 revolutions of the measured shaft); inside the envelope it must not exceed
 * rattle_est_settle_cycles() + rattle_est_window_cycles() cycles + 2 periods (the window's
 * rising period, and the first period, timed at the first sample's speed, off by up to dw),
 * unless a window was refused for its quality before. Refused windows inside the envelope are
 * counted and may be at most 1 per 1000 (the quality gate is conservative; the budget holds for
 * every published output). */
#include <stdio.h>
#include <stdlib.h>

#include "est_signal.h"
#include "rattle/advanced/estimator.h"
#include "rattle_ref/estimator.h"

#define BUDGET_REL 0.01
#define SETTLE     4u
#define AVG        8u
#define DURATION_S 4.5

typedef struct {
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
    return s->v[(size_t)(p * (double)(s->n - 1u) + 0.5)];
}

int main(void)
{
    static const double omegas[] = {50.0, 83.78, 150.0, 300.0};
    static const struct {
        unsigned cyl, strokes;
    } engines[] = {{1u, 2u}, {3u, 4u}, {4u, 4u}, {6u, 4u}, {8u, 4u}, {6u, 2u}};
    static const unsigned rates[] = {500u, 1000u, 2000u, 5000u};
    static const double dws[] = {2.0, 5.0, 12.57, 25.0, 50.0};
    static const struct {
        double drift, wander;
        const char *name;
    } drifts[] = {{-5.24, 0.0, "ramp -5.24"},
                  {0.0, 0.0, "steady"},
                  {5.24, 0.0, "ramp +5.24"},
                  {0.0, 1.67, "wander"}};
    stats_t fx_err = {0}, rf_err = {0}, settle_cyc = {0}, settle_per = {0};
    stats_t by_dw[5] = {{0}}, by_drift[4] = {{0}}, outside = {0};
    stats_t settle_by_engine[6] = {{0}};
    double worst = -1.0;
    char worst_desc[200] = "";
    unsigned n_cases = 0u, n_fail_settle = 0u, n_no_output = 0u, n_refused = 0u;
    unsigned long long samples = 0u;
    est_rng_t seed = {0x243F6A8885A308D3u};
    for (size_t io = 0; io < sizeof omegas / sizeof omegas[0]; io++) {
        for (size_t ie = 0; ie < sizeof engines / sizeof engines[0]; ie++) {
            for (size_t ir = 0; ir < sizeof rates / sizeof rates[0]; ir++) {
                for (size_t id = 0; id < sizeof dws / sizeof dws[0]; id++) {
                    for (size_t ik = 0; ik < sizeof drifts / sizeof drifts[0]; ik++) {
                        const double order = 2.0 * engines[ie].cyl / engines[ie].strokes;
                        const double w0 = omegas[io];
                        const double dw = dws[id];
                        const unsigned fs = rates[ir];
                        double smax = floor(EST_TWO_PI * fs / (4.0 * order)) - 1.0;
                        smax = smax > 1000.0 ? 1000.0 : smax;
                        if (w0 + dw + 30.0 > smax || w0 - dw < 30.0) {
                            continue;
                        }
                        n_cases++;
                        const double w_low =
                            w0 + fmin(0.0, drifts[ik].drift * DURATION_S) - drifts[ik].wander;
                        const int inside = dw <= 0.5 * w_low;
                        const rattle_est_config_t cfg = {
                            .sample_rate_hz = (uint16_t)fs,
                            .cylinders = (uint8_t)engines[ie].cyl,
                            .strokes = (uint8_t)engines[ie].strokes,
                            .speed_min = est_to_q16(1.0),
                            .speed_max = est_to_q16(smax),
                            .step_max = est_to_q16(
                                fmin(smax - 1.0, 2.0 * dw * order * (w0 + dw) / fs + 5.0)),
                            .avg_periods = AVG,
                            .settle_periods = SETTLE,
                        };
                        rattle_est_t fx;
                        rattle_ref_est_t rf;
                        rattle_diag_t d;
                        if (rattle_est_init(&fx, &cfg, &d) != RATTLE_OK ||
                            rattle_ref_est_init(&rf, &cfg, &d) != RATTLE_OK) {
                            printf("FAIL: config rejected: %s %s\n", rattle_field_str(d.field),
                                   rattle_err_str(d.why));
                            return 1;
                        }
                        est_signal_t g = {0};
                        g.fs = fs;
                        g.order = order;
                        g.w0 = w0;
                        g.dw = dw;
                        g.drift = drifts[ik].drift;
                        g.wander_amp = drifts[ik].wander;
                        g.wander_period = drifts[ik].wander > 0.0 ? 2.0 : 0.0;
                        g.noise = 0.005 * dw;
                        g.quant = 0.01;
                        g.phi0 = EST_TWO_PI * est_urand(&seed);
                        g.rng.s = seed.s;
                        uint32_t seen_fx = 0u, seen_rf = 0u;
                        const unsigned refused0 = n_refused;
                        int settled = 0;
                        const unsigned long n = (unsigned long)(DURATION_S * fs);
                        for (unsigned long k = 0u; k < n; k++) {
                            const rattle_q16_t wq = est_to_q16(est_signal_next(&g));
                            const double wd = (double)wq / 65536.0;
                            (void)rattle_est_push(&fx, &wq, 1u);
                            (void)rattle_ref_est_push(&rf, &wd, 1u);
                            samples++;
                            rattle_est_out_t o;
                            rattle_ref_est_out_t ro;
                            const rattle_err_t got_fx = rattle_est_get(&fx, &o);
                            if (got_fx != RATTLE_OK && o.counters.outputs != seen_fx) {
                                /* a window refused for its quality */
                                seen_fx = o.counters.outputs;
                                if (inside) {
                                    n_refused++;
                                    if (getenv("EST_VERBOSE")) {
                                        printf("  refused: omega_m %.2f dw %.2f order %.1f fs %u "
                                               "%s output %u quality %.3f\n",
                                               w0, dw, order, fs, drifts[ik].name,
                                               o.counters.outputs, o.quality / 65536.0);
                                    }
                                }
                            }
                            if (got_fx == RATTLE_OK && o.counters.outputs != seen_fx) {
                                seen_fx = o.counters.outputs;
                                const double e = fabs(o.delta_omega / 65536.0 - dw) / dw;
                                if (!inside) {
                                    push_stat(&outside, e);
                                } else {
                                    push_stat(&fx_err, e);
                                    push_stat(&by_dw[id], e);
                                    push_stat(&by_drift[ik], e);
                                }
                                if (inside && e > BUDGET_REL && getenv("EST_VERBOSE")) {
                                    printf("  over budget: omega_m %.2f dw %.2f order %.1f fs %u "
                                           "%s output %u t %.3f: %.5f (%.2e) periods %u\n",
                                           w0, dw, order, fs, drifts[ik].name, o.counters.outputs,
                                           g.t, o.delta_omega / 65536.0, e, o.periods);
                                }
                                if (inside && e > worst) {
                                    worst = e;
                                    snprintf(
                                        worst_desc, sizeof worst_desc,
                                        "omega_m %.2f, dw %.2f, order %.1f, fs %u, %s, output %u",
                                        w0, dw, order, fs, drifts[ik].name, seen_fx);
                                }
                                if (!settled) {
                                    settled = 1;
                                    /* theta is the measured shaft angle at this sample */
                                    const double revs = g.theta / EST_TWO_PI;
                                    const double cycles = revs / (engines[ie].strokes / 2.0);
                                    const double periods = revs * order;
                                    push_stat(&settle_cyc, cycles);
                                    push_stat(&settle_by_engine[ie], cycles);
                                    push_stat(&settle_per, periods);
                                    /* settling + the window's rising period + the window */
                                    const double bound = (double)((rattle_est_settle_cycles(&cfg) +
                                                                   rattle_est_window_cycles(&cfg)) *
                                                                  engines[ie].cyl) +
                                                         2.0;
                                    if (inside && periods > bound && n_refused == refused0) {
                                        n_fail_settle++;
                                        if (getenv("EST_VERBOSE")) {
                                            printf("  late: omega_m %.2f dw %.2f order %.1f fs %u "
                                                   "%s: %.2f periods (bound %.1f), %u resets\n",
                                                   w0, dw, order, fs, drifts[ik].name, periods,
                                                   bound, o.counters.resets);
                                        }
                                    }
                                }
                            }
                            if (rattle_ref_est_get(&rf, &ro) == RATTLE_OK &&
                                ro.counters.outputs != seen_rf) {
                                seen_rf = ro.counters.outputs;
                                if (inside) {
                                    push_stat(&rf_err, fabs(ro.delta_omega - dw) / dw);
                                }
                            }
                        }
                        if (!settled && inside) {
                            n_no_output++;
                        }
                    }
                }
            }
        }
    }
    const size_t n_out = fx_err.n;
    const double fx_max = pct(&fx_err, 1.0), fx_p99 = pct(&fx_err, 0.99);
    printf("estimator vs true amplitude: %u cases, %zu outputs, %llu samples\n", n_cases, n_out,
           samples);
    printf("  (quantization 0.01 rad/s, noise 0.5 %% of dw, drift +-5.24 rad/s^2; settle %u, avg "
           "%u)\n",
           SETTLE, AVG);
    printf("  fixed  |dw - true|/true: p50 %.3e  p99 %.3e  max %.3e (budget %.0e)\n",
           pct(&fx_err, 0.5), fx_p99, fx_max, BUDGET_REL);
    printf("  double |dw - true|/true: p50 %.3e  p99 %.3e  max %.3e\n", pct(&rf_err, 0.5),
           pct(&rf_err, 0.99), pct(&rf_err, 1.0));
    printf("  worst (fixed): %s\n", worst_desc);
    for (size_t id = 0; id < sizeof dws / sizeof dws[0]; id++) {
        printf("    dw %6.2f rad/s: p99 %.3e  max %.3e\n", dws[id], pct(&by_dw[id], 0.99),
               pct(&by_dw[id], 1.0));
    }
    for (size_t ik = 0; ik < sizeof drifts / sizeof drifts[0]; ik++) {
        printf("    %-10s     : p99 %.3e  max %.3e\n", drifts[ik].name, pct(&by_drift[ik], 0.99),
               pct(&by_drift[ik], 1.0));
    }
    printf("  outside the envelope (dw > 0.5 omega_m): %zu outputs, p99 %.3e  max %.3e (not held "
           "to the budget)\n",
           outside.n, pct(&outside, 0.99), pct(&outside, 1.0));
    for (size_t ie = 0; ie < sizeof engines / sizeof engines[0]; ie++) {
        printf("    settling, %2u cylinders %u-stroke (order %.1f): engine cycles min %.2f  max "
               "%.2f\n",
               engines[ie].cyl, engines[ie].strokes, 2.0 * engines[ie].cyl / engines[ie].strokes,
               pct(&settle_by_engine[ie], 0.0), pct(&settle_by_engine[ie], 1.0));
    }
    printf("  settling to the first valid output: engine cycles min %.2f  p50 %.2f  max %.2f;"
           " excitation periods min %.2f  max %.2f\n",
           pct(&settle_cyc, 0.0), pct(&settle_cyc, 0.5), pct(&settle_cyc, 1.0),
           pct(&settle_per, 0.0), pct(&settle_per, 1.0));
    int fail = 0;
    if (fx_max > BUDGET_REL) {
        printf("FAIL: an output is off the true amplitude by more than 1 %%\n");
        fail = 1;
    }
    printf("  windows refused for quality inside the envelope: %u of %zu (allowed 1 per 1000)\n",
           n_refused, n_out + n_refused);
    if (n_refused * 1000u > n_out + n_refused) {
        printf("FAIL: too many clean windows refused\n");
        fail = 1;
    }
    if (n_no_output > 0u || n_fail_settle > 0u) {
        printf("FAIL: %u cases without output, %u settling over (settle + window) cycles + 1 "
               "period\n",
               n_no_output, n_fail_settle);
        fail = 1;
    }
    free(fx_err.v);
    free(rf_err.v);
    free(settle_cyc.v);
    free(settle_per.v);
    free(outside.v);
    for (size_t k = 0; k < 6u; k++) {
        free(settle_by_engine[k].v);
        if (k < 5u) {
            free(by_dw[k].v);
        }
        if (k < 4u) {
            free(by_drift[k].v);
        }
    }
    printf("%s\n", fail ? "FAILED" : "PASSED");
    return fail;
}
