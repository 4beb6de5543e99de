/* Exact free-flight kinematics of the wheel between impacts, dimensionless, fixed point.
 *
 * Algorithm (docs/physics.md, identical in ref/ref_impact.c): with rho = sin(phi_s),
 * c = cos(phi_s) and psi the phase after separation, the lead is d(psi) and the relative speed
 * u(psi) = d'(psi). Its maxima on the falling pinion half-cycles have closed-form envelope values
 * (s + rho)^2 / (2 rho), s = sqrt(1 - L^2), L = c - rho psi; its minima are all > 0.
 *   Regime I (phi_s + (1 + c)/rho < pi): one excursion; scaled variables x = psi / c,
 *     U = u / c^3, D = d / c^4 with series in y = c x, so that relative accuracy holds as
 *     rho -> 1 (the threshold). Double iff D(x_max) >= beta / c^4.
 *   Regime II: maxima at phi = 2 pi k - acos(L), k = 1 .. K; the first k whose maximum reaches
 *     beta follows from the envelope in closed form (then checked and corrected by one cycle).
 * Every root is found by Newton steps safeguarded by bisection in a sign-change bracket,
 * RATTLE_IMPACT_MAX_ITER at most. Arithmetic: int64 Q24.39 ("kq"), 128-bit products. */
#include "rattle/advanced/impact.h"

#include <stdbool.h>
#include <stddef.h>

#include "wide.h"

/* left out of the ECU configuration (RATTLE_NO_KINEMATIC, docs/porting.md) */
#if !defined(RATTLE_NO_KINEMATIC)

#define KQ            39u
#define KQ_ONE        ((int64_t)549755813888) /* 2^39 = 1 */
#define KQ_HALF       ((int64_t)274877906944) /* 2^38 = 1/2 */
#define KQ_PI         ((int64_t)1727108826179)
#define KQ_2PI        ((int64_t)3454217652358)
#define KQ_PIH        ((int64_t)863554413089)
#define KQ_INV2PI_Q64 ((uint64_t)2935890503282001226u)
/* 2.3e-10: Newton step accepted as converged */
#define KQ_TOL ((int64_t)128)
/* 2^19 = 9.5e-7: last Newton step, result corrected */
#define KQ_NEWTON_DONE ((int64_t)524288)
/* |f - target| at the rounding floor: converged */
#define KQ_GTOL ((int64_t)4)
/* 1.5 = 3 * 2^38: y <= 1.5: series */
#define KQ_SPLIT ((int64_t)824633720832)
/* 0.25 = 2^37: c < 0.25: series for every y in the brackets */
#define KQ_C_SERIES ((int64_t)137438953472)
/* 2^23 = 2^62 in kq: saturation value */
#define KQ_BIG ((int64_t)4611686018427387904)
/* largest cycle index (2 pi K < 2^24 rad, the kq range) */
#define KQ_KMAX 2000000

#define KQ_NSER 8 /* terms of the regime I series (kq_poly) */

typedef struct kctx {
    int64_t rho;   /* kq */
    int64_t rho62; /* rho in UQ2.62, for rho * psi and divisions by rho at large psi */
    int64_t c62;   /* c in UQ2.62, for the parabola c psi - rho psi^2 / 2 at large psi */
    int64_t c;
    int64_t inv_c2; /* 1/c^2, 1/c^3, 1/c^4 (regime I trig path only, c >= 0.25) */
    int64_t inv_c3;
    int64_t inv_c4;
    int scaled;       /* 1: regime I variables */
    rattle_err_t err; /* sticky: first root that did not converge (later steps run on, bounded) */
    uint16_t iters;
} kctx_t;

typedef struct kval {
    int64_t d;  /* lead (D in regime I) */
    int64_t u;  /* relative speed (U) */
    int64_t up; /* du/dpsi (dU/dx) */
} kval_t;

static int64_t kmul(int64_t a, int64_t b)
{
    return rattle_mulshr_s64(a, b, KQ);
}

