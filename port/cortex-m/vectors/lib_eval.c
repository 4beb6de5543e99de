/* Evaluate lib vectors (see lib_eval.h). */
#include "lib_eval.h"

#include "rattle/drag.h"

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
    {.mode = RATTLE_DRAG_MODEL,
     .t_const = 0u,
     .f0 = 2000u,
     .dm = 46000u,
     .t1 = 110u,
     .density = 870000u,
     .area = 6300u,
     .depth = 30000u,
     .diameter = 100000u,
     .volume = 1500000u,
     .radius = 50000u},
    {.mode = RATTLE_DRAG_CONSTANT, .t_const = 250000u},
};

static const rattle_oil_params_t oil = {.nu40 = 100000u, .nu100 = 15000u};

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
    out[3] = o.periods;
    out[4] = o.counters.samples ^ (o.counters.missing << 16);
    out[5] = o.counters.resets | (o.counters.outputs << 16);
    out[6] = (uint32_t)err ^ ((uint32_t)g << 8) ^ ((uint32_t)ctx->init_err << 16);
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
    case LV_KIND_COUNT:
    default:
        out[6] = 0xDEADu;
        break;
    }
}

const char *lv_kind_name(uint32_t kind)
{
    static const char *const names[LV_KIND_COUNT] = {"est_push", "est_gap", "drag_torque",
                                                     "oil_viscosity"};
    return kind < (uint32_t)LV_KIND_COUNT ? names[kind] : "?";
}
