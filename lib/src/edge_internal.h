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

/* sin and minus cos of full-turn bin b (taken modulo a turn), Q1.15: rattle_est_table_sin(b) and
 * -rattle_est_table_sin(b + RATTLE_EST_TABLE_COS), from one index and one sign (the table holds
 * three quarters of a turn, so the cosine of an in-half-turn bin is 1024 entries on). */
static inline RATTLE_ALWAYS_INLINE void rattle_edge_sin_ncos(uint32_t b, int32_t *sn, int32_t *ncs)
{
    const uint32_t half_turn = (uint32_t)1u << RATTLE_EST_TABLE_QBITS;
    const uint32_t i = b & (half_turn - 1u);
    const int32_t s = rattle_est_sin_q15[i];
    const int32_t c = rattle_est_sin_q15[i + RATTLE_EST_TABLE_COS];
    const bool neg = (b & half_turn) != 0u;
    *sn = neg ? -s : s;
    *ncs = neg ? c : -c;
}

/* sin and cos of full-turn bin b, Q1.15 (rattle_edge_sin_ncos()). */
static inline RATTLE_ALWAYS_INLINE void rattle_edge_sincos(uint32_t b, int32_t *sn, int32_t *cs)
{
    int32_t ncs;
    rattle_edge_sin_ncos(b, sn, &ncs);
    *cs = -ncs;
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
    uint32_t gp[2u * RATTLE_EDGE_GAP_MAX]; /* the missing block positions */
    uint64_t k1;                           /* 2^44 / block counts: 2^32 per block = t k1 >> 12 */
    int64_t inv_m;                         /* 2^40 / the last block's mean (Q15.16) */
    int64_t t_blk;                         /* block counts */
    int64_t u0;                            /* the model's mean-speed time at the block's start */
    int64_t slope;                         /* the line's counts per position, Q16 */
    int64_t curve;                         /* the drift parabola's coefficient, Q16 counts */
    bool on;                               /* a model exists (a block closed before) */
} rattle_edge_fill_ctx_t;

/* Start the fill of the block that closes t_end counts after its first edge. */
void rattle_edge_fill_begin(const rattle_edge_t *e, uint32_t t_end, rattle_edge_fill_ctx_t *f);

/* The model's term a_q sin(q psi) - b_q cos(q psi) of harmonic i (ha, hb: the last block's
 * phasors / q) from the table's sin and cos at q psi: the fill's share of
 * rattle_edge_block_end()'s table lookups. */
static inline int64_t rattle_edge_fill_term(const rattle_edge_t *e, uint32_t i, int64_t sn,
                                            int64_t cs)
{
    return ((int64_t)e->ha[i] * sn) - ((int64_t)e->hb[i] * cs);
}

/* Present position p at corrected time t counts with the model's sum g there. */
void rattle_edge_fill_add(const rattle_edge_t *e, rattle_edge_fill_ctx_t *f, uint32_t p, int64_t t,
                          int64_t g);

/* Place the missing positions (blk_t), strictly between the edges around each; the last
 * block's phasors ha, hb are still those of the model. */
void rattle_edge_fill_end(rattle_edge_t *e, const rattle_edge_fill_ctx_t *f, uint32_t t_end);

/* The gap fill's kernel and (I - K_gg)^-1 (kern, fill_m) from fill_q[] (gap configured). */
void rattle_edge_fill_init(rattle_edge_t *e);

/* num / den truncated toward zero, equal to C's num / den (den > 0), without the 64-bit division
 * where it is not needed (the learning's two per position): a 32-bit one where both fit in 32
 * bits; for den < 2^17 and |num| < 2^47 two 32-bit ones (|num| = a 2^15 + b: a / den, then
 * (a % den) 2^15 + b < 2^32); else the 64-bit one. */
int64_t rattle_edge_div_trunc(int64_t num, int64_t den);

/* Corrected time of block position p since the block's first edge, counts (>= 0). */
int64_t rattle_edge_time(const rattle_edge_t *e, uint32_t p);

/* cos(2 pi r / n) in Q2.30 (|error| < 1e-8; n >= 1). */
int32_t rattle_edge_cos_q30(uint32_t r, uint32_t n);

#endif /* RATTLE_EDGE_INTERNAL_H */
