/* SI doubles of the gearbox file to the library's integer parameters, with range checks. */
#include "gearbox_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rattle/calib.h"
#include "rattle/advanced/drag.h"
#include "rattle/advanced/estimator.h"
#include "rattle/advanced/gear.h"

static rattle_err_t conv_fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why,
                              uint8_t index)
{
    if (diag != NULL) {
        diag->field = f;
        diag->why = why;
        diag->index = index;
    }
    return why;
}

/* round(v * scale) into uint32; out of uint32 gives BELOW_MIN / ABOVE_MAX for field f. */
static rattle_err_t to_u32(double v, double scale, uint32_t *out)
{
    double x = nearbyint(v * scale);
    if (!(x >= 0.0)) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (x > 4294967295.0) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    *out = (uint32_t)x;
    return RATTLE_OK;
}

/* Table-driven conversion of one value. */
typedef struct conv_item {
    double value;
    double scale;
    uint32_t *dst;
    rattle_field_t field;
    uint32_t min; /* params.h ranges, checked here too so that every field is covered even */
    uint32_t max; /* before the library gains a check for it */
} conv_item_t;

static rattle_err_t conv_items(const conv_item_t *it, unsigned n, rattle_diag_t *diag,
                               uint8_t index)
{
    for (unsigned i = 0u; i < n; i++) {
        rattle_err_t e = to_u32(it[i].value, it[i].scale, it[i].dst);
        if (e == RATTLE_OK && *it[i].dst < it[i].min) {
            e = RATTLE_ERR_BELOW_MIN;
        }
        if (e == RATTLE_OK && *it[i].dst > it[i].max) {
            e = RATTLE_ERR_ABOVE_MAX;
        }
        if (e != RATTLE_OK) {
            return conv_fail(diag, it[i].field, e, index);
        }
    }
    return RATTLE_OK;
}

rattle_err_t rattle_conf_to_params(const rattle_conf_gearbox_t *conf, uint8_t pair,
                                   rattle_gear_params_t *out, rattle_diag_t *diag)
{
    if (conf == NULL || out == NULL) {
        return conv_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL, pair);
    }
    if (pair >= conf->n_pairs) {
        return conv_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_ABOVE_MAX, pair);
    }
    const rattle_conf_pair_t *p = &conf->pairs[pair];
    memset(out, 0, sizeof(*out));
    rattle_drag_params_t *d = &out->drag;
    const conv_item_t gear[] = {
        {p->inertia_w, 1e9, &out->inertia_w, RATTLE_FIELD_INERTIA_W, 100000u, 10000000u},
        {p->stiffness, 1.0, &out->stiffness, RATTLE_FIELD_STIFFNESS, 50000000u, 1000000000u},
        {p->zeta, 1e6, &out->zeta, RATTLE_FIELD_ZETA, 10000u, 200000u},
        {p->half_backlash, 1e9, &out->half_backlash, RATTLE_FIELD_HALF_BACKLASH, 5000u, 300000u},
        {p->rb_pinion, 1e6, &out->rb_pinion, RATTLE_FIELD_RB_PINION, 10000u, 150000u},
        {p->rb_wheel, 1e6, &out->rb_wheel, RATTLE_FIELD_RB_WHEEL, 10000u, 150000u},
        {p->pinion_ratio, 65536.0, &out->pinion_ratio, RATTLE_FIELD_PINION_RATIO, 6554u, 655360u},
        {p->rms_ref, 1e3, &out->rms_ref, RATTLE_FIELD_RMS_REF, 1u, 4000000000u},
    };
    rattle_err_t e = conv_items(gear, (unsigned)(sizeof(gear) / sizeof(gear[0])), diag, pair);
    if (e != RATTLE_OK) {
        return e;
    }
    out->impact_model = (uint8_t)p->impact_model;
    out->rms_model = (uint8_t)p->rms_model;
    d->mode = (uint8_t)p->drag_mode;
    if (p->drag_mode == (int)RATTLE_DRAG_CONSTANT) {
        const conv_item_t c[] = {
            {p->drag_torque, 1e6, &d->t_const, RATTLE_FIELD_DRAG_CONST, 0u, UINT32_MAX},
        };
        e = conv_items(c, 1u, diag, pair);
    } else {
        const conv_item_t m[] = {
            {p->bearing_f0, 1e3, &d->f0, RATTLE_FIELD_BEARING_F0, 0u, UINT32_MAX},
            {p->bearing_dm, 1e6, &d->dm, RATTLE_FIELD_BEARING_DM, 0u, UINT32_MAX},
            {p->bearing_t1, 1e6, &d->t1, RATTLE_FIELD_BEARING_T1, 0u, UINT32_MAX},
            {conf->density, 1e3, &d->density, RATTLE_FIELD_CHURN_DENSITY, 0u, UINT32_MAX},
            {p->churn_area, 1e6, &d->area, RATTLE_FIELD_CHURN_AREA, 0u, UINT32_MAX},
            {p->churn_depth, 1e6, &d->depth, RATTLE_FIELD_CHURN_DEPTH, 0u, UINT32_MAX},
            {p->churn_diameter, 1e6, &d->diameter, RATTLE_FIELD_CHURN_DIAMETER, 0u, UINT32_MAX},
            {p->oil_volume, 1e9, &d->volume, RATTLE_FIELD_CHURN_VOLUME, 0u, UINT32_MAX},
            {p->churn_radius, 1e6, &d->radius, RATTLE_FIELD_CHURN_RADIUS, 0u, UINT32_MAX},
        };
        e = conv_items(m, (unsigned)(sizeof(m) / sizeof(m[0])), diag, pair);
    }
    if (e != RATTLE_OK) {
        return e;
    }
    e = rattle_drag_check(d, diag); /* the library's own ranges for drag */
    if (e != RATTLE_OK) {
        if (diag != NULL) {
            diag->index = pair;
        }
        return e;
    }
    e = rattle_gear_check(out, diag); /* the library's own ranges for the gear pair */
    if (e != RATTLE_OK) {
        if (diag != NULL) {
            diag->index = pair;
        }
        return e;
    }
    return conv_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK, pair);
}