static int64_t kdiv(int64_t a, int64_t b)
{
    return rattle_divshl_s64(a, b, KQ);
}

static int64_t kabs(int64_t a)
{
    return (a < 0) ? -a : a;
}

/* a / rho (a kq, result kq) with rho at full UQ2.62 precision. */
static int64_t kdiv_rho(const kctx_t *k, int64_t a)
{
    return rattle_divshl_s64(a, k->rho62, 62u);
}

#define TWO_PI60_S ((int64_t)7244019458077122842)

/* sin and cos of psi >= 0 (kq), to ~1e-18 before the final rounding to kq. The phase is reduced
 * exactly in turns (128-bit product with 1/(2 pi) in Q64), then to |r| <= pi/4 and a quadrant. */
static void kq_sincos(int64_t psi, int64_t *s, int64_t *c)
{
    /* (-1)^n / (2n+1)! and (-1)^n / (2n)!, Q60: Taylor series of sin and cos on |r| <= pi/4
     * (truncation below 1e-19) */
    static const int64_t kq_sin60[9] = {
        1152921504606846976,
        -192153584101141163,
        9607679205057058,
        -228754266787073,
        3177142594265,
        -28883114493,
        185148170,
        -881658,
        3241,
    };
    static const int64_t kq_cos60[10] = {
        1152921504606846976,
        -576460752303423488,
        48038396025285291,
        -1601279867509510,
        28594283348384,
        -317714259426,
        2406926208,
        -13224869,
        55104,
        -180,
    };
    rattle_u128_t t = rattle_u128_mul((uint64_t)psi, KQ_INV2PI_Q64);
    uint64_t frac = (t.hi << (64u - KQ)) | (t.lo >> KQ); /* fraction of a turn, UQ0.64 */
    uint64_t f = frac + ((uint64_t)1 << 61);
    unsigned quad = (unsigned)(f >> 62);
    uint64_t fr = f & (((uint64_t)1 << 62) - 1u);
    int64_t rem = (int64_t)fr - (int64_t)2305843009213693952; /* - 2^61 */
    int64_t r = rattle_mulshr_s64(rem, TWO_PI60_S, 64u);      /* rad, Q60 */
    int64_t r2 = rattle_mulshr_s64(r, r, 60u);
    int64_t ps = kq_sin60[6];
    for (int i = 5; i >= 0; i--) {
        ps = rattle_mulshr_s64(ps, r2, 60u) + kq_sin60[i];
    }
    int64_t pc = kq_cos60[7];
    for (int i = 6; i >= 0; i--) {
        pc = rattle_mulshr_s64(pc, r2, 60u) + kq_cos60[i];
    }
    int64_t sv = rattle_rshift_round(rattle_mulshr_s64(ps, r, 60u), 60u - KQ);
    int64_t cv = rattle_rshift_round(pc, 60u - KQ);
    switch (quad) {
    case 0u:
        *s = sv;
        *c = cv;
        break;
    case 1u:
        *s = cv;
        *c = -sv;
        break;
    case 2u:
        *s = -sv;
        *c = -cv;
        break;
    default:
        *s = -cv;
        *c = sv;
        break;
    }
}

/* sqrt of a non-negative kq value, kq. */
static int64_t kq_sqrt(int64_t x)
{
    if (x <= 0) {
        return 0;
    }
    rattle_u128_t w;
    w.hi = 0u;
    w.lo = (uint64_t)x;
    return (int64_t)rattle_u128_isqrt(rattle_u128_shl(w, KQ));
}

/* Horner in Q60, z in Q60; result in kq. */
static int64_t kq_poly(const int64_t *coef, int64_t z60)
{
    int64_t acc = coef[KQ_NSER - 1];
    for (int i = KQ_NSER - 2; i >= 0; i--) {
        acc = rattle_mulshr_s64(acc, z60, 60u) + coef[i];
    }
    return rattle_rshift_round(acc, 60u - KQ);
}

