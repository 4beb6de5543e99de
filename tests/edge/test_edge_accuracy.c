/* Accuracy of the edge input (issue 14): delta_omega of the firing order within 1 % of the true
 * amplitude and omega_m within 0.05 % of the true mean speed over the output window, for wheels
 * of 20 .. 120 teeth (with no gap, 1 or 2 missing teeth), timers of 1 .. 80 MHz, idle 500 ..
 * 1500 rpm, 4-stroke engines of 3, 4, 6 and 8 cylinders, 16 start phases spread over one engine
 * cycle, and the signal classes of tests/estimator/test_est_orders.c:
 *   single  the firing order alone, dw = 0.15 w0 (the paper's 12.57 rad/s at 800 rpm)
 *   harm    2nd and 3rd harmonic of the firing order, 30 % of dw each
 *   half    every half order 0.5 .. n_o - 0.5, 20 % of dw each
 *   runout  wheel runout: apparent speed error of 1 % of w_m at order 1
 *   noise   edge timing jitter equal to a tooth speed noise of 1 % of dw
 *   drift   +-5.24 rad/s^2 ramps (+-50 rpm/s) or a wander of 1.67 rad/s at 0.5 Hz
 *   all     every class at once
 * Each case has tooth position errors: uniform +-0.05 deg without learning (part 1), or
 * +-0.2 deg learned first during 5 s without firing (overrun), then the engine fires (part 2).
 * Both the fixed-point input and its double twin (ref/ref_edge.c) run; the budget is
 * asserted on the fixed-point outputs, every valid output counts (the first one included).
 * The budget is asserted for wheels of HELD_TEETH teeth and more, and on coarser wheels (20, 36
 * teeth) without a reference gap for every class whose orders lie below the wheel's Nyquist
 * order teeth / 2 (8 cylinders' 3rd harmonic, order 12, on 20 teeth does not: no method recovers
 * it from 20 samples per revolution; printed, not held). Coarse wheels with a gap are held to the
 * budget after learning and at COARSE_GAP_20 / COARSE_GAP_36 before (docs/tooth-wheel.md,
 * limits); the test prints the maxima per class, cylinders and gap for 20 and 36 teeth.
 * Part 3: signals that are not engine-periodic (a chirp) must be refused (UNEXPLAINED).
 * Part 4: the harmonics ratio h over the classes (part_harmonics()).
 * Usage: test_edge_accuracy [part] (1, 2, 3, 4; none = all). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "edge_wheel.h"
#include "rattle/edge.h"
#include "rattle_ref/edge.h"

/* A call of the input under test that fails where the wheel model is clean is a test failure. */
static void must_ok(rattle_err_t e, const char *what)
{
    if (e != RATTLE_OK) {
        fprintf(stderr, "FAIL %s: %s\n", what, rattle_err_str(e));
        exit(1);
    }
}

#define DW_BUDGET 0.01
#define WM_BUDGET 0.0005
#define BETA      0.15
#define STARTS    16u
#define DUR_S     3.0
#define LEARN_S   5.0
#define RING      8192u
#define DEG       (EW_TWO_PI / 360.0)
/* The budget is held from this many teeth on; coarser wheels as held_bound() says (see
 * docs/tooth-wheel.md, limits: harmonics above the tooth Nyquist, the gap interpolation). */
#define HELD_TEETH 60u
/* Coarse wheels (20, 36 teeth) with a gap: after learning the budget; before learning the
 * bound held instead of DW_BUDGET (the unlearned +-0.05 deg position errors of the present teeth
 * enter the gap fill's least squares as well as the sum: docs/tooth-wheel.md, limits). */
#define COARSE_GAP_20 0.013
#define COARSE_GAP_36 0.0105
/* the bound per part (before, after learning) and coarse wheel (20, 36 teeth) */
static const double k_coarse_gap_bound[2][2] = {{COARSE_GAP_20, COARSE_GAP_36},
                                                {DW_BUDGET, DW_BUDGET}};

enum { C_SINGLE, C_HARM, C_HALF, C_RUNOUT, C_NOISE, C_DRIFT, C_ALL, C_N };
static const char *const class_name[C_N] = {"single", "harm",  "half", "runout",
                                            "noise",  "drift", "all"};

static const unsigned k_teeth[] = {20u, 36u, 60u, 120u};
static const double k_clock[] = {1e6, 8e6, 80e6};
static const double k_w0[] = {52.36, 83.78, 157.08};
static const unsigned k_cyl[] = {3u, 4u, 6u, 8u};
static const unsigned k_gap[] = {0u, 1u, 2u};

