/* Private to the estimator sources (lib/src/estimator_*.c) and its unit tests. */
#ifndef RATTLE_ESTIMATOR_INTERNAL_H
#define RATTLE_ESTIMATOR_INTERNAL_H

#include <stdint.h>

#include "rattle/estimator.h"

/* Demodulation table: RATTLE_EST_TABLE_BINS bins per turn (the top 12 phase bits), stored for
 * three quarters of a turn (RATTLE_EST_TABLE_LEN entries). Within a half turn the bin index is
 * the top RATTLE_EST_TABLE_QBITS bits of the in-half-turn angle, sin = table[bin] and
 * cos = table[bin + RATTLE_EST_TABLE_COS]; the second half turn follows by symmetry
 * (rattle_est_table_sin()). Measured against a quarter-wave table (4 KiB, sums rotated a quarter
 * turn per quadrant): 183 instead of 190 Thumb-2 instructions per 1-sample push, the quarter
 * turn rotation costing register moves in the loop. */
#define RATTLE_EST_TABLE_BITS  12u
#define RATTLE_EST_TABLE_BINS  ((uint32_t)1u << RATTLE_EST_TABLE_BITS)
#define RATTLE_EST_TABLE_QBITS (RATTLE_EST_TABLE_BITS - 1u)
#define RATTLE_EST_TABLE_COS   (RATTLE_EST_TABLE_BINS / 4u)
#define RATTLE_EST_TABLE_LEN   ((RATTLE_EST_TABLE_BINS / 2u) + RATTLE_EST_TABLE_COS)
#define RATTLE_EST_TABLE_SHIFT (32u - RATTLE_EST_TABLE_BITS)

/* Largest angle per sample (just below a quarter turn, so at least 4 samples per period),
 * rattle_est_dphi() saturates there. */
#define RATTLE_EST_DPHI_MAX 0x3FFFFFFFu

/* Baseline format: rad/s with 48 fractional bits (Q16.48 in int64). */
#define RATTLE_EST_BASE_FRAC 48u
/* k_phase format: angle per sample per rad/s with 13 fractional bits. */
#define RATTLE_EST_K_FRAC 13u

/* sin(2 pi (i + 0.5) / 4096) in Q1.15 (32767 = 1), i = 0 .. RATTLE_EST_TABLE_LEN - 1 (three
 * quarters of a turn). cos of in-half-turn bin i is rattle_est_sin_q15[i + RATTLE_EST_TABLE_COS].
 */
extern const int16_t rattle_est_sin_q15[RATTLE_EST_TABLE_LEN];

/* sin of full-turn bin b (0 .. RATTLE_EST_TABLE_BINS - 1, taken modulo a turn) at its centre,
 * Q1.15, from the quarter-wave table; cos(b) = rattle_est_table_sin(b + RATTLE_EST_TABLE_COS).
 * Equal to the hot path's demodulation values (which use quadrant rotation instead). */
static inline int32_t rattle_est_table_sin(uint32_t b)
{
    /* bit RATTLE_EST_TABLE_QBITS of b is the half turn, the bits below it the in-half-turn bin */
    const uint32_t half_turn = (uint32_t)1u << RATTLE_EST_TABLE_QBITS;
    const int32_t v = rattle_est_sin_q15[b & (half_turn - 1u)];
    return ((b & half_turn) != 0u) ? -v : v;
}

/* sin and cos of an angle (2^32 = one turn) in Q2.30; |error| <= 4e-9. Per-block use only;
 * both pointers are required. */
void rattle_est_sincos_q30(uint32_t angle, int64_t *s, int64_t *c);

/* One excitation period's sums, as accumulated by the hot path. */
typedef struct rattle_est_block {
    uint32_t n;        /* samples, >= 1 */
    uint32_t phase0;   /* angle of the first sample */
    uint32_t dphi;     /* angle per sample */
    int64_t sum_x;     /* Q16.16 */
    int64_t sum_xc;    /* Q16.16 * Q1.15 */
    int64_t sum_xs;    /* Q16.16 * Q1.15 */
    uint64_t sum_xx;   /* Q.26 */
    int64_t sum_px;    /* sum of the running sum_x after each sample, Q16.16 */
    int64_t base0;     /* baseline at the first sample, Q16.48 */
    int64_t base_step; /* baseline change per sample, Q16.48 */
} rattle_est_block_t;

/* Least-squares fit of one block: mean (rad/s Q16.16), amplitude (rad/s Q16.16, >= 0) and
 * quality (Q0.16). Returns 0 when the block is too short or ill-conditioned (outputs untouched). */
int rattle_est_fit_block(const rattle_est_block_t *blk, rattle_q16_t *mean, rattle_q16_t *amp,
                         uint16_t *quality);

/* floor(num / d) for d >= 1, exact. On a 32-bit machine with d <= 65535 (block lengths, the
 * averaging count) it runs as three 32-bit divisions (one instruction each on a Cortex-M4)
 * instead of the 64-bit division helper; otherwise it is the C division. Checked against the C
 * division on the target by the bit-exact tests (port/cortex-m). */
uint64_t rattle_est_udiv(uint64_t num, uint32_t d);

/* Shared by the hot path (estimator_track.c) and the per-period update (estimator_period.c). */
/* *c += d, saturating at UINT32_MAX. */
void rattle_est_count(uint32_t *c, uint32_t d);
/* Angle per sample at mean speed omega (rad/s Q16.16, within the configured speed range). */
uint32_t rattle_est_dphi(const rattle_est_t *e, rattle_q16_t omega);
/* Zero the current block's sums and sample count. */
void rattle_est_clear_block(rattle_est_t *e);
/* Zero the averaging window. */
void rattle_est_clear_window(rattle_est_t *e);
/* The phase wrapped: fit the closed block (e->sum_*, e->n), update the tracker, the next block's
 * phase increment and baseline, and the averaged output. Clears the block sums. */
void rattle_est_period_end(rattle_est_t *e);

#endif /* RATTLE_ESTIMATOR_INTERNAL_H */
