/* Private to the edge input sources (lib/src/edge_*.c) and its unit tests. */
#ifndef RATTLE_EDGE_INTERNAL_H
#define RATTLE_EDGE_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "estimator_internal.h"
#include "inline_hint.h"
#include "rattle/edge.h"

/* Counter increment, saturating at UINT32_MAX. */
static inline void rattle_edge_count(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        *c += 1u;
    }
}

/* sin and cos of full-turn bin b (taken modulo a turn), Q1.15: rattle_est_table_sin(b) and
 * rattle_est_table_sin(b + RATTLE_EST_TABLE_COS), two lookups without a sign (the table holds a
 * turn and a quarter). */
static inline RATTLE_ALWAYS_INLINE void rattle_edge_sincos(uint32_t b, int32_t *sn, int32_t *cs)
{
    const uint32_t i = b & (RATTLE_EST_TABLE_BINS - 1u);
    *sn = rattle_est_sin_q15[i];
    *cs = rattle_est_sin_q15[i + RATTLE_EST_TABLE_COS];
}

/* Phase scale: angle (2^32 per excitation period) = counts * k >> RATTLE_EDGE_K_FRAC with
 * k = (periods << (32 + RATTLE_EDGE_K_FRAC)) / block counts. */
#define RATTLE_EDGE_K_FRAC 12u

/* Drop every block, window and output and wait for the next sync (after a fault or a reset);
 * keeps the timestamps' history (prev_ts, prev_dt), the counters and, with a gap configured,
 * the learned corrections. */
void rattle_edge_restart(rattle_edge_t *e);

/* Close the block whose last position time (the next block's first edge) is t_end counts after
 * its first edge: phasor, mean, history, learning, windows, output. */
void rattle_edge_block_end(rattle_edge_t *e, uint32_t t_end);

/* The reference gap's fill of one block (docs/tooth-wheel.md, Method 5): the present positions'
 * deviations from the last block's model (its mean-speed time), least squares over the block's
 * own present positions in the angle domain (kern, fill_m), the model solved for the times of
 * the missing ones (three Newton steps). rattle_edge_block_end() runs it over its pass of the
 * present positions: _begin(), _add() per present position, _end() places the missing ones. */
typedef struct rattle_edge_fill_ctx {
    int64_t raw[2u * RATTLE_EDGE_GAP_MAX]; /* K_gp d, counts Q2.30 */
    uint64_t k1;                           /* 2^44 / block counts: 2^32 per block = t k1 >> 12 */
    int64_t inv_m;                         /* 2^40 / the last block's mean (Q15.16) */
    int64_t t_blk;                         /* block counts */
    int64_t u0;                            /* the model's mean-speed time at the block's start */
    int64_t slope;                         /* the line's counts per position, Q16 */
    int64_t curve;                         /* the drift parabola's coefficient, Q16 counts */
    /* the pass (rattle_edge_fill_pass()): at its next position p, s_lp = p slope + p (n - p)
     * curve and s_dp = its step to p + 1 (Q16 counts; s_dp moves by -2 curve a position); the
     * kernel weights of pass position j are kern[teeth - gap - j + i] into raw_a[i] and
     * kern[gap + j - i] into raw_b[i] (i < gap: the missing positions of one revolution, then of
     * the other) */
    int64_t s_lp;
    int64_t s_dp;
    int64_t curve2; /* 2 curve */
    int64_t *raw_a;
    int64_t *raw_b;
    bool on; /* a model exists (a block closed before) */
} rattle_edge_fill_ctx_t;

/* Start the fill of the block that closes t_end counts after its first edge. */
void rattle_edge_fill_begin(const rattle_edge_t *e, uint32_t t_end, rattle_edge_fill_ctx_t *f);

/* The model's term a_q sin(q psi) - b_q cos(q psi) of harmonic i (a, bn: the last block's
 * phasors / q, b negated) from the table's sin and cos at q psi. */
static inline int64_t rattle_edge_fill_term(const rattle_edge_t *e, uint32_t i, int64_t sn,
                                            int64_t cs)
{
    return ((int64_t)e->harm[i].a * sn) + ((int64_t)e->harm[i].bn * cs);
}

/* round(2^16 / (2 pi)) */
#define RATTLE_EDGE_INV_TWO_PI_Q16 10430
/* Largest deviation of a present position taken into the fill, counts (2^30) */
#define RATTLE_EDGE_FILL_DEV_MAX ((int64_t)1073741824)
/* the model's Q8.23 clamp (+-2): 2^24 */
#define RATTLE_EDGE_FILL_R23_MAX ((int64_t)16777216)

/* v clamped to [-lim, lim] (lim >= 0). */
static inline int64_t rattle_edge_fill_clamp(int64_t v, int64_t lim)
{
    if (v > lim) {
        return lim;
    }
    return (v < -lim) ? -lim : v;
}

/* The model's fluctuation angle in mean-speed counts from its sum g (rattle_edge_fill_term()):
 * t_blk sum_q (a_q sin q psi - b_q cos q psi) / (2 pi q m); 0 without a model. */