static void keval(kctx_t *k, int64_t p, kval_t *v)
{
    /* (-1)^m / (2m + 4)! and (-1)^m / (2m + 5)!, m = 0 .. 7, in Q60 (the series for y <= 2 is
     * truncated below 3e-14) */
    static const int64_t kq_dm60[KQ_NSER] = {
        48038396025285291, -1601279867509510, 28594283348384, -317714259426,
        2406926208,        -13224869,         55104,          -180,
    };
    static const int64_t kq_em60[KQ_NSER] = {
        9607679205057058, -228754266787073, 3177142594265, -28883114493,
        185148170,        -881658,          3241,          -9,
    };
    k->iters++;
    if (k->scaled != 0) {
        int64_t y = kmul(k->c, p);
        int64_t z = kmul(y, y);
        if ((y <= KQ_SPLIT) || (k->c < KQ_C_SERIES)) {
            int64_t z60 = rattle_mulshr_s64(y, y, (2u * KQ) - 60u);
            int64_t dm = kq_poly(kq_dm60, z60);
            int64_t em = kq_poly(kq_em60, z60);
            int64_t cm = KQ_HALF - kmul(z, dm);
            int64_t sm = (KQ_ONE / 6) - kmul(z, em);
            int64_t rx = kmul(k->rho, p);
            int64_t x2 = kmul(p, p);
            v->u = kmul(x2, cm - kmul(rx, sm));
            v->d = kmul(kmul(x2, p), sm - kmul(rx, dm));
            v->up = kmul(p, (KQ_ONE - kmul(z, sm)) - kmul(rx, cm));
        } else {
            int64_t s;
            int64_t co;
            kq_sincos(y, &s, &co);
            int64_t omc = KQ_ONE - co;
            int64_t pms = y - s;
            int64_t dd = (z / 2) - KQ_ONE + co;
            v->u = kmul(kmul(k->c, omc) - kmul(k->rho, pms), k->inv_c3);
            v->d = kmul(kmul(k->c, pms) - kmul(k->rho, dd), k->inv_c4);
            v->up = kmul(kmul(k->c, s) - kmul(k->rho, omc), k->inv_c2);
        }
    } else {
        int64_t s;
        int64_t co;
        kq_sincos(p, &s, &co);
        int64_t sinphi = kmul(k->rho, co) + kmul(k->c, s);
        int64_t cosphi = kmul(k->c, co) - kmul(k->rho, s);
        int64_t l = k->c - rattle_mulshr_s64(k->rho62, p, 62u);
        v->u = l - cosphi;
        /* psi (c + L) / 2 = psi (2c - rho psi) / 2 with the bracket in Q60 (d ~ 1e6 at most) */
        int64_t t60 = (2 * rattle_asr64(k->c62, 2u)) - rattle_mulshr_s64(k->rho62, p, 41u);
        v->d = rattle_mulshr_s64(p, t60, 61u) + k->rho - sinphi;
        v->up = sinphi - k->rho;
    }
}

/* Root of f = target on [lo, hi] (f = d with derivative u if what == 0, f = u with derivative
 * up if what == 1); dir = +1 if f - target < 0 at lo, -1 if > 0. *at = values at the root. */
