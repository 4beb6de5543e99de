/* The gearbox INI vocabulary: sections, keys, units, defaults (docs/gearbox-ini.md). */
#include "gearbox_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define PK(key, idx, member, type_, req, unit_, field_)                                            \
    {                                                                                              \
        .name = (key), .sec = CONF_SEC_PAIR, .type = (type_), .index = (idx),                      \
        .off = offsetof(rattle_conf_pair_t, member), .required = (req), .unit = (unit_),           \
        .words = {NULL, NULL, NULL}, .field = (field_)                                             \
    }
#define PE(key, idx, member, w0, w1, req, field_)                                                  \
    {                                                                                              \
        .name = (key), .sec = CONF_SEC_PAIR, .type = CONF_T_ENUM, .index = (idx),                  \
        .off = offsetof(rattle_conf_pair_t, member), .required = (req), .unit = "word",            \
        .words = {(w0), (w1), NULL}, .field = (field_)                                             \
    }
#define PE3(key, idx, member, w0, w1, w2, req, field_)                                             \
    {                                                                                              \
        .name = (key), .sec = CONF_SEC_PAIR, .type = CONF_T_ENUM, .index = (idx),                  \
        .off = offsetof(rattle_conf_pair_t, member), .required = (req), .unit = "word",            \
        .words = {(w0), (w1), (w2)}, .field = (field_)                                             \
    }
#define GK(sec_, key, idx, member, type_, req, unit_, field_)                                      \
    {                                                                                              \
        .name = (key), .sec = (sec_), .type = (type_), .index = (idx),                             \
        .off = offsetof(rattle_conf_gearbox_t, member), .required = (req), .unit = (unit_),        \
        .words = {NULL, NULL, NULL}, .field = (field_)                                             \
    }

static const conf_key_t conf_global_keys[CONF_G_KEYS] = {
    GK(CONF_SEC_GEARBOX, "name", CONF_G_NAME, name, CONF_T_TEXT, 1, "text", RATTLE_FIELD_NONE),
    GK(CONF_SEC_ENGINE, "cylinders", CONF_G_CYLINDERS, cylinders, CONF_T_UINT, 1, "1 .. 16",
       RATTLE_FIELD_CYLINDERS),
    GK(CONF_SEC_ENGINE, "strokes", CONF_G_STROKES, strokes, CONF_T_UINT, 1, "2 or 4",
       RATTLE_FIELD_STROKES),
    GK(CONF_SEC_ENGINE, "idle_speed", CONF_G_IDLE_SPEED, idle_speed, CONF_T_REAL, 0, "rad/s, > 0",
       RATTLE_FIELD_NONE),
    GK(CONF_SEC_ENGINE, "idle_delta", CONF_G_IDLE_DELTA, idle_delta, CONF_T_REAL, 0, "rad/s, >= 0",
       RATTLE_FIELD_NONE),
    GK(CONF_SEC_OIL, "nu40", CONF_G_NU40, nu40, CONF_T_REAL, 1, "m^2/s, 2e-6 .. 2e-3",
       RATTLE_FIELD_OIL_NU40),
    GK(CONF_SEC_OIL, "nu100", CONF_G_NU100, nu100, CONF_T_REAL, 1, "m^2/s, 1e-6 .. < nu40",
       RATTLE_FIELD_OIL_NU100),
    GK(CONF_SEC_OIL, "density", CONF_G_DENSITY, density, CONF_T_REAL, 1, "kg/m^3, 600 .. 1200",
       RATTLE_FIELD_CHURN_DENSITY),
    GK(CONF_SEC_OIL, "temp", CONF_G_OIL_TEMP, oil_temp, CONF_T_REAL, 0, "degC, -20 .. 120",
       RATTLE_FIELD_OIL_TEMP),
    GK(CONF_SEC_SENSOR, "sample_rate", CONF_G_SAMPLE_RATE, sample_rate, CONF_T_REAL, 1,
       "Hz, whole number, 500 .. 5000", RATTLE_FIELD_SAMPLE_RATE),
    GK(CONF_SEC_SENSOR, "speed_min", CONF_G_SPEED_MIN, speed_min, CONF_T_REAL, 1,
       "rad/s, 1 .. < speed_max", RATTLE_FIELD_SPEED_MIN),
    GK(CONF_SEC_SENSOR, "speed_max", CONF_G_SPEED_MAX, speed_max, CONF_T_REAL, 1,
       "rad/s, <= 1000, and n_o speed_max / (2 pi) <= sample_rate / 4 (n_o = 2 cylinders / "
       "strokes)",
       RATTLE_FIELD_SPEED_MAX),
    GK(CONF_SEC_SENSOR, "speed_step_max", CONF_G_SPEED_STEP_MAX, speed_step_max, CONF_T_REAL, 1,
       "rad/s per sample, > 0 .. speed_max - speed_min", RATTLE_FIELD_SPEED_STEP),
    GK(CONF_SEC_SENSOR, "avg_periods", CONF_G_AVG_PERIODS, avg_periods, CONF_T_UINT, 1, "1 .. 64",
       RATTLE_FIELD_AVERAGING),
    GK(CONF_SEC_SENSOR, "settle_periods", CONF_G_SETTLE_PERIODS, settle_periods, CONF_T_UINT, 1,
       "1 .. 64", RATTLE_FIELD_SETTLE),
};

