/* The rebound table's "uncertain" bit of the cell that holds a point, by the double reference's
 * cell selection (rattle_ref_rebound_cell) and the committed bits (impact_rebound_table.h): what
 * the fixed-point lookup must return (shared by the physics unit tests and the accuracy test). */
#ifndef REBOUND_CELL_H
#define REBOUND_CELL_H

#include <math.h>

#include "impact_rebound_table.h"
#include "rattle_ref/ref_rebound.h"

/* The bit at (rho, beta, zeta, kappa); *edge = the point's smallest distance to a face of its
 * cell along an axis whose position is inside the grid, in units of the cell (near 0 the fixed-
 * point selection may round into the neighbour; an axis clamped at an end is not near a face). */
static inline int rebound_cell_bit(double rho, double beta, double zeta, double kappa, double *edge)
{
    int cell[4];
    double frac[4];
    rattle_ref_rebound_cell(rho, beta, zeta, kappa, cell, frac);
    double e = 1.0;
    for (int d = 0; d < 4; d++) {
        if (frac[d] > 0.0 && frac[d] < 1.0) {
            e = fmin(e, fmin(frac[d], 1.0 - frac[d]));
        } else if (frac[d] == 0.0 && cell[d] > 0) {
            e = 0.0; /* exactly on an inner node */
        }
    }
    if (edge != NULL) {
        *edge = e;
    }
    return (rattle_rebound_uncertain[cell[0]][cell[1]][cell[2]] >> cell[3]) & 1;
}

#endif /* REBOUND_CELL_H */
