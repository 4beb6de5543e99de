/* Per-block (once per excitation period) part of the estimator: the least-squares fit of one
 * period's samples to a0 + a cos(phase) + b sin(phase), and the exact integer helpers it needs.
 *
 * The normal equations need sums of cos, sin, cos 2phi and sin 2phi over the block's phases
 * phi_k = phi_0 + k dphi, k = 0 .. n-1. They are geometric series with closed forms:
 *   sum e^{i phi_k}  = e^{i (phi_0 + (n-1) dphi / 2)} sin(n dphi / 2) / sin(dphi / 2)
 *   sum e^{i 2phi_k} = e^{i (2 phi_0 + (n-1) dphi)}  sin(n dphi) / sin(dphi)
 * so the hot path accumulates only the data sums (x, x cos, x sin, x^2). */
#include "estimator_internal.h"
#include "rattle/fix.h"

#include <stdbool.h>

#define Q30_ONE ((int64_t)0x40000000) /* 2^30 */

/* a / b rounded to nearest, ties away from zero; b > 0; |a| < 2^62. */
static int64_t est_fit_div_round(int64_t a, int64_t b)
{
    return (a >= 0) ? ((a + (b / 2)) / b) : -((-a + (b / 2)) / b);
}

uint64_t rattle_est_udiv(uint64_t num, uint32_t d)
{
#if defined(UINTPTR_MAX) && (UINTPTR_MAX > 0xFFFFFFFFu)
    /* 64-bit machine: its native division is cheaper still (the result is the same) */
    return num / d;
#else
    if (d > 0xFFFFu) {
        return num / d;
    }
    /* long division: the high word by d, then two 16-bit digits; each partial remainder is
     * below d < 2^16, so every dividend below fits 32 bits */
    const uint32_t hi = (uint32_t)(num >> 32);
    const uint32_t lo = (uint32_t)num;
    const uint32_t q_hi = hi / d;
    const uint32_t c1 = ((hi - (q_hi * d)) << 16) | (lo >> 16);
    const uint32_t q1 = c1 / d;
    const uint32_t c2 = ((c1 - (q1 * d)) << 16) | (lo & 0xFFFFu);
    const uint32_t q2 = c2 / d;
    return ((uint64_t)q_hi << 32) | ((uint64_t)q1 << 16) | q2;
#endif
}

/* a / (d 2^sh) rounded to nearest, ties away from zero (= est_fit_div_round(a, d << sh)), d <=
 * 65535 for speed (rattle_est_udiv()), |a| + d 2^(sh-1) < 2^63. Exact, since floor(floor(m / 2^sh)
 * / d) = floor(m / (d 2^sh)). */
static int64_t div_round_n(int64_t a, uint32_t d, unsigned sh)
{
    const uint64_t mag = ((a >= 0) ? (uint64_t)a : (uint64_t)(-a)) + (((uint64_t)d << sh) >> 1);
    const int64_t q = (int64_t)rattle_est_udiv(mag >> sh, d);
    return (a >= 0) ? q : -q;
}

/* a / (2 n^2) rounded to nearest, ties away from zero (= est_fit_div_round(a, 2 n^2)); n <= 65535,
 * |a| < 2^62: floor(floor(floor(m / n) / n) / 2) = floor(m / 2 n^2). */
static int64_t div_round_nn(int64_t a, uint32_t n)
{
    const uint64_t mag = ((a >= 0) ? (uint64_t)a : (uint64_t)(-a)) + (uint64_t)n * n;
    const int64_t q = (int64_t)(rattle_est_udiv(rattle_est_udiv(mag, n), n) >> 1);
    return (a >= 0) ? q : -q;
}

/* a * 2^-sh rounded to nearest, ties away from zero, without relying on signed shifts. */
static int64_t shr_round(int64_t a, unsigned sh)
{
    const unsigned sh1 = sh - 1u;
    const uint64_t half = (uint64_t)1u << sh1;
    const uint64_t mag = (a >= 0) ? (uint64_t)a : (uint64_t)(-a);
    const uint64_t rm = (mag + half) >> sh;
    const int64_t r = (int64_t)rm;
    return (a >= 0) ? r : -r;
}

