/* Design figures of a gear pair at an operating point, on ref/ (see calib_eval.h). */
#include "calib_eval.h"

#include <math.h>
#include <string.h>

#include "rattle_ref/ref_rebound.h"
#include "rattle_ref/ref_impact.h"

void calib_evaluate(const rattle_ref_gear_t *g, const calib_op_t *op, calib_eval_t *out)
{
    memset(out, 0, sizeof(*out));
    out->omega_p = op->shaft_speed * g->ratio;
    double dw_p = op->delta * g->ratio;
    out->omega_w = out->omega_p * g->rb_p / g->rb_w;
    out->big_omega = op->order * op->shaft_speed;
    rattle_ref_drag_torque(&g->drag, &op->oil, out->omega_w, op->oil_temp, &out->drag);
    /* r_bw T / I_w in this order: the rebound orbit of a double-sided pair can be sensitive to
     * the last bit of a_w (five-speed.ini, pair first), and the report keeps its figures */
    out->a_w = g->rb_w * out->drag.total / g->inertia_w;
    out->crit = g->rb_w * out->drag.total / (g->rb_p * g->inertia_w);
    out->pinion_decel = dw_p * out->big_omega;
    double v_amp = g->rb_p * dw_p;
    rattle_ref_impact_t kin;
    rattle_ref_impact_t pap;
    rattle_ref_impact_eval(v_amp, out->big_omega, out->a_w, g->b, (int)RATTLE_IMPACT_KINEMATIC,
                           &kin);
    rattle_ref_impact_eval(v_amp, out->big_omega, out->a_w, g->b, (int)RATTLE_IMPACT_PAPER, &pap);
    out->a_pinion = kin.a_pinion;
    out->rattle = kin.rattle;
    out->klass = kin.klass;
    out->ok = kin.ok && pap.ok;
    out->v_d_kinematic = kin.v_d;
    out->v_d_paper = pap.v_d;
    rattle_ref_rebound_t reb;
    rattle_ref_rebound_eval(v_amp, out->big_omega, out->a_w, g->b, g->zeta, g->omega_n, &reb);
    out->v_d_rebound = reb.v_d;
    out->rms_paper = pap.v_d * g->omega_n * g->g;
    out->rms_kinematic = kin.v_d * g->omega_n * g->g;
    out->rms_rebound = reb.rms;
    if (g->impact_model == (int)RATTLE_IMPACT_REBOUND) {
        out->v_d = reb.v_d;
        out->rms = reb.rms;
    } else {
        out->v_d = (g->impact_model == (int)RATTLE_IMPACT_KINEMATIC) ? kin.v_d : pap.v_d;
        out->rms = out->v_d * g->omega_n * g->g;
    }
}

/* Scale parameter `which` of (g, op) by f and re-derive the coefficients. */
static void scale(rattle_ref_gear_t *g, calib_op_t *op, int which, double f)
{
    switch (which) {
    case CALIB_S_B:
        g->b *= f;
        break;
    case CALIB_S_KG:
        g->stiffness *= f;
        break;
    case CALIB_S_IW:
        g->inertia_w *= f;
        break;
    case CALIB_S_ZETA:
        g->zeta *= f;
        break;
    case CALIB_S_RBW:
        g->rb_w *= f;
        break;
    case CALIB_S_RBP:
        g->rb_p *= f;
        break;
    default:
        op->delta *= f;
        break;
    }
    rattle_ref_gear_derive(g);
}

static double rms_of(const rattle_ref_gear_t *g0, const calib_op_t *op0, int which, double f,
                     int model)
{
    rattle_ref_gear_t g = *g0;
    calib_op_t op = *op0;
    scale(&g, &op, which, f);
    g.impact_model = model;
    calib_eval_t e;
    calib_evaluate(&g, &op, &e);
    return e.rms;
}

void calib_sensitivities(const rattle_ref_gear_t *g, const calib_op_t *op, double rel,
                         calib_sens_t out[CALIB_S_COUNT])
{
    static const char *const names[CALIB_S_COUNT] = {"b",    "k_g",  "I_w", "zeta",
                                                     "r_bw", "r_bp", "dw"};
    double lo = 1.0 - rel;
    double hi = 1.0 + rel;
    double dl = log(hi) - log(lo);
    for (int i = 0; i < (int)CALIB_S_COUNT; i++) {
        out[i].name = names[i];
        out[i].has_eq19 = 0;
        out[i].eq19 = 0.0;
        for (int m = 0; m < 2; m++) {
            double rp = rms_of(g, op, i, hi, m);
            double rm = rms_of(g, op, i, lo, m);
            double s = (rp > 0.0 && rm > 0.0) ? (log(rp) - log(rm)) / dl : (double)NAN;
            if (m == (int)RATTLE_IMPACT_PAPER) {
                out[i].paper = s;
            } else {
                out[i].kinematic = s;
            }
        }
    }
    /* Eq. 19 at fixed k_d: RMS = k_d omega_n g(zeta) sqrt(2 b), omega_n = r_bw sqrt(k_g/I_w). */
    out[CALIB_S_B].has_eq19 = 1;
    out[CALIB_S_B].eq19 = 0.5;
    out[CALIB_S_KG].has_eq19 = 1;
    out[CALIB_S_KG].eq19 = 0.5;
    out[CALIB_S_IW].has_eq19 = 1;
    out[CALIB_S_IW].eq19 = -0.5;
    out[CALIB_S_RBW].has_eq19 = 1;
    out[CALIB_S_RBW].eq19 = 1.0;
    out[CALIB_S_ZETA].has_eq19 = 1;
    double z = g->zeta;
    double h = z * rel;
    double (*gz)(double) =
        (g->rms_model == (int)RATTLE_RMS_EXACT) ? rattle_ref_g_exact : rattle_ref_g_approx;
    out[CALIB_S_ZETA].eq19 = (log(gz(z + h)) - log(gz(z - h))) / (log(z + h) - log(z - h));
}