rattle_err_t rattle_conf_to_oil(const rattle_conf_gearbox_t *conf, rattle_oil_params_t *out,
                                rattle_diag_t *diag)
{
    if (conf == NULL || out == NULL) {
        return conv_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL, 0u);
    }
    /* m^2/s to 1e-3 mm^2/s */
    const conv_item_t o[] = {
        {conf->nu40, 1e9, &out->nu40, RATTLE_FIELD_OIL_NU40, 0u, UINT32_MAX},
        {conf->nu100, 1e9, &out->nu100, RATTLE_FIELD_OIL_NU100, 0u, UINT32_MAX},
    };
    rattle_err_t e = conv_items(o, 2u, diag, 0u);
    if (e != RATTLE_OK) {
        return e;
    }
    return rattle_oil_check(out, diag);
}

static rattle_err_t to_q16(double v, rattle_q16_t *out)
{
    double x = nearbyint(v * 65536.0);
    if (!(x >= -2147483648.0)) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (x > 2147483647.0) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    *out = (rattle_q16_t)x;
    return RATTLE_OK;
}

rattle_err_t rattle_conf_to_est_config(const rattle_conf_gearbox_t *conf, rattle_est_config_t *out,
                                       rattle_diag_t *diag)
{
    if (conf == NULL || out == NULL) {
        return conv_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL, 0u);
    }
    memset(out, 0, sizeof(*out));
    if (floor(conf->sample_rate) != conf->sample_rate || conf->sample_rate < 500.0) {
        return conv_fail(diag, RATTLE_FIELD_SAMPLE_RATE,
                         conf->sample_rate < 500.0 ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_INCONSISTENT,
                         0u);
    }
    if (conf->sample_rate > 5000.0) {
        return conv_fail(diag, RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_ABOVE_MAX, 0u);
    }
    out->sample_rate_hz = (uint16_t)conf->sample_rate;
    if (conf->cylinders < 1u || conf->cylinders > 16u) {
        return conv_fail(diag, RATTLE_FIELD_CYLINDERS,
                         conf->cylinders < 1u ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, 0u);
    }
    out->cylinders = (uint8_t)conf->cylinders;
    if (conf->strokes != 2u && conf->strokes != 4u) {
        return conv_fail(diag, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED, 0u);
    }
    out->strokes = (uint8_t)conf->strokes;
    rattle_err_t e = to_q16(conf->speed_min, &out->speed_min);
    if (e != RATTLE_OK || conf->speed_min < 0.0) {
        return conv_fail(diag, RATTLE_FIELD_SPEED_MIN, e != RATTLE_OK ? e : RATTLE_ERR_BELOW_MIN,
                         0u);
    }
    e = to_q16(conf->speed_max, &out->speed_max);
    if (e != RATTLE_OK || conf->speed_max > 1000.0) {
        return conv_fail(diag, RATTLE_FIELD_SPEED_MAX, e != RATTLE_OK ? e : RATTLE_ERR_ABOVE_MAX,
                         0u);
    }
    if (out->speed_max <= out->speed_min) {
        return conv_fail(diag, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT, 0u);
    }
    e = to_q16(conf->speed_step_max, &out->step_max);
    if (e != RATTLE_OK || out->step_max <= 0) {
        return conv_fail(diag, RATTLE_FIELD_SPEED_STEP, e != RATTLE_OK ? e : RATTLE_ERR_BELOW_MIN,
                         0u);
    }
    if (conf->avg_periods < 1u || conf->avg_periods > 64u) {
        return conv_fail(diag, RATTLE_FIELD_AVERAGING,
                         conf->avg_periods < 1u ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, 0u);
    }
    out->avg_periods = (uint8_t)conf->avg_periods;
    if (conf->settle_periods < 1u || conf->settle_periods > 64u) {
        return conv_fail(diag, RATTLE_FIELD_SETTLE,
                         conf->settle_periods < 1u ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX,
                         0u);
    }
    out->settle_periods = (uint8_t)conf->settle_periods;
    return rattle_est_check(out, diag); /* the estimator's own checks (e.g. Nyquist) */
}

