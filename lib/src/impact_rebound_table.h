/* Tables of the rebound impact model, generated on the host from the double reference by
 * tools/gen/gen_rebound_table.c (docs/physics.md). Internal to lib/src.
 *
 * Grid: sqrt(rho) = r / 10 for r = 0 .. 9, then 0.95, 0.975 and sqrt(0.99) for r = 10 .. 12
 *       (rho = a_w / A; nodes dense at small rho, where the envelope's points lie, and towards the
 *       threshold, where the single/double-sided boundary crosses the cells);
 *       log2(beta) = -9 + b / 2, b = 0 .. 22 (beta = 2 b Omega / V from 2e-3 to 4);
 *       zeta = 0.01 + 0.019 z, z = 0 .. 10 (the documented zeta range 0.01 .. 0.2);
 *       log2(kappa) = 2 + k, k = 0 .. 8 (kappa = omega_n / Omega from 4 to 1024: the contact lasts
 *       pi / kappa rad of excitation phase).
 * Values: ratio = u_rebound / u_paper, u_paper = sqrt(2 (1 - rho) beta) the paper's impact speed
 *         in units of V (continuous across the single/double-sided boundary), UQ4.12 (2^-12 ..
 *         16, LSB 2.4e-4);
 *         press = F / A, the relative acceleration pressing the wheel into the flank at the
 *         dominant impact, Q1.14 (-2 .. 2); side = mean flank sign (+1 coast, -1 drive), Q1.6
 *         (int8, LSB 0.016).
 * Uncertain cells: one bit per cell of the grid (8 x 10 x 22 x 12 = 21120 cells, 1760 rows of
 * 16 bits = 3520 B), 1 when any of the cell's 16 corner nodes holds an irregular orbit
 * (period-to-period spread cv of the dominant impact speed > 0.10: bifurcations, chaotic or
 * multi-periodic orbits, which the interpolation cannot follow; docs/physics.md). The OR is
 * precomputed so that a lookup reads one bit: cell (k, z, b, r) (lower corner node indices) is
 * bit r of rattle_rebound_uncertain[k][z][b] (bits 12 .. 15 are 0).
 * Window coefficients c0 .. c4 of W^2 (rattle/advanced/impact.h) at zeta = 0.01 + 0.005 k, k = 0 ..
 * 38, Q3.28 (-8 .. 8, LSB 3.7e-9). */
#ifndef RATTLE_IMPACT_REBOUND_TABLE_H
#define RATTLE_IMPACT_REBOUND_TABLE_H

#include <stdint.h>

#define RATTLE_REBOUND_NR 13u
#define RATTLE_REBOUND_NB 23u
#define RATTLE_REBOUND_NZ 11u
#define RATTLE_REBOUND_NK 9u
#define RATTLE_REBOUND_NW 39u

extern const uint16_t rattle_rebound_ratio[RATTLE_REBOUND_NK][RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB]
                                          [RATTLE_REBOUND_NR];
extern const int16_t rattle_rebound_press[RATTLE_REBOUND_NK][RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB]
                                         [RATTLE_REBOUND_NR];
extern const int8_t rattle_rebound_side[RATTLE_REBOUND_NK][RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB]
                                       [RATTLE_REBOUND_NR];
extern const uint16_t rattle_rebound_uncertain[RATTLE_REBOUND_NK - 1u][RATTLE_REBOUND_NZ - 1u]
                                              [RATTLE_REBOUND_NB - 1u];
extern const int32_t rattle_rebound_window[RATTLE_REBOUND_NW][5];

#endif /* RATTLE_IMPACT_REBOUND_TABLE_H */
