/* Edge input, the reference gap's missing positions: the fill's kernel (at init) and the fill
 * of each block from its own present positions. docs/tooth-wheel.md (Method 5) derives it. */
#include "edge_internal.h"

#include "estimator_internal.h"

/* pi / 2 in Q2.30 */
#define HALF_PI_Q30 1686629713LL
/* 1 in Q2.30 and Q8.24 */
#define ONE_Q30 ((int64_t)1073741824)
#define ONE_Q24 ((int64_t)16777216)
/* 2^38, 2^40 */
#define W15_MAX ((int64_t)274877906944)
#define TWO40   ((int64_t)1099511627776)
/* Taylor terms of cos and sin on [0, pi / 2): x^14 / 14! and x^15 / 15! (< 1e-9) */
#define TAYLOR_TERMS 7

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
int32_t rattle_edge_cos_q30(uint32_t r, uint32_t n)
{
    /* quadrant and the angle in it: 2 pi r / n = quad pi / 2 + (pi / 2) rem / n */
    const uint32_t rr = r % n;
    const uint64_t s = 4u * (uint64_t)rr;
    const uint64_t quad = s / n;
    const uint64_t rem = s - (quad * n);
    const uint64_t xu = ((uint64_t)HALF_PI_Q30 * rem) / n;
    const int64_t x = (int64_t)xu;
    const int64_t x2 = rattle_asr64(x * x, 30u);
    int64_t c = ONE_Q30;
    int64_t sn = ONE_Q30;
    for (int64_t j = TAYLOR_TERMS; j >= 1; j--) {
        c = ONE_Q30 - (rattle_asr64(x2 * c, 30u) / (((2 * j) - 1) * (2 * j)));
        sn = ONE_Q30 - (rattle_asr64(x2 * sn, 30u) / ((2 * j) * ((2 * j) + 1)));
    }
    sn = rattle_asr64(x * sn, 30u);
    int64_t v;
    if (quad == 0u) {
        v = c;
    } else if (quad == 1u) {
        v = -sn;
    } else if (quad == 2u) {
        v = -c;
    } else {
        v = sn;
    }
    return (int32_t)v;
}

/* Block position of missing position i (0 .. 2 gap - 1): the gap before tooth 0 of the second
 * revolution, then the one before the next block's first edge. */
static uint32_t fill_pos(const rattle_edge_t *e, uint32_t i)
{
    const uint32_t g = e->gap;
    return (i < g) ? ((uint32_t)e->teeth - g + i) : ((uint32_t)e->block_len - g + (i - g));
}

/* Kernel k(p - q) of block positions p, q, Q2.30. */
static int64_t fill_kern(const rattle_edge_t *e, uint32_t p, uint32_t q)
{
    const uint32_t n = e->block_len;
    const uint32_t m = (p + n - q) % n;
    uint32_t idx = m;
    if (m > e->teeth) {
        idx = n - m;
    }
    return (int64_t)e->kern[idx];
}

void rattle_edge_fill_init(rattle_edge_t *e)
{
    const uint32_t n = e->block_len;
    for (uint32_t m = 0u; m <= e->teeth; m++) {
        int64_t acc = ONE_Q30;
        for (uint32_t i = 0u; i < e->fill_k; i++) {
            acc += 2 * (int64_t)rattle_edge_cos_q30((uint32_t)e->fill_q[i] * m, n);
        }
        /* |k| <= k(0) = (2 fill_k + 1) / n < 1 */
        e->kern[m] = (int32_t)(acc / (int64_t)n);
    }
    /* (I - K_gg)^-1 by Gauss-Jordan in Q8.24: I - K_gg is symmetric positive definite (its
     * smallest eigenvalue is above 0.1 for every valid configuration), no pivoting needed */
    const uint32_t ng = 2u * (uint32_t)e->gap;
    int32_t a[2u * RATTLE_EDGE_GAP_MAX][4u * RATTLE_EDGE_GAP_MAX];
    for (uint32_t i = 0u; i < (2u * RATTLE_EDGE_GAP_MAX); i++) {
        for (uint32_t j = 0u; j < (4u * RATTLE_EDGE_GAP_MAX); j++) {
            a[i][j] = 0;
        }
    }
    for (uint32_t i = 0u; i < ng; i++) {
        for (uint32_t j = 0u; j < ng; j++) {
            a[i][j] = (int32_t)-rattle_asr64(fill_kern(e, fill_pos(e, i), fill_pos(e, j)), 6u);
        }
        a[i][i] += (int32_t)ONE_Q24;
        a[i][ng + i] = (int32_t)ONE_Q24;
    }
    for (uint32_t c = 0u; c < ng; c++) {
        const int64_t piv = a[c][c];
        for (uint32_t j = 0u; j < (2u * ng); j++) {
            a[c][j] = (int32_t)(((int64_t)a[c][j] * ONE_Q24) / piv);
        }
        for (uint32_t i = 0u; i < ng; i++) {
            const int64_t f = (i == c) ? 0 : a[i][c];
            for (uint32_t j = 0u; j < (2u * ng); j++) {
                a[i][j] -= (int32_t)rattle_asr64(f * (int64_t)a[c][j], 24u);
            }
        }
    }
    for (uint32_t i = 0u; i < ng; i++) {
        for (uint32_t j = 0u; j < ng; j++) {
            e->fill_m[i][j] = (int32_t)a[i][ng + j];
        }
    }
}

