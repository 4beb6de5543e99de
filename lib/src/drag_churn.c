/* Churning torque (Eq. 2-3) as one power law in the log2 domain:
 *   T_ch = 0.68 rho S_m (h/d)^0.45 (V0/d^3)^0.1 g^0.6 w^0.59 r^1.98 nu^0.21
 * (0.5 * 1.36 = 0.68; Re^-0.21 Fr^-0.6 contribute w^-1.41 r^-1.02 nu^0.21 g^0.6). All exponents
 * are multiples of 0.01, so the sum is formed exactly in units of 0.01 * Q24 and divided by 100
 * once, with rounding. */
#include "drag_internal.h"

#include <stddef.h>

/* 100 * [log2(0.68) - log2(1e3) - log2(1e6) - 1.98 log2(1e6) + 0.1 log2(1e9)
 *        - 0.21 log2(1e6) + 0.6 log2(9.80665)] in Q24:
 * density in 1e-3 kg/m^3, area in mm^2, radius in um, V0/d^3 with V0 in mm^3 and d in um,
 * nu from mm^2/s to m^2/s, standard gravity. */
#define C100_Q24 ((int64_t)-115994131181)

rattle_err_t rattle_drag_prep_churn(const rattle_drag_params_t *p, rattle_drag_prep_t *prep)
{
    prep->churn_on = (p->depth != 0u) ? 1u : 0u;
    prep->churn100 = 0;
    if (p->depth == 0u) {
        return RATTLE_OK; /* no immersion, no churning */
    }
    const uint32_t in[5] = {p->density, p->area, p->radius, p->depth, p->volume};
    rattle_log2_t l[5] = {0, 0, 0, 0, 0};
    rattle_log2_t ld = 0;
    rattle_err_t err = rattle_log2_uq(p->diameter, 0u, &ld);
    for (unsigned i = 0u; (i < 5u) && (err == RATTLE_OK); i++) {
        err = rattle_log2_uq(in[i], 0u, &l[i]);
    }
    if (err != RATTLE_OK) {
        return err; /* a zero parameter: rejected by rattle_drag_check */
    }
    int64_t s = C100_Q24;
    s += 100 * ((int64_t)l[0] + (int64_t)l[1]);    /* rho S_m */
    s += 198 * (int64_t)l[2];                      /* r^1.98 */
    s += 45 * ((int64_t)l[3] - (int64_t)ld);       /* (h/d)^0.45 */
    s += 10 * ((int64_t)l[4] - (3 * (int64_t)ld)); /* (V0/d^3)^0.1 */
    prep->churn100 = s;
    return RATTLE_OK;
}

rattle_err_t rattle_drag_eval_churn(const rattle_drag_prep_t *prep, rattle_log2_t log2_nu,
                                    rattle_q16_t speed, rattle_log2_t lw, rattle_torque_t *t_ch)
{
    if ((speed == 0) || (prep->churn_on == 0u)) {
        *t_ch = 0u; /* T_ch ~ w^0.59 -> 0; no immersion, no churning */
        return RATTLE_OK;
    }
    int64_t s = prep->churn100 + (59 * (int64_t)lw) /* w^0.59 */ + (21 * (int64_t)log2_nu);
    return rattle_drag_exp2_torque(rattle_drag_div_round(s, 100), t_ch);
}

rattle_err_t rattle_drag_churn(const rattle_drag_params_t *p, rattle_log2_t log2_nu,
                               rattle_q16_t speed, rattle_torque_t *t_ch)
{
    rattle_log2_t lw;
    rattle_err_t err = rattle_drag_component_args(p, speed, t_ch, &lw);
    rattle_drag_prep_t prep;
    if (err == RATTLE_OK) {
        err = rattle_drag_prep_churn(p, &prep);
    }
    if (err != RATTLE_OK) {
        return err;
    }
    return rattle_drag_eval_churn(&prep, log2_nu, speed, lw, t_ch);
}
