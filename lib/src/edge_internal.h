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

#endif /* RATTLE_EDGE_INTERNAL_H */
