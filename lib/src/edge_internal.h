/* Private to the edge input sources (lib/src/edge_*.c) and its unit tests. */
#ifndef RATTLE_EDGE_INTERNAL_H
#define RATTLE_EDGE_INTERNAL_H

#include <stdint.h>

#include "rattle/edge.h"

/* Counter increment, saturating at UINT32_MAX. */
static inline void rattle_edge_count(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        *c += 1u;
    }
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

/* Place the missing positions of the block that closes t_end counts after its first edge
 * (docs/tooth-wheel.md, Method 5): the present positions' deviations from the last block's
 * model (its mean-speed time), least squares over the block's own present positions in the
 * angle domain (kern, fill_m), the model solved for the times (three Newton steps). */
void rattle_edge_fill(rattle_edge_t *e, uint32_t t_end);

/* The gap fill's kernel and (I - K_gg)^-1 (kern, fill_m) from fill_q[] (gap configured). */
void rattle_edge_fill_init(rattle_edge_t *e);

/* Corrected time of block position p since the block's first edge, counts (>= 0). */
int64_t rattle_edge_time(const rattle_edge_t *e, uint32_t p);

/* cos(2 pi r / n) in Q2.30 (|error| < 1e-8; n >= 1). */
int32_t rattle_edge_cos_q30(uint32_t r, uint32_t n);

#endif /* RATTLE_EDGE_INTERNAL_H */
