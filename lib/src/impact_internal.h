/* Internal to lib/src: the impact evaluation with a precomputed log of the backlash. */
#ifndef RATTLE_IMPACT_INTERNAL_H
#define RATTLE_IMPACT_INTERNAL_H

#include "rattle/advanced/impact.h"

/* rattle_impact_eval() with log2(4 b / m) in Q7.24 given (rattle_gear_coef_t.log2_4b, sealed in
 * the calibration: the per-update path takes no log of a per-pair constant), or INT32_MIN to
 * take it from in->backlash_q64. Same returns as rattle_impact_eval(). */
rattle_err_t rattle_impact_eval_b(const rattle_impact_in_t *in, uint8_t model,
                                  rattle_log2_t log2_4b, rattle_impact_t *out);

#endif /* RATTLE_IMPACT_INTERNAL_H */
