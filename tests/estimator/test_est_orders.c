/* Accuracy on engine-like signals (issue 10): delta_omega of the firing order within 1 % of the
 * true amplitude and omega_m within 0.05 % of the true mean speed over the output window, at 16
 * acquisition start points spread over one engine cycle, for each nuisance class alone and all
 * combined:
 *   harm   harmonics 2x and 3x of the firing order, each 30 % of dw, phases rotating per start
 *   half   every half order 0.5 .. n_o - 0.5 (cylinder imbalance), each 20 % of dw, random phases
 *   runout order 1 of the measured shaft at 1 % of omega_m (sensor-wheel runout)
 *   noise  white noise 1 % of dw
 *   drift  idle speed ramping +-50 rpm/s (+-5.24 rad/s^2) or wandering (1.67 rad/s at 0.5 Hz)
 *   all    every class above at once (drift: ramp +, ramp -, wander in turn)
 * over 4-stroke engines of 3, 4, 5, 6 and 8 cylinders and sample rates 500 .. 5000 Hz, every
 * signal quantized to the DBC resolution (0.01 rad/s). Paper idle point: omega_m 83.78 rad/s,
 * dw 12.57 rad/s. Fixed seeds. Both the fixed-point estimator and its double twin run; the
 * budget is asserted on the fixed-point outputs (the ones the product publishes), and every
 * valid output counts, the first one included.
 * Second part: signals the model cannot explain must be refused (quality below
 * RATTLE_EST_QUALITY_MIN, state RATTLE_EST_UNEXPLAINED): a chirp, a step of the mean speed,
 * strong white noise; and the clean signals above must all stay above it. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "est_signal.h"
#include "rattle/advanced/estimator.h"
#include "rattle/advanced/report.h"
#include "rattle_ref/estimator.h"

#define DW_BUDGET 0.01
#define WM_BUDGET 0.0005
#define W0        83.78
#define DW        12.57
#define STARTS    16u
#define DUR_S     2.0
/* h of the fixed point within this of its double twin (absolute; h's LSB is 2.4e-4) */
#define H_TWIN_BUDGET 0.005

enum { C_SINGLE, C_HARM, C_HALF, C_RUNOUT, C_NOISE, C_DRIFT, C_ALL, C_N };
static const char *const class_name[C_N] = {"single", "harm",  "half", "runout",
                                            "noise",  "drift", "all"};

typedef struct {
    double dw_max, wm_max, q_min;
    unsigned outputs, invalid;
    /* harmonics ratio h (rattle_est_out_t.harmonics / 4096): largest and smallest of the valid
     * outputs, largest |fixed - double| and its sum (typical = mean) over the outputs compared
     * (output i of each), largest |fixed - true| */
    double h_max, h_min, h_twin_max, h_twin_sum, h_true_max;
    unsigned h_twin_n;
} result_t;

static void result_add(result_t *r, const result_t *x)
{
    r->h_max = fmax(r->h_max, x->h_max);
    r->h_min = (r->outputs == 0u) ? x->h_min : fmin(r->h_min, x->h_min);
    r->h_twin_max = fmax(r->h_twin_max, x->h_twin_max);
    r->h_twin_sum += x->h_twin_sum;
    r->h_twin_n += x->h_twin_n;
    r->h_true_max = fmax(r->h_true_max, x->h_true_max);
    r->dw_max = fmax(r->dw_max, x->dw_max);
    r->wm_max = fmax(r->wm_max, x->wm_max);
    r->q_min = (r->outputs == 0u) ? x->q_min : fmin(r->q_min, x->q_min);
    r->outputs += x->outputs;
    r->invalid += x->invalid;
}

static rattle_est_config_t config(unsigned fs, unsigned cyl)
{
    const double order = cyl / 2.0;
    double smax = floor(EST_TWO_PI * fs / (4.0 * order)) - 1.0;
    smax = smax > 400.0 ? 400.0 : smax;
    const rattle_est_config_t cfg = {
        .sample_rate_hz = (uint16_t)fs,
        .cylinders = (uint8_t)cyl,
        .strokes = 4u,
        .speed_min = est_to_q16(20.0),
        .speed_max = est_to_q16(smax),
        .step_max = est_to_q16(fmin(smax - 21.0, 2.0 * DW * order * (W0 + DW) / fs + 5.0)),
        .avg_periods = 8u,
        .settle_periods = 4u,
    };
    return cfg;
}

