/* Total drag torque on a wheel gear: preparation of the parameter-only terms, evaluation, and
 * the caller-owned re-evaluation cache. */
#include "drag_internal.h"

#include <stdbool.h>
#include <stddef.h>

static void drag_zero(rattle_drag_out_t *out)
{
    out->total = 0u;
    out->bearing = 0u;
    out->churn = 0u;
}

rattle_err_t rattle_drag_prepare(const rattle_drag_params_t *p, const rattle_oil_params_t *oil,
                                 rattle_drag_prep_t *prep, rattle_diag_t *diag)
{
    if (prep == NULL) {
        return RATTLE_ERR_NULL;
    }
    prep->bear_hi = 0;
    prep->bear_lo = 0;
    prep->churn100 = 0;
    prep->slope_q32 = 0;
    prep->y40 = 0;
    prep->t1 = 0u;
    prep->t_const = 0u;
    prep->mode = 0xFFu; /* not usable until fully prepared */
    prep->churn_on = 0u;
    rattle_err_t err = rattle_drag_check(p, diag);
    if (err != RATTLE_OK) {
        return err;
    }
    if (p->mode == (uint8_t)RATTLE_DRAG_CONSTANT) {
        /* 1e-6 N m to UQ4.28; t_const <= 5e6: the product fits 64 bits, the result 32. */
        prep->t_const =
            (rattle_torque_t)((((uint64_t)p->t_const * ((uint64_t)1 << RATTLE_TORQUE_FRAC)) +
                               500000u) /
                              1000000u);
        prep->mode = (uint8_t)RATTLE_DRAG_CONSTANT;
        return RATTLE_OK;
    }
    err = rattle_oil_check(oil, diag);
    if (err == RATTLE_OK) {
        err = rattle_drag_walther_line(oil, &prep->y40, &prep->slope_q32);
    }
    if (err == RATTLE_OK) {
        err = rattle_drag_prep_bearing(p, prep);
    }
    if (err == RATTLE_OK) {
        err = rattle_drag_prep_churn(p, prep);
    }
    if (err != RATTLE_OK) {
        return err;
    }
    prep->mode = (uint8_t)RATTLE_DRAG_MODEL;
    return RATTLE_OK;
}

rattle_err_t rattle_drag_torque_prep(const rattle_drag_prep_t *prep, rattle_q16_t speed,
                                     rattle_q16_t temp_c, rattle_drag_out_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    drag_zero(out);
    if (prep == NULL) {
        return RATTLE_ERR_NULL;
    }
    if ((prep->mode != (uint8_t)RATTLE_DRAG_CONSTANT) &&
        (prep->mode != (uint8_t)RATTLE_DRAG_MODEL)) {
        return RATTLE_ERR_STATE;
    }
    if (speed < 0) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (speed > RATTLE_DRAG_SPEED_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    if (prep->mode == (uint8_t)RATTLE_DRAG_CONSTANT) {
        out->total = prep->t_const;
        return RATTLE_OK;
    }
    rattle_log2_t lnu;
    rattle_err_t err = rattle_drag_walther_eval(prep->y40, prep->slope_q32, temp_c, &lnu);
    rattle_log2_t lw = 0;
    if ((err == RATTLE_OK) && (speed > 0)) {
        err = rattle_log2_uq((uint64_t)speed, 16u, &lw);
    }
    if (err != RATTLE_OK) {
        return err;
    }
    rattle_torque_t tb;
    rattle_torque_t tc;
    rattle_err_t eb = rattle_drag_eval_bearing(prep, lnu, speed, lw, &tb);
    rattle_err_t ec = rattle_drag_eval_churn(prep, lnu, speed, lw, &tc);
    out->bearing = tb;
    out->churn = tc;
    uint64_t sum = (uint64_t)tb + tc;
    out->total = (sum > UINT32_MAX) ? UINT32_MAX : (rattle_torque_t)sum;
    if (eb != RATTLE_OK) {
        return eb;
    }
    if (ec != RATTLE_OK) {
        return ec;
    }
    return (sum > UINT32_MAX) ? RATTLE_ERR_OVERFLOW : RATTLE_OK;
}

rattle_err_t rattle_drag_torque(const rattle_drag_params_t *p, const rattle_oil_params_t *oil,
                                rattle_q16_t speed, rattle_q16_t temp_c, rattle_drag_out_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    drag_zero(out);
    rattle_drag_prep_t prep;
    rattle_err_t err = rattle_drag_prepare(p, oil, &prep, NULL);
    if (err != RATTLE_OK) {
        return err;
    }
    return rattle_drag_torque_prep(&prep, speed, temp_c, out);
}

rattle_err_t rattle_drag_cache_init(rattle_drag_cache_t *cache, rattle_q16_t speed_step,
                                    rattle_q16_t temp_step)
{
    if (cache == NULL) {
        return RATTLE_ERR_NULL;
    }
    if ((speed_step < 0) || (temp_step < 0)) {
        return RATTLE_ERR_BELOW_MIN;
    }
    cache->speed_step = speed_step;
    cache->temp_step = temp_step;
    cache->speed_at = 0;
    cache->temp_at = 0;
    drag_zero(&cache->out);
    cache->evaluations = 0u;
    cache->valid = 0u;
    cache->prepared = 0u;
    cache->prep.mode = 0xFFu;
    return RATTLE_OK;
}

/* |a - b| <= step without overflow (a, b any int32, step >= 0). */
static bool within(rattle_q16_t a, rattle_q16_t b, rattle_q16_t step)
{
    int64_t d = (int64_t)a - (int64_t)b;
    if (d < 0) {
        d = -d;
    }
    return d <= (int64_t)step;
}

rattle_err_t rattle_drag_torque_cached(const rattle_drag_params_t *p,
                                       const rattle_oil_params_t *oil, rattle_drag_cache_t *cache,
                                       rattle_q16_t speed, rattle_q16_t temp_c,
                                       rattle_drag_out_t *out)
{
    if ((cache == NULL) || (out == NULL)) {
        if (out != NULL) {
            drag_zero(out);
        }
        return RATTLE_ERR_NULL;
    }
    if ((cache->valid != 0u) && within(speed, cache->speed_at, cache->speed_step) &&
        within(temp_c, cache->temp_at, cache->temp_step)) {
        *out = cache->out;
        return RATTLE_OK;
    }
    rattle_err_t err = RATTLE_OK;
    if (cache->prepared == 0u) {
        err = rattle_drag_prepare(p, oil, &cache->prep, NULL);
        cache->prepared = (err == RATTLE_OK) ? 1u : 0u;
    }
    if (err == RATTLE_OK) {
        err = rattle_drag_torque_prep(&cache->prep, speed, temp_c, out);
    } else {
        drag_zero(out);
    }
    cache->evaluations++;
    if (err != RATTLE_OK) {
        cache->valid = 0u;
        return err;
    }
    cache->out = *out;
    cache->speed_at = speed;
    cache->temp_at = temp_c;
    cache->valid = 1u;
    return RATTLE_OK;
}