static void ksolve(kctx_t *k, int what, int64_t lo0, int64_t hi0, int dir, int64_t target,
                   int64_t x0, int64_t *root, kval_t *at)
{
    int64_t lo = lo0;
    int64_t hi = hi0;
    int64_t x = x0;
    if (!((x > lo) && (x < hi))) {
        x = lo + ((hi - lo) / 2);
    }
    for (unsigned it = 0u; it < RATTLE_IMPACT_MAX_ITER; it++) {
        kval_t v;
        keval(k, x, &v);
        int64_t f = (what == 0) ? v.d : v.u;
        int64_t fp = (what == 0) ? v.u : v.up;
        int64_t g = f - target;
        if ((dir > 0) ? (g < 0) : (g > 0)) {
            lo = x;
        } else {
            hi = x;
        }
        int64_t xn = x;
        if (what == 0) {
            /* Halley step for d = target (d' = u, d'' = up are at hand): cubic convergence */
            int64_t den = (2 * kmul(fp, fp)) - kmul(g, v.up);
            if ((den != 0) && ((den > 0) == (kmul(fp, fp) > 0))) {
                xn = x - kdiv(2 * kmul(g, fp), den);
            } else if (fp != 0) {
                xn = x - kdiv(g, fp);
            } else {
                /* nothing: fp == 0, no step; the bisection below moves x */
            }
        } else if (fp != 0) {
            xn = x - kdiv(g, fp);
        } else {
            /* nothing: fp == 0, no step; the bisection below moves x */
        }
        if ((xn > lo) && (xn < hi) && (kabs(xn - x) <= KQ_NEWTON_DONE)) {
            /* a Newton step below 2^-20: the root is at xn to ~1e-12; values by one Taylor term */
            int64_t dx = xn - x;
            *root = xn;
            *at = v;
            if (what == 0) {
                at->d = target;
                at->u = v.u + kmul(v.up, dx);
            } else {
                at->d = v.d + kmul(v.u, dx);
                at->u = 0;
            }
            return;
        }
        if (!((xn > lo) && (xn < hi))) {
            xn = lo + ((hi - lo) / 2);
        }
        if ((kabs(xn - x) <= KQ_TOL) || ((hi - lo) <= KQ_TOL) || (kabs(g) <= KQ_GTOL)) {
            *root = x;
            *at = v;
            return;
        }
        x = xn;
    }
    k->err = RATTLE_ERR_NO_CONVERGE;
    *root = x;
    at->d = 0;
    at->u = 0;
    at->up = 0;
}

/* k-th maximum of the lead on the falling half-cycles (regime II): u = 0, u decreasing, on
 * psi in [2 pi k - pi - phi_s, 2 pi k - phi_s]. */
static void kmax_k(kctx_t *k, int64_t phis, int64_t kk, int64_t *psi, int64_t *m)
{
    int64_t lo = (KQ_2PI * kk) - KQ_PI - phis; /* >= pi/2 for k >= 1 (phi_s <= pi/2) */
    int64_t hi = (KQ_2PI * kk) - phis;
    kval_t v;
    ksolve(k, 1, lo, hi, -1, 0, lo + ((hi - lo) / 2), psi, &v);
    *m = v.d;
}

/* log2 of |v| (kq) in Q7.24. */
static rattle_log2_t kq_log2(int64_t v)
{
    rattle_log2_t l = (rattle_log2_t)INT32_MIN;
    (void)rattle_log2_uq((uint64_t)kabs(v), KQ, &l);
    return l;
}

/* exp2(l) as kq, saturated to KQ_BIG. */
static int64_t kq_exp2(rattle_log2_t l)
{
    uint64_t r = 0u;
    if (l >= (rattle_log2_t)0x17000000) { /* 23.0 in Q7.24 */
        return KQ_BIG;
    }
    (void)rattle_exp2_uq(l, KQ, &r);
    return (int64_t)r;
}

#define KQ_PI4    ((int64_t)431777206545)
#define KQ_TANPI8 ((int64_t)227716314106)

/* atan2(y, x) for y, x >= 0 (not both 0), kq rad in [0, pi/2]; absolute error < 1e-7 (enough:
 * the separation phase only positions brackets and counts cycles; d and u use rho and c). */
static int64_t kq_atan2_pos(int64_t y, int64_t x)
{
    /* (-1)^n / (2n + 1), n = 0 .. 8, kq: atan series on |t| <= tan(pi/8) (truncation < 2e-8) */
    static const int64_t kq_atan[9] = {
        549755813888, -183251937963, 109951162778, -78536544841, 61083979321,
        -49977801263, 42288908761,   -36650387593, 32338577288,
    };
    bool swap = (y > x);
    int64_t t = swap ? kdiv(x, y) : kdiv(y, x); /* [0, 1] */
    int64_t base = 0;
    if (t > KQ_TANPI8) {
        t = kdiv(t - KQ_ONE, t + KQ_ONE); /* atan t = pi/4 + atan((t - 1)/(t + 1)) */
        base = KQ_PI4;
    }
    int64_t t2 = kmul(t, t);
    int64_t acc = kq_atan[8];
    for (int i = 7; i >= 0; i--) {
        acc = kmul(acc, t2) + kq_atan[i];
    }
    int64_t a = base + kmul(acc, t);
    return swap ? (KQ_PIH - a) : a;
}