static int64_t clamp64(int64_t v, int64_t lim)
{
    if (v > lim) {
        return lim;
    }
    if (v < -lim) {
        return -lim;
    }
    return v;
}

/* Taylor coefficients in Q30 for x in [0, pi/4]; truncation error < 2e-10. */
#define S3       (-178956971) /* -1/6 */
#define S5       (8947849)    /* 1/120 */
#define S7       (-213044)    /* -1/5040 */
#define S9       (2959)       /* 1/362880 */
#define C2       (-536870912) /* -1/2 */
#define C4       (44739243)   /* 1/24 */
#define C6       (-1491308)   /* -1/720 */
#define C8       (26630)      /* 1/40320 */
#define C10      (-296)       /* -1/3628800 */
#define PI_2_Q30 1686629713   /* pi/2 in Q30 */

static int64_t mul30(int64_t a, int64_t b)
{
    return shr_round(a * b, 30u);
}

void rattle_est_sincos_q30(uint32_t angle, int64_t *s, int64_t *c)
{
    const uint32_t quadrant = angle >> 30;
    uint32_t r = angle & 0x3FFFFFFFu;
    const bool mirror = r > 0x20000000u;
    if (mirror) {
        r = 0x40000000u - r;
    }
    /* r <= 2^29 (1/8 turn) -> x = r * 2 pi / 2^32 rad = r * (pi/2) / 2^30, in Q30 */
    const int64_t x = shr_round((int64_t)r * PI_2_Q30, 30u);
    const int64_t x2 = mul30(x, x);
    const int64_t sp =
        mul30(x, Q30_ONE + mul30(x2, S3 + mul30(x2, S5 + mul30(x2, S7 + mul30(x2, S9)))));
    const int64_t cp =
        Q30_ONE + mul30(x2, C2 + mul30(x2, C4 + mul30(x2, C6 + mul30(x2, C8 + mul30(x2, C10)))));
    const int64_t sr = mirror ? cp : sp;
    const int64_t cr = mirror ? sp : cp;
    int64_t so;
    int64_t co;
    switch (quadrant) {
    case 0u:
        so = sr;
        co = cr;
        break;
    case 1u:
        so = cr;
        co = -sr;
        break;
    case 2u:
        so = -sr;
        co = -cr;
        break;
    default:
        so = -cr;
        co = sr;
        break;
    }
    *s = so;
    *c = co;
}