/* True mean speed over an output window: the mean of w_m over the samples [k_prev - P, k_out)
 * with the window's linear edges (rising over the first excitation period of P samples, falling
 * over the last), P = samples per excitation period at the mean speed (docs/estimator.md). */
static double true_mean(const est_signal_t *g, unsigned long k_prev, unsigned long k_out)
{
    const double t_mid = 0.5 * ((double)k_prev + (double)k_out) / g->fs;
    const double p = g->fs * EST_TWO_PI / (g->order * est_signal_mean(g, t_mid));
    const double k0 = (double)k_prev - p;
    double s = 0.0, sw = 0.0;
    for (unsigned long k = (k0 > 0.0) ? (unsigned long)k0 : 0u; k < k_out; k++) {
        double w = 1.0;
        if ((double)k < (double)k_prev) {
            w = ((double)k - k0) / p;
        } else if ((double)k >= (double)k_out - p) {
            w = ((double)k_out - (double)k) / p;
        }
        if (w > 0.0) {
            s += w * est_signal_mean(g, (double)k / g->fs);
            sw += w;
        }
    }
    return s / sw;
}

/* Build the signal of class c for start index st (0 .. STARTS-1). */
static void make_signal(est_signal_t *g, int c, unsigned fs, unsigned cyl, unsigned st,
                        est_rng_t *rng)
{
    memset(g, 0, sizeof *g);
    const double order = cyl / 2.0;
    g->fs = fs;
    g->order = order;
    g->w0 = W0;
    g->dw = DW;
    g->quant = 0.01;
    g->phi0 = EST_TWO_PI * est_urand(rng);
    /* acquisition start: st/16 of an engine cycle (two revolutions) into the signal */
    g->theta = 2.0 * EST_TWO_PI * (double)st / STARTS;
    g->rng.s = rng->s ^ 0x9E3779B97F4A7C15u;
    const int all = c == C_ALL;
    if (c == C_HARM || all) {
        for (unsigned h = 2u; h <= 3u; h++) {
            g->extra[g->n_extra].order = h * order;
            g->extra[g->n_extra].amp = 0.3 * DW;
            g->extra[g->n_extra].phase = EST_TWO_PI * est_urand(rng);
            g->n_extra++;
        }
    }
    if (c == C_HALF || all) {
        for (double o = 0.5; o < order - 0.25 && g->n_extra < 8u; o += 0.5) {
            if (all && o == 1.0) {
                continue; /* order 1 is the runout's below */
            }
            g->extra[g->n_extra].order = o;
            g->extra[g->n_extra].amp = 0.2 * DW;
            g->extra[g->n_extra].phase = EST_TWO_PI * est_urand(rng);
            g->n_extra++;
        }
    }
    if ((c == C_RUNOUT || all) && g->n_extra < 8u) {
        g->extra[g->n_extra].order = 1.0;
        g->extra[g->n_extra].amp = 0.01 * W0;
        g->extra[g->n_extra].phase = EST_TWO_PI * est_urand(rng);
        g->n_extra++;
    }
    if (c == C_NOISE || all) {
        g->noise = 0.01 * DW;
    }
    if (c == C_DRIFT || all) {
        switch (st % 3u) {
        case 0u:
            g->drift = 5.24;
            break;
        case 1u:
            g->drift = -5.24;
            break;
        default:
            g->wander_amp = 1.67;
            g->wander_period = 2.0;
            break;
        }
    }
}

/* True harmonics ratio of class c: 2 a_2 / dw + 3 a_3 / dw (harmonics at 30 % of dw each). */
static double true_h(int c)
{
    return (c == C_HARM || c == C_ALL) ? (2.0 + 3.0) * 0.3 : 0.0;
}

