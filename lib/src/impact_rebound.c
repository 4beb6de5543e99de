/* Rebound impact model in fixed point: table lookup of the rebound orbit's corrections and the
 * impact window with the pinion's forced motion superposed (rattle/advanced/impact.h,
 * docs/physics.md). */
#include <stddef.h>

#include "impact_class_table.h"
#include "impact_internal.h"
#include "impact_rebound_table.h"
#include "inline_hint.h"
#include "rattle/advanced/impact.h"
#include "wide.h"

#define Q14        14u
#define RATIO_Q    12u            /* ratio table: UQ4.12 */
#define ONE14      INT64_C(16384) /* 1 in Q14 */
#define HALF14     INT32_C(8192)  /* 0.5 in Q14 (rounding) */
#define Q28        28u
#define ONE28      INT64_C(268435456) /* 1 in Q28 */
#define ZETA_LO30  10737418u          /* 0.01 in Q30 */
#define ZETA_DZ30  20401094u          /* 0.019 in Q30 */
#define ZETA_DW30  5368709u           /* 0.005 in Q30 */
#define QW_MAX28   INT64_C(536870912) /* |q|, |w| clamp: 2 in Q28 (products stay below 2^62) */
#define W2_MIN28   INT64_C(256)       /* W^2 floor 2^-20 in Q28 */
#define ONE24      INT64_C(16777216)  /* 1 in Q24 (log2 values) */
#define T9_31      1932735283u        /* sqrt(rho) node 9: 0.9 in Q31 */
#define NR_UNIFORM 10u                /* sqrt(rho) nodes 0 .. 9 at r / 10 */
#define SIDE_SHIFT 8u                 /* side Q1.6 -> Q1.14 */

/* Index and Q14 fraction of x on nodes 0, 2^sh, 2 2^sh, ... (Q of x and of 2^sh equal,
 * 14 <= sh <= 62), clamped to the last interval [n - 2, n - 1]; x <= 0 is node 0. The log-domain
 * axes are uniform in log2, so the index is a shift and the fraction a mask (no division). */
static void node_pos_pow2(int64_t x, unsigned sh, unsigned n, unsigned *i, int32_t *f)
{
    *i = 0u;
    *f = 0;
    if (x > 0) {
        const uint64_t ux = (uint64_t)x;
        const uint64_t k = ux >> sh;
        if (k >= ((uint64_t)n - 1u)) {
            *i = n - 2u;
            *f = (int32_t)ONE14;
        } else {
            const uint64_t mask = ((uint64_t)1 << sh) - 1u;
            const uint64_t rem = ux & mask;
            const unsigned down = sh - Q14;
            const uint64_t fr = rem >> down;
            *i = (unsigned)k;
            *f = (int32_t)fr;
        }
    }
}

/* rem 2^14 / step truncated, for rem < step <= 2^27: long division in 32 bits, 5 + 5 + 4
 * quotient bits per step (each partial remainder shifted stays below 2^32). */
static int32_t frac14(uint32_t rem, uint32_t step)
{
    uint32_t q = 0u;
    uint32_t r = rem;
    for (unsigned s = 0u; s < 3u; s++) {
        unsigned c = 5u;
        if (s == 2u) {
            c = 4u;
        }
        const uint32_t num = r << c;
        const uint32_t d = num / step;
        q = (q << c) + d;
        r = num - (d * step);
    }
    return (int32_t)q;
}

/* Index and Q14 fraction of x on nodes 0, step, 2 step, ... (0 < step <= 2^27), clamped to the
 * last interval [n - 2, n - 1]: 32-bit divisions only. */
static void node_pos_step(uint32_t x, uint32_t step, unsigned n, unsigned *i, int32_t *f)
{
    const uint32_t k = x / step;
    if (k >= (n - 1u)) {
        *i = n - 2u;
        *f = (int32_t)ONE14;
    } else {
        *i = k;
        *f = frac14(x - (k * step), step);
    }
}

/* zeta above the grid's first node 0.01 (UQ2.30), 0 below it */
static uint32_t zeta_above_lo(uint32_t zeta_q30)
{
    uint32_t z = 0u;
    if (zeta_q30 > ZETA_LO30) {
        z = zeta_q30 - ZETA_LO30;
    }
    return z;
}

/* the window coefficients: |b - a| < 2^32, so the product is below 2^46 */
static int64_t lerp14(int64_t a, int64_t b, int64_t f)
{
    return a + rattle_round_shr64((b - a) * f, Q14);
}

typedef struct rb_pos {
    unsigned i[4]; /* node index: kappa, zeta, beta, rho */
    int32_t f[4];  /* Q14 fraction inside the cell, same order */
} rb_pos_t;