/* the harmonics ratio (part 4): h_err is |h - h_true| (h_true 1.5 for the classes with 30 %
 * harmonics, else 0), h_fxd |h - h_ref| of the double twin; unmeasured counts the outputs with
 * RATTLE_EST_HARMONICS_UNMEASURED, h_wrong those where it is (not) reported against 3 n_o >=
 * teeth / 2 */
typedef struct {
    double dw_max, wm_max, q_min, ref_dw_max, ref_wm_max, fx_ref_max;
    double h_err, h_fxd, h_sum;
    unsigned outputs, refused, cases, h_n, unmeasured, h_wrong, h_stale;
} result_t;

static void result_add(result_t *r, const result_t *x)
{
    r->dw_max = fmax(r->dw_max, x->dw_max);
    r->wm_max = fmax(r->wm_max, x->wm_max);
    r->ref_dw_max = fmax(r->ref_dw_max, x->ref_dw_max);
    r->ref_wm_max = fmax(r->ref_wm_max, x->ref_wm_max);
    r->fx_ref_max = fmax(r->fx_ref_max, x->fx_ref_max);
    r->h_err = fmax(r->h_err, x->h_err);
    r->h_fxd = fmax(r->h_fxd, x->h_fxd);
    r->h_sum += x->h_sum;
    r->h_n += x->h_n;
    r->unmeasured += x->unmeasured;
    r->h_wrong += x->h_wrong;
    r->h_stale += x->h_stale;
    r->q_min = (r->outputs == 0u) ? x->q_min : fmin(r->q_min, x->q_min);
    r->outputs += x->outputs;
    r->refused += x->refused;
    r->cases += x->cases;
}

/* every |fixed - double| / dw of a part, for its typical value */
#define FXD_MAX 40000u
static double g_fxd[FXD_MAX];
static unsigned g_nfxd;

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct {
    unsigned teeth, gap, cyl;
    double clock, w0;
} combo_t;

/* The highest order of the speed in class cls (per revolution): 3 n_o with harmonics. */
static double top_order(const combo_t *c, unsigned cls)
{
    const double n_o = c->cyl / 2.0;
    return (cls == C_HARM || cls == C_ALL) ? 3.0 * n_o : n_o;
}

/* The harmonics ratio is measured on this wheel and engine: below the tooth Nyquist order (3 P <
 * teeth) on wheels of RATTLE_EDGE_HARM_TEETH_MIN teeth and more. */
static int h_on_wheel(const combo_t *c)
{
    return c->teeth >= RATTLE_EDGE_HARM_TEETH_MIN && top_order(c, C_HARM) < c->teeth / 2.0;
}

/* The dw bound a case is held to (0: printed, not held): DW_BUDGET from HELD_TEETH teeth on and
 * on coarse wheels without a gap, COARSE_GAP_BOUND on coarse wheels with a gap; nothing where a
 * speed order lies at or above the wheel's Nyquist order. */
static double held_bound(const combo_t *c, unsigned cls, unsigned ti, int learn)
{
    if (c->teeth >= HELD_TEETH) {
        return DW_BUDGET;
    }
    if (top_order(c, cls) >= c->teeth / 2.0) {
        return 0.0;
    }
    return (c->gap == 0u) ? DW_BUDGET : k_coarse_gap_bound[learn][ti];
}