/* Run one signal through both estimators; errors of every valid fixed-point output. */
static result_t run_case(est_signal_t *g, const rattle_est_config_t *cfg, double h_true,
                         result_t *ref_res, double *q_min_fx)
{
    result_t r = {0}, rr = {0};
    double h_fx[64], h_rf[64]; /* the valid outputs' h, in order (2 s: fewer than 64) */
    unsigned n_fx = 0u, n_rf = 0u;
    r.q_min = 2.0;
    r.h_min = 1e9;
    rr.q_min = 2.0;
    rattle_est_t fx;
    rattle_ref_est_t rf;
    rattle_diag_t d;
    if (rattle_est_init(&fx, cfg, &d) != RATTLE_OK ||
        rattle_ref_est_init(&rf, cfg, &d) != RATTLE_OK) {
        printf("FAIL: config rejected: %s %s\n", rattle_field_str(d.field), rattle_err_str(d.why));
        exit(1);
    }
    uint32_t seen = 0u, seen_rf = 0u;
    const unsigned long n = (unsigned long)(DUR_S * g->fs);
    unsigned long last_out = 0u;
    unsigned long last_out_rf = 0u;
    for (unsigned long k = 0u; k < n; k++) {
        const rattle_q16_t wq = est_to_q16(est_signal_next(g));
        const double wd = (double)wq / 65536.0;
        (void)rattle_est_push(&fx, &wq, 1u);
        (void)rattle_ref_est_push(&rf, &wd, 1u);
        /* an output appears with the sample after its window: the window is the samples since
         * the previous output plus one period before it (the first output: dw only) */
        rattle_est_out_t o;
        const rattle_err_t got = rattle_est_get(&fx, &o);
        if (o.counters.outputs != seen) {
            seen = o.counters.outputs;
            if (got != RATTLE_OK) {
                r.invalid++;
            } else {
                r.dw_max = fmax(r.dw_max, fabs(o.delta_omega / 65536.0 - g->dw) / g->dw);
                r.q_min = fmin(r.q_min, o.quality / 65536.0);
                const double h = o.harmonics / 4096.0;
                r.h_max = fmax(r.h_max, h);
                r.h_min = fmin(r.h_min, h);
                r.h_true_max = fmax(r.h_true_max, fabs(h - h_true));
                if (n_fx < 64u) {
                    h_fx[n_fx++] = h;
                }
                r.outputs++;
                if (last_out > 0u) {
                    const double wm = true_mean(g, last_out, k);
                    r.wm_max = fmax(r.wm_max, fabs(o.omega_m / 65536.0 - wm) / wm);
                }
            }
            last_out = k;
        }
        rattle_ref_est_out_t ro;
        const rattle_err_t got_rf = rattle_ref_est_get(&rf, &ro);
        if (ro.counters.outputs != seen_rf) {
            seen_rf = ro.counters.outputs;
            if (got_rf != RATTLE_OK) {
                rr.invalid++;
            } else {
                rr.dw_max = fmax(rr.dw_max, fabs(ro.delta_omega - g->dw) / g->dw);
                rr.q_min = fmin(rr.q_min, ro.quality);
                rr.h_max = fmax(rr.h_max, ro.harmonics);
                rr.h_true_max = fmax(rr.h_true_max, fabs(ro.harmonics - h_true));
                if (n_rf < 64u) {
                    h_rf[n_rf++] = ro.harmonics;
                }
                rr.outputs++;
                if (last_out_rf > 0u) {
                    const double wm = true_mean(g, last_out_rf, k);
                    rr.wm_max = fmax(rr.wm_max, fabs(ro.omega_m - wm) / wm);
                }
            }
            last_out_rf = k;
        }
    }
    for (unsigned i = 0u; (i < n_fx) && (i < n_rf); i++) {
        const double e = fabs(h_fx[i] - h_rf[i]);
        r.h_twin_max = fmax(r.h_twin_max, e);
        r.h_twin_sum += e;
        r.h_twin_n++;
    }
    *ref_res = rr;
    *q_min_fx = r.q_min;
    return r;
}

