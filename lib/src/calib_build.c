/* The one coefficient path: gearbox parameters -> sealed, verified calibration image. */
#include "rattle/calib.h"

#include <stddef.h>

static void calib_zero(rattle_calib_t *calib)
{
    rattle_calib_t z = {0};
    *calib = z;
}

static rattle_err_t build_fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = f;
        diag->why = why;
        diag->index = 0u;
    }
    return why;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
rattle_err_t rattle_calib_build(const rattle_est_config_t *est, const rattle_oil_params_t *oil,
                                const rattle_gear_params_t *params, uint8_t n_pairs,
                                rattle_calib_t *out, rattle_diag_t *diag)
{
    if (out == NULL) {
        return build_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_NULL);
    }
    calib_zero(out);
    if ((est == NULL) || (oil == NULL) || (params == NULL)) {
        return build_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_NULL);
    }
    if ((n_pairs == 0u) || (n_pairs > RATTLE_CALIB_MAX_PAIRS)) {
        return build_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY);
    }
    out->n_pairs = n_pairs;
    out->est = *est;
    out->oil = *oil;
    rattle_err_t e = RATTLE_OK;
    for (uint8_t i = 0u; (e == RATTLE_OK) && (i < n_pairs); i++) {
        e = rattle_gear_coef_init(&params[i], &out->pair[i], diag);
        if ((e != RATTLE_OK) && (diag != NULL)) {
            diag->index = i;
        }
    }
    if (e == RATTLE_OK) {
        e = rattle_calib_seal(out);
    }
    if (e == RATTLE_OK) {
        /* the checks the target makes at boot (estimator, oil of model-mode pairs, every pair) */
        e = rattle_calib_verify(out, diag);
    }
    if (e != RATTLE_OK) {
        calib_zero(out); /* never an image that looks valid */
    }
    return e;
}
