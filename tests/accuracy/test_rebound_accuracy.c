/* Accuracy of the fixed-point rebound model (lib/src/impact_rebound.c, gear_zeta.c) against the
 * double reference (ref/ref_rebound.c), over the envelope of the fidelity test
 * (docs/physics.md):
 *  - zeta recovered from the coefficients, 2 000 random pairs;
 *  - the window factor W, 100 000 random (zeta, q, w) with |q| <= 1, |w| <= 0.1;
 *  - v_d and the RMS of the whole model, 300 random operating points, against the reference's
 *    direct orbit (so the error includes the table's interpolation);
 *  - the "uncertain" flag (the table cell's bit) of the fixed-point lookup against the double
 *    twin's cell selection (rattle_ref_rebound_cell), at those 300 points and at 200 000 random
 *    dimensionless points: disagreements are counted and printed, and each must lie within
 *    FLAG_EDGE of a cell face (the only place where the two selections may round apart).
 * Prints max / p99 / p50 of each relative error and fails when a budget is exceeded. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "acc_stats.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/impact.h"
#include "rattle/advanced/params.h"
#include "rattle_ref/ref_rebound.h"
#include "rebound_cell.h"

/* a fixed-vs-double flag disagreement must lie within this fraction of a cell from a face */
#define FLAG_EDGE 1e-3

typedef struct flag_stat {
    unsigned n, flagged, disagree, far; /* far: disagreements away from every face */
    double edge_max;                    /* largest distance to a face of a disagreement */
} flag_stat_t;

static void flag_add(flag_stat_t *f, int fixed, int dbl, double edge)
{
    f->n++;
    f->flagged += (unsigned)fixed;
    if (fixed != dbl) {
        f->disagree++;
        f->far += edge >= FLAG_EDGE;
        f->edge_max = fmax(f->edge_max, edge);
    }
}

static int flag_report(const char *what, const flag_stat_t *f)
{
    printf("uncertain flag, %s: %u points, %u flagged (%.1f %%), %u fixed-vs-double "
           "disagreement(s), %u of them farther than %g cell from a face (largest distance %.2e)\n",
           what, f->n, f->flagged, f->n ? 100.0 * f->flagged / f->n : 0.0, f->disagree, f->far,
           FLAG_EDGE, f->edge_max);
    return (f->far != 0u) || (f->flagged == 0u) || (f->flagged == f->n);
}

static uint64_t g_seed = 20261217u;

static double urand(void)
{
    g_seed = g_seed * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(g_seed >> 11) / 9007199254740992.0;
}

static double lu(double lo, double hi)
{
    return exp(log(lo) + urand() * (log(hi) - log(lo)));
}

static uint64_t uq32(double x)
{
    return (uint64_t)llround(x * 4294967296.0);
}

static double exp2q24(int64_t l)
{
    return exp2((double)l / 16777216.0);
}

static void pair_params(rattle_gear_params_t *p, double iw, double k, double zeta, double b)
{
    rattle_gear_params_t z = {0};
    *p = z;
    p->inertia_w = (uint32_t)llround(iw * 1e9);
    p->stiffness = (uint32_t)llround(k);
    p->zeta = (uint32_t)llround(zeta * 1e6);
    p->half_backlash = (uint32_t)llround(b * 1e9);
    p->rb_pinion = 46985u;
    p->rb_wheel = 46985u;
    p->pinion_ratio = 65536u;
    p->rms_ref = 1000000u;
    p->impact_model = (uint8_t)RATTLE_IMPACT_REBOUND;
    p->rms_model = (uint8_t)RATTLE_RMS_EXACT;
    p->drag.mode = (uint8_t)RATTLE_DRAG_CONSTANT;
    p->drag.t_const = 100000u;
}

