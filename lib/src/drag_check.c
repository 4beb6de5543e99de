/* Range checks of rattle_drag_params_t (ranges: rattle/advanced/params.h). */
#include "rattle/advanced/drag.h"

#include <stddef.h>

typedef struct drag_range {
    rattle_field_t field;
    uint32_t min;
    uint32_t max;
} drag_range_t;

static rattle_err_t drag_fail(rattle_diag_t *diag, rattle_field_t field, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = field;
        diag->why = why;
        diag->index = 0u;
    }
    return why;
}

rattle_err_t rattle_drag_check(const rattle_drag_params_t *p, rattle_diag_t *diag)
{
    static const drag_range_t drag_ranges[9] = {
        {RATTLE_FIELD_BEARING_F0, 500u, 20000u},
        {RATTLE_FIELD_BEARING_DM, 5000u, 200000u},
        {RATTLE_FIELD_BEARING_T1, 0u, 1000000u},
        {RATTLE_FIELD_CHURN_DENSITY, 600000u, 1200000u},
        {RATTLE_FIELD_CHURN_AREA, 10u, 200000u},
        {RATTLE_FIELD_CHURN_DEPTH, 0u, 300000u},
        {RATTLE_FIELD_CHURN_DIAMETER, 10000u, 400000u},
        {RATTLE_FIELD_CHURN_VOLUME, 10000u, 2000000000u},
        {RATTLE_FIELD_CHURN_RADIUS, 5000u, 200000u},
    };
    if (p == NULL) {
        return drag_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL);
    }
    if (p->mode == (uint8_t)RATTLE_DRAG_CONSTANT) {
        if (p->t_const < 1000u) {
            return drag_fail(diag, RATTLE_FIELD_DRAG_CONST, RATTLE_ERR_BELOW_MIN);
        }
        if (p->t_const > 5000000u) {
            return drag_fail(diag, RATTLE_FIELD_DRAG_CONST, RATTLE_ERR_ABOVE_MAX);
        }
        return drag_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK);
    }
    if (p->mode != (uint8_t)RATTLE_DRAG_MODEL) {
        return drag_fail(diag, RATTLE_FIELD_DRAG_MODE, RATTLE_ERR_ABOVE_MAX);
    }
    const uint32_t v[9] = {p->f0,    p->dm,       p->t1,     p->density, p->area,
                           p->depth, p->diameter, p->volume, p->radius};
    for (unsigned i = 0u; i < 9u; i++) {
        if (v[i] < drag_ranges[i].min) {
            return drag_fail(diag, drag_ranges[i].field, RATTLE_ERR_BELOW_MIN);
        }
        if (v[i] > drag_ranges[i].max) {
            return drag_fail(diag, drag_ranges[i].field, RATTLE_ERR_ABOVE_MAX);
        }
    }
    if (p->depth > p->diameter) {
        return drag_fail(diag, RATTLE_FIELD_CHURN_DEPTH, RATTLE_ERR_INCONSISTENT);
    }
    return drag_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK);
}