/* Signals the model cannot explain, on the paper's 6-cylinder idle at 1 and 5 kHz, 16 starts:
 *   chirp  the fluctuation is not locked to the shaft: dw cos(2 pi (f0 t + r t^2 / 2)) sweeping
 *          30 -> 60 Hz (the firing order is at 40 Hz) instead of the firing-order term;
 *   step   the mean speed rises by dw within 20 ms at t = 1.0 s (inside step_max);
 *   noise  random speed content not locked to the shaft: low-pass noise (one pole at 50 Hz) of
 *          RMS dw on top of the firing order (step_max widened to 40 rad/s so that the
 *          quality, not the plausibility check, has to judge it).
 * chirp and noise: every window must be refused. step: a window that holds the step is either
 * refused or, if published, within the budget above (dw 1 %, omega_m 0.05 % of the true mean
 * over the window, the step included); and at least one window per run is refused.
 * Both sides of the threshold are printed: the lowest quality of the clean classes above, the
 * highest quality of these. */
static int unexplained(void)
{
    static const unsigned rates[] = {1000u, 5000u};
    static const char *const names[] = {"chirp", "step", "noise"};
    int fail = 0;
    est_rng_t rng = {0x9E3779B97F4A7C15u};
    for (int kind = 0; kind < 3; kind++) {
        double q_max_fx = 0.0, q_max_rf = 0.0;
        unsigned refused = 0u, windows = 0u, passed_bad = 0u, passed_ok = 0u;
        double passed_err = 0.0;
        for (size_t ir = 0; ir < 2u; ir++) {
            rattle_est_config_t cfg = config(rates[ir], 6u);
            cfg.step_max = est_to_q16(40.0);
            for (unsigned st = 0u; st < STARTS; st++) {
                est_signal_t g;
                make_signal(&g, C_SINGLE, rates[ir], 6u, st, &rng);
                double step_t = -1.0;
                if (kind == 0) {
                    g.dw = 0.0;
                    g.chirp_amp = DW;
                    g.chirp_f0 = 30.0;
                    g.chirp_rate = 15.0;
                } else if (kind == 1) {
                    step_t = 1.0;
                    g.step_amp = DW;
                    g.step_t = step_t;
                    g.step_ramp = 0.02;
                } else {
                    g.lp_rms = DW;
                    g.lp_fc = 50.0;
                }
                rattle_est_t fx;
                rattle_ref_est_t rf;
                rattle_diag_t d;
                if (rattle_est_init(&fx, &cfg, &d) != RATTLE_OK ||
                    rattle_ref_est_init(&rf, &cfg, &d) != RATTLE_OK) {
                    return 1;
                }
                uint32_t seen = 0u, seen_rf = 0u;
                unsigned long last = 0u, last_rf = 0u;
                unsigned refused_run = 0u;
                const unsigned long n = (unsigned long)(3.0 * rates[ir]);
                for (unsigned long k = 0u; k < n; k++) {
                    const rattle_q16_t wq = est_to_q16(est_signal_next(&g));
                    const double wd = (double)wq / 65536.0;
                    (void)rattle_est_push(&fx, &wq, 1u);
                    (void)rattle_ref_est_push(&rf, &wd, 1u);
                    rattle_est_out_t o;
                    const rattle_err_t got = rattle_est_get(&fx, &o);
                    rattle_ref_est_out_t ro;
                    (void)rattle_ref_est_get(&rf, &ro);
                    if (ro.counters.outputs != seen_rf) {
                        seen_rf = ro.counters.outputs;
                        const double te = (double)k / rates[ir];
                        const double ts = (last_rf > 0u) ? (double)last_rf / rates[ir] : 0.0;
                        last_rf = k;
                        const double per = EST_TWO_PI / (3.0 * W0);
                        if (kind != 1 || (te > step_t && ts - per < step_t + g.step_ramp)) {
                            q_max_rf = fmax(q_max_rf, ro.quality);
                        }
                    }
                    if (o.counters.outputs == seen) {
                        continue;
                    }
                    seen = o.counters.outputs;
                    const double t_end = (double)k / rates[ir];
                    const double t_start = (last > 0u) ? (double)last / rates[ir] : 0.0;
                    last = k;
                    /* step: the windows that hold it (the window starts one period before
                     * the previous output) */
                    const double period = EST_TWO_PI / (3.0 * W0);
                    const int holds =
                        (kind != 1) || (t_end > step_t && t_start - period < step_t + g.step_ramp);
                    if (!holds) {
                        continue;
                    }
                    windows++;
                    q_max_fx = fmax(q_max_fx, o.quality / 65536.0);
                    if (got != RATTLE_OK) {
                        refused += (o.state == RATTLE_EST_UNEXPLAINED) ? 1u : 0u;
                        refused_run++;
                    } else if (kind == 1 && t_start > 0.0) {
                        const double e = fabs(o.delta_omega / 65536.0 - g.dw) / g.dw;
                        const double wm = true_mean(&g, (unsigned long)(t_start * rates[ir]), k);
                        const double ew = fabs(o.omega_m / 65536.0 - wm) / wm;
                        passed_err = fmax(passed_err, e);
                        if (e > DW_BUDGET || ew > WM_BUDGET) {
                            passed_bad++;
                        } else {
                            passed_ok++;
                        }
                    } else {
                        passed_bad++;
                    }
                }
                if (refused_run == 0u) {
                    passed_bad++; /* the step went unnoticed */
                }
            }
        }
        printf("  unexplained %-5s: %u windows judged, %u refused, %u published within the budget "
               "(worst dw err %.3f %%), %u wrong; highest quality %.3f (double %.3f), threshold "
               "%.3f\n",
               names[kind], windows, refused, passed_ok, 100.0 * passed_err, passed_bad, q_max_fx,
               q_max_rf, RATTLE_EST_QUALITY_MIN / 65536.0);
        if (windows == 0u || passed_bad > 0u || refused + passed_ok != windows) {
            printf("FAIL: unexplained %s signal published as valid\n", names[kind]);
            fail = 1;
        }
    }
    return fail;
}