int main(void)
{
    int fail = 0;
    double qmax = 0.0;
    double wmax = 0.0;
    acc_stat_t s_zeta;
    acc_stat_t s_w;
    acc_stat_t s_vd;
    acc_stat_t s_rms;
    acc_stat_t s_vd_typ;
    acc_init(&s_zeta, "zeta from coefficients", "rel", 2000, 1e-6, 1e-6);
    acc_init(&s_w, "window factor W", "rel", 100000, 2e-5, 5e-5);
    /* budgets of the 4-D table (rho, beta, zeta, kappa) against the finite-contact orbit: the
     * max tightened from 0.35 (3-D table) to 0.25; the steady-orbit p99 moved from 0.12 to 0.13
     * (measured 0.122: periodic orbits at small zeta that bifurcate inside a cell,
     * docs/physics.md). Since the orbit starts as the plant starts (in contact at phase 0), the p99
     * over all points is 0.18 (measured 0.174; was 0.15): its largest errors are irregular orbits
     * (cv >= 2 %), where the reference itself is one realization of a start-sensitive orbit; the
     * steady-orbit budgets are unchanged. */
    acc_init(&s_vd, "v_d (table vs orbit)", "rel", 300, 0.18, 0.25);
    acc_init(&s_rms, "RMS (table vs orbit)", "rel", 300, 0.18, 0.25);
    acc_init(&s_vd_typ, "v_d, steady orbits (cv<2%)", "rel", 300, 0.13, 0.25);
    flag_stat_t f_op = {0u, 0u, 0u, 0u, 0.0};
    flag_stat_t f_nd = {0u, 0u, 0u, 0u, 0.0};
    for (int i = 0; i < 2000; i++) {
        rattle_gear_params_t p;
        double zeta = 0.01 + 0.19 * urand();
        pair_params(&p, lu(1e-4, 1e-2), lu(5e7, 1e9), zeta, lu(5e-6, 3e-4));
        p.rb_wheel = (uint32_t)(10000u + (uint32_t)(urand() * 140000.0));
        rattle_gear_coef_t c;
        rattle_diag_t d;
        if (rattle_gear_coef_init(&p, &c, &d) != RATTLE_OK) {
            printf("coef_init failed\n");
            return 1;
        }
        double zf = (double)rattle_gear_zeta_q30(&c) / 1073741824.0;
        acc_add(&s_zeta, fabs(zf / ((double)p.zeta * 1e-6) - 1.0));
    }
    for (int i = 0; i < 100000; i++) {
        double zeta = 0.01 + 0.19 * urand();
        double q = 2.0 * urand() - 1.0;
        double w = 0.2 * urand() - 0.1;
        /* realise q and w through v_d = 1 m/s, omega_n = 1e4 rad/s */
        rattle_impact_window_in_t in;
        in.zeta_q30 = (uint32_t)llround(zeta * 1073741824.0);
        in.log2_v_d = 0;
        in.omega_n = uq32(1e4);
        double a = 1e4 * (0.5 + urand());
        in.a_pinion = uq32(a);
        in.press = (int16_t)lrint(q * 1e4 / a * 16384.0);
        double qf = (double)in.press / 16384.0 * a / 1e4;
        in.a_w = uq32(fabs(w) * 1e4);
        in.side = (int16_t)((w < 0.0) ? -16384 : 16384);
        double wf = ((w < 0.0) ? -1.0 : 1.0) * ((double)in.a_w / 4294967296.0) / 1e4;
        rattle_log2_t lw;
        if (rattle_impact_window(&in, &lw) != RATTLE_OK) {
            printf("window failed\n");
            return 1;
        }
        /* the reference at the fixed point's zeta node resolution is exact in zeta, so compare
         * at the same zeta and the same (q, w) after quantisation */
        double ref = rattle_ref_window_factor(zeta, qf, wf);
        acc_add(&s_w, fabs(exp2q24(lw) / ref - 1.0));
    }
    for (int i = 0; i < 300; i++) {
        double b = lu(20e-6, 200e-6);
        double k = lu(5e7, 5e8);
        double iw = lu(0.3e-3, 5e-3);
        double zeta = 0.01 + 0.19 * urand();
        double wm = 60.0 + 90.0 * urand();
        double dw = 3.0 + 27.0 * urand();
        double torque = lu(0.01, 0.3);
        double order = 1.5 + 0.5 * floor(10.0 * urand());
        double rb = 0.046985;
        double v = rb * dw;
        double om = order * wm;
        double aw = rb * torque / iw;
        if (!(v * om > aw)) {
            i--;
            continue;
        }
        rattle_gear_params_t p;
        pair_params(&p, iw, k, zeta, b);
        rattle_gear_coef_t c;
        rattle_diag_t d;
        if (rattle_gear_coef_init(&p, &c, &d) != RATTLE_OK) {
            printf("coef_init failed\n");
            return 1;
        }
        rattle_impact_in_t in;
        in.v_amp = uq32(v);
        in.omega = uq32(om);
        in.a_w = uq32(aw);
        in.backlash_q64 = c.backlash_q64;
        in.zeta_q30 = rattle_gear_zeta_q30(&c);
        in.omega_n = c.omega_n;
        rattle_impact_t im;
        if (rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_REBOUND, &im) != RATTLE_OK) {
            printf("impact_eval failed\n");
            return 1;
        }
        rattle_impact_window_in_t wi;
        wi.zeta_q30 = in.zeta_q30;
        wi.log2_v_d = im.log2_v_d;
        wi.omega_n = c.omega_n;
        wi.a_pinion = im.a_pinion;
        wi.a_w = in.a_w;
        wi.press = im.press;
        wi.side = im.side;
        rattle_log2_t lw;
        (void)rattle_impact_window(&wi, &lw);
        double vd_fx = exp2q24(im.log2_v_d);
        double rms_fx = exp2q24((int64_t)im.log2_v_d + lw + c.log2_omega_n_g);
        double wn = rb * sqrt(k / iw);
        rattle_ref_rebound_t ref;
        rattle_ref_rebound_eval(v, om, aw, b, zeta, wn, &ref);
        qmax = fmax(qmax, fabs(ref.q));
        wmax = fmax(wmax, fabs(ref.w));
        double evd = fabs(vd_fx / ref.v_d - 1.0);
        acc_add(&s_vd, evd);
        acc_add(&s_rms, fabs(rms_fx / ref.rms - 1.0));
        if (ref.cv < 0.02) {
            acc_add(&s_vd_typ, evd);
        }
        double edge = 0.0;
        const int dbl = rebound_cell_bit(aw / (v * om), 2.0 * b * om / v, zeta, wn / om, &edge);
        flag_add(&f_op, im.uncertain, dbl, edge);
    }
    /* after the operating points, so that their draws are unchanged */
    for (int i = 0; i < 200000; i++) {
        /* the grid's span and a little beyond each end (clamped there) */
        const double s = 0.999 * urand();
        const double beta = exp2(-9.5 + 12.0 * urand());
        const double zeta = 0.005 + 0.2 * urand();
        const double lk = 1.5 + 9.0 * urand();
        rattle_impact_rebound_t o;
        if (rattle_impact_rebound_lookup(
                (uint64_t)llround(ldexp(1.0 - s * s, 62)), (uint64_t)llround(ldexp(beta, 40)),
                (uint32_t)llround(zeta * 1073741824.0), (rattle_log2_t)llround(lk * 16777216.0),
                &o) != RATTLE_OK) {
            printf("rebound lookup failed\n");
            return 1;
        }
        double edge = 0.0;
        const int dbl = rebound_cell_bit(s * s, beta, zeta, exp2(lk), &edge);
        flag_add(&f_nd, o.uncertain, dbl, edge);
    }
    printf("window inputs over the operating points: max |q| %.3f, max |w| %.4f (clamp 2)\n", qmax,
           wmax);
    fail |= (qmax >= 2.0) || (wmax >= 2.0);
    fail |= acc_report(&s_zeta);
    fail |= acc_report(&s_w);
    fail |= acc_report(&s_vd);
    fail |= acc_report(&s_rms);
    fail |= acc_report(&s_vd_typ);
    fail |= flag_report("300 operating points", &f_op);
    fail |= flag_report("200000 random lookups", &f_nd);
    printf("%s\n", fail ? "FAIL" : "PASS");
    return fail;
}
