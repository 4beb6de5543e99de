/* Tables of the rebound impact model, generated on the host from the double reference by
 * tools/gen/gen_rebound_table.c (docs/physics.md). Internal to lib/src.
 *
 * Grid: rho = r / 16 for r = 0 .. 15 and 0.99 for r = 16 (rho = a_w / A);
 *       log2(beta) = -10 + b / 2, b = 0 .. 28 (beta = 2 b Omega / V from 9.8e-4 to 16);
 *       zeta = 0.01 + 0.019 z, z = 0 .. 10 (the documented zeta range 0.01 .. 0.2).
 * Values: ratio = u_rebound / u_kinematic, UQ2.14 (0 .. 4, LSB 6.1e-5);
 *         press = F / A, the relative acceleration pressing the wheel into the flank at the
 *         dominant impact, Q1.14 (-2 .. 2); side = mean flank sign (+1 coast, -1 drive), Q1.14.
 * Window coefficients c0 .. c4 of W^2 (rattle/impact.h) at zeta = 0.01 + 0.005 k, k = 0 .. 38,
 * Q3.28 (-8 .. 8, LSB 3.7e-9). */
#ifndef RATTLE_IMPACT_REBOUND_TABLE_H
#define RATTLE_IMPACT_REBOUND_TABLE_H

#include <stdint.h>

#define RATTLE_REBOUND_NR 17u
#define RATTLE_REBOUND_NB 29u
#define RATTLE_REBOUND_NZ 11u
#define RATTLE_REBOUND_NW 39u

extern const uint16_t rattle_rebound_ratio[RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB][RATTLE_REBOUND_NR];
extern const int16_t rattle_rebound_press[RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB][RATTLE_REBOUND_NR];
extern const int16_t rattle_rebound_side[RATTLE_REBOUND_NZ][RATTLE_REBOUND_NB][RATTLE_REBOUND_NR];
extern const int32_t rattle_rebound_window[RATTLE_REBOUND_NW][5];

#endif /* RATTLE_IMPACT_REBOUND_TABLE_H */