/* Block phase of tau counts, 2^32 per block. */
static uint32_t fill_psi(const rattle_edge_fill_ctx_t *f, int64_t tau)
{
    return (uint32_t)(((uint64_t)((tau < 0) ? 0 : tau) * f->k1) >> RATTLE_EDGE_K_FRAC);
}

/* The model at tau counts from one set of table lookups: its fluctuation angle in mean-speed
 * counts (rattle_edge_fill_dev_of()), and in *du its d(mean-speed time) / dt, 1 + sum_q (a_q
 * cos q psi + b_q sin q psi) / m, Q1.15, at least 1/4 (1 without a model). */
static int64_t fill_model(const rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, int64_t tau,
                          int64_t *du)
{
    const uint32_t psi = fill_psi(f, tau);
    int64_t g = 0;
    int64_t w = 0;
    for (uint32_t i = 0u; i < e->fill_k; i++) {
        int32_t sn;
        int32_t cs;
        rattle_edge_sincos((psi * e->fill_q[i]) >> RATTLE_EST_TABLE_SHIFT, &sn, &cs);
        g += rattle_edge_fill_term(e, i, sn, cs);
        w += (((int64_t)e->harm[i].a * cs) - ((int64_t)e->harm[i].bn * sn)) * (int64_t)e->fill_q[i];
    }
    /* w / m in Q1.15: w is Q31, >> 16 (clamped to 2^23 rad/s: the product stays below 2^62)
     * times 2^40 / m, >> 40 */
    const int64_t w15 = rattle_edge_fill_clamp(rattle_asr64(w, 16u), W15_MAX);
    const int64_t d =
        32768 + rattle_edge_fill_clamp(rattle_asr64(w15 * f->inv_m, 40u), (int64_t)65536);
    *du = f->on ? ((d < 8192) ? 8192 : d) : 32768;
    return rattle_edge_fill_dev_of(f, g);
}

/* The model's fluctuation angle at tau counts. */
static int64_t fill_dev(const rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, int64_t tau)
{
    int64_t du;
    return fill_model(e, f, tau, &du);
}

void rattle_edge_fill_begin(const rattle_edge_t *e, uint32_t t_end, rattle_edge_fill_ctx_t *f)
{
    const uint32_t n = e->block_len;
    f->k1 = ((uint64_t)1u << (32u + RATTLE_EDGE_K_FRAC)) / t_end;
    f->t_blk = (int64_t)t_end;
    f->on = (e->hist_n > 0u);
    /* the model relative to the mean of the block it was fitted on (harm_m), at least 1 rad/s
     * (speed_min): 2^40 / m <= 2^24 */
    f->inv_m = TWO40 / ((e->harm_m > 65536) ? (int64_t)e->harm_m : 65536);
    for (uint32_t i = 0u; i < (2u * RATTLE_EDGE_GAP_MAX); i++) {
        f->raw[i] = 0;
    }
    f->u0 = fill_dev(e, f, 0);
    const int64_t du1 = ((int64_t)t_end + fill_dev(e, f, (int64_t)t_end)) - f->u0;
    /* a ramp of the mean: the parabola dd x (1 - x) of the block's time, dd from the last
     * block's length tp: t_end^2 (tp - t_end) / (tp (tp + t_end)) */
    int64_t dd = 0;
    if (f->on) {
        const int64_t tp = (int64_t)e->zt[0];
        const int64_t tc = (int64_t)t_end;
        const int64_t r = ((tp - tc) * ONE_Q30) / (tp + tc);
        dd = (rattle_asr64(tc * r, 30u) * tc) / tp;
    }
    /* the line and the parabola per position, Q16 counts: u0 + p slope + p (n - p) curve */
    f->slope = (du1 * 65536) / (int64_t)n;
    f->curve = (dd * 65536) / ((int64_t)n * (int64_t)n);
}

