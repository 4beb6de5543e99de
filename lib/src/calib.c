/* Calibration image: defined serialization, CRC-32, verification. */
#include "rattle/calib.h"

#include "rattle/drag.h"
#include "rattle/estimator.h"

/* CRC state fed field by field, little-endian, in declaration order. */
static uint32_t put(uint32_t crc, uint64_t v, unsigned bytes)
{
    uint8_t b[8];
    for (unsigned i = 0u; i < bytes; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
    return rattle_crc32(crc, b, bytes);
}

static uint32_t put_drag(uint32_t crc, const rattle_drag_params_t *d)
{
    crc = put(crc, d->mode, 1u);
    crc = put(crc, d->t_const, 4u);
    crc = put(crc, d->f0, 4u);
    crc = put(crc, d->dm, 4u);
    crc = put(crc, d->t1, 4u);
    crc = put(crc, d->density, 4u);
    crc = put(crc, d->area, 4u);
    crc = put(crc, d->depth, 4u);
    crc = put(crc, d->diameter, 4u);
    crc = put(crc, d->volume, 4u);
    crc = put(crc, d->radius, 4u);
    return crc;
}

static uint32_t put_coef(uint32_t crc, const rattle_gear_coef_t *c)
{
    crc = put(crc, c->rb_pinion, 4u);
    crc = put(crc, c->rb_wheel, 4u);
    crc = put(crc, c->half_backlash, 4u);
    crc = put(crc, c->pinion_ratio, 4u);
    crc = put(crc, c->rms_ref, 4u);
    crc = put(crc, c->impact_model, 1u);
    crc = put(crc, c->rms_model, 1u);
    crc = put_drag(crc, &c->drag);
    crc = put(crc, c->omega_n, 8u);
    crc = put(crc, c->omega_d, 8u);
    crc = put(crc, c->c_g, 8u);
    crc = put(crc, c->g_approx, 4u);
    crc = put(crc, c->g_exact, 4u);
    crc = put(crc, c->c19, 8u);
    crc = put(crc, c->aw_per_torque, 8u);
    crc = put(crc, c->crit_per_torque, 8u);
    crc = put(crc, c->rb_pinion_m, 8u);
    crc = put(crc, c->backlash_q64, 8u);
    crc = put(crc, c->wheel_per_pinion, 4u);
    crc = put(crc, (uint32_t)c->log2_omega_n_g, 4u);
    crc = put(crc, (uint32_t)c->log2_rms_ref, 4u);
    crc = put(crc, (uint32_t)c->log2_4b, 4u);
    return crc;
}

uint32_t rattle_calib_crc(const rattle_calib_t *k)
{
    uint32_t crc = 0u;
    crc = put(crc, k->magic, 4u);
    crc = put(crc, k->version, 2u);
    crc = put(crc, k->n_pairs, 1u);
    crc = put(crc, k->est.sample_rate_hz, 2u);
    crc = put(crc, k->est.cylinders, 1u);
    crc = put(crc, k->est.strokes, 1u);
    crc = put(crc, (uint32_t)k->est.speed_min, 4u);
    crc = put(crc, (uint32_t)k->est.speed_max, 4u);
    crc = put(crc, (uint32_t)k->est.step_max, 4u);
    crc = put(crc, k->est.avg_periods, 1u);
    crc = put(crc, k->est.settle_periods, 1u);
    crc = put(crc, k->oil.nu40, 4u);
    crc = put(crc, k->oil.nu100, 4u);
    unsigned n = (k->n_pairs > RATTLE_CALIB_MAX_PAIRS) ? RATTLE_CALIB_MAX_PAIRS : k->n_pairs;
    for (unsigned i = 0u; i < n; i++) {
        crc = put_coef(crc, &k->pair[i]);
    }
    return crc;
}

static rattle_err_t fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why, unsigned i)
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
    if (c->impact_model > (uint8_t)RATTLE_IMPACT_KINEMATIC) {
        return fail(diag, RATTLE_FIELD_IMPACT_MODEL, RATTLE_ERR_ABOVE_MAX, i);
    }
    if (c->rms_model > (uint8_t)RATTLE_RMS_EXACT) {
        return fail(diag, RATTLE_FIELD_RMS_MODEL, RATTLE_ERR_ABOVE_MAX, i);
    }
    if (c->rms_ref < RATTLE_GEAR_RMS_REF_MIN) {
        return fail(diag, RATTLE_FIELD_RMS_REF, RATTLE_ERR_BELOW_MIN, i);
    }
    if (c->rb_pinion < RATTLE_GEAR_RB_MIN || c->rb_pinion > RATTLE_GEAR_RB_MAX) {
        return fail(
            diag, RATTLE_FIELD_RB_PINION,
            (c->rb_pinion < RATTLE_GEAR_RB_MIN) ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, i);
    }
    if (c->rb_wheel < RATTLE_GEAR_RB_MIN || c->rb_wheel > RATTLE_GEAR_RB_MAX) {
        return fail(
            diag, RATTLE_FIELD_RB_WHEEL,
            (c->rb_wheel < RATTLE_GEAR_RB_MIN) ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, i);
    }
    if (c->pinion_ratio < RATTLE_GEAR_RATIO_MIN || c->pinion_ratio > RATTLE_GEAR_RATIO_MAX) {
        return fail(diag, RATTLE_FIELD_PINION_RATIO,
                    (c->pinion_ratio < RATTLE_GEAR_RATIO_MIN) ? RATTLE_ERR_BELOW_MIN
                                                              : RATTLE_ERR_ABOVE_MAX,
                    i);
    }
    if (c->omega_n == 0u || c->aw_per_torque == 0u || c->rb_pinion_m == 0u ||
        c->backlash_q64 == 0u || c->wheel_per_pinion == 0u) {
        return fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_INCONSISTENT, i);
    }
    rattle_diag_t dd;
    rattle_err_t e = rattle_drag_check(&c->drag, &dd);
    if (e != RATTLE_OK) {
        return fail(diag, dd.field, dd.why, i);
    }
    return RATTLE_OK;
}