/* a + (b - a) f / 2^14 rounded (ties away from zero) in 32 bits: |b - a| < 2^17 and f <= 2^14,
 * so the product stays below 2^31 (the table values are 16-bit). Branch-free: for d < 0,
 * floor((d + 2^13 - 1) / 2^14) = -floor((-d + 2^13) / 2^14). Inlined: a lookup runs 45 of these,
 * and at -Os a call would cost as much as the lerp itself. */
static inline RATTLE_ALWAYS_INLINE int32_t lerp14_32(int32_t a, int32_t b, int32_t f)
{
    const int32_t d = (b - a) * f;
    const uint32_t neg = (uint32_t)d >> 31;
    const int32_t h = HALF14 - (int32_t)neg;
    return a + rattle_asr32(d + h, Q14);
}

/* The three tables (0 ratio in UQ4.12, 1 press in Q14, 2 side in Q14) at cell corner (k, z) and
 * the two beta nodes of the cell, each interpolated in rho, then in beta (fraction fb). */
static void corner_kz(unsigned k, unsigned z, const rb_pos_t *p, int32_t y[3])
{
    const unsigned b = p->i[2];
    const unsigned r = p->i[3];
    const int32_t fr = p->f[3];
    const uint16_t(*ra)[RATTLE_REBOUND_NR] = &rattle_rebound_ratio[k][z][b];
    const int16_t(*pr)[RATTLE_REBOUND_NR] = &rattle_rebound_press[k][z][b];
    const int8_t(*si)[RATTLE_REBOUND_NR] = &rattle_rebound_side[k][z][b];
    const int32_t r0 = lerp14_32((int32_t)ra[0][r], (int32_t)ra[0][r + 1u], fr);
    const int32_t r1 = lerp14_32((int32_t)ra[1][r], (int32_t)ra[1][r + 1u], fr);
    const int32_t p0 = lerp14_32((int32_t)pr[0][r], (int32_t)pr[0][r + 1u], fr);
    const int32_t p1 = lerp14_32((int32_t)pr[1][r], (int32_t)pr[1][r + 1u], fr);
    const int32_t s0 = lerp14_32((int32_t)si[0][r] * (INT32_C(1) << SIDE_SHIFT),
                                 (int32_t)si[0][r + 1u] * (INT32_C(1) << SIDE_SHIFT), fr);
    const int32_t s1 = lerp14_32((int32_t)si[1][r] * (INT32_C(1) << SIDE_SHIFT),
                                 (int32_t)si[1][r + 1u] * (INT32_C(1) << SIDE_SHIFT), fr);
    y[0] = lerp14_32(r0, r1, p->f[2]);
    y[1] = lerp14_32(p0, p1, p->f[2]);
    y[2] = lerp14_32(s0, s1, p->f[2]);
}

/* Quadrilinear interpolation of the three tables at once, folded one dimension at a time (rho
 * first, then beta, zeta, kappa) as the corners are read: no array of the 16 corners is kept. */
static void quad16(const rb_pos_t *p, int32_t out[3])
{
    int32_t x[2][3];
    for (unsigned h = 0u; h < 2u; h++) {
        int32_t y0[3];
        int32_t y1[3];
        corner_kz(p->i[0] + h, p->i[1], p, y0);
        corner_kz(p->i[0] + h, p->i[1] + 1u, p, y1);
        for (unsigned t = 0u; t < 3u; t++) {
            x[h][t] = lerp14_32(y0[t], y1[t], p->f[1]);
        }
    }
    for (unsigned t = 0u; t < 3u; t++) {
        out[t] = lerp14_32(x[0][t], x[1][t], p->f[0]);
    }
}

/* The kinematic class at sqrt(rho) t31 (Q31) and log2 beta lb (Q7.24): double-sided below the
 * boundary sqrt(rho*)(beta), node j at log2 beta = -9 + j / 4 (impact_class_table.h), UQ0.16 ->
 * Q31. */
uint8_t rattle_impact_class_log(uint32_t t31, rattle_log2_t lb)
{
    unsigned jb = 0u;
    int32_t fb = 0;
    node_pos_pow2(4 * ((int64_t)lb + (9 * ONE24)), 24u, RATTLE_CLASS_NB, &jb, &fb);
    const int32_t s16 =
        lerp14_32((int32_t)rattle_class_boundary[jb], (int32_t)rattle_class_boundary[jb + 1u], fb);
    const uint32_t s31 = (uint32_t)s16 << 15;
    return (t31 < s31) ? (uint8_t)RATTLE_IMPACT_DOUBLE : (uint8_t)RATTLE_IMPACT_SINGLE;
}

