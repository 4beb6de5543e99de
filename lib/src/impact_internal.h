/* Internal to lib/src: the impact evaluation with a precomputed log of the backlash. */
#ifndef RATTLE_IMPACT_INTERNAL_H
#define RATTLE_IMPACT_INTERNAL_H

#include "rattle/advanced/impact.h"

/* rattle_impact_eval() with log2(4 b / m) and log2(omega_n / (rad/s)) in Q7.24 given
 * (rattle_gear_coef_t.log2_4b and .log2_omega_n, sealed in the calibration: the per-update path
 * takes no log of a per-pair constant), each INT32_MIN to take it from in->backlash_q64 or
 * in->omega_n. Same returns as rattle_impact_eval(). */
rattle_err_t rattle_impact_eval_b(const rattle_impact_in_t *in, uint8_t model,
                                  rattle_log2_t log2_4b, rattle_log2_t log2_omega_n,
                                  rattle_impact_t *out);

/* The kinematic class (RATTLE_IMPACT_SINGLE or _DOUBLE) at sqrt(rho) in Q31 (0 .. 2^31) and
 * log2 beta in Q7.24 (not INT32_MIN), from the tabulated boundary (impact_class_table.h): what
 * rattle_impact_rebound_lookup_log() gives in klass, without the rebound corrections (the paper
 * model reads only the class). */
uint8_t rattle_impact_class_log(uint32_t t31, rattle_log2_t lb);

/* rattle_impact_rebound_lookup_log() inside its domain (sqrt(rho) t31 in Q31, 0 .. 2^31; log2 beta
 * lb in Q7.24, not INT32_MIN), without the argument checks: the per-update path, whose inputs are
 * in the domain by construction. Writes every field of *out. */
void rattle_impact_rebound_at(uint32_t t31, rattle_log2_t lb, uint32_t zeta_q30,
                              rattle_log2_t log2_kappa, rattle_impact_rebound_t *out);

/* rattle_impact_window_of() for an evaluation known to be in its domain (the rebound model with
 * rattle = 1: log2_a and log2_omega_n finite), as a value: log2 W in Q7.24. */
rattle_log2_t rattle_impact_window_log(const rattle_impact_t *im, uint32_t zeta_q30);

#endif /* RATTLE_IMPACT_INTERNAL_H */
