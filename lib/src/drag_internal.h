/* Internal helpers shared by lib/src/drag_*.c (not a public header). */
#ifndef RATTLE_DRAG_INTERNAL_H
#define RATTLE_DRAG_INTERNAL_H

#include "rattle/drag.h"

/* 2^(y / 2^24) for y in Q24 held in int64, as rattle_torque_t (UQ4.28). y <= -128 gives 0;
 * results >= 16 N m give UINT32_MAX and RATTLE_ERR_OVERFLOW. */
rattle_err_t rattle_drag_exp2_torque(int64_t y, rattle_torque_t *t);

/* round(num / den) for den > 0, ties away from zero. */
int64_t rattle_drag_div_round(int64_t num, int64_t den);

#endif