static const conf_key_t conf_pair_keys[RATTLE_CONF_PAIR_KEYS] = {
    PK("inertia_w", RATTLE_CONF_K_INERTIA_W, inertia_w, CONF_T_REAL, 1, "kg m^2, 1e-4 .. 1e-2",
       RATTLE_FIELD_INERTIA_W),
    PK("stiffness", RATTLE_CONF_K_STIFFNESS, stiffness, CONF_T_REAL, 1, "N/m, 5e7 .. 1e9",
       RATTLE_FIELD_STIFFNESS),
    PK("zeta", RATTLE_CONF_K_ZETA, zeta, CONF_T_REAL, 1, "1, 0.01 .. 0.2", RATTLE_FIELD_ZETA),
    PK("half_backlash", RATTLE_CONF_K_HALF_BACKLASH, half_backlash, CONF_T_REAL, 1,
       "m, 5e-6 .. 3e-4", RATTLE_FIELD_HALF_BACKLASH),
    PK("rb_pinion", RATTLE_CONF_K_RB_PINION, rb_pinion, CONF_T_REAL, 0, "m, 0.01 .. 0.15",
       RATTLE_FIELD_RB_PINION),
    PK("rb_wheel", RATTLE_CONF_K_RB_WHEEL, rb_wheel, CONF_T_REAL, 0, "m, 0.01 .. 0.15",
       RATTLE_FIELD_RB_WHEEL),
    PK("teeth_pinion", RATTLE_CONF_K_TEETH_PINION, teeth_pinion, CONF_T_REAL, 0,
       "whole number, 6 .. 400", RATTLE_FIELD_TEETH),
    PK("teeth_wheel", RATTLE_CONF_K_TEETH_WHEEL, teeth_wheel, CONF_T_REAL, 0,
       "whole number, 6 .. 400", RATTLE_FIELD_TEETH),
    PK("module", RATTLE_CONF_K_MODULE, module, CONF_T_REAL, 0, "m, 2.5e-4 .. 0.05",
       RATTLE_FIELD_MODULE),
    PK("pressure_angle", RATTLE_CONF_K_PRESSURE_ANGLE, pressure_angle, CONF_T_REAL, 0,
       "degrees, 14 .. 25", RATTLE_FIELD_PRESSURE_ANGLE),
    PK("pinion_ratio", RATTLE_CONF_K_PINION_RATIO, pinion_ratio, CONF_T_REAL, 0, "1, 0.1 .. 10",
       RATTLE_FIELD_PINION_RATIO),
    PK("rms_ref", RATTLE_CONF_K_RMS_REF, rms_ref, CONF_T_REAL, 1, "m/s^2, 0.001 .. 4e6",
       RATTLE_FIELD_RMS_REF),
    PK("inertia_p", RATTLE_CONF_K_INERTIA_P, inertia_p, CONF_T_REAL, 0, "kg m^2, > 0",
       RATTLE_FIELD_NONE),
    PE3("impact_model", RATTLE_CONF_K_IMPACT_MODEL, impact_model, "paper", "kinematic", "rebound",
        0, RATTLE_FIELD_IMPACT_MODEL),
    PE("rms_model", RATTLE_CONF_K_RMS_MODEL, rms_model, "approx", "exact", 0,
       RATTLE_FIELD_RMS_MODEL),
    PE("drag", RATTLE_CONF_K_DRAG, drag_mode, "constant", "model", 1, RATTLE_FIELD_DRAG_MODE),
    PK("drag_torque", RATTLE_CONF_K_DRAG_TORQUE, drag_torque, CONF_T_REAL, 0, "N m, 1e-3 .. 5",
       RATTLE_FIELD_DRAG_CONST),
    PK("bearing_f0", RATTLE_CONF_K_BEARING_F0, bearing_f0, CONF_T_REAL, 0, "1, 0.5 .. 20",
       RATTLE_FIELD_BEARING_F0),
    PK("bearing_dm", RATTLE_CONF_K_BEARING_DM, bearing_dm, CONF_T_REAL, 0, "m, 0.005 .. 0.2",
       RATTLE_FIELD_BEARING_DM),
    PK("bearing_t1", RATTLE_CONF_K_BEARING_T1, bearing_t1, CONF_T_REAL, 0, "N m, 0 .. 1",
       RATTLE_FIELD_BEARING_T1),
    PK("churn_area", RATTLE_CONF_K_CHURN_AREA, churn_area, CONF_T_REAL, 0, "m^2, 1e-5 .. 0.2",
       RATTLE_FIELD_CHURN_AREA),
    PK("churn_depth", RATTLE_CONF_K_CHURN_DEPTH, churn_depth, CONF_T_REAL, 0,
       "m, 0 .. 0.3 and <= churn_diameter", RATTLE_FIELD_CHURN_DEPTH),
    PK("churn_diameter", RATTLE_CONF_K_CHURN_DIAMETER, churn_diameter, CONF_T_REAL, 0,
       "m, 0.01 .. 0.4", RATTLE_FIELD_CHURN_DIAMETER),
    PK("oil_volume", RATTLE_CONF_K_OIL_VOLUME, oil_volume, CONF_T_REAL, 0, "m^3, 1e-5 .. 2",
       RATTLE_FIELD_CHURN_VOLUME),
    PK("churn_radius", RATTLE_CONF_K_CHURN_RADIUS, churn_radius, CONF_T_REAL, 0, "m, 0.005 .. 0.2",
       RATTLE_FIELD_CHURN_RADIUS),
};

