/* One full per-pair update: speeds, drag, Eq. 8 flag, impact class, v_d, RMS, index, dB. */
#include "rattle/advanced/report.h"

#include <stdbool.h>
#include <stddef.h>

#include "impact_internal.h"
#include "inline_hint.h"
#include "wide.h"

/* 20 log10(2) in Q8.24: dB per unit of log2 */
#define DB_PER_LOG2_Q24 ((int64_t)101008905)

static void report_zero(rattle_report_t *r)
{
    static const rattle_report_t z = {0}; /* a constant: no 88 B zero built on the stack */
    *r = z;
    r->err = RATTLE_OK;
    r->log2_rms = INT32_MIN;
}

static rattle_err_t first(rattle_err_t have, rattle_err_t e)
{
    return (have != RATTLE_OK) ? have : e;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
rattle_err_t rattle_report_severity(const rattle_gear_coef_t *coef, rattle_log2_t log2_v_d,
                                    rattle_report_t *rep)
{
    if ((coef == NULL) || (rep == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rep->valid &= ~(RATTLE_REPORT_V_RMS | RATTLE_REPORT_V_INDEX | RATTLE_REPORT_V_DB);
    rep->rms = 0u;
    rep->index = 0u;
    rep->level_db = 0;
    rep->log2_rms = INT32_MIN;
    int64_t l = (int64_t)log2_v_d + coef->log2_omega_n_g;
    if (l >= ((int64_t)32 * RATTLE_LOG2_ONE)) {
        rep->rms = UINT64_MAX;
        rep->status |= RATTLE_REPORT_S_SATURATED;
        return RATTLE_ERR_OVERFLOW;
    }
    if (l < -((int64_t)64 * RATTLE_LOG2_ONE)) {
        /* below 5e-20 m/s^2: rms is 0 in UQ32.32, the log2 stays exact */
        l = -((int64_t)64 * RATTLE_LOG2_ONE);
    }
    rep->log2_rms = (rattle_log2_t)l;
    uint64_t rms = 0u;
    (void)rattle_exp2_uq(rep->log2_rms, 32u, &rms); /* l < 32: fits UQ32.32 */
    rep->rms = rms;
    rep->valid |= RATTLE_REPORT_V_RMS;
    int64_t rel = l - coef->log2_rms_ref; /* log2(rms / rms_ref) */
    uint64_t idx = UINT64_MAX;
    if (rel < ((int64_t)16 * RATTLE_LOG2_ONE)) {
        (void)rattle_exp2_uq((rattle_log2_t)rel, 16u, &idx);
    }
    if (idx > UINT32_MAX) {
        rep->index = UINT32_MAX; /* >= 65536: not a valid value */
        rep->status |= RATTLE_REPORT_S_SATURATED;
    } else {
        rep->index = (uint32_t)idx;
        rep->valid |= RATTLE_REPORT_V_INDEX;
    }
    /* dB = 20 log10(2) * rel: Q7.24 * Q8.24 -> Q15.16 */
    /* |rel| < 2^31 (l and log2_rms_ref within +-96), so |rel * DB| < 2^58 */
    rep->level_db = rattle_sat32(rattle_round_shr64(rel * DB_PER_LOG2_Q24, 32u));
    rep->valid |= RATTLE_REPORT_V_DB;
    return RATTLE_OK;
}

/* x k 2^-frac rounded and saturated, frac 16 or 24: |x k| < 2^63 - 2^31 */
static rattle_q16_t scale_q16(rattle_q16_t x, uint32_t k, unsigned frac)
{
    return rattle_sat32(rattle_round_shr64((int64_t)x * (int64_t)k, frac));
}

/* T_drag and a_w of the update, rep->status and rep->err set on an error (its rattle_drag_out_t
 * lives only here, off the stack of the impact evaluation). */
static RATTLE_NOINLINE rattle_err_t report_drag(const rattle_gear_coef_t *coef,
                                                const rattle_oil_params_t *oil,
                                                rattle_drag_cache_t *cache,
                                                const rattle_report_in_t *in, rattle_report_t *rep)
{
    rattle_err_t err;
    if ((coef->drag.mode == (uint8_t)RATTLE_DRAG_MODEL) && !in->oil_valid) {
        rep->status |= RATTLE_REPORT_S_OIL;
        rep->err = RATTLE_ERR_NOT_READY;
        return rep->err;
    }
    bool constant = (coef->drag.mode == (uint8_t)RATTLE_DRAG_CONSTANT);
    /* constant drag does not depend on speed: the drag envelope does not apply */
    rattle_q16_t w_drag = constant ? 0 : rep->omega_wheel;
    if (!constant && (rep->omega_wheel > RATTLE_DRAG_SPEED_MAX)) {
        rep->status |= RATTLE_REPORT_S_SPEED_RANGE;
        rep->err = RATTLE_ERR_ABOVE_MAX;
        return rep->err;
    }
    rattle_drag_out_t dr;
    if (cache != NULL) {
        err =
            rattle_drag_torque_cached(&coef->drag, oil, cache, rep->omega_wheel, in->oil_temp, &dr);
    } else {
        err = rattle_drag_torque(&coef->drag, oil, w_drag, in->oil_temp, &dr);
    }
    if (err != RATTLE_OK) {
        /* a valid oil temperature outside the drag model's -20 .. 120 degC is the oil input's
         * fault (S_OIL with BELOW_MIN / ABOVE_MAX), not the drag evaluation's; tested only on
         * this error path, so the update costs nothing more */
        if ((in->oil_temp < RATTLE_OIL_TEMP_MIN) || (in->oil_temp > RATTLE_OIL_TEMP_MAX)) {
            rep->status |= RATTLE_REPORT_S_OIL;
        } else {
            rep->status |= RATTLE_REPORT_S_DRAG_ERR;
        }
        rep->err = err;
        return err;
    }
    rep->t_drag = dr.total;
    rep->a_w = rattle_mulshr_u64(dr.total, coef->aw_per_torque, RATTLE_TORQUE_FRAC);
    rep->valid |= RATTLE_REPORT_V_DRAG;
    return RATTLE_OK;
}

rattle_err_t rattle_report_update(const rattle_gear_coef_t *coef, const rattle_oil_params_t *oil,
                                  rattle_drag_cache_t *cache, const rattle_report_in_t *in,
                                  rattle_report_t *rep)
{
    if (rep == NULL) {
        return RATTLE_ERR_NULL;
    }
    report_zero(rep);
    if ((coef == NULL) || (in == NULL)) {
        rep->status |= RATTLE_REPORT_S_COEF;
        rep->err = RATTLE_ERR_NULL;
        return rep->err;
    }
    rattle_err_t err = RATTLE_OK;
    if (!in->speed_valid || (in->omega_m < 0) || (in->delta_omega < 0)) {
        rep->status |= RATTLE_REPORT_S_EST_NOT_VALID;
        err = RATTLE_ERR_NOT_READY;
    }
    if (!in->state_ok) {
        rep->status |= RATTLE_REPORT_S_STATE;
        err = first(err, RATTLE_ERR_STATE);
    }
    if (err != RATTLE_OK) {
        rep->err = err;
        return err;
    }
    rep->omega_pinion = scale_q16(in->omega_m, coef->pinion_ratio, 16u);
    rep->delta_omega_pinion = scale_q16(in->delta_omega, coef->pinion_ratio, 16u);
    rep->omega_wheel = scale_q16(rep->omega_pinion, coef->wheel_per_pinion, 24u);
    rep->valid |= RATTLE_REPORT_V_SPEED;

    err = report_drag(coef, oil, cache, in, rep);
    if (err != RATTLE_OK) {
        return err;
    }

    /* Eq. 8, impact */
    rattle_impact_in_t ii;
    ii.v_amp = rattle_mulshr_u64((uint64_t)rep->delta_omega_pinion, coef->rb_pinion_m, 16u);
    ii.omega = ((uint64_t)(uint32_t)in->omega_m * in->half_order) << 15;
    ii.a_w = rep->a_w;
    ii.backlash_q64 = coef->backlash_q64;
    ii.zeta_q30 = (in->zeta_q30 != 0u) ? in->zeta_q30 : rattle_gear_zeta_q30(coef);
    ii.omega_n = coef->omega_n;
    rattle_impact_t im;
    err = rattle_impact_eval_b(&ii, coef->impact_model, coef->log2_4b, coef->log2_omega_n, &im);
    /* A < 2^32 m/s^2 always here (|dw_p| < 32768 rad/s, r_bp <= 0.15 m, Omega < 2^19 rad/s), so
     * the flag is computed whatever the solver says; only an overflow of A would void it. */
    rep->a_pinion = im.a_pinion;
    rep->rattle = im.rattle;
    rep->valid |= RATTLE_REPORT_V_FLAG;
    if (err != RATTLE_OK) {
        rep->valid &= (err == RATTLE_ERR_OVERFLOW) ? ~RATTLE_REPORT_V_FLAG : ~0u;
        rep->status |= RATTLE_REPORT_S_IMPACT_ERR;
        rep->err = err;
        return err;
    }
    rep->impact_class = im.klass;
    rep->regime = im.regime;
    rep->cycle = im.cycle;
    rep->valid |= RATTLE_REPORT_V_CLASS;
    if (!im.rattle) {
        rep->status |= RATTLE_REPORT_S_NO_RATTLE;
        rep->valid |= RATTLE_REPORT_V_VD | RATTLE_REPORT_V_RMS | RATTLE_REPORT_V_INDEX;
        return RATTLE_OK;
    }
    rep->v_d = im.v_d;
    rep->valid |= RATTLE_REPORT_V_VD;
    /* valid, and flagged where the rebound table cannot resolve the orbit (0 or 1: no branch) */
    rep->status |= (RATTLE_REPORT_S_UNCERTAIN | RATTLE_REPORT_S_IRREGULAR) * (uint32_t)im.uncertain;
    /* harmonics of the firing order the single-order model does not take (docs/physics.md,
     * "One order"); an unmeasured ratio is not flagged */
    if (in->harmonics_high != 0u) {
        rep->status |= RATTLE_REPORT_S_UNCERTAIN | RATTLE_REPORT_S_HARMONICS;
    }
    rattle_log2_t lw = 0;
    if (coef->impact_model == (uint8_t)RATTLE_IMPACT_REBOUND) {
        /* with the logs the evaluation took; A > a_w >= 0 and omega_n > 0 here */
        lw = rattle_impact_window_log(&im, ii.zeta_q30);
    }
    /* the window factor enters the severity as an effective impact speed v_d W */
    err = rattle_report_severity(coef, (rattle_log2_t)((int64_t)im.log2_v_d + lw), rep);
    rep->err = err;
    return err;
}
