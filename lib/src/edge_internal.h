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

/* Time of missing tooth j (1 .. steps - 1) of a gap of `steps` pitches that starts base counts
 * after the block's first edge and lasts dt counts, from the last block's phasor (hist_n >= 1):
 * equal steps of the model's mean-speed time, two Newton steps (docs/tooth-wheel.md). */
uint32_t rattle_edge_gap_time(const rattle_edge_t *e, uint32_t base, uint32_t dt, uint32_t j,
                              uint32_t steps);

#endif /* RATTLE_EDGE_INTERNAL_H */