static inline RATTLE_ALWAYS_INLINE int64_t rattle_edge_fill_dev_of(const rattle_edge_fill_ctx_t *f,
                                                                   int64_t g)
{
    if (!f->on) {
        return 0;
    }
    /* g / m in Q8.23 (clamped to +-2): g is Q31 rad/s, g / 2^16 times 2^40 / m, >> 16. 512 <=
     * inv_m <= 2^24 (m <= INT32_MAX): a g / 2^16 outside 32 bits is clamped whatever m, one
     * inside takes a 32 x 32-bit product; r23 (25 bits) times the block's counts (< 2^31) too */
    const int64_t g16 = rattle_asr64(g, 16u);
    int32_t r23 =
        (g16 < 0) ? -(int32_t)RATTLE_EDGE_FILL_R23_MAX : (int32_t)RATTLE_EDGE_FILL_R23_MAX;
    if ((g16 >= (int64_t)INT32_MIN) && (g16 <= (int64_t)INT32_MAX)) {
        const int64_t gm = (int64_t)(int32_t)g16 * (int64_t)(int32_t)f->inv_m;
        r23 = (int32_t)rattle_edge_fill_clamp(rattle_asr64(gm, 16u), RATTLE_EDGE_FILL_R23_MAX);
    }
    const int64_t num = rattle_asr64((int64_t)r23 * (int64_t)(int32_t)f->t_blk, 7u);
    /* rounded (a tie rounds up; no call: this is the deepest frame of the edge path) */
    return rattle_asr64((num * RATTLE_EDGE_INV_TWO_PI_Q16) + (int64_t)2147483648, 32u);
}

/* Start the fill's pass over the present positions p0 .. p0 + teeth - gap - 1 (p0 = 0 or teeth,
 * in this order of positions). */
void rattle_edge_fill_pass(const rattle_edge_t *e, rattle_edge_fill_ctx_t *f, uint32_t p0);

/* Place the missing positions (blk_t), strictly between the edges around each; the last
 * block's phasors (harm[].a, .bn) are still those of the model. */
void rattle_edge_fill_end(rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, uint32_t t_end);

/* The gap fill's kernel and (I - K_gg)^-1 (kern, fill_m) from fill_q[] (gap configured). */
void rattle_edge_fill_init(rattle_edge_t *e);

/* num / den truncated toward zero, equal to C's num / den (den > 0), without the 64-bit division
 * where it is not needed (the learning's per position, the gap fill's Newton steps): a 32-bit
 * one where both fit in 32 bits; for den < 2^17 and |num| < 2^47 two 32-bit ones (|num| =
 * a 2^15 + b: a / den, then (a % den) 2^15 + b < 2^32); else the 64-bit one. */
int64_t rattle_edge_div_trunc(int64_t num, int64_t den);

/* A value q + r / den with 0 <= r < den (den > 0): exact sums without a division. */
typedef struct rattle_edge_qr {
    int64_t q;
    int32_t r;
} rattle_edge_qr_t;

/* *a += b (both normalized for den <= 2^30): exact, normalized (one carry). */
static inline RATTLE_ALWAYS_INLINE void rattle_edge_qr_add(rattle_edge_qr_t *a, rattle_edge_qr_t b,
                                                           int32_t den)
{
    a->q += b.q;
    a->r += b.r;
    if (a->r >= den) {
        a->q += 1;
        a->r -= den;
    }
}

/* The pitch learning's parabola through a block's tooth-0 edges (0, t_n, t_end counts at
 * positions 0, N, 2 N), q(x) = num(x) / (2 N^2) with num(x) = 2 t_n x (2N - x) + t_end x (x - N),
 * in Q15 counts as floor(num(x) 2^15 / (2 N^2)) at x = k and x = k + N, stepped from tooth to
 * tooth without a division (edge_learn_block()): p = num(k) 2^15 / den, dp its step to k + 1 (dp
 * moves by ddp, num's second difference 2 t_end - 4 t_n), o = (num(k + N) - num(k)) 2^15 / den,
 * moving by dop = 2 N (t_end - 2 t_n) 2^15 / den, each as a quotient and remainder of den = 2 N^2
 * (< 2^17). Equal to the division of num(x) 2^15 by den, floored, for 0 <= t_n, t_end < 2^31 and
 * N <= 200: |num 2^15| < 2^63 (test_edge_guards, test_learn_parabola). */
typedef struct rattle_edge_parab {
    rattle_edge_qr_t p;
    rattle_edge_qr_t dp;
    rattle_edge_qr_t ddp;
    rattle_edge_qr_t o;
    rattle_edge_qr_t dop;
    int32_t den;
} rattle_edge_parab_t;

/* The parabola at position 0 (p = 0) of a block of `teeth` teeth. */
void rattle_edge_parab_init(rattle_edge_parab_t *s, int64_t t_n, int64_t t_end, uint32_t teeth);

/* Step to the next tooth k (from k - 1): the parabola at k into *p1 and at k + N into *p2, Q15
 * counts, floored. */
static inline RATTLE_ALWAYS_INLINE void rattle_edge_parab_step(rattle_edge_parab_t *s, int64_t *p1,
                                                               int64_t *p2)
{
    rattle_edge_qr_add(&s->p, s->dp, s->den);
    rattle_edge_qr_add(&s->dp, s->ddp, s->den);
    rattle_edge_qr_add(&s->o, s->dop, s->den);
    rattle_edge_qr_t p = s->p;
    rattle_edge_qr_add(&p, s->o, s->den);
    *p1 = s->p.q;
    *p2 = p.q;
}

/* cos(2 pi r / n) in Q2.30 (|error| < 1e-8; n >= 1). */
int32_t rattle_edge_cos_q30(uint32_t r, uint32_t n);

#endif /* RATTLE_EDGE_INTERNAL_H */
