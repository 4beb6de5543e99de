/* Total drag torque on a wheel gear, and the caller-owned re-evaluation cache. */
#include "drag_internal.h"

#include <stddef.h>

static void drag_zero(rattle_drag_out_t *out)
{
    out->total = 0u;
    out->bearing = 0u;
    out->churn = 0u;
}

rattle_err_t rattle_drag_torque(const rattle_drag_params_t *p, const rattle_oil_params_t *oil,
                                rattle_q16_t speed, rattle_q16_t temp_c, rattle_drag_out_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    drag_zero(out);
    rattle_err_t err = rattle_drag_check(p, NULL);
    if (err != RATTLE_OK) {
        return err;
    }
    if (speed < 0) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (speed > RATTLE_DRAG_SPEED_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    if (p->mode == (uint8_t)RATTLE_DRAG_CONSTANT) {
        /* 1e-6 N m to UQ4.28; t_const <= 5e6: the product fits 64 bits, the result 32. */
        out->total = (rattle_torque_t)(((uint64_t)p->t_const * ((uint64_t)1 << RATTLE_TORQUE_FRAC) +
                                        500000u) /
                                       1000000u);
        return RATTLE_OK;
    }
    rattle_log2_t lnu;
    err = rattle_oil_log2_viscosity(oil, temp_c, &lnu);
    if (err != RATTLE_OK) {
        return err;
    }
    rattle_torque_t tb;
    rattle_torque_t tc;
    rattle_err_t eb = rattle_drag_bearing(p, lnu, speed, &tb);
    rattle_err_t ec = rattle_drag_churn(p, lnu, speed, &tc);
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

rattle_err_t rattle_drag_cache_init(rattle_drag_cache_t *cache, rattle_q16_t speed_step,
                                    rattle_q16_t temp_step)
{
    if (cache == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (speed_step < 0 || temp_step < 0) {
        return RATTLE_ERR_BELOW_MIN;
    }
    cache->speed_step = speed_step;
    cache->temp_step = temp_step;
    cache->speed_at = 0;
    cache->temp_at = 0;
    drag_zero(&cache->out);
    cache->evaluations = 0u;
    cache->valid = 0u;
    return RATTLE_OK;
}

/* |a - b| <= step without overflow (a, b any int32, step >= 0). */
static int within(rattle_q16_t a, rattle_q16_t b, rattle_q16_t step)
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
    if (cache == NULL || out == NULL) {
        if (out != NULL) {
            drag_zero(out);
        }
        return RATTLE_ERR_NULL;
    }
    if (cache->valid != 0u && within(speed, cache->speed_at, cache->speed_step) &&
        within(temp_c, cache->temp_at, cache->temp_step)) {
        *out = cache->out;
        return RATTLE_OK;
    }
    rattle_err_t err = rattle_drag_torque(p, oil, speed, temp_c, out);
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
