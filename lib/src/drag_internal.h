/* Internal helpers shared by lib/src/drag_*.c and oil_viscosity.c (not a public header). */
#ifndef RATTLE_DRAG_INTERNAL_H
#define RATTLE_DRAG_INTERNAL_H

#include "rattle/advanced/drag.h"

/* 2^(y / 2^24) for y in Q24 held in int64, as rattle_torque_t (UQ4.28). y <= -128 gives 0;
 * results >= 16 N m give UINT32_MAX and RATTLE_ERR_OVERFLOW. */
rattle_err_t rattle_drag_exp2_torque(int64_t y, rattle_torque_t *t);

/* round(num / den) for den > 0, ties away from zero. */
int64_t rattle_drag_div_round(int64_t num, int64_t den);

/* Argument checks shared by the component entry points: out != NULL (then *out = 0), p != NULL,
 * speed 0 .. RATTLE_DRAG_SPEED_MAX; on success *lw = log2(speed) Q7.24 (0 for speed 0). */
rattle_err_t rattle_drag_component_args(const rattle_drag_params_t *p, rattle_q16_t speed,
                                        rattle_torque_t *out, rattle_log2_t *lw);

/* Parameter-only parts of the prepared drag (parameters already checked). */
rattle_err_t rattle_drag_prep_bearing(const rattle_drag_params_t *p, rattle_drag_prep_t *prep);
rattle_err_t rattle_drag_prep_churn(const rattle_drag_params_t *p, rattle_drag_prep_t *prep);
/* Walther line of a checked oil: y40 = log2 log2 Z(40 degC) in Q24, slope in Q32 per Q24 unit of
 * log2 T_K. */
rattle_err_t rattle_drag_walther_line(const rattle_oil_params_t *oil, int32_t *y40,
                                      int64_t *slope_q32);
/* log2 nu (Q7.24) on that line at temp_c (checked against the envelope). */
rattle_err_t rattle_drag_walther_eval(int32_t y40, int64_t slope_q32, rattle_q16_t temp_c,
                                      rattle_log2_t *log2_nu);
/* Speed-dependent parts (speed already checked, 0 .. RATTLE_DRAG_SPEED_MAX; lw = log2 speed,
 * unused when speed == 0). */
rattle_err_t rattle_drag_eval_bearing(const rattle_drag_prep_t *prep, rattle_log2_t log2_nu,
                                      rattle_q16_t speed, rattle_log2_t lw, rattle_torque_t *t_bf);
rattle_err_t rattle_drag_eval_churn(const rattle_drag_prep_t *prep, rattle_log2_t log2_nu,
                                    rattle_q16_t speed, rattle_log2_t lw, rattle_torque_t *t_ch);

#endif
