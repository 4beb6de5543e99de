/* Base radius from teeth, module and pressure angle. */
#include <stddef.h>

#include "rattle/advanced/gear.h"
#include "wide.h"

/* 2^32 / (2 pi 1e6) in UQ32.32: urad -> turns (2^32 per turn) */
#define URAD_TO_TURN_Q32 ((uint64_t)2935890503282u)

static rattle_err_t gear_radius_fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = f;
        diag->why = why;
        diag->index = 0u;
    }
    return why;
}

rattle_err_t rattle_gear_base_radius(uint32_t teeth, uint32_t module_um, uint32_t alpha_urad,
                                     uint32_t *rb_um, rattle_diag_t *diag)
{
    if (rb_um == NULL) {
        return gear_radius_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL);
    }
    *rb_um = 0u;
    if (teeth < RATTLE_GEAR_TEETH_MIN) {
        return gear_radius_fail(diag, RATTLE_FIELD_TEETH, RATTLE_ERR_BELOW_MIN);
    }
    if (teeth > RATTLE_GEAR_TEETH_MAX) {
        return gear_radius_fail(diag, RATTLE_FIELD_TEETH, RATTLE_ERR_ABOVE_MAX);
    }
    if (module_um < RATTLE_GEAR_MODULE_MIN) {
        return gear_radius_fail(diag, RATTLE_FIELD_MODULE, RATTLE_ERR_BELOW_MIN);
    }
    if (module_um > RATTLE_GEAR_MODULE_MAX) {
        return gear_radius_fail(diag, RATTLE_FIELD_MODULE, RATTLE_ERR_ABOVE_MAX);
    }
    if (alpha_urad < RATTLE_GEAR_ALPHA_MIN) {
        return gear_radius_fail(diag, RATTLE_FIELD_PRESSURE_ANGLE, RATTLE_ERR_BELOW_MIN);
    }
    if (alpha_urad > RATTLE_GEAR_ALPHA_MAX) {
        return gear_radius_fail(diag, RATTLE_FIELD_PRESSURE_ANGLE, RATTLE_ERR_ABOVE_MAX);
    }
    rattle_angle_t turn = (rattle_angle_t)rattle_mulshr_u64(alpha_urad, URAD_TO_TURN_Q32, 32u);
    rattle_q31_t c31;
    rattle_sincos_q31(turn, NULL, &c31);
    /* m z cos / 2 in um: (m z c31) * 2^-32 */
    uint64_t mz = (uint64_t)module_um * teeth;
    uint64_t rb = rattle_mulshr_u64(mz, (uint64_t)c31, 32u);
    if (rb < RATTLE_GEAR_RB_MIN) {
        return gear_radius_fail(diag, RATTLE_FIELD_RB_PINION, RATTLE_ERR_BELOW_MIN);
    }
    if (rb > RATTLE_GEAR_RB_MAX) {
        return gear_radius_fail(diag, RATTLE_FIELD_RB_PINION, RATTLE_ERR_ABOVE_MAX);
    }
    *rb_um = (uint32_t)rb;
    if (diag != NULL) {
        diag->field = RATTLE_FIELD_NONE;
        diag->why = RATTLE_OK;
        diag->index = 0u;
    }
    return RATTLE_OK;
}