/* phase of asin(x) for 0 <= x <= 1 (kq), in rad kq. */
static int64_t kq_asin(int64_t x)
{
    int32_t ph = 0;
    (void)rattle_asin_q30(rattle_sat32(rattle_rshift_round(x, KQ - 30u)), &ph);
    /* 2^32 per turn -> rad: ph * 2 pi / 2^32 in kq = ph * (2 pi * 2^39) >> 32 */
    return rattle_mulshr_s64((int64_t)ph, KQ_2PI, 32u);
}

#define KQ_4_94 ((int64_t)2715793720607) /* 4.94: sm(pi) = 1/pi^2 > 0.1013 => U < 0 beyond */
#define KQ_5_53 ((int64_t)3040149650801) /* 5.53: dm(pi) > 0.0301 => D < 0 beyond */

/* Regime I: one excursion, scaled variables. bs = beta / c^4 (kq, saturated). */
static rattle_err_t regime1(kctx_t *k, int64_t bs, rattle_impact_nd_t *out, int64_t *psi)
{
    int64_t lo = kdiv(2 * KQ_ONE, k->rho);
    int64_t hi = kdiv(KQ_ONE + k->c, kmul(k->c, k->rho));
    int64_t b494 = kdiv(KQ_4_94, k->rho);
    if ((kmul(b494, k->c) <= KQ_PI) && (b494 < hi)) {
        hi = b494;
    }
    kval_t v;
    int64_t xm;
    ksolve(k, 1, lo, hi, -1, 0, kdiv(3 * KQ_ONE, k->rho), &xm, &v);
    int64_t x;
    if (v.d >= bs) {
        out->klass = (uint8_t)RATTLE_IMPACT_DOUBLE;
        int64_t x0 = kq_exp2(kq_log2(6 * bs) / 3);
        ksolve(k, 0, 0, xm, +1, bs, x0, &x, &v);
    } else {
        out->klass = (uint8_t)RATTLE_IMPACT_SINGLE;
        int64_t xr = kdiv(KQ_5_53, k->rho);
        if (kmul(xr, k->c) > KQ_PI) {
            int64_t r = k->rho;
            int64_t disc = kmul(k->c, k->c) + (2 * kmul(r, (2 * KQ_ONE) + r));
            xr = kdiv(kdiv(k->c + kq_sqrt(disc), r), k->c);
        }
        ksolve(k, 0, xm, xr, -1, 0, kdiv(4 * KQ_ONE, k->rho), &x, &v);
    }
    *psi = kmul(k->c, x);
    out->log2_u = kq_log2(v.u);
    return k->err;
}

/* Regime II: K = number of maxima, the largest k with 2 pi k < h_end = phi_s + (1 + c)/rho + pi.
 * Returns 1 (and *kmax = KQ_KMAX) if K is beyond the kq range, else 0. */
static int kq_cycle_count(const kctx_t *k, int64_t phis, int64_t *kmax)
{
    int ksat = 1;
    *kmax = KQ_KMAX;
    if (k->rho >= (int64_t)131072) { /* 2^17 = 2^-22 in kq */
        int64_t hend = phis + kdiv_rho(k, KQ_ONE + k->c) + KQ_PI;
        int64_t n = (hend - 1) / KQ_2PI; /* largest k with 2 pi k < h_end */
        if (n < KQ_KMAX) {
            *kmax = (n < 1) ? 1 : n;
            ksat = 0;
        }
    }
    return ksat;
}