/* The wheel of a case: speed content of the class, pitch errors, runout, jitter. */
static void setup(ew_t *g, const combo_t *c, unsigned cls, unsigned start, double pitch_deg,
                  double t_fire)
{
    memset(g, 0, sizeof(*g));
    g->rng.s = 0x9E3779B97F4A7C15ull ^ ((uint64_t)(cls * 131u + start) << 20) ^ c->teeth;
    g->order = c->cyl / 2.0;
    g->w0 = c->w0;
    g->dw = BETA * c->w0;
    g->phi0 = EW_TWO_PI * ew_urand(&g->rng);
    g->t_fire = t_fire;
    g->t_drift = t_fire;    /* ramps from the firing on: 3 s at most (500 rpm - 15.7 rad/s) */
    g->t_drift_len = DUR_S; /* then held (a case that runs on for the harmonics ratio) */
    g->teeth = c->teeth;
    g->gap = c->gap;
    g->clock = c->clock;
    g->count0 = 0xFFFFFFFFu - (uint32_t)(0.5 * c->clock); /* the timer wraps after 0.5 s */
    for (unsigned k = 0; k < c->teeth; k++) {
        g->pitch[k] = pitch_deg * DEG * (2.0 * ew_urand(&g->rng) - 1.0);
    }
    const int all = (cls == C_ALL);
    if (cls == C_HARM || all) {
        for (unsigned h = 2; h <= 3; h++) {
            g->extra[g->n_extra].order = h * g->order;
            g->extra[g->n_extra].amp = 0.3 * g->dw;
            g->extra[g->n_extra].phase = EW_TWO_PI * ew_urand(&g->rng);
            g->n_extra++;
        }
    }
    if (cls == C_HALF || all) {
        for (double o = 0.5; o < g->order - 0.25 && g->n_extra < 8; o += 0.5) {
            g->extra[g->n_extra].order = o;
            g->extra[g->n_extra].amp = 0.2 * g->dw;
            g->extra[g->n_extra].phase = EW_TWO_PI * ew_urand(&g->rng);
            g->n_extra++;
        }
    }
    if (cls == C_RUNOUT || all) {
        g->runout = 0.01;
        g->runout_phase = EW_TWO_PI * ew_urand(&g->rng);
    }
    if (cls == C_NOISE || all) {
        const double dt = EW_TWO_PI / (c->teeth * c->w0);
        g->jitter = 0.01 * g->dw * dt / (sqrt(2.0) * c->w0);
    }
    if (cls == C_DRIFT || all) {
        const unsigned kind = start % 3u;
        if (kind == 0u) {
            g->drift = 5.24;
        } else if (kind == 1u) {
            g->drift = -5.24;
        } else {
            g->wander_amp = 1.67;
            g->wander_period = 2.0;
        }
    }
    /* start phases spread over one engine cycle (4 pi) */
    ew_start(g, 2.0 * EW_TWO_PI * start / STARTS);
}

/* After learning (t_fire > 0) the harmonics ratio is taken only where its measured block
 * (RATTLE_EDGE_HARM_BLOCKS apart) and the blocks around it, whose means correct its ramp, lie in
 * the firing: until then the windows carry the h of a block without firing (h_stale). A case runs
 * past dur (its dw no longer taken) until H_AFTER_MIN such outputs, at most H_AFTER_BLOCKS
 * blocks more. */
#define H_AFTER_MIN    2u
#define H_AFTER_BLOCKS (RATTLE_EDGE_HARM_BLOCKS + 8u)