rattle_err_t rattle_calib_verify(const rattle_calib_t *k, rattle_diag_t *diag)
{
    if (k == NULL) {
        return fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_NULL, 0u);
    }
    if (k->magic != RATTLE_CALIB_MAGIC || k->version != RATTLE_CALIB_VERSION) {
        return fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_VERSION, 0u);
    }
    if (k->n_pairs == 0u || k->n_pairs > RATTLE_CALIB_MAX_PAIRS) {
        return fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY, 0u);
    }
    if (rattle_calib_crc(k) != k->crc) {
        return fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_CRC, 0u);
    }
    rattle_diag_t dd;
    rattle_err_t e = rattle_est_check(&k->est, &dd);
    if (e != RATTLE_OK) {
        return fail(diag, dd.field, dd.why, 0u);
    }
    int model = 0;
    for (unsigned i = 0u; i < k->n_pairs; i++) {
        e = coef_check(&k->pair[i], diag, i);
        if (e != RATTLE_OK) {
            return e;
        }
        model |= (k->pair[i].drag.mode == (uint8_t)RATTLE_DRAG_MODEL);
    }
    if (model) {
        e = rattle_oil_check(&k->oil, &dd);
        if (e != RATTLE_OK) {
            return fail(diag, dd.field, dd.why, 0u);
        }
    }
    return fail(diag, RATTLE_FIELD_NONE, RATTLE_OK, 0u);
}

rattle_err_t rattle_calib_seal(rattle_calib_t *k)
{
    if (k == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (k->n_pairs == 0u || k->n_pairs > RATTLE_CALIB_MAX_PAIRS) {
        return RATTLE_ERR_CAPACITY;
    }
    k->magic = RATTLE_CALIB_MAGIC;
    k->version = (uint16_t)RATTLE_CALIB_VERSION;
    k->crc = rattle_calib_crc(k);
    return RATTLE_OK;
}