/* The harmonics ratio h per class (docs/estimator.md, harmonics): the fixed point against its
 * double twin (max and mean of |fixed - double|, budget H_TWIN_BUDGET), against the true ratio,
 * and against the report's flag threshold: no class without harmonics may reach it (a half
 * order, the runout, noise or drift leaking into the one-period bins would flag a severity that
 * is right), every class with them must exceed it. */
static int harmonics_report(const result_t *by_class, const result_t *by_class_rf)
{
    const double flag = RATTLE_REPORT_HARMONICS_MAX / 4096.0;
    int fail = 0;
    printf("  harmonics ratio h = (2 dw_2 + 3 dw_3) / dw (true: harm, all %.2f; others 0), flagged "
           "above %.4f:\n",
           true_h(C_HARM), flag);
    printf("  %-7s %8s %8s %12s %10s %10s | double: %8s %12s\n", "class", "min h", "max h",
           "max |h-true|", "twin max", "twin mean", "max h", "max |h-true|");
    for (int c = 0; c < C_N; c++) {
        const result_t *r = &by_class[c];
        const double mean = (r->h_twin_n > 0u) ? r->h_twin_sum / r->h_twin_n : 0.0;
        printf("  %-7s %8.4f %8.4f %12.4f %10.5f %10.5f | %8.4f %12.4f\n", class_name[c], r->h_min,
               r->h_max, r->h_true_max, r->h_twin_max, mean, by_class_rf[c].h_max,
               by_class_rf[c].h_true_max);
        if (r->h_twin_max > H_TWIN_BUDGET) {
            printf("FAIL: %s: h fixed vs double %.5f > %.5f\n", class_name[c], r->h_twin_max,
                   H_TWIN_BUDGET);
            fail = 1;
        }
        if ((true_h(c) == 0.0) && (r->h_max > flag)) {
            printf("FAIL: %s: h %.4f would flag a signal without harmonics\n", class_name[c],
                   r->h_max);
            fail = 1;
        }
        if ((true_h(c) > flag) && (r->h_min <= flag)) {
            printf("FAIL: %s: h %.4f would not flag harmonics of h = %.2f\n", class_name[c],
                   r->h_min, true_h(c));
            fail = 1;
        }
    }
    return fail;
}

