/* Double-precision reference of the impact model (same algorithm as lib/src/impact_*.c). */
#include "rattle_ref/ref_impact.h"

#include <math.h>
#include <string.h>

#include "rattle/advanced/impact.h"
#include "rattle/advanced/params.h"

#define REF_PI       3.14159265358979323846
#define REF_2PI      (2.0 * REF_PI)
#define REF_MAX_ITER 200
#define REF_SPLIT    1.5 /* y = psi <= this: series, else trig */

typedef struct nd_ctx {
    double rho;
    double c;
    int scaled; /* 1: regime I scaled variables (x = psi / c, D = d / c^4, U = u / c^3) */
} nd_ctx_t;

/* Normalized series: cm = (1 - cos y)/y^2, sm = (y - sin y)/y^3, dm = (y^2/2 - 1 + cos y)/y^4. */
static void ref_series(double y, double *cm, double *sm, double *dm)
{
    double z = y * y;
    if (y <= REF_SPLIT) {
        double tc = 0.5;
        double ts = 1.0 / 6.0;
        double td = 1.0 / 24.0;
        double ac = 0.0;
        double as = 0.0;
        double ad = 0.0;
        for (int n = 0; n < 14; n++) {
            ac += tc;
            as += ts;
            ad += td;
            tc *= -z / (double)((2 * n + 3) * (2 * n + 4));
            ts *= -z / (double)((2 * n + 4) * (2 * n + 5));
            td *= -z / (double)((2 * n + 5) * (2 * n + 6));
        }
        *cm = ac;
        *sm = as;
        *dm = ad;
    } else {
        *cm = (1.0 - cos(y)) / z;
        *sm = (y - sin(y)) / (z * y);
        *dm = (z / 2.0 - 1.0 + cos(y)) / (z * z);
    }
}

/* Lead d (or D), relative speed u (or U), and du/dpsi (or dU/dx) at position p. */
static void ref_eval(const nd_ctx_t *k, double p, double *d, double *u, double *up)
{
    if (k->scaled) {
        double cm;
        double sm;
        double dm;
        double y = k->c * p;
        ref_series(y, &cm, &sm, &dm);
        *u = p * p * (cm - k->rho * p * sm);
        *d = p * p * p * (sm - k->rho * p * dm);
        *up = p * ((1.0 - y * y * sm) - k->rho * p * cm);
    } else {
        double s = sin(p);
        double co = cos(p);
        double sinphi = k->rho * co + k->c * s;
        double cosphi = k->c * co - k->rho * s;
        double l = k->c - k->rho * p;
        *u = l - cosphi;
        *d = p * (k->c + l) / 2.0 + k->rho - sinphi;
        *up = sinphi - k->rho;
    }
}

/* Root of f(p) = target on [lo, hi] where f changes sign once (dir = +1: f - target < 0 at lo).
 * what = 0: f = d (derivative u); what = 1: f = u (derivative up). */