rattle_err_t rattle_conf_to_calib(const rattle_conf_gearbox_t *conf, rattle_calib_t *out,
                                  rattle_diag_t *diag)
{
    if (conf == NULL || out == NULL) {
        return conv_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL, 0u);
    }
    memset(out, 0, sizeof(*out));
    if (conf->n_pairs == 0u || conf->n_pairs > RATTLE_CALIB_MAX_PAIRS) {
        return conv_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY, 0u);
    }
    rattle_est_config_t est;
    rattle_oil_params_t oil;
    rattle_gear_params_t params[RATTLE_CALIB_MAX_PAIRS];
    memset(params, 0, sizeof(params));
    rattle_err_t e = rattle_conf_to_est_config(conf, &est, diag);
    if (e == RATTLE_OK) {
        e = rattle_conf_to_oil(conf, &oil, diag);
    }
    for (unsigned i = 0u; e == RATTLE_OK && i < conf->n_pairs; i++) {
        e = rattle_conf_to_params(conf, (uint8_t)i, &params[i], diag);
    }
    if (e != RATTLE_OK) {
        return e;
    }
    return rattle_calib_build(&est, &oil, params, (uint8_t)conf->n_pairs, out, diag);
}

static const char *why_text(rattle_err_t why)
{
    switch (why) {
    case RATTLE_ERR_BELOW_MIN:
        return "below the minimum";
    case RATTLE_ERR_ABOVE_MAX:
        return "above the maximum";
    case RATTLE_ERR_INCONSISTENT:
        return "inconsistent with related values";
    case RATTLE_ERR_NOT_ALLOWED:
        return "not one of the allowed values";
    case RATTLE_ERR_NULL:
        return "missing argument";
    default:
        return "rejected";
    }
}

const char *rattle_conf_diag_str(const rattle_conf_gearbox_t *conf, const rattle_diag_t *diag,
                                 char *buf, size_t len)
{
    if (buf == NULL || len == 0u) {
        return buf;
    }
    if (conf == NULL || diag == NULL) {
        (void)snprintf(buf, len, "(no diagnostic)");
        return buf;
    }
    const conf_key_t *k = conf_key_for_field(diag->field);
    const char *fname = rattle_field_str(diag->field);
    if (k == NULL) {
        (void)snprintf(buf, len, "%s: %s: %s (%s)", conf->path, fname, why_text(diag->why),
                       rattle_err_str(diag->why));
        return buf;
    }
    unsigned line;
    char sect[RATTLE_CONF_NAME_LEN + 8];
    const char *key = k->name;
    if (k->sec == CONF_SEC_PAIR && diag->index < conf->n_pairs) {
        const rattle_conf_pair_t *p = &conf->pairs[diag->index];
        (void)snprintf(sect, sizeof(sect), "pair %s", p->name);
        line = p->line[k->index];
        if (line == 0u &&
            (k->index == RATTLE_CONF_K_RB_PINION || k->index == RATTLE_CONF_K_RB_WHEEL)) {
            line = p->line[RATTLE_CONF_K_MODULE]; /* radius derived from teeth and module */
            key = k->index == RATTLE_CONF_K_RB_PINION ? "rb_pinion (from teeth_pinion, module)"
                                                      : "rb_wheel (from teeth_wheel, module)";
        }
        if (line == 0u) {
            line = p->section_line; /* a defaulted key */
        }
    } else {
        (void)snprintf(sect, sizeof(sect), "%s", conf_section_name(k->sec));
        /* a pair key of no loaded pair has no line (k->index is not an index of conf->line) */
        line = (k->sec == CONF_SEC_PAIR) ? 0u : conf->line[k->index];
    }
    (void)snprintf(buf, len, "%s:%u: [%s] %s: %s (%s; allowed: %s)", conf->path, line, sect, key,
                   why_text(diag->why), rattle_err_str(diag->why), k->unit);
    return buf;
}