/* Run one case; outputs of windows starting after t_check are held to the budget. */
static result_t run_case(const combo_t *c, unsigned cls, unsigned start, double pitch_deg,
                         unsigned learn_shift, double t_fire, double dur)
{
    result_t r = {0};
    r.cases = 1u;
    ew_t g;
    setup(&g, c, cls, start, pitch_deg, t_fire);
    const rattle_edge_config_t cfg = ew_edge_config(&g, c->cyl, learn_shift);
    static rattle_edge_t e;
    static rattle_ref_edge_t re;
    rattle_diag_t d;
    if (rattle_edge_init(&e, &cfg, &d) != RATTLE_OK || rattle_ref_edge_init(&re, &cfg) != 0) {
        fprintf(stderr, "FAIL: config rejected: %s %s\n", rattle_field_str(d.field),
                rattle_err_str(d.why));
        exit(1);
    }
    if (learn_shift > 0u) {
        must_ok(rattle_edge_learn(&e, 1u), "rattle_edge_learn");
        rattle_ref_edge_learn(&re, 1);
    }
    static double t_pos[RING];
    uint32_t outs = 0u, ref_outs = 0u;
    int learning = (learn_shift > 0u);
    const double dw_true = BETA * c->w0;
    const int h_on = h_on_wheel(c);
    const unsigned long bl = 2ul * c->teeth;
    /* the start of the block before the measured one: of the pending measurement, of the one
     * the windows publish (-1: none yet) */
    double h_pend_t0 = -1.0, h_t0 = -1.0;
    uint8_t pend = 0u;
    const double w_lo = ew_mean(&g, dur) - g.wander_amp; /* the lowest mean after dur */
    const double dur_h =
        (t_fire > 0.0 && h_on) ? dur + H_AFTER_BLOCKS * 2.0 * EW_TWO_PI / w_lo : dur;
    for (;;) {
        double t;
        uint32_t cnt;
        const unsigned long pos = ew_next(&g, &t, &cnt);
        const int in_dur = (t <= dur);
        if (!in_dur && (t > dur_h || r.h_n >= H_AFTER_MIN)) {
            break;
        }
        t_pos[pos % RING] = t;
        if (learning && t > t_fire - 0.3) {
            must_ok(rattle_edge_learn(&e, 0u), "rattle_edge_learn");
            rattle_ref_edge_learn(&re, 0);
            learning = 0;
        }
        must_ok(rattle_edge_push(&e, &cnt, 1u), "rattle_edge_push");
        rattle_ref_edge_push(&re, &cnt, 1u);
        if (e.harm_pend != pend) {
            /* measured at the close of the block that ends at this edge / finished at the close
             * of the next one, into the windows from here on */
            pend = e.harm_pend;
            if (pend != 0u) {
                h_pend_t0 = (pos >= 2u * bl) ? t_pos[(pos - 2u * bl) % RING] : -1.0;
            } else {
                h_t0 = h_pend_t0;
            }
        }
        rattle_est_out_t o, ro;
        const rattle_err_t err = rattle_edge_get(&e, &o);
        const int rv = rattle_ref_edge_get(&re, &ro);
        if (o.counters.outputs == outs) {
            continue;
        }
        outs = o.counters.outputs;
        /* the window: W blocks ending one block before this edge */
        const unsigned long p_end = pos - bl, p_start = pos - bl * (cfg.win_blocks + 1u);
        /* held: windows whose blocks and the quality's history (3 blocks before) lie after
         * the firing began (the ramp into firing is a transient the quality refuses) */
        if (pos < bl * (cfg.win_blocks + 1u + RATTLE_EDGE_HIST) ||
            t_pos[(p_start - bl * (RATTLE_EDGE_HIST - 1u)) % RING] < t_fire) {
            continue;
        }
        const double wm_true =
            2.0 * EW_TWO_PI * cfg.win_blocks / (t_pos[p_end % RING] - t_pos[p_start % RING]);
        if (err != RATTLE_OK) {
            r.refused += (unsigned)in_dur;
            continue;
        }
        const double dw = o.delta_omega / 65536.0, wm = o.omega_m / 65536.0;
        if (in_dur) {
            const double q = o.quality / 65536.0;
            r.dw_max = fmax(r.dw_max, fabs(dw - dw_true) / dw_true);
            r.wm_max = fmax(r.wm_max, fabs(wm - wm_true) / wm_true);
            r.q_min = (r.outputs == 0u) ? q : fmin(r.q_min, q);
            r.outputs++;
        }
        if ((o.harmonics == RATTLE_EST_HARMONICS_UNMEASURED) == h_on) {
            r.h_wrong++;
        }
        if (o.harmonics == RATTLE_EST_HARMONICS_UNMEASURED) {
            r.unmeasured++;
        } else if (h_t0 < t_fire) {
            r.h_stale++; /* the h of a block without (full) firing */
        } else {
            const double h = o.harmonics / 4096.0;
            const double h_true = (cls == C_HARM || cls == C_ALL) ? 1.5 : 0.0;
            r.h_err = fmax(r.h_err, fabs(h - h_true));
            r.h_sum += fabs(h - h_true);
            r.h_n++;
            if (rv == 0 && ro.counters.outputs == o.counters.outputs) {
                r.h_fxd = fmax(r.h_fxd, fabs(h - re.out_h));
            }
        }
        if (in_dur && ro.counters.outputs != ref_outs && rv == 0) {
            ref_outs = ro.counters.outputs;
            const double rdw = ro.delta_omega / 65536.0, rwm = ro.omega_m / 65536.0;
            r.ref_dw_max = fmax(r.ref_dw_max, fabs(rdw - dw_true) / dw_true);
            r.ref_wm_max = fmax(r.ref_wm_max, fabs(rwm - wm_true) / wm_true);
            r.fx_ref_max = fmax(r.fx_ref_max, fabs(dw - rdw) / dw_true);
            if (g_nfxd < FXD_MAX) {
                g_fxd[g_nfxd++] = fabs(dw - rdw) / dw_true;
            }
        }
    }
    return r;
}

