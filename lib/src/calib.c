/* Calibration image: defined serialization, CRC-32, verification. */
#include "rattle/calib.h"

#include <stdbool.h>

#include "rattle/advanced/drag.h"
#include "rattle/advanced/estimator.h"

/* CRC state fed field by field, little-endian, in declaration order. */
static uint32_t put(uint32_t crc, uint64_t v, unsigned bytes)
{
    uint8_t b[8];
    for (unsigned i = 0u; i < bytes; i++) {
        unsigned sh = 8u * i; /* 0..56 */
        b[i] = (uint8_t)(v >> sh);
    }
    return rattle_crc32(crc, b, bytes);
}

static uint32_t put_drag(uint32_t crc, const rattle_drag_params_t *d)
{
    uint32_t acc = crc;
    acc = put(acc, d->mode, 1u);
    acc = put(acc, d->t_const, 4u);
    acc = put(acc, d->f0, 4u);
    acc = put(acc, d->dm, 4u);
    acc = put(acc, d->t1, 4u);
    acc = put(acc, d->density, 4u);
    acc = put(acc, d->area, 4u);
    acc = put(acc, d->depth, 4u);
    acc = put(acc, d->diameter, 4u);
    acc = put(acc, d->volume, 4u);
    acc = put(acc, d->radius, 4u);
    return acc;
}

static uint32_t put_coef(uint32_t crc, const rattle_gear_coef_t *c)
{
    uint32_t acc = crc;
    acc = put(acc, c->rb_pinion, 4u);
    acc = put(acc, c->rb_wheel, 4u);
    acc = put(acc, c->half_backlash, 4u);
    acc = put(acc, c->pinion_ratio, 4u);
    acc = put(acc, c->rms_ref, 4u);
    acc = put(acc, c->impact_model, 1u);
    acc = put(acc, c->rms_model, 1u);
    acc = put_drag(acc, &c->drag);
    acc = put(acc, c->omega_n, 8u);
    acc = put(acc, c->omega_d, 8u);
    acc = put(acc, c->c_g, 8u);
    acc = put(acc, c->g_approx, 4u);
    acc = put(acc, c->g_exact, 4u);
    acc = put(acc, c->c19, 8u);
    acc = put(acc, c->aw_per_torque, 8u);
    acc = put(acc, c->crit_per_torque, 8u);
    acc = put(acc, c->rb_pinion_m, 8u);
    acc = put(acc, c->backlash_q64, 8u);
    acc = put(acc, c->wheel_per_pinion, 4u);
    acc = put(acc, (uint32_t)c->log2_omega_n_g, 4u);
    acc = put(acc, (uint32_t)c->log2_rms_ref, 4u);
    acc = put(acc, (uint32_t)c->log2_4b, 4u);
    acc = put(acc, (uint32_t)c->log2_omega_n, 4u);
    return acc;
}

uint32_t rattle_calib_crc(const rattle_calib_t *calib)
{
    uint32_t crc = 0u;
    crc = put(crc, calib->magic, 4u);
    crc = put(crc, calib->version, 2u);
    crc = put(crc, calib->n_pairs, 1u);
    crc = put(crc, calib->est.sample_rate_hz, 2u);
    crc = put(crc, calib->est.cylinders, 1u);
    crc = put(crc, calib->est.strokes, 1u);
    crc = put(crc, (uint32_t)calib->est.speed_min, 4u);
    crc = put(crc, (uint32_t)calib->est.speed_max, 4u);
    crc = put(crc, (uint32_t)calib->est.step_max, 4u);
    crc = put(crc, calib->est.avg_periods, 1u);
    crc = put(crc, calib->est.settle_periods, 1u);
    crc = put(crc, calib->oil.nu40, 4u);
    crc = put(crc, calib->oil.nu100, 4u);
    unsigned n = calib->n_pairs;
    if (n > RATTLE_CALIB_MAX_PAIRS) {
        n = RATTLE_CALIB_MAX_PAIRS;
    }
    for (unsigned i = 0u; i < n; i++) {
        crc = put_coef(crc, &calib->pair[i]);
    }
    return crc;
}

static rattle_err_t calib_fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why, unsigned i)
{
    if (diag != NULL) {
        diag->field = f;
        diag->why = why;
        diag->index = (uint8_t)i;
    }
    return why;
}