int main(void)
{
    static const unsigned cyls[] = {3u, 4u, 5u, 6u, 8u};
    static const unsigned rates[] = {500u, 1000u, 2000u, 5000u};
    result_t by_class[C_N] = {{0}}, by_class_rf[C_N] = {{0}};
    result_t by_rate[4] = {{0}}, by_cyl[5] = {{0}}, by_cr_rf[C_N][4] = {{{0}}};
    double by_start[STARTS] = {0};
    est_rng_t rng = {0x2545F4914F6CDD1Du};
    int fail = 0;
    unsigned cases = 0u;
    for (int c = 0; c < C_N; c++) {
        for (size_t ic = 0; ic < sizeof cyls / sizeof cyls[0]; ic++) {
            for (size_t ir = 0; ir < sizeof rates / sizeof rates[0]; ir++) {
                const rattle_est_config_t cfg = config(rates[ir], cyls[ic]);
                for (unsigned st = 0u; st < STARTS; st++) {
                    est_signal_t g;
                    make_signal(&g, c, rates[ir], cyls[ic], st, &rng);
                    result_t rr;
                    double qf;
                    const result_t r = run_case(&g, &cfg, true_h(c), &rr, &qf);
                    cases++;
                    result_add(&by_class[c], &r);
                    result_add(&by_class_rf[c], &rr);
                    result_add(&by_rate[ir], &r);
                    result_add(&by_cr_rf[c][ir], &rr);
                    result_add(&by_cyl[ic], &r);
                    by_start[st] = fmax(by_start[st], r.dw_max);
                    if (r.outputs == 0u || r.invalid > 0u || r.dw_max > DW_BUDGET ||
                        r.wm_max > WM_BUDGET) {
                        if (getenv("EST_VERBOSE") || !fail) {
                            printf("  over budget: %s, %u cyl, %u Hz, start %u/16: %u valid, %u "
                                   "refused, dw err %.3f %%, omega_m err %.4f %%, q_min %.3f\n",
                                   class_name[c], cyls[ic], rates[ir], st, r.outputs, r.invalid,
                                   100.0 * r.dw_max, 100.0 * r.wm_max, qf);
                        }
                        fail = 1;
                    }
                }
            }
        }
    }
    printf("estimator on engine-like signals: %u cases (classes x 5 engines x 4 rates x %u "
           "starts), %.1f s each\n",
           cases, STARTS, DUR_S);
    printf("  %-7s %8s %10s %12s %9s %8s | double: %10s %12s\n", "class", "outputs", "max dw err",
           "max wm err", "min qual", "refused", "max dw err", "max wm err");
    for (int c = 0; c < C_N; c++) {
        printf("  %-7s %8u %9.3f%% %11.4f%% %9.3f %8u | %9.3f%% %11.4f%%\n", class_name[c],
               by_class[c].outputs, 100.0 * by_class[c].dw_max, 100.0 * by_class[c].wm_max,
               by_class[c].q_min, by_class[c].invalid, 100.0 * by_class_rf[c].dw_max,
               100.0 * by_class_rf[c].wm_max);
    }
    printf(
        "  double, max dw err / max omega_m err per class and rate (500, 1000, 2000, 5000 Hz):\n");
    for (int c = 0; c < C_N; c++) {
        printf("  %-7s", class_name[c]);
        for (size_t ir = 0; ir < 4u; ir++) {
            printf("  %6.3f%% %7.4f%% %5.3f", 100.0 * by_cr_rf[c][ir].dw_max,
                   100.0 * by_cr_rf[c][ir].wm_max, by_cr_rf[c][ir].q_min);
        }
        printf("\n");
    }
    for (size_t ir = 0; ir < 4u; ir++) {
        printf("  fs %4u Hz: max dw err %.3f %%, max omega_m err %.4f %%\n", rates[ir],
               100.0 * by_rate[ir].dw_max, 100.0 * by_rate[ir].wm_max);
    }
    for (size_t ic = 0; ic < 5u; ic++) {
        printf("  %u cylinders: max dw err %.3f %%, max omega_m err %.4f %%\n", cyls[ic],
               100.0 * by_cyl[ic].dw_max, 100.0 * by_cyl[ic].wm_max);
    }
    printf("  max dw err per start (1/16 cycle steps):");
    for (unsigned st = 0u; st < STARTS; st++) {
        printf(" %.2f", 100.0 * by_start[st]);
    }
    printf(" %%\n");
    fail |= harmonics_report(by_class, by_class_rf);
    fail |= unexplained();
    printf("%s\n", fail ? "FAILED" : "PASSED");
    return fail;
}
