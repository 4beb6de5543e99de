/* The kinematic model's impact-class boundary, generated on the host from the double solver by
 * tools/gen/gen_class_boundary.c (docs/physics.md). Internal to lib/src.
 *
 * At log2 beta = -9 + j / 4 (j = 0 .. 72, beta = 2 b Omega / V from 2^-9 to 512; clamped outside),
 * impacts are double-sided for sqrt(rho) below rattle_class_boundary[j] and single-sided above it
 * (rho = a_w / A); UQ0.16 (0 .. 1, LSB 1.5e-5). Linear interpolation in log2 beta between nodes. */
#ifndef RATTLE_IMPACT_CLASS_TABLE_H
#define RATTLE_IMPACT_CLASS_TABLE_H

#include <stdint.h>

#define RATTLE_CLASS_NB 73u

extern const uint16_t rattle_class_boundary[RATTLE_CLASS_NB];

#endif /* RATTLE_IMPACT_CLASS_TABLE_H */
