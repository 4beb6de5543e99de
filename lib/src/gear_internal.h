/* Internal to the gear modules: ranges and UQ4.60 helpers. Not public. */
#ifndef RATTLE_GEAR_INTERNAL_H
#define RATTLE_GEAR_INTERNAL_H

#include <stdint.h>

#include "rattle/advanced/gear.h"

/* UQ4.60 zeta from 1e-6 units. */
uint64_t rattle_gear_zeta60(uint32_t zeta_u);
/* g(zeta) factors for zeta in UQ4.60 (0.01 .. 0.2), UQ4.60. */
uint64_t rattle_gear_g_approx60(uint64_t zeta60);
uint64_t rattle_gear_g_exact60(uint64_t zeta60);
/* sqrt of a UQ4.60 value, UQ4.60 (floor). */
uint64_t rattle_gear_sqrt60(uint64_t x);

#endif /* RATTLE_GEAR_INTERNAL_H */