static const char *const conf_section_names[CONF_SEC_COUNT] = {"",    "gearbox", "engine",
                                                               "oil", "sensor",  "pair"};

conf_section_t conf_section_find(const char *name)
{
    for (int s = (int)CONF_SEC_GEARBOX; s < (int)CONF_SEC_PAIR; s++) {
        if (strcmp(name, conf_section_names[s]) == 0) {
            return (conf_section_t)s;
        }
    }
    return CONF_SEC_NONE;
}

const char *conf_section_name(conf_section_t s)
{
    return ((unsigned)s < (unsigned)CONF_SEC_COUNT) ? conf_section_names[s] : "";
}

unsigned conf_keys(conf_section_t s, const conf_key_t **keys)
{
    if (s == CONF_SEC_PAIR) {
        *keys = conf_pair_keys;
        return RATTLE_CONF_PAIR_KEYS;
    }
    unsigned first = CONF_G_KEYS;
    unsigned n = 0u;
    for (unsigned i = 0u; i < CONF_G_KEYS; i++) {
        if (conf_global_keys[i].sec == s) {
            if (first == CONF_G_KEYS) {
                first = i;
            }
            n++;
        }
    }
    *keys = (n > 0u) ? &conf_global_keys[first] : NULL;
    return n;
}

const conf_key_t *conf_key_find(conf_section_t s, const char *name)
{
    const conf_key_t *keys;
    unsigned n = conf_keys(s, &keys);
    for (unsigned i = 0u; i < n; i++) {
        if (strcmp(keys[i].name, name) == 0) {
            return &keys[i];
        }
    }
    return NULL;
}