static int check(const char *what, const result_t *r, unsigned min_outputs, double dw_bound)
{
    int fail = 0;
    if (r->dw_max > dw_bound || r->wm_max > WM_BUDGET) {
        fprintf(stderr,
                "FAIL: %s: max dw err %.3f %%, max w_m err %.4f %% (held %.2f %%, 0.05 %%)\n", what,
                100 * r->dw_max, 100 * r->wm_max, 100 * dw_bound);
        fail = 1;
    }
    if (r->refused > 0u || r->outputs < min_outputs) {
        fprintf(stderr, "FAIL: %s: %u outputs (at least %u), %u refused\n", what, r->outputs,
                min_outputs, r->refused);
        fail = 1;
    }
    return fail;
}

static void print_row(const char *name, const result_t *r)
{
    printf("  %-7s %5u %6u   %7.3f%%   %8.4f%%   %6.3f %7u | %7.3f%%  %8.4f%%   %7.3f%%\n", name,
           r->cases, r->outputs, 100 * r->dw_max, 100 * r->wm_max, r->q_min, r->refused,
           100 * r->ref_dw_max, 100 * r->ref_wm_max, 100 * r->fx_ref_max);
}

static combo_t combo(unsigned start, unsigned ti, unsigned ci)
{
    const combo_t c = {
        .teeth = k_teeth[ti],
        .gap = k_gap[(start + ti + ci) % 3u],
        .cyl = k_cyl[ci],
        .clock = k_clock[(start + ti) % 3u],
        .w0 = k_w0[(start + ci) % 3u],
    };
    return c;
}

/* The harmonics ratio's bounds, before learning (part 4) and after it (part 2). */
#define H_CLEAN 0.07  /* 56 % of the report's RATTLE_REPORT_HARMONICS_MAX (0.125) */
#define H_HARM  0.075 /* 5 % of h = 1.5 */
#define H_FXD   0.005 /* the estimator's budget for h */

/* The case's harmonics ratio against the bounds: UNMEASURED exactly where the rule says, h of a
 * measured block (after learning: one in the firing) within H_CLEAN / H_HARM of h_true and
 * H_FXD of the double twin; some output, and with need_h (a wheel that measures h) at least one
 * such h. */
static int check_h(const char *what, const result_t *x, double h_true, int need_h)
{
    if (x->h_wrong > 0u || x->h_err > (h_true > 0.0 ? H_HARM : H_CLEAN) || x->h_fxd > H_FXD ||
        (x->h_n + x->unmeasured == 0u) || (need_h && x->h_n == 0u)) {
        fprintf(stderr,
                "FAIL: h: %s: %u outputs, %u unmeasured (%u wrongly), %u with the h of a block "
                "without firing, max |h - %.1f| %.4f, max |h - h_ref| %.5f\n",
                what, x->h_n + x->unmeasured + x->h_stale, x->unmeasured, x->h_wrong, x->h_stale,
                h_true, x->h_err, x->h_fxd);
        return 1;
    }
    return 0;
}

/* The harmonics ratio after learning (part 2): per class and wheel. */
static void print_h_after(const result_t *h_cls, const result_t *per_teeth)
{
    printf("harmonics ratio h = (2 dw_2 + 3 dw_3) / dw, after learning: the cases above from "
           "%u teeth on, h of a measured block in the firing (a case runs past %.0f s until %u "
           "such outputs); held: |h - h_true| <= %.4f (h_true 0) / %.4f (h_true 1.5), fixed vs "
           "double <= %.4f\n",
           RATTLE_EDGE_HARM_TEETH_MIN, LEARN_S + DUR_S, H_AFTER_MIN, H_CLEAN, H_HARM, H_FXD);
    printf("  class   h_true outputs unmeasured before-firing max |h - h_true| mean |h - h_true| "
           "max |h - h_ref|\n");
    result_t total = {0};
    for (unsigned cls = 0; cls < C_N; cls++) {
        const result_t *rc = &h_cls[cls];
        const double h_true = (cls == C_HARM || cls == C_ALL) ? 1.5 : 0.0;
        printf("  %-7s %6.1f %7u %10u %14u %18.4f %18.4f %16.5f\n", class_name[cls], h_true,
               rc->h_n, rc->unmeasured, rc->h_stale, rc->h_err, rc->h_n ? rc->h_sum / rc->h_n : 0.0,
               rc->h_fxd);
        result_add(&total, rc);
    }
    for (unsigned ti = 0; ti < 4u; ti++) {
        printf("  %3u teeth: %u measured, %u unmeasured, max |h - h_true| %.4f\n", k_teeth[ti],
               per_teeth[ti].h_n, per_teeth[ti].unmeasured, per_teeth[ti].h_err);
    }
    printf("  total: %u measured, %u unmeasured, max fixed vs double |h - h_ref| %.5f\n", total.h_n,
           total.unmeasured, total.h_fxd);
}