/* The lookup at sqrt(rho) t31 (Q31, 0 .. 1) and log2 beta lb (Q7.24) (impact_internal.h). */
void rattle_impact_rebound_at(uint32_t t31, rattle_log2_t lb, uint32_t zeta_q30,
                              rattle_log2_t log2_kappa, rattle_impact_rebound_t *out)
{
    rb_pos_t p;
    /* node k at log2 kappa = 2 + k */
    node_pos_pow2((int64_t)log2_kappa - (2 * ONE24), 24u, RATTLE_REBOUND_NK, &p.i[0], &p.f[0]);
    node_pos_step(zeta_above_lo(zeta_q30), ZETA_DZ30, RATTLE_REBOUND_NZ, &p.i[1], &p.f[1]);
    /* node b at log2 beta = -9 + b / 2: position 2 (log2 beta + 9) in Q24 */
    const int64_t lb9 = (int64_t)lb + (9 * ONE24);
    node_pos_pow2(2 * lb9, 24u, RATTLE_REBOUND_NB, &p.i[2], &p.f[2]);
    /* node r at sqrt(rho) = r / 10 (r <= 9), then sqrt(0.99) */
    if (t31 < T9_31) {
        node_pos_pow2(10 * (int64_t)t31, 31u, NR_UNIFORM, &p.i[3], &p.f[3]);
    } else {
        /* the dense nodes towards the threshold (impact_rebound_table.h), Q31: 0.9, 0.95, 0.975,
         * sqrt(0.99); the last interval whose start is <= t31 */
        static const uint32_t t_high31[RATTLE_REBOUND_NR - NR_UNIFORM + 1u] = {
            T9_31, 2040109466u, 2093796557u, 2136719251u};
        unsigned j = 0u;
        while ((j < (RATTLE_REBOUND_NR - NR_UNIFORM - 1u)) && (t31 >= t_high31[j + 1u])) {
            j++;
        }
        p.i[3] = (NR_UNIFORM - 1u) + j;
        const uint32_t d = t31 - t_high31[j];
        const uint32_t span = t_high31[j + 1u] - t_high31[j];
        p.f[3] = (d >= span) ? (int32_t)ONE14 : frac14(d, span);
    }
    out->klass = rattle_impact_class_log(t31, lb);
    /* the cell's precomputed "some corner irregular" bit (impact_rebound_table.h) */
    const unsigned row = rattle_rebound_uncertain[p.i[0]][p.i[1]][p.i[2]];
    out->uncertain = (uint8_t)((row >> p.i[3]) & 1u);
    int32_t v[3];
    quad16(&p, v);
    /* every ratio node is >= 1 (2^-12, the generator's floor), so the interpolation is > 0 */
    (void)rattle_log2_uq((uint64_t)v[0], RATIO_Q, &out->log2_ratio);
    out->press = (int16_t)v[1];
    out->side = (int16_t)v[2];
}

static void rebound_zero(rattle_impact_rebound_t *out)
{
    out->log2_ratio = 0;
    out->press = 0;
    out->side = 0;
    out->klass = (uint8_t)RATTLE_IMPACT_NONE;
    out->uncertain = 0u;
}

rattle_err_t rattle_impact_rebound_lookup(uint64_t eps_q62, uint64_t beta_q40, uint32_t zeta_q30,
                                          rattle_log2_t log2_kappa, rattle_impact_rebound_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    rebound_zero(out);
    if ((eps_q62 == 0u) || (eps_q62 > ((uint64_t)1 << 62)) || (beta_q40 == 0u)) {
        return RATTLE_ERR_DOMAIN;
    }
    rattle_log2_t lb = 0;
    (void)rattle_log2_uq(beta_q40, 40u, &lb);
    /* sqrt of UQ2.62 is Q31, <= 2^31; lb is finite (beta > 0): within the log form's domain */
    return rattle_impact_rebound_lookup_log(rattle_isqrt64(((uint64_t)1 << 62) - eps_q62), lb,
                                            zeta_q30, log2_kappa, out);
}

/* public (impact.h); the update path calls rattle_impact_rebound_at directly */
/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
rattle_err_t rattle_impact_rebound_lookup_log(uint32_t sqrt_rho_q31, rattle_log2_t log2_beta,
                                              uint32_t zeta_q30, rattle_log2_t log2_kappa,
                                              rattle_impact_rebound_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    if ((sqrt_rho_q31 > ((uint32_t)1 << 31)) || (log2_beta == INT32_MIN)) {
        rebound_zero(out);
        return RATTLE_ERR_DOMAIN;
    }
    rattle_impact_rebound_at(sqrt_rho_q31, log2_beta, zeta_q30, log2_kappa, out); /* all fields */
    return RATTLE_OK;
}

/* m / 2^14 times exp2(l0) in Q28 for a Q14 factor m, clamped to +-QW_MAX28; 0 for m == 0.
 * exp2(l0) is taken in Q28 and multiplied by m (|m| <= 2^15): the absolute error stays within
 * about 1 LSB of Q28, as a log2 of m would give, without taking that log. For l0 >= 15 the
 * product is at least 2^-14 2^15 = 2, the clamp. */