const conf_key_t *conf_key_for_field(rattle_field_t f)
{
    if (f == RATTLE_FIELD_NONE) {
        return NULL;
    }
    for (unsigned i = 0u; i < RATTLE_CONF_PAIR_KEYS; i++) {
        if (conf_pair_keys[i].field == f) {
            return &conf_pair_keys[i];
        }
    }
    for (unsigned i = 0u; i < CONF_G_KEYS; i++) {
        if (conf_global_keys[i].field == f) {
            return &conf_global_keys[i];
        }
    }
    return NULL;
}

unsigned *conf_key_line(rattle_conf_gearbox_t *g, int pair, const conf_key_t *k)
{
    if (k->sec == CONF_SEC_PAIR) {
        return &g->pairs[pair].line[k->index];
    }
    return &g->line[k->index];
}

void *conf_key_dst(rattle_conf_gearbox_t *g, int pair, const conf_key_t *k)
{
    if (k->sec == CONF_SEC_PAIR) {
        return (char *)&g->pairs[pair] + k->off;
    }
    return (char *)g + k->off;
}

void conf_gearbox_defaults(rattle_conf_gearbox_t *g)
{
    g->idle_speed = 83.78; /* the paper's idle point: 800 rpm */
    g->idle_delta = 12.57; /* 120 rpm */
    g->oil_temp = 70.0;    /* the paper's churning evaluation temperature */
}

void conf_pair_defaults(rattle_conf_pair_t *p)
{
    memset(p, 0, sizeof(*p));
    p->pinion_ratio = 1.0;
    p->impact_model = (int)RATTLE_IMPACT_REBOUND;
    p->rms_model = (int)RATTLE_RMS_APPROX;
    p->drag_mode = -1;
}

static rattle_err_t pair_fail(const rattle_conf_gearbox_t *g, const rattle_conf_pair_t *p,
                              unsigned line, rattle_err_t err, char *msg, size_t msglen,
                              const char *key, const char *why)
{
    if (msg != NULL && msglen > 0u) {
        (void)snprintf(msg, msglen, "%s:%u: [pair %s] %s: %s", g->path, line, p->name, key, why);
    }
    return err;
}

/* A whole number in [lo, hi]. */
static int whole_in(double v, double lo, double hi)
{
    return v >= lo && v <= hi && floor(v) == v;
}