int rattle_est_fit_block(const rattle_est_block_t *blk, rattle_q16_t *mean, rattle_q16_t *amp,
                         uint16_t *quality)
{
    const uint32_t nu = blk->n;
    if ((nu < RATTLE_EST_MIN_SAMPLES_PER_PERIOD) || (nu > UINT16_MAX) || (blk->dphi == 0u)) {
        return 0;
    }
    const int64_t n = (int64_t)nu;
    /* Inputs held to the bounds the hot path guarantees (|x| < 2^26, baseline in [0, 1000 rad/s],
     * n < 2^16), so that no intermediate below can overflow whatever the caller passes. */
    const int64_t lim_x = n * (int64_t)0x4000000; /* n 2^26 */
    const int64_t sum_x = clamp64(blk->sum_x, lim_x);
    const int64_t sum_px = clamp64(blk->sum_px, n * lim_x);
    const int64_t sum_xc = clamp64(blk->sum_xc, lim_x * 32768);
    const int64_t sum_xs = clamp64(blk->sum_xs, lim_x * 32768);
    const uint64_t xx_max = (uint64_t)n << 46;
    const int64_t sum_xx = (int64_t)((blk->sum_xx > xx_max) ? xx_max : blk->sum_xx);
    const int64_t base_lim = (int64_t)0x400000000000000LL; /* 2^58 */
    const int64_t base0 = clamp64(blk->base0, base_lim);
    const int64_t base_step = clamp64(blk->base_step, base_lim / n);
    const uint64_t ndphi = (uint64_t)nu * blk->dphi;
    const uint32_t nu_1 = nu - 1u;
    const uint64_t spanphi = (uint64_t)nu_1 * blk->dphi;
    /* half-angle terms: sN, cN of n dphi / 2 and sh, ch of dphi / 2 (Q30) */
    int64_t sn_h;
    int64_t cn_h;
    int64_t s_h;
    int64_t c_h;
    rattle_est_sincos_q30((uint32_t)(ndphi >> 1), &sn_h, &cn_h);
    rattle_est_sincos_q30(blk->dphi >> 1, &s_h, &c_h);
    /* dphi <= 1/4 turn (rattle_est_check), so sh > 0 and ch >= cos(pi/4) */
    if ((s_h <= 0) || (c_h <= 0)) {
        return 0;
    }
    /* D1 = sin(n dphi/2) / sin(dphi/2);  D2 = sin(n dphi) / sin(dphi) = D1 cN / ch */
    const int64_t d1 = est_fit_div_round(sn_h * Q30_ONE, s_h);
    /* a block spans one period, so |D1| < ~2; anything larger is not a period block */
    if ((d1 > (4 * Q30_ONE)) || (d1 < (-4 * Q30_ONE))) {
        return 0;
    }
    const int64_t d2 = est_fit_div_round(d1 * cn_h, c_h);
    /* centre phase psi1 = phi_0 + (n-1) dphi / 2; the 2 phi sums are centred on 2 psi1 */
    int64_t s1;
    int64_t c1;
    rattle_est_sincos_q30(blk->phase0 + (uint32_t)(spanphi >> 1), &s1, &c1);
    const int64_t s2 = 2 * mul30(s1, c1);
    const int64_t c2 = mul30(c1, c1) - mul30(s1, s1);
    /* means over the block of cos, sin, cos 2phi, sin 2phi (Q30) */
    const int64_t mc = div_round_n(c1 * d1, nu, 30u);
    const int64_t ms = div_round_n(s1 * d1, nu, 30u);
    const int64_t mc2 = div_round_n(c2 * d2, nu, 30u);
    const int64_t ms2 = div_round_n(s2 * d2, nu, 30u);
    /* ramp u_k = (k - (n-1)/2) / n: sum_k u_k e^{i phi_k} / n = i e^{i psi1} S / n^2 with
     * S = sum_j j sin(j dphi) = -D1'(dphi) = (sN ch - n cN sh) / (2 sh^2)   (Q30) */
    const int64_t q = n * s_h;            /* n sin(dphi/2), ~pi for one period */
    const int64_t q28 = shr_round(q, 2u); /* Q28 so that its square fits */
    const int64_t q2 = shr_round(q28 * q28, 26u);
    if (q2 <= 0) {
        return 0;
    }
    const int64_t snum = shr_round((sn_h * c_h) - (q * cn_h), 31u);
    /* S / n^2; |S| <= sum |j| <= n^2 / 4: the clamp only bounds the rounding noise of a tiny q2 */
    const int64_t sn2 = clamp64(est_fit_div_round(snum * Q30_ONE, q2), Q30_ONE);
    const int64_t mu_c = -mul30(s1, sn2); /* mean of u cos */
    const int64_t mu_s = mul30(c1, sn2);  /* mean of u sin */
    /* mean of u^2 = (n^2 - 1) / (12 n^2), rounded: floor(floor(m / n) / n) / 12 = floor(m / 12 n^2)
     */
    const int64_t uu_m = (((n * n) - 1) * Q30_ONE) + (6 * n * n);
    const int64_t uu =
        (int64_t)rattle_est_udiv(rattle_est_udiv(rattle_est_udiv((uint64_t)uu_m, nu), nu), 12u);
    /* normal matrix after eliminating a0 and the ramp (Q30) */
    const int64_t a11 =
        shr_round(Q30_ONE + mc2, 1u) - mul30(mc, mc) - est_fit_div_round(mu_c * mu_c, uu);
    const int64_t a22 =
        shr_round(Q30_ONE - mc2, 1u) - mul30(ms, ms) - est_fit_div_round(mu_s * mu_s, uu);
    const int64_t a12 = shr_round(ms2, 1u) - mul30(mc, ms) - est_fit_div_round(mu_c * mu_s, uu);
    const int64_t det = mul30(a11, a22) - mul30(a12, a12);
    if (det < Q30_ONE / 64) {
        return 0;
    }
    /* right-hand side (Q20 rad/s): covariances of x with cos and sin after mean and ramp */
    const int64_t xm = div_round_n(sum_x, nu, 0u); /* Q16 */
    /* sum k x_k = n X - sum of running sums; sum u x / n = (2 sum k x - (n-1) X) / (2 n^2) */
    const int64_t skx = (n * sum_x) - sum_px;
    /* Q16, clamped to 2^26 */
    const int64_t xu = clamp64(div_round_nn((2 * skx) - ((n - 1) * sum_x), nu), (int64_t)0x4000000);
    const int64_t h1 = div_round_n(sum_xc, nu, 11u) - shr_round(mc * xm, 26u); /* cov(x,c) */
    const int64_t h2 = div_round_n(sum_xs, nu, 11u) - shr_round(ms * xm, 26u); /* cov(x,s) */
    const int64_t r1 = h1 - est_fit_div_round(mu_c * xu * 16, uu);
    const int64_t r2 = h2 - est_fit_div_round(mu_s * xu * 16, uu);
    const int64_t lim = (int64_t)0x40000000; /* 2^30: 1024 rad/s in Q20 */
    const int64_t ca =
        clamp64(est_fit_div_round((a22 * clamp64(r1, lim)) - (a12 * clamp64(r2, lim)), det), lim);
    const int64_t cb =
        clamp64(est_fit_div_round((a11 * clamp64(r2, lim)) - (a12 * clamp64(r1, lim)), det), lim);
    const int64_t ca2 = ca * ca;
    const int64_t cb2 = cb * cb;
    const uint64_t pow2 = (uint64_t)ca2 + (uint64_t)cb2; /* Q40 */
    const int64_t amp20 = (int64_t)rattle_isqrt64(pow2);
    const int64_t a0 = xm - shr_round((mc * ca) + (ms * cb), 34u); /* Q16 */
    /* ramp coefficient a1 (Q16, rad/s across the block) */
    const int64_t a1 =
        clamp64(est_fit_div_round(((xu * 16) - shr_round((mu_c * ca) + (mu_s * cb), 30u)) * Q30_ONE,
                                  uu * 16),
                (int64_t)0x10000000); /* 2^28 */
    /* baseline at the block centre (Q16.48 -> Q16) */
    const int64_t base_mid =
        shr_round(base0 + shr_round(base_step * (n - 1), 1u), RATTLE_EST_BASE_FRAC - 16u);
    /* |base_mid| < 2^27 and |a0| < 2^28 by the input bounds, amp20 < 2^31: both fit int32 */
    *mean = (rattle_q16_t)(base_mid + a0);
    *amp = (rattle_q16_t)shr_round(amp20, 4u);
    /* quality: order power p = (a^2 + b^2) / 2 over p + residual power of the fit (Q26);
     * residual = var(x) - (a cov(x,c) + b cov(x,s) + a1 cov(x,u)) */
    const int64_t var = div_round_n(sum_xx, nu, 0u) - shr_round(xm * xm, 6u);
    const int64_t fitted =
        shr_round((ca * clamp64(h1, lim)) + (cb * clamp64(h2, lim)) + (a1 * xu * 256), 14u);
    int64_t rss = 0;
    if (var > fitted) {
        rss = var - fitted;
    }
    const uint64_t pu = pow2 >> 15u;
    const int64_t p = (int64_t)pu;
    if ((p + rss) <= 0) {
        *quality = 0u;
    } else if (rss == 0) {
        *quality = UINT16_MAX;
    } else {
        const int64_t qv = (p * 65536) / (p + rss); /* < 65536 since rss > 0 */
        *quality = (uint16_t)qv;
    }
    return 1;
}