/* Regime II: several cycles, unscaled psi. */
static rattle_err_t regime2(kctx_t *k, int64_t phis, int64_t beta, rattle_impact_nd_t *out,
                            int64_t *psi)
{
    int64_t r = k->rho;
    int64_t c = k->c;
    int64_t kmax;
    int ksat = kq_cycle_count(k, phis, &kmax);
    kval_t v;
    int64_t p;
    /* the common case first: d increases on [0, pi - phi_s] (u > 0 there in regime II), so if it
     * reaches beta there, that is the first crossing (double-sided, first cycle) */
    int64_t pe = KQ_PI - phis;
    keval(k, pe, &v);
    if (v.d >= beta) {
        out->klass = (uint8_t)RATTLE_IMPACT_DOUBLE;
        ksolve(k, 0, 0, pe, +1, beta, kq_exp2((kq_log2(6 * beta) - kq_log2(c)) / 3), &p, &v);
        *psi = p;
        out->log2_u = kq_log2(v.u);
        return k->err;
    }
    /* envelope maximum (1 + rho)^2 / (2 rho) */
    int64_t menv = kdiv_rho(k, kmul(KQ_ONE + r, KQ_ONE + r)) / 2;
    int64_t ks = 0;
    int64_t pks = 0;
    int64_t mks = 0;
    if (beta <= menv) {
        int64_t sb = kq_sqrt(2 * kmul(r, beta)) - r;
        ks = 1;
        if (sb > r) {
            int64_t lb = kq_sqrt(KQ_ONE - kmul(sb, sb));
            int64_t psia = kdiv_rho(k, c - lb);
            psia = (psia > KQ_BIG) ? KQ_BIG : psia; /* beyond any cycle count: clamped below */
            int64_t ha = phis + psia + (KQ_PIH - kq_asin(lb));
            ks = (ha / KQ_2PI) + (((ha % KQ_2PI) != 0) ? 1 : 0);
            if (ks < 1) {
                ks = 1;
            }
        }
        if (ks > kmax) {
            ks = kmax;
        }
        kmax_k(k, phis, ks, &pks, &mks);
        if ((mks < beta) && ((ks + 1) <= kmax)) {
            ks++;
            kmax_k(k, phis, ks, &pks, &mks);
        }
        if (mks < beta) {
            ks = 0;
        }
    }
    if (ks > 0) {
        int64_t plo = 0;
        for (int guard = 0; (guard < 2) && (ks > 1); guard++) {
            int64_t m;
            kmax_k(k, phis, ks - 1, &plo, &m);
            if (m >= beta) {
                ks--;
                pks = plo;
                plo = 0;
            } else {
                break;
            }
        }
        if (ks == 1) {
            plo = 0;
        }
        out->klass = (uint8_t)RATTLE_IMPACT_DOUBLE;
        int64_t p0 = plo + ((pks - plo) / 2);
        if (ks == 1) {
            /* d ~ c psi^3 / 6 near separation */
            p0 = kq_exp2((kq_log2(6 * beta) - kq_log2(c)) / 3);
        }
        ksolve(k, 0, plo, pks, +1, beta, p0, &p, &v);
    } else {
        if (ksat != 0) {
            return RATTLE_ERR_NO_CONVERGE; /* more cycles than the kq range holds */
        }
        out->klass = (uint8_t)RATTLE_IMPACT_SINGLE;
        int64_t pk;
        int64_t m;
        kmax_k(k, phis, kmax, &pk, &m);
        int64_t phi = kdiv_rho(k, c + kq_sqrt(kmul(c, c) + (2 * kmul(r, (2 * KQ_ONE) + r))));
        int64_t p0 = kdiv_rho(k, c + kq_sqrt(kmul(c, c) + (2 * kmul(r, r))));
        ksolve(k, 0, pk, phi, -1, 0, p0, &p, &v);
    }
    *psi = p;
    out->log2_u = kq_log2(v.u);
    return k->err;
}

