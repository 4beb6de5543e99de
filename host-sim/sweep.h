/* The Fig. 9 sweep cases and their Eq. 19 coefficient (used by sweep.c and tests/sim). */
#ifndef RATTLE_SIM_SWEEP_H
#define RATTLE_SIM_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "pair.h"
#include "plant_setup.h"

/* Case idx (0..4) of param (0 backlash, 1 stiffness, 2 inertia, 3 damping) from base:
 * factors 1/3 .. 5/3 (zeta: 0.02 .. 0.10, factor = zeta / base zeta); value in SI. */
void sim_sweep_case(const sim_pair_cfg_t *base, int param, unsigned idx, sim_pair_cfg_t *out,
                    double *factor, double *value);

/* Eq. 19 with k_d = 1: omega_n g(zeta) sqrt(2 b), m^0.5/s... (only ratios are used). */
double sim_eq19_coeff(const sim_pair_cfg_t *c);

/* Run the 20 cases of pair 0 of pl and write out/fig9.csv and out/fig9_detail.csv; a table goes
 * to report (may be NULL). Returns 0, or 1 with a message in err. */
int sim_sweep_write(const sim_plant_t *pl, const char *out, FILE *report, char *err, size_t errlen);

#endif /* RATTLE_SIM_SWEEP_H */