static int ref_solve(const nd_ctx_t *k, int what, double lo, double hi, int dir, double target,
                     double x, double *root, int *iters)
{
    if (!(x > lo && x < hi)) {
        x = 0.5 * (lo + hi);
    }
    for (int it = 0; it < REF_MAX_ITER; it++) {
        double d;
        double u;
        double up;
        ref_eval(k, x, &d, &u, &up);
        double f = (what == 0) ? d : u;
        double fp = (what == 0) ? u : up;
        double g = (f - target) * (double)dir;
        (*iters)++;
        if (g < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        double xn = x;
        if (fp != 0.0) {
            xn = x - (f - target) / fp;
        }
        if (!(xn > lo && xn < hi)) {
            xn = 0.5 * (lo + hi);
        }
        if (fabs(xn - x) <= 1e-14 * fmax(1.0, fabs(x)) || hi - lo <= 1e-15 * fmax(1.0, fabs(x))) {
            *root = xn;
            return 1;
        }
        x = xn;
    }
    *root = x;
    return 0;
}

/* Location of the k-th maximum on the falling pinion half-cycles (regime II). */
static int ref_max_k(const nd_ctx_t *k, double phis, long kk, double *psi, double *m, int *iters)
{
    double lo = REF_2PI * (double)kk - REF_PI - phis;
    double hi = REF_2PI * (double)kk - phis;
    if (lo < 0.0) {
        lo = 0.0;
    }
    int ok = ref_solve(k, 1, lo, hi, -1, 0.0, 0.5 * (lo + hi), psi, iters);
    double d;
    double u;
    double up;
    ref_eval(k, *psi, &d, &u, &up);
    *m = d;
    return ok;
}

/* Regime I (one excursion of the lead, scaled variables): class, margin, u and psi. */
static int ref_regime1(nd_ctx_t *k, double rho, double c, double beta, rattle_ref_impact_nd_t *out,
                       int *iters)
{
    int ok = 1;
    /* Regime I: one excursion; scaled variables. */
    out->regime = 1;
    k->scaled = 1;
    double bs = beta / (c * c * c * c);
    double lo = 2.0 / rho;
    double hi = (1.0 + c) / (c * rho);
    if (4.94 * c / rho <= REF_PI && 4.94 / rho < hi) {
        hi = 4.94 / rho;
    }
    double xm;
    ok &= ref_solve(k, 1, lo, hi, -1, 0.0, 3.0 / rho, &xm, iters);
    double dm;
    double u;
    double up;
    ref_eval(k, xm, &dm, &u, &up);
    out->margin = dm / bs - 1.0;
    double x;
    if (dm >= bs) {
        out->klass = RATTLE_IMPACT_DOUBLE;
        ok &= ref_solve(k, 0, 0.0, xm, +1, bs, cbrt(6.0 * bs), &x, iters);
        ref_eval(k, x, &dm, &u, &up);
        out->u = c * c * c * u;
    } else {
        out->klass = RATTLE_IMPACT_SINGLE;
        double xr = 5.53 / rho;
        if (5.53 * c / rho > REF_PI) {
            xr = (c + sqrt(c * c + 2.0 * rho * (2.0 + rho))) / rho / c;
        }
        ok &= ref_solve(k, 0, xm, xr, -1, 0.0, 4.0 / rho, &x, iters);
        ref_eval(k, x, &dm, &u, &up);
        out->u = -c * c * c * u;
    }
    out->psi = c * x;
    return ok;
}

/* Regime II (maxima of the lead at phi = 2 pi k - acos(L)): class, margin, u and psi. */
static int ref_regime2(nd_ctx_t *k, double rho, double c, double phis, double beta,
                       rattle_ref_impact_nd_t *out, int *iters)
{
    int ok = 1;
    /* Regime II: maxima of the lead at phi = 2 pi k - acos(L), k = 1 .. K. */
    out->regime = 2;
    double hend = phis + (1.0 + c) / rho + REF_PI;
    long kmax = (long)ceil(hend / REF_2PI) - 1;
    if (kmax < 1) {
        kmax = 1;
    }
    double menv = (1.0 + rho) * (1.0 + rho) / (2.0 * rho);
    /* margin: the largest maximum is next to the envelope peak (L = 0). */
    long k0 = (long)floor((phis + c / rho + REF_PI / 2.0) / REF_2PI);
    double mpk = -1.0;
    for (long kk = k0; kk <= k0 + 1; kk++) {
        if (kk >= 1 && kk <= kmax) {
            double p;
            double m;
            ok &= ref_max_k(k, phis, kk, &p, &m, iters);
            mpk = fmax(mpk, m);
        }
    }
    out->margin = mpk / beta - 1.0;
    long ks = 0;
    double pks = 0.0;
    double mks = 0.0;
    if (beta <= menv) {
        double sb = sqrt(2.0 * rho * beta) - rho;
        ks = 1;
        if (sb > rho) {
            double lb = sqrt(fmax(0.0, 1.0 - sb * sb));
            double psia = (c - lb) / rho;
            double ha = phis + psia + acos(lb);
            ks = (long)ceil(ha / REF_2PI);
            if (ks < 1) {
                ks = 1;
            }
        }
        if (ks > kmax) {
            ks = kmax;
        }
        ok &= ref_max_k(k, phis, ks, &pks, &mks, iters);
        if (mks < beta) {
            if (ks + 1 <= kmax) {
                ks++;
                ok &= ref_max_k(k, phis, ks, &pks, &mks, iters);
            }
        }
        if (mks < beta) {
            ks = 0;
        }
    }
    double p;
    double d;
    double u;
    double up;
    if (ks > 0) {
        double plo = 0.0;
        for (int guard = 0; guard < 2 && ks > 1; guard++) {
            double m;
            ok &= ref_max_k(k, phis, ks - 1, &plo, &m, iters);
            if (m >= beta) {
                ks--;
                pks = plo;
                plo = 0.0;
            } else {
                break;
            }
        }
        if (ks == 1) {
            plo = 0.0;
        }
        out->klass = RATTLE_IMPACT_DOUBLE;
        ok &= ref_solve(k, 0, plo, pks, +1, beta, 0.5 * (plo + pks), &p, iters);
        ref_eval(k, p, &d, &u, &up);
        out->u = u;
    } else {
        out->klass = RATTLE_IMPACT_SINGLE;
        double pk;
        double m;
        ok &= ref_max_k(k, phis, kmax, &pk, &m, iters);
        double phi = (c + sqrt(c * c + 2.0 * rho * (2.0 + rho))) / rho;
        double p0 = (c + sqrt(c * c + 2.0 * rho * rho)) / rho;
        ok &= ref_solve(k, 0, pk, phi, -1, 0.0, p0, &p, iters);
        ref_eval(k, p, &d, &u, &up);
        out->u = -u;
    }
    out->psi = p;
    return ok;
}

/* Common start of the solvers: clears out; rho = 1 - eps, c = sqrt(eps (2 - eps)), the phase
 * phis = atan2(rho, c) of the separation point. */
static nd_ctx_t nd_setup(double eps, rattle_ref_impact_nd_t *out, double *phis)
{
    memset(out, 0, sizeof(*out));
    const double rho = 1.0 - eps;
    const double c = sqrt(eps * (2.0 - eps));
    *phis = atan2(rho, c);
    nd_ctx_t k = {rho, c, 0};
    return k;
}

void rattle_ref_impact_solve_nd(double eps, double beta, rattle_ref_impact_nd_t *out)
{
    double phis;
    nd_ctx_t k = nd_setup(eps, out, &phis);
    const double rho = k.rho;
    const double c = k.c;
    int ok = 1;
    int iters = 0;
    if (phis + (1.0 + c) / rho < REF_PI) {
        ok = ref_regime1(&k, rho, c, beta, out, &iters);
    } else {
        ok = ref_regime2(&k, rho, c, phis, beta, out, &iters);
    }
    out->cycle = (long)floor((phis + out->psi) / REF_2PI);
    out->iterations = iters;
    out->ok = ok;
}

/* Lead d(psi) and its derivatives for the brute-force scan: the series (scaled) form below
 * psi = 1 keeps tiny leads accurate; d is returned unscaled in both forms. */
static void brute_lead(const nd_ctx_t *k, double p, double *d, double *u, double *up)
{
    if (p < 1.0) {
        const nd_ctx_t ks = {k->rho, k->c, 1};
        ref_eval(&ks, p / k->c, d, u, up);
        *d *= k->c * k->c * k->c * k->c;
    } else {
        ref_eval(k, p, d, u, up);
    }
}

void rattle_ref_impact_brute_nd(double eps, double beta, double dpsi, double psi_max,
                                rattle_ref_impact_nd_t *out)
{
    double phis;
    nd_ctx_t k = nd_setup(eps, out, &phis);
    double prev = 0.0;
    double d;
    double u;
    double up;
    const long n_steps = (long)floor(psi_max / dpsi);
    for (long step = 1; step <= n_steps; step++) {
        const double p = (double)step * dpsi;
        /* the series form near 0 keeps tiny leads accurate */
        brute_lead(&k, p, &d, &u, &up);
        int hit = (d >= beta) ? 2 : ((d <= 0.0) ? 1 : 0);
        if (hit) {
            double lo = p - dpsi;
            double hi = p;
            double target = (hit == 2) ? beta : 0.0;
            for (int i = 0; i < 200; i++) {
                double mid = 0.5 * (lo + hi);
                double dd;
                brute_lead(&k, mid, &dd, &u, &up);
                int above = (hit == 2) ? (dd >= target) : (dd <= target);
                if (above) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            ref_eval(&k, hi, &d, &u, &up);
            out->klass = hit;
            out->psi = hi;
            out->u = (hit == 2) ? u : -u;
            out->cycle = (long)floor((phis + hi) / REF_2PI);
            out->ok = 1;
            return;
        }
        prev = d;
    }
    (void)prev;
}

void rattle_ref_impact_eval(double v_amp, double omega, double a_w, double b, int model,
                            rattle_ref_impact_t *out)
{
    memset(out, 0, sizeof(*out));
    out->a_pinion = v_amp * omega;
    out->ok = 1;
    if (!(out->a_pinion > a_w)) {
        out->klass = RATTLE_IMPACT_NONE;
        return;
    }
    out->rattle = 1;
    double eps = (out->a_pinion - a_w) / out->a_pinion;
    out->rho = a_w / out->a_pinion;
    out->beta = 2.0 * b * omega / v_amp;
    rattle_ref_impact_nd_t nd;
    rattle_ref_impact_solve_nd(eps, out->beta, &nd);
    out->klass = nd.klass;
    out->regime = nd.regime;
    out->cycle = nd.cycle;
    out->margin = nd.margin;
    out->ok = nd.ok;
    if (model == RATTLE_IMPACT_PAPER) {
        out->v_d = sqrt(4.0 * b * (out->a_pinion - a_w));
    } else {
        out->v_d = v_amp * nd.u;
    }
}