/* The line and the drift parabola at block position p, counts. */
static int64_t fill_line(const rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, uint32_t p)
{
    const int64_t x = (int64_t)p;
    const int64_t n = (int64_t)e->block_len;
    return f->u0 + rattle_asr64((x * f->slope) + (x * (n - x) * f->curve), 16u);
}

void rattle_edge_fill_pass(const rattle_edge_t *e, rattle_edge_fill_ctx_t *f, uint32_t p0)
{
    const int64_t x = (int64_t)p0;
    const int64_t n = (int64_t)e->block_len;
    const uint32_t g = e->gap;
    f->s_lp = (x * f->slope) + (x * (n - x) * f->curve);
    f->s_dp = f->slope + (((n - (2 * x)) - 1) * f->curve);
    f->curve2 = 2 * f->curve;
    /* pass 0: the first revolution's missing positions teeth - gap + i at kernel index
     * teeth - gap + i - j, the second one's at n - gap + i folded, gap - i + j; pass teeth the
     * other way round */
    f->raw_a = (p0 == 0u) ? &f->raw[0] : &f->raw[g];
    f->raw_b = (p0 == 0u) ? &f->raw[g] : &f->raw[0];
}

/* Row i of (I - K_gg)^-1 K_gp d, counts, rounded: the counts of raw (Q30) and its fraction (Q16)
 * apart, so that neither product leaves 64 bits and the fraction is not dropped (fill_m's
 * entries reach 4.7: a dropped fraction moved the fill by up to 4 counts against the double
 * twin). Out of line: its locals stay out of rattle_edge_fill_end()'s frame (the edge path's
 * stack bound). */
static RATTLE_NOINLINE int64_t fill_offset(const rattle_edge_t *e, const rattle_edge_fill_ctx_t *f,
                                           uint32_t i)
{
    const uint32_t ng = 2u * (uint32_t)e->gap;
    int64_t acc = 0;
    int64_t acc_f = 0;
    for (uint32_t j = 0u; j < ng; j++) {
        const int64_t r = f->raw[j];
        const int64_t ri = rattle_asr64(r, 30u);
        const int64_t rf = rattle_asr64(r - (ri * ONE_Q30), 14u);
        acc += (int64_t)e->fill_m[i][j] * ri;
        acc_f += (int64_t)e->fill_m[i][j] * rf;
    }
    return rattle_rshift_round(acc + rattle_rshift_round(acc_f, 16u), 24u);
}

void rattle_edge_fill_end(rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, uint32_t t_end)
{
    const uint32_t n = e->block_len;
    const uint32_t ng = 2u * (uint32_t)e->gap;
    for (uint32_t i = 0u; i < ng; i++) {
        const uint32_t gp = fill_pos(e, i);
        const int64_t target = fill_line(e, f, gp) + fill_offset(e, f, i);
        int64_t t = (int64_t)e->blk_t[gp];
        for (uint32_t it = 0u; it < 3u; it++) {
            int64_t du;
            const int64_t dev = fill_model(e, f, t, &du);
            /* du in [8192, 98304]: C's division, mostly in 32 bits */
            t -= rattle_edge_div_trunc(((t + dev) - target) * 32768, du);
        }
        /* strictly between the edges around it, in order (room left for the ones after it) */
        const int64_t lo = (int64_t)e->blk_t[gp - 1u];
        const uint32_t next = (i < e->gap) ? e->teeth : n;
        const uint32_t in_gap = i % e->gap;
        const int64_t after = ((int64_t)e->gap - 1) - (int64_t)in_gap;
        const int64_t hi = ((next < n) ? (int64_t)e->blk_t[next] : (int64_t)t_end) - after;
        if (t <= lo) {
            t = lo + 1;
        }
        if (t >= hi) {
            t = hi - 1;
        }
        e->blk_t[gp] = (uint32_t)t;
    }
}