static int part_grid(int learn)
{
    const double pitch = learn ? 0.2 : 0.05;
    printf("edge input, %s: pitch errors +-%.2f deg%s; %u teeth x %u engines x %u starts per "
           "class, timers 1/8/80 MHz, 500/800/1500 rpm, gap 0/1/2 rotating; %.0f s each\n",
           learn ? "after learning" : "before learning", pitch,
           learn ? " (learned 5 s without firing, gain 2^-3 per block)" : "",
           (unsigned)(sizeof k_teeth / sizeof k_teeth[0]),
           (unsigned)(sizeof k_cyl / sizeof k_cyl[0]), STARTS, learn ? LEARN_S + DUR_S : DUR_S);
    printf("  class   cases outputs max dw err  max wm err  min qual refused | double: dw err    "
           "wm err   fixed-double\n");
    result_t total = {0};
    result_t per_teeth[4] = {{0}}, per_start[STARTS] = {{0}}, per_clock[3] = {{0}};
    result_t h_cls[C_N] = {{0}};
    static double coarse[2][C_N][4][3]; /* 20 / 36 teeth: max dw err per class, cylinders, gap */
    memset(coarse, 0, sizeof coarse);
    /* 20 / 36 teeth, held cases with a gap: max dw err with the gap, of the same cases without
     * it, and the largest increase of a case */
    double pair[2][3] = {{0}};
    int fail = 0;
    for (unsigned cls = 0; cls < C_N; cls++) {
        result_t rc = {0};
        for (unsigned s = 0; s < STARTS; s++) {
            for (unsigned ti = 0; ti < 4u; ti++) {
                for (unsigned ci = 0; ci < 4u; ci++) {
                    const combo_t c = combo(s, ti, ci);
                    if (learn && ti != (s % 4u)) {
                        continue; /* the learning part runs one wheel per start */
                    }
                    const result_t x =
                        learn ? run_case(&c, cls, s, pitch, 3u, LEARN_S, LEARN_S + DUR_S)
                              : run_case(&c, cls, s, pitch, 0u, 0.0, DUR_S);
                    char what[128];
                    snprintf(what, sizeof what,
                             "%s teeth %u gap %u cyl %u clock %.0f w0 %.2f start %u",
                             class_name[cls], c.teeth, c.gap, c.cyl, c.clock, c.w0, s);
                    const double bound = held_bound(&c, cls, ti, learn);
                    if (bound > 0.0) {
                        fail |= check(what, &x, 2u, bound);
                    }
                    if (learn) {
                        const double h_true = (cls == C_HARM || cls == C_ALL) ? 1.5 : 0.0;
                        fail |= check_h(what, &x, h_true, h_on_wheel(&c));
                    }
                    if (ti < 2u) {
                        double *m = &coarse[ti][cls][ci][c.gap];
                        *m = fmax(*m, x.dw_max);
                    }
                    if (ti < 2u && c.gap != 0u && bound > 0.0) {
                        /* the same case (position errors, signal, timer, start) on the wheel
                         * without a gap: what the gap adds */
                        combo_t c0 = c;
                        c0.gap = 0u;
                        const result_t y =
                            learn ? run_case(&c0, cls, s, pitch, 3u, LEARN_S, LEARN_S + DUR_S)
                                  : run_case(&c0, cls, s, pitch, 0u, 0.0, DUR_S);
                        pair[ti][0] = fmax(pair[ti][0], x.dw_max);
                        pair[ti][1] = fmax(pair[ti][1], y.dw_max);
                        pair[ti][2] = fmax(pair[ti][2], x.dw_max - y.dw_max);
                    }
                    result_add(&rc, &x);
                    result_add(&per_teeth[ti], &x);
                    result_add(&per_start[s], &x);
                    result_add(&per_clock[(s + ti) % 3u], &x);
                }
            }
        }
        print_row(class_name[cls], &rc);
        h_cls[cls] = rc;
        result_add(&total, &rc);
    }
    print_row("total", &total);
    printf("  budget held for %u teeth and more, and for 20 / 36 teeth without a gap where every "
           "order < teeth / 2; 20 / 36 teeth with a gap held at %.2f / %.2f %%; the rows below "
           "give every wheel\n",
           HELD_TEETH, 100 * k_coarse_gap_bound[learn][0], 100 * k_coarse_gap_bound[learn][1]);
    if (g_nfxd > 0u) {
        qsort(g_fxd, g_nfxd, sizeof g_fxd[0], cmp_double);
        printf(
            "  fixed vs double |dw - dw_ref| / dw over %u outputs: p50 %.4f %%  p99 %.4f %%  max "
            "%.4f %% (12-bit phase table against exact trigonometry)\n",
            g_nfxd, 100 * g_fxd[g_nfxd / 2u], 100 * g_fxd[(g_nfxd * 99u) / 100u],
            100 * g_fxd[g_nfxd - 1u]);
        g_nfxd = 0u;
    }
    for (unsigned ti = 0; ti < 4u; ti++) {
        printf("  %3u teeth: max dw err %.3f %%, max omega_m err %.4f %%\n", k_teeth[ti],
               100 * per_teeth[ti].dw_max, 100 * per_teeth[ti].wm_max);
    }
    for (unsigned ti = 0; ti < 2u; ti++) {
        printf("  %u teeth, max dw err %% per class; columns cylinders 3 4 6 8, each gap 0 1 2 "
               "(- not run, * an order at or above teeth / 2: not held):\n",
               k_teeth[ti]);
        for (unsigned cls = 0; cls < C_N; cls++) {
            printf("    %-7s", class_name[cls]);
            for (unsigned ci = 0; ci < 4u; ci++) {
                printf(" |");
                for (unsigned gp = 0; gp < 3u; gp++) {
                    const double m = coarse[ti][cls][ci][gp];
                    const combo_t c = {k_teeth[ti], gp, k_cyl[ci], 1e6, 80.0};
                    if (m > 0.0) {
                        printf(" %5.2f%c", 100 * m,
                               held_bound(&c, cls, ti, learn) > 0.0 ? ' ' : '*');
                    } else {
                        printf("      -");
                    }
                }
            }
            printf("\n");
        }
    }
    for (unsigned ti = 0; ti < 2u; ti++) {
        printf("  %u teeth with a gap, held cases: max dw err %.3f %%; the same cases on the wheel "
               "without a gap %.3f %%; largest increase of a case by the gap %+.3f %%\n",
               k_teeth[ti], 100 * pair[ti][0], 100 * pair[ti][1], 100 * pair[ti][2]);
    }
    for (unsigned k = 0; k < 3u; k++) {
        printf("  timer %2.0f MHz: max dw err %.3f %%, max omega_m err %.4f %%\n", k_clock[k] / 1e6,
               100 * per_clock[k].dw_max, 100 * per_clock[k].wm_max);
    }
    printf("  max dw err per start (1/16 cycle steps):");
    for (unsigned s = 0; s < STARTS; s++) {
        printf(" %.2f", 100 * per_start[s].dw_max);
    }
    printf(" %%\n");
    if (learn) {
        print_h_after(h_cls, per_teeth);
    }
    return fail;
}

