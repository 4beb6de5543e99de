/* Evaluate lib vectors (see lib_eval.h). */
#include "lib_eval.h"

#include <stddef.h>

#include "../../drag/drag_table1.h"
#include "rattle/advanced/drag.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/report.h"

static const rattle_est_config_t est_cfg = {
    .sample_rate_hz = 1000u,
    .cylinders = 6u,
    .strokes = 4u,
    .speed_min = 10 * 65536,
    .speed_max = 400 * 65536,
    .step_max = 20 * 65536,
    .avg_periods = 8u,
    .settle_periods = 4u,
};

/* Table 1 drag (examples/table1.ini, docs/drag.md) and a constant-drag set. */
static const rattle_drag_params_t drag_sets[2] = {
    RATTLE_TEST_TABLE1_DRAG,
    {.mode = RATTLE_DRAG_CONSTANT, .t_const = 250000u},
};

static const rattle_oil_params_t oil = RATTLE_TEST_TABLE1_OIL;

static int32_t as_i32(uint32_t v)
{
    return (v <= (uint32_t)INT32_MAX) ? (int32_t)v : -(int32_t)(~v) - 1;
}

void lv_init(lv_ctx_t *ctx)
{
    rattle_diag_t d;
    ctx->init_err = rattle_est_init(&ctx->est, &est_cfg, &d);
}

static void est_words(const lv_ctx_t *ctx, int32_t err, uint32_t out[7])
{
    rattle_est_out_t o;
    const rattle_err_t g = rattle_est_get(&ctx->est, &o);
    out[0] = (uint32_t)o.omega_m;
    out[1] = (uint32_t)o.delta_omega;
    out[2] = (uint32_t)o.quality | ((uint32_t)o.state << 16) | ((uint32_t)o.last_fault << 24);
    out[3] = o.periods ^ ((uint32_t)o.harmonics << 16); /* harmonics: docs/estimator.md */
    out[4] = o.counters.samples ^ (o.counters.missing << 16);
    out[5] = o.counters.resets | (o.counters.outputs << 16);
    out[6] = (uint32_t)err ^ ((uint32_t)g << 8) ^ ((uint32_t)ctx->init_err << 16);
}

/* A gear pair drawn from `seed` (integer LCG, the same on host and target) over the fidelity
 * envelope: b 20 .. 200 um, k_g 5e7 .. 5e8 N/m, I_w 0.3e-3 .. 5e-3 kg m^2, zeta 0.01 .. 0.2,
 * constant drag 0.01 .. 0.3 N m; impact model rebound (2 in 4), kinematic or paper. */
static uint32_t lcg(uint32_t *x, uint32_t lo, uint32_t hi)
{
    *x = (*x * 1664525u) + 1013904223u;
    return lo + (uint32_t)(((uint64_t)(*x >> 8) * (hi - lo)) >> 24);
}

static void report_words(uint32_t seed, rattle_q16_t dw, rattle_q16_t wm, uint32_t out[7])
{
    uint32_t x = seed;
    rattle_gear_params_t p = {0};
    p.half_backlash = lcg(&x, 20000u, 200000u);
    p.stiffness = lcg(&x, 50000000u, 500000000u);
    p.inertia_w = lcg(&x, 300000u, 5000000u);
    p.zeta = lcg(&x, 10000u, 200000u);
    p.rb_pinion = 46985u;
    p.rb_wheel = 46985u;
    p.pinion_ratio = 65536u;
    p.rms_ref = 1000000u;
    const uint32_t m = lcg(&x, 0u, 4u);
    p.impact_model = (uint8_t)((m >= 2u) ? RATTLE_IMPACT_REBOUND : m);
    p.rms_model = (uint8_t)lcg(&x, 0u, 2u);
    p.drag.mode = RATTLE_DRAG_CONSTANT;
    p.drag.t_const = lcg(&x, 10000u, 300000u);
    rattle_gear_coef_t c;
    rattle_diag_t d;
    rattle_err_t e = rattle_gear_coef_init(&p, &c, &d);
    rattle_report_t r = {0};
    if (e == RATTLE_OK) {
        rattle_report_in_t in = {0};
        in.omega_m = wm;
        in.delta_omega = dw;
        in.half_order = lcg(&x, 3u, 13u);
        /* both sides of the harmonics flag (RATTLE_REPORT_HARMONICS_MAX = 512) */
        in.harmonics_high = rattle_report_harmonics_high((uint16_t)lcg(&x, 0u, 1024u));
        in.oil_temp = 70 * 65536;
        in.speed_valid = 1u;
        in.oil_valid = 1u;
        in.state_ok = 1u;
        e = rattle_report_update(&c, &oil, NULL, &in, &r);
    }
    out[0] = (uint32_t)r.rms;
    out[1] = (uint32_t)(r.rms >> 32);
    out[2] = (uint32_t)r.v_d;
    out[3] = (uint32_t)(r.v_d >> 32);
    out[4] = (uint32_t)r.log2_rms;
    out[5] = r.valid ^ (r.status << 16);
    out[6] = (uint32_t)e ^ ((uint32_t)r.impact_class << 8) ^ ((uint32_t)p.impact_model << 12);
}

void lv_eval(lv_ctx_t *ctx, const lv_rec_t *rec, uint32_t out[7])
{
    for (unsigned i = 0; i < 7u; i++) {
        out[i] = 0u;
    }
    switch ((lv_kind_t)rec->kind) {
    case LV_EST_PUSH: {
        const rattle_q16_t s[3] = {as_i32(rec->in[0]), as_i32(rec->in[1]), as_i32(rec->in[2])};
        est_words(ctx, rattle_est_push(&ctx->est, s, 3u), out);
        break;
    }
    case LV_EST_GAP:
        est_words(ctx, rattle_est_gap(&ctx->est, rec->in[0]), out);
        break;
    case LV_DRAG: {
        rattle_drag_out_t d = {0u, 0u, 0u};
        const rattle_err_t e = rattle_drag_torque(&drag_sets[rec->in[2] & 1u], &oil,
                                                  as_i32(rec->in[0]), as_i32(rec->in[1]), &d);
        out[0] = d.total;
        out[1] = d.bearing;
        out[2] = d.churn;
        out[3] = (uint32_t)e;
        break;
    }
    case LV_OIL: {
        rattle_visc_t nu = 0u;
        const rattle_err_t e = rattle_oil_viscosity(&oil, as_i32(rec->in[0]), &nu);
        out[0] = nu;
        out[1] = (uint32_t)e;
        break;
    }
    case LV_REPORT:
        report_words(rec->in[2], as_i32(rec->in[0]), as_i32(rec->in[1]), out);
        break;
    case LV_KIND_COUNT:
    default:
        out[6] = 0xDEADu;
        break;
    }
}

const char *lv_kind_name(uint32_t kind)
{
    static const char *const names[LV_KIND_COUNT] = {"est_push", "est_gap", "drag_torque",
                                                     "oil_viscosity", "report"};
    return kind < (uint32_t)LV_KIND_COUNT ? names[kind] : "?";
}