static int64_t signed_ratio28(int64_t m, rattle_log2_t l0)
{
    if (m == 0) {
        return 0;
    }
    const uint64_t mag = (uint64_t)((m < 0) ? -m : m);
    int64_t v = QW_MAX28;
    if (l0 < (15 * ONE24)) {
        uint64_t e = 0u;
        (void)rattle_exp2_uq(l0, Q28, &e);                                   /* < 2^43 */
        const uint64_t p = ((mag * e) + ((uint64_t)1 << (Q14 - 1u))) >> Q14; /* < 2^58 */
        v = (p > (uint64_t)QW_MAX28) ? QW_MAX28 : (int64_t)p;
    }
    return (m < 0) ? -v : v;
}

/* a b 2^-28 rounded, a and b in Q28 within int32 (q, w and their products |.| <= 4, the
 * coefficients |c| < 8): one 32x32->64 multiply. */
static int64_t mul28(int32_t a, int32_t b)
{
    return rattle_round_shr64((int64_t)a * b, Q28);
}

/* log2 W from the logs of v_d, A, a_w (INT32_MIN for a_w = 0) and omega_n (all Q7.24) and the
 * press and side of the lookup, as the evaluation carries them in *im. */
rattle_log2_t rattle_impact_window_log(const rattle_impact_t *im, uint32_t zeta_q30)
{
    unsigned k = 0u;
    int32_t fk = 0;
    node_pos_step(zeta_above_lo(zeta_q30), ZETA_DW30, RATTLE_REBOUND_NW, &k, &fk);
    int32_t c[5];
    for (unsigned j = 0u; j < 5u; j++) {
        c[j] = (int32_t)lerp14(rattle_rebound_window[k][j], rattle_rebound_window[k + 1u][j], fk);
    }
    /* log2(1 / (v_d omega_n)) */
    const rattle_log2_t lden = (rattle_log2_t)(-(int64_t)im->log2_v_d - im->log2_omega_n);
    const int32_t q =
        (int32_t)signed_ratio28(im->press, (rattle_log2_t)((int64_t)im->log2_a + lden));
    int32_t w = 0;
    if (im->log2_a_w != INT32_MIN) {
        w = (int32_t)signed_ratio28(im->side, (rattle_log2_t)((int64_t)im->log2_a_w + lden));
    }
    const int32_t qq = (int32_t)mul28(q, q);
    const int32_t qw = (int32_t)mul28(q, w);
    const int32_t ww = (int32_t)mul28(w, w);
    int64_t w2 = ONE28 + (2 * mul28(q, c[1])) + mul28(qq, c[2]) + (2 * mul28(w, c[0])) +
                 (2 * mul28(qw, c[3])) + mul28(ww, c[4]);
    if (w2 < W2_MIN28) {
        w2 = W2_MIN28;
    }
    rattle_log2_t l2 = 0;
    (void)rattle_log2_uq((uint64_t)w2, Q28, &l2);
    return (rattle_log2_t)rattle_round_shr64((int64_t)l2, 1u);
}

rattle_err_t rattle_impact_window(const rattle_impact_window_in_t *in, rattle_log2_t *log2_w)
{
    if ((in == NULL) || (log2_w == NULL)) {
        return RATTLE_ERR_NULL;
    }
    *log2_w = 0;
    if ((in->a_pinion == 0u) || (in->omega_n == 0u)) {
        return RATTLE_ERR_DOMAIN;
    }
    rattle_impact_t im = {0}; /* the fields the window reads are set below */
    (void)rattle_log2_uq(in->omega_n, 32u, &im.log2_omega_n);
    (void)rattle_log2_uq(in->a_pinion, 32u, &im.log2_a);
    (void)rattle_log2_uq(in->a_w, 32u, &im.log2_a_w); /* INT32_MIN for a_w = 0 */
    im.log2_v_d = in->log2_v_d;
    im.press = in->press;
    im.side = in->side;
    *log2_w = rattle_impact_window_log(&im, in->zeta_q30);
    return RATTLE_OK;
}

rattle_err_t rattle_impact_window_of(const rattle_impact_t *im, uint32_t zeta_q30,
                                     rattle_log2_t *log2_w)
{
    if ((im == NULL) || (log2_w == NULL)) {
        return RATTLE_ERR_NULL;
    }
    *log2_w = 0;
    if ((im->log2_a == INT32_MIN) || (im->log2_omega_n == INT32_MIN)) {
        return RATTLE_ERR_DOMAIN;
    }
    *log2_w = rattle_impact_window_log(im, zeta_q30);
    return RATTLE_OK;
}