/* Part 4, the harmonics ratio h = (2 dw_2 + 3 dw_3) / dw (docs/tooth-wheel.md, harmonics): every
 * class on every wheel and engine, two starts, before learning (+-0.05 deg pitch errors), 2 s
 * each; h within H_CLEAN of 0 without harmonics, within H_HARM of 1.5 with 30 % harmonics,
 * fixed vs double within H_FXD, and UNMEASURED exactly where 3 n_o >= teeth / 2 or teeth <
 * RATTLE_EDGE_HARM_TEETH_MIN (20 teeth: every output UNMEASURED, held as such). The bounds
 * (defined above part_grid()) hold after learning too (part 2). */
#define H_STARTS 2u
#define H_DUR_S  2.0

static int part_harmonics(void)
{
    printf("harmonics ratio h = (2 dw_2 + 3 dw_3) / dw, before learning: pitch errors +-0.05 deg; "
           "%u teeth x %u engines x %u starts per class, %.0f s each; held: |h - h_true| <= %.4f "
           "(h_true 0) / %.4f (h_true 1.5), fixed vs double <= %.4f\n",
           (unsigned)(sizeof k_teeth / sizeof k_teeth[0]),
           (unsigned)(sizeof k_cyl / sizeof k_cyl[0]), H_STARTS, H_DUR_S, H_CLEAN, H_HARM, H_FXD);
    printf(
        "  class   h_true outputs unmeasured max |h - h_true| mean |h - h_true| max |h - h_ref|\n");
    int fail = 0;
    result_t total = {0};
    result_t per_teeth[4] = {{0}};
    for (unsigned cls = 0; cls < C_N; cls++) {
        result_t rc = {0};
        const double h_true = (cls == C_HARM || cls == C_ALL) ? 1.5 : 0.0;
        for (unsigned s = 0; s < H_STARTS; s++) {
            for (unsigned ti = 0; ti < 4u; ti++) {
                for (unsigned ci = 0; ci < 4u; ci++) {
                    const unsigned start = s * (STARTS / H_STARTS) + ti;
                    const combo_t c = combo(start, ti, ci);
                    const result_t x = run_case(&c, cls, start, 0.05, 0u, 0.0, H_DUR_S);
                    char what[128];
                    snprintf(what, sizeof what,
                             "%s teeth %u gap %u cyl %u clock %.0f w0 %.2f start %u",
                             class_name[cls], c.teeth, c.gap, c.cyl, c.clock, c.w0, start);
                    fail |= check_h(what, &x, h_true, h_on_wheel(&c));
                    result_add(&rc, &x);
                    result_add(&per_teeth[ti], &x);
                }
            }
        }
        printf("  %-7s %6.1f %7u %10u %18.4f %18.4f %16.5f\n", class_name[cls], h_true, rc.h_n,
               rc.unmeasured, rc.h_err, rc.h_n ? rc.h_sum / rc.h_n : 0.0, rc.h_fxd);
        result_add(&total, &rc);
    }
    for (unsigned ti = 0; ti < 4u; ti++) {
        printf("  %3u teeth: %u measured, %u unmeasured, max |h - h_true| %.4f\n", k_teeth[ti],
               per_teeth[ti].h_n, per_teeth[ti].unmeasured, per_teeth[ti].h_err);
    }
    printf("  total: %u measured, %u unmeasured, max fixed vs double |h - h_ref| %.5f\n", total.h_n,
           total.unmeasured, total.h_fxd);
    return fail;
}