static rattle_err_t coef_check(const rattle_gear_coef_t *c, rattle_diag_t *diag, unsigned i)
{
    if (c->impact_model > (uint8_t)RATTLE_IMPACT_REBOUND) {
        return calib_fail(diag, RATTLE_FIELD_IMPACT_MODEL, RATTLE_ERR_ABOVE_MAX, i);
    }
#if defined(RATTLE_NO_KINEMATIC)
    if (c->impact_model == (uint8_t)RATTLE_IMPACT_KINEMATIC) {
        return calib_fail(diag, RATTLE_FIELD_IMPACT_MODEL, RATTLE_ERR_NOT_BUILT, i);
    }
#endif
    if (c->rms_model > (uint8_t)RATTLE_RMS_EXACT) {
        return calib_fail(diag, RATTLE_FIELD_RMS_MODEL, RATTLE_ERR_ABOVE_MAX, i);
    }
    if (c->rms_ref < RATTLE_GEAR_RMS_REF_MIN) {
        return calib_fail(diag, RATTLE_FIELD_RMS_REF, RATTLE_ERR_BELOW_MIN, i);
    }
    if ((c->rb_pinion < RATTLE_GEAR_RB_MIN) || (c->rb_pinion > RATTLE_GEAR_RB_MAX)) {
        return calib_fail(
            diag, RATTLE_FIELD_RB_PINION,
            (c->rb_pinion < RATTLE_GEAR_RB_MIN) ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, i);
    }
    if ((c->rb_wheel < RATTLE_GEAR_RB_MIN) || (c->rb_wheel > RATTLE_GEAR_RB_MAX)) {
        return calib_fail(
            diag, RATTLE_FIELD_RB_WHEEL,
            (c->rb_wheel < RATTLE_GEAR_RB_MIN) ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, i);
    }
    if ((c->pinion_ratio < RATTLE_GEAR_RATIO_MIN) || (c->pinion_ratio > RATTLE_GEAR_RATIO_MAX)) {
        return calib_fail(diag, RATTLE_FIELD_PINION_RATIO,
                          (c->pinion_ratio < RATTLE_GEAR_RATIO_MIN) ? RATTLE_ERR_BELOW_MIN
                                                                    : RATTLE_ERR_ABOVE_MAX,
                          i);
    }
    if ((c->omega_n == 0u) || (c->aw_per_torque == 0u) || (c->rb_pinion_m == 0u) ||
        (c->backlash_q64 == 0u) || (c->wheel_per_pinion == 0u)) {
        return calib_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_INCONSISTENT, i);
    }
    rattle_diag_t dd;
    rattle_err_t e = rattle_drag_check(&c->drag, &dd);
    if (e != RATTLE_OK) {
        return calib_fail(diag, dd.field, dd.why, i);
    }
    return RATTLE_OK;
}

rattle_err_t rattle_calib_verify(const rattle_calib_t *calib, rattle_diag_t *diag)
{
    if (calib == NULL) {
        return calib_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_NULL, 0u);
    }
    /* before any read: the Cortex-M4 faults on a doubleword or multiple load (LDRD, LDM) from a
     * misaligned image, e.g. a flashing tool's offset */
    /* cppcheck-suppress misra-c2012-11.4 ; DEV-013 */
    const uintptr_t addr = (uintptr_t)calib;
    if ((addr % (uintptr_t)RATTLE_CALIB_ALIGN) != 0u) {
        return calib_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_ALIGN, 0u);
    }
    if ((calib->magic != RATTLE_CALIB_MAGIC) || (calib->version != RATTLE_CALIB_VERSION)) {
        return calib_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_VERSION, 0u);
    }
    if ((calib->n_pairs == 0u) || (calib->n_pairs > RATTLE_CALIB_MAX_PAIRS)) {
        return calib_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY, 0u);
    }
    if (rattle_calib_crc(calib) != calib->crc) {
        return calib_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_CRC, 0u);
    }
    rattle_diag_t dd;
    rattle_err_t e = rattle_est_check(&calib->est, &dd);
    if (e != RATTLE_OK) {
        return calib_fail(diag, dd.field, dd.why, 0u);
    }
    bool model = false;
    for (unsigned i = 0u; i < calib->n_pairs; i++) {
        e = coef_check(&calib->pair[i], diag, i);
        if (e != RATTLE_OK) {
            return e;
        }
        if (calib->pair[i].drag.mode == (uint8_t)RATTLE_DRAG_MODEL) {
            model = true;
        }
    }
    if (model) {
        e = rattle_oil_check(&calib->oil, &dd);
        if (e != RATTLE_OK) {
            return calib_fail(diag, dd.field, dd.why, 0u);
        }
    }
    return calib_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK, 0u);
}

rattle_err_t rattle_calib_seal(rattle_calib_t *calib)
{
    if (calib == NULL) {
        return RATTLE_ERR_NULL;
    }
    if ((calib->n_pairs == 0u) || (calib->n_pairs > RATTLE_CALIB_MAX_PAIRS)) {
        return RATTLE_ERR_CAPACITY;
    }
    calib->magic = RATTLE_CALIB_MAGIC;
    calib->version = (uint16_t)RATTLE_CALIB_VERSION;
    calib->crc = rattle_calib_crc(calib);
    return RATTLE_OK;
}
