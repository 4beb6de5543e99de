/* Range check of one gear pair's parameters (every field, in declaration order). */
#include <stddef.h>

#include "rattle/advanced/drag.h"
#include "rattle/advanced/gear.h"

static rattle_err_t range(uint32_t v, uint32_t lo, uint32_t hi, rattle_field_t field,
                          rattle_diag_t *diag)
{
    rattle_err_t why = RATTLE_OK;
    if (v < lo) {
        why = RATTLE_ERR_BELOW_MIN;
    } else if (v > hi) {
        why = RATTLE_ERR_ABOVE_MAX;
    } else {
        /* nothing: in range */
    }
    if ((why != RATTLE_OK) && (diag != NULL)) {
        diag->field = field;
        diag->why = why;
    }
    return why;
}

rattle_err_t rattle_gear_check(const rattle_gear_params_t *p, rattle_diag_t *diag)
{
    if (diag != NULL) {
        diag->field = RATTLE_FIELD_NONE;
        diag->why = RATTLE_OK;
        diag->index = 0u;
    }
    if (p == NULL) {
        if (diag != NULL) {
            diag->why = RATTLE_ERR_NULL;
        }
        return RATTLE_ERR_NULL;
    }
    /* in declaration order; the first field out of range is reported */
    rattle_err_t e = range(p->inertia_w, RATTLE_GEAR_INERTIA_MIN, RATTLE_GEAR_INERTIA_MAX,
                           RATTLE_FIELD_INERTIA_W, diag);
    if (e == RATTLE_OK) {
        e = range(p->stiffness, RATTLE_GEAR_STIFFNESS_MIN, RATTLE_GEAR_STIFFNESS_MAX,
                  RATTLE_FIELD_STIFFNESS, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->zeta, RATTLE_GEAR_ZETA_MIN, RATTLE_GEAR_ZETA_MAX, RATTLE_FIELD_ZETA, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->half_backlash, RATTLE_GEAR_BACKLASH_MIN, RATTLE_GEAR_BACKLASH_MAX,
                  RATTLE_FIELD_HALF_BACKLASH, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->rb_pinion, RATTLE_GEAR_RB_MIN, RATTLE_GEAR_RB_MAX, RATTLE_FIELD_RB_PINION,
                  diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->rb_wheel, RATTLE_GEAR_RB_MIN, RATTLE_GEAR_RB_MAX, RATTLE_FIELD_RB_WHEEL, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->pinion_ratio, RATTLE_GEAR_RATIO_MIN, RATTLE_GEAR_RATIO_MAX,
                  RATTLE_FIELD_PINION_RATIO, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->rms_ref, RATTLE_GEAR_RMS_REF_MIN, RATTLE_GEAR_RMS_REF_MAX,
                  RATTLE_FIELD_RMS_REF, diag);
    }
    if (e == RATTLE_OK) {
        e = range(p->impact_model, 0u, (uint32_t)RATTLE_IMPACT_REBOUND, RATTLE_FIELD_IMPACT_MODEL,
                  diag);
    }
#if defined(RATTLE_NO_KINEMATIC)
    if ((e == RATTLE_OK) && (p->impact_model == (uint8_t)RATTLE_IMPACT_KINEMATIC)) {
        e = RATTLE_ERR_NOT_BUILT; /* left out of this build (docs/porting.md) */
        if (diag != NULL) {
            diag->field = RATTLE_FIELD_IMPACT_MODEL;
            diag->why = e;
        }
    }
#endif
    if (e == RATTLE_OK) {
        e = range(p->rms_model, 0u, (uint32_t)RATTLE_RMS_EXACT, RATTLE_FIELD_RMS_MODEL, diag);
    }
    if (e != RATTLE_OK) {
        return e;
    }
    rattle_diag_t dd;
    e = rattle_drag_check(&p->drag, &dd);
    if ((e != RATTLE_OK) && (diag != NULL)) {
        diag->field = dd.field;
        diag->why = dd.why;
    }
    return e;
}