static void nd_zero(rattle_impact_nd_t *out)
{
    out->klass = (uint8_t)RATTLE_IMPACT_NONE;
    out->regime = 0u;
    out->iterations = 0u;
    out->cycle = 0u;
    out->log2_u = INT32_MIN;
}

rattle_err_t rattle_impact_solve_nd(uint64_t eps_q62, uint64_t beta_q40, rattle_impact_nd_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    nd_zero(out);
    const uint64_t one62 = (uint64_t)1 << 62;
    if ((eps_q62 == 0u) || (eps_q62 > (one62 - RATTLE_IMPACT_RHO_MIN_Q62)) || (beta_q40 == 0u)) {
        return RATTLE_ERR_DOMAIN;
    }
    uint64_t beta40 = beta_q40;
    if (beta40 > RATTLE_IMPACT_BETA_MAX_Q40) {
        beta40 = RATTLE_IMPACT_BETA_MAX_Q40;
    }
    kctx_t k;
    k.iters = 0u;
    k.err = RATTLE_OK;
    k.scaled = 0;
    k.inv_c2 = 0;
    k.inv_c3 = 0;
    k.inv_c4 = 0;
    k.rho62 = (int64_t)one62 - (int64_t)eps_q62;
    k.rho = rattle_rshift_round(k.rho62, 62u - KQ);
    /* c^2 = eps (2 - eps), Q62; c and log2 c with full relative accuracy */
    uint64_t two_m_eps = (2u * one62) - eps_q62;
    uint64_t c2_62 = rattle_mulshr_u64(eps_q62, two_m_eps, 62u);
    rattle_u128_t w;
    w.hi = 0u;
    w.lo = c2_62;
    uint64_t c62 = rattle_u128_isqrt(rattle_u128_shl(w, 62u));
    k.c62 = (int64_t)c62;
    k.c = rattle_rshift_round(k.c62, 62u - KQ);
    /* phi_s = atan2(rho, c) */
    int64_t phis = kq_atan2_pos(k.rho, k.c);
    uint64_t beta_half = beta40 >> 1; /* beta in Q39 (kq) */
    int64_t beta = (int64_t)beta_half;
    int64_t psi = 0;
    rattle_err_t err;
    int64_t inv = (k.c > 0) ? kdiv(KQ_ONE + k.c, k.rho) : KQ_BIG;
    if ((k.c > 0) && (inv < (KQ_PI - phis))) { /* inv saturates for tiny rho: no sum */
        out->regime = 1u;
        k.scaled = 1;
        if (k.c >= KQ_C_SERIES) {
            k.inv_c2 = kdiv(KQ_ONE, kmul(k.c, k.c));
            k.inv_c3 = kdiv(k.inv_c2, k.c);
            k.inv_c4 = kdiv(k.inv_c3, k.c);
        }
        rattle_log2_t le;
        rattle_log2_t l2;
        (void)rattle_log2_uq(eps_q62, 62u, &le);
        (void)rattle_log2_uq(two_m_eps, 62u, &l2);
        rattle_log2_t log2c = (le + l2) / 2;
        rattle_log2_t lb;
        (void)rattle_log2_uq(beta40, 40u, &lb);
        int64_t bs = kq_exp2(lb - (4 * log2c));
        err = regime1(&k, bs, out, &psi);
        if (err == RATTLE_OK) {
            out->log2_u += 3 * log2c;
        }
    } else {
        out->regime = 2u;
        err = regime2(&k, phis, beta, out, &psi);
    }
    out->iterations = k.iters;
    if (err != RATTLE_OK) {
        uint16_t it = k.iters;
        nd_zero(out);
        out->iterations = it;
        return err;
    }
    int64_t cyc = (phis + psi) / KQ_2PI;
    out->cycle = (uint32_t)((cyc < 0) ? 0 : cyc);
    return RATTLE_OK;
}

#else
typedef int rattle_impact_kinematic_not_built_t; /* ISO C: no empty translation unit */
#endif /* RATTLE_NO_KINEMATIC */
