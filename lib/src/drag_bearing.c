/* Palmgren bearing torque (Eq. 1): T_bf = T_0 + T_1, evaluated in the log2 domain. */
#include "drag_internal.h"

#include <stddef.h>

/* log2 constants in Q24 (computed in double and rounded; docs/drag.md derives them).
 * With f0 in 1e-3, dm in um, speed w in rad/s and nu in mm^2/s, T_0 in N m:
 *   nu n >= 2000: log2 T_0 = K_HI + log2 f0 + (2/3) (log2 nu + log2 w) + 3 log2 dm
 *   nu n <  2000: log2 T_0 = K_LO + log2 f0 + 3 log2 dm
 *   K_HI = log2(1e-10) - 4 log2(1000) + (2/3) log2(60 / (2 pi))
 *   K_LO = log2(160e-10) - 4 log2(1000)
 * (1e-7 N mm = 1e-10 N m; f0 carries 1e-3, dm^3 carries 1e-9 to mm^3.) */
#define K_HI_Q24      ((int64_t)-1189708543)
#define K_LO_Q24      ((int64_t)-1103277945)
#define LOG2_2000_Q24 ((int64_t)183975332)   /* log2(2000) */
#define LOG2_RPM_Q24  ((int64_t)54616456)    /* log2(60 / (2 pi)): rad/s to rpm */
#define Y_ZERO_Q24    ((int64_t)-2147483648) /* -128 * 2^24: 2^y below the UQ4.28 LSB */
#define Y_OVER_Q24    ((int64_t)67108864)    /* 4 * 2^24: 2^y >= 16 N m */

int64_t rattle_drag_div_round(int64_t num, int64_t den)
{
    int64_t half = den / 2;
    return (num >= 0) ? ((num + half) / den) : -((-num + half) / den);
}

rattle_err_t rattle_drag_exp2_torque(int64_t y, rattle_torque_t *t)
{
    if (y <= Y_ZERO_Q24) {
        *t = 0;
        return RATTLE_OK;
    }
    if (y >= Y_OVER_Q24) {
        *t = UINT32_MAX;
        return RATTLE_ERR_OVERFLOW;
    }
    uint64_t v;
    rattle_err_t err = rattle_exp2_uq((rattle_log2_t)y, RATTLE_TORQUE_FRAC, &v);
    if ((err != RATTLE_OK) || (v > UINT32_MAX)) {
        *t = UINT32_MAX;
        return RATTLE_ERR_OVERFLOW;
    }
    *t = (rattle_torque_t)v;
    return RATTLE_OK;
}

rattle_err_t rattle_drag_prep_bearing(const rattle_drag_params_t *p, rattle_drag_prep_t *prep)
{
    rattle_log2_t lf0 = 0;
    rattle_log2_t ldm = 0;
    rattle_err_t err = rattle_log2_uq(p->f0, 0u, &lf0);
    if (err == RATTLE_OK) {
        err = rattle_log2_uq(p->dm, 0u, &ldm);
    }
    if (err != RATTLE_OK) {
        return err; /* f0 or dm == 0: rejected by rattle_drag_check */
    }
    int64_t base = (int64_t)lf0 + (3 * (int64_t)ldm);
    prep->bear_hi = K_HI_Q24 + base;
    prep->bear_lo = K_LO_Q24 + base;
    /* T_1 in 1e-6 N m (<= 1 N m by rattle_drag_check) to UQ4.28: t1 * 2^28 / 1e6. */
    prep->t1 =
        (rattle_torque_t)((((uint64_t)p->t1 * ((uint64_t)1 << RATTLE_TORQUE_FRAC)) + 500000u) /
                          1000000u);
    return RATTLE_OK;
}

rattle_err_t rattle_drag_eval_bearing(const rattle_drag_prep_t *prep, rattle_log2_t log2_nu,
                                      rattle_q16_t speed, rattle_log2_t lw, rattle_torque_t *t_bf)
{
    int64_t y = prep->bear_lo;
    if (speed > 0) {
        int64_t lnun = (int64_t)log2_nu + (int64_t)lw + LOG2_RPM_Q24; /* log2(nu n) */
        if (lnun >= LOG2_2000_Q24) {
            y = prep->bear_hi + rattle_drag_div_round(2 * ((int64_t)log2_nu + (int64_t)lw), 3);
        }
    }
    rattle_torque_t t0;
    rattle_err_t err = rattle_drag_exp2_torque(y, &t0);
    if (err != RATTLE_OK) {
        *t_bf = UINT32_MAX;
        return err;
    }
    uint64_t sum = (uint64_t)t0 + prep->t1;
    if (sum > UINT32_MAX) {
        *t_bf = UINT32_MAX;
        return RATTLE_ERR_OVERFLOW;
    }
    *t_bf = (rattle_torque_t)sum;
    return RATTLE_OK;
}

rattle_err_t rattle_drag_component_args(const rattle_drag_params_t *p, rattle_q16_t speed,
                                        rattle_torque_t *out, rattle_log2_t *lw)
{
    *lw = 0;
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    *out = 0;
    if (p == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (speed < 0) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (speed > RATTLE_DRAG_SPEED_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    return (speed > 0) ? rattle_log2_uq((uint64_t)speed, 16u, lw) : RATTLE_OK;
}

rattle_err_t rattle_drag_bearing(const rattle_drag_params_t *p, rattle_log2_t log2_nu,
                                 rattle_q16_t speed, rattle_torque_t *t_bf)
{
    rattle_log2_t lw;
    rattle_err_t err = rattle_drag_component_args(p, speed, t_bf, &lw);
    rattle_drag_prep_t prep;
    if (err == RATTLE_OK) {
        err = rattle_drag_prep_bearing(p, &prep);
    }
    if (err != RATTLE_OK) {
        return err;
    }
    return rattle_drag_eval_bearing(&prep, log2_nu, speed, lw, t_bf);
}