rattle_err_t conf_pair_finish(const rattle_conf_gearbox_t *g, rattle_conf_pair_t *p, char *msg,
                              size_t msglen)
{
    const unsigned *ln = p->line;
    int radii = (ln[RATTLE_CONF_K_RB_PINION] != 0u) + (ln[RATTLE_CONF_K_RB_WHEEL] != 0u);
    int teeth = (ln[RATTLE_CONF_K_TEETH_PINION] != 0u) + (ln[RATTLE_CONF_K_TEETH_WHEEL] != 0u) +
                (ln[RATTLE_CONF_K_MODULE] != 0u) + (ln[RATTLE_CONF_K_PRESSURE_ANGLE] != 0u);
    if (radii > 0 && teeth > 0) {
        unsigned l = ln[RATTLE_CONF_K_RB_PINION] != 0u ? ln[RATTLE_CONF_K_RB_PINION]
                                                       : ln[RATTLE_CONF_K_RB_WHEEL];
        return pair_fail(g, p, l, RATTLE_ERR_INCONSISTENT, msg, msglen, "rb_pinion/rb_wheel",
                         "give either the base radii or teeth_pinion, teeth_wheel, module, "
                         "pressure_angle, not both");
    }
    if (radii == 1 || (radii == 0 && teeth != 4)) {
        return pair_fail(g, p, p->section_line, RATTLE_ERR_PARSE, msg, msglen,
                         radii == 1 ? "rb_pinion/rb_wheel"
                                    : "teeth_pinion/teeth_wheel/module/pressure_angle",
                         "missing required key: give rb_pinion and rb_wheel, or all of "
                         "teeth_pinion, teeth_wheel, module, pressure_angle");
    }
    if (teeth == 4) {
        if (!whole_in(p->teeth_pinion, 6.0, 400.0)) {
            return pair_fail(g, p, ln[RATTLE_CONF_K_TEETH_PINION], RATTLE_ERR_PARSE, msg, msglen,
                             "teeth_pinion", "must be a whole number in 6 .. 400");
        }
        if (!whole_in(p->teeth_wheel, 6.0, 400.0)) {
            return pair_fail(g, p, ln[RATTLE_CONF_K_TEETH_WHEEL], RATTLE_ERR_PARSE, msg, msglen,
                             "teeth_wheel", "must be a whole number in 6 .. 400");
        }
        if (!(p->module >= 2.5e-4 && p->module <= 0.05)) {
            return pair_fail(g, p, ln[RATTLE_CONF_K_MODULE],
                             p->module < 2.5e-4 ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX, msg,
                             msglen, "module", "outside 2.5e-4 .. 0.05 m (module in metres)");
        }
        if (!(p->pressure_angle >= 14.0 && p->pressure_angle <= 25.0)) {
            return pair_fail(g, p, ln[RATTLE_CONF_K_PRESSURE_ANGLE],
                             p->pressure_angle < 14.0 ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX,
                             msg, msglen, "pressure_angle", "outside 14 .. 25 degrees");
        }
        double c = cos(p->pressure_angle * 3.14159265358979323846 / 180.0);
        p->rb_pinion = 0.5 * p->module * p->teeth_pinion * c;
        p->rb_wheel = 0.5 * p->module * p->teeth_wheel * c;
    }
    if (p->drag_mode == (int)RATTLE_DRAG_CONSTANT && ln[RATTLE_CONF_K_DRAG_TORQUE] == 0u) {
        return pair_fail(g, p, ln[RATTLE_CONF_K_DRAG], RATTLE_ERR_PARSE, msg, msglen, "drag_torque",
                         "missing required key (drag = constant needs it, N m)");
    }
    if (p->drag_mode == (int)RATTLE_DRAG_MODEL) {
        static const rattle_conf_pair_key_t need[6] = {
            RATTLE_CONF_K_BEARING_F0,  RATTLE_CONF_K_BEARING_DM,     RATTLE_CONF_K_CHURN_AREA,
            RATTLE_CONF_K_CHURN_DEPTH, RATTLE_CONF_K_CHURN_DIAMETER, RATTLE_CONF_K_OIL_VOLUME};
        for (unsigned i = 0u; i < 6u; i++) {
            if (ln[need[i]] == 0u) {
                char why[96];
                (void)snprintf(why, sizeof(why), "missing required key (drag = model needs it, %s)",
                               conf_pair_keys[need[i]].unit);
                return pair_fail(g, p, ln[RATTLE_CONF_K_DRAG], RATTLE_ERR_PARSE, msg, msglen,
                                 conf_pair_keys[need[i]].name, why);
            }
        }
        if (ln[RATTLE_CONF_K_CHURN_RADIUS] == 0u) {
            p->churn_radius = 0.5 * p->churn_diameter;
        }
    }
    if (ln[RATTLE_CONF_K_INERTIA_P] == 0u) {
        p->inertia_p = 6.0 * p->inertia_w; /* the paper's choice (Sec. 4) */
    } else if (!(p->inertia_p > 0.0)) {
        return pair_fail(g, p, ln[RATTLE_CONF_K_INERTIA_P], RATTLE_ERR_BELOW_MIN, msg, msglen,
                         "inertia_p", "must be > 0 kg m^2");
    }
    return RATTLE_OK;
}