/* A chirp not locked to the shaft must be refused. */
static int part_unexplained(void)
{
    unsigned judged = 0u, refused = 0u;
    double q_max = 0.0;
    for (unsigned s = 0; s < STARTS; s++) {
        const combo_t c = combo(s, s % 4u, s % 4u);
        ew_t g;
        setup(&g, &c, C_SINGLE, s, 0.05, 0.0);
        g.dw = 0.0;
        g.chirp_amp = BETA * c.w0;
        g.chirp_f0 = 30.0;
        g.chirp_rate = 10.0;
        const rattle_edge_config_t cfg = ew_edge_config(&g, c.cyl, 0u);
        static rattle_edge_t e;
        must_ok(rattle_edge_init(&e, &cfg, NULL), "rattle_edge_init");
        uint32_t outs = 0u;
        for (;;) {
            double t;
            uint32_t cnt;
            (void)ew_next(&g, &t, &cnt);
            if (t > DUR_S) {
                break;
            }
            must_ok(rattle_edge_push(&e, &cnt, 1u), "rattle_edge_push");
            rattle_est_out_t o;
            const rattle_err_t err = rattle_edge_get(&e, &o);
            if (o.counters.outputs != outs) {
                outs = o.counters.outputs;
                judged++;
                refused += (err != RATTLE_OK);
                q_max = fmax(q_max, o.quality / 65536.0);
            }
        }
    }
    printf("  unexplained chirp (30 Hz + 10 Hz/s, amplitude 0.15 w0): %u windows judged, %u "
           "refused; highest quality %.3f, threshold %.3f\n",
           judged, refused, q_max, RATTLE_EST_QUALITY_MIN / 65536.0);
    if (judged == 0u || refused != judged) {
        fprintf(stderr, "FAIL: a chirp was published\n");
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const int part = (argc > 1) ? atoi(argv[1]) : 0;
    int fail = 0;
    printf("sizeof(rattle_edge_t) = %zu B, sizeof(rattle_ref_edge_t) = %zu B\n",
           sizeof(rattle_edge_t), sizeof(rattle_ref_edge_t));
    if (part == 0 || part == 1) {
        fail |= part_grid(0);
    }
    if (part == 0 || part == 2) {
        fail |= part_grid(1);
    }
    if (part == 0 || part == 3) {
        fail |= part_unexplained();
    }
    if (part == 0 || part == 4) {
        fail |= part_harmonics();
    }
    printf(fail ? "FAILED\n" : "PASSED\n");
    return fail;
}
