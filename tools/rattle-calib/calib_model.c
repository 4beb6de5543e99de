/* Double design model of a gear pair (docs/physics.md, dimensionally consistent form). */
#include "calib_model.h"

#include <math.h>
#include <string.h>

#include "rattle_ref/ref_impact.h"
#include "rattle_ref/ref_rebound.h"

#define CALIB_PI 3.14159265358979323846

void calib_pair_from_params(const rattle_gear_params_t *p, calib_pair_si_t *out)
{
    out->inertia_w = (double)p->inertia_w * 1e-9;
    out->stiffness = (double)p->stiffness;
    out->zeta = (double)p->zeta * 1e-6;
    out->half_backlash = (double)p->half_backlash * 1e-9;
    out->rb_pinion = (double)p->rb_pinion * 1e-6;
    out->rb_wheel = (double)p->rb_wheel * 1e-6;
    out->pinion_ratio = (double)p->pinion_ratio / 65536.0;
    out->rms_ref = (double)p->rms_ref * 1e-3;
    out->impact_model = (int)p->impact_model;
    out->rms_model = (int)p->rms_model;
    rattle_ref_drag_from_params(&p->drag, &out->drag);
}

double calib_g_approx(double zeta)
{
    double z4 = zeta * zeta * zeta * zeta;
    return sqrt((1.0 - exp(-2.0 * CALIB_PI * zeta)) * (1.0 + 4.0 * z4) / (4.0 * CALIB_PI * zeta));
}

/* sqrt((1/pi) int_0^pi e^(-k s) (a sin s + 2 zeta cos s)^2 ds), k = 2 zeta / sqrt(1 - zeta^2),
 * a = (1 - 2 zeta^2) / sqrt(1 - zeta^2), in closed form:
 *   int e^-ks = E/k, int e^-ks cos 2s = k E/(k^2+4), int e^-ks sin 2s = 2E/(k^2+4), E = 1-e^-k pi
 */
double calib_g_exact(double zeta)
{
    double s = sqrt(1.0 - zeta * zeta);
    double k = 2.0 * zeta / s;
    double a = (1.0 - 2.0 * zeta * zeta) / s;
    double e = -expm1(-k * CALIB_PI);
    double i0 = e / k;
    double ic = k * e / (k * k + 4.0);
    double is = 2.0 * e / (k * k + 4.0);
    double integral = 0.5 * a * a * (i0 - ic) + 2.0 * a * zeta * is + 2.0 * zeta * zeta * (i0 + ic);
    return sqrt(integral / CALIB_PI);
}

void calib_coef(const calib_pair_si_t *p, calib_coef_t *out)
{
    out->omega_n = p->rb_wheel * sqrt(p->stiffness / p->inertia_w);
    out->omega_d = out->omega_n * sqrt(1.0 - p->zeta * p->zeta);
    out->c_g = 2.0 * p->zeta * sqrt(p->stiffness * p->inertia_w) / p->rb_wheel;
    out->g_approx = calib_g_approx(p->zeta);
    out->g_exact = calib_g_exact(p->zeta);
    out->g = (p->rms_model == (int)RATTLE_RMS_EXACT) ? out->g_exact : out->g_approx;
    out->c19 = out->omega_n * out->g * sqrt(2.0);
    out->c19_approx = out->omega_n * out->g_approx * sqrt(2.0);
    out->c19_exact = out->omega_n * out->g_exact * sqrt(2.0);
}

void calib_evaluate(const calib_pair_si_t *p, const calib_op_t *op, calib_eval_t *out)
{
    memset(out, 0, sizeof(*out));
    calib_coef(p, &out->coef);
    out->omega_p = op->shaft_speed * p->pinion_ratio;
    double dw_p = op->delta * p->pinion_ratio;
    out->omega_w = out->omega_p * p->rb_pinion / p->rb_wheel;
    out->big_omega = op->order * op->shaft_speed;
    rattle_ref_drag_torque(&p->drag, &op->oil, out->omega_w, op->oil_temp, &out->drag);
    out->a_w = p->rb_wheel * out->drag.total / p->inertia_w;
    out->crit = p->rb_wheel * out->drag.total / (p->rb_pinion * p->inertia_w);
    out->pinion_decel = dw_p * out->big_omega;
    double v_amp = p->rb_pinion * dw_p;
    rattle_ref_impact_t kin;
    rattle_ref_impact_t pap;
    rattle_ref_impact_eval(v_amp, out->big_omega, out->a_w, p->half_backlash,
                           (int)RATTLE_IMPACT_KINEMATIC, &kin);
    rattle_ref_impact_eval(v_amp, out->big_omega, out->a_w, p->half_backlash,
                           (int)RATTLE_IMPACT_PAPER, &pap);
    out->a_pinion = kin.a_pinion;
    out->rattle = kin.rattle;
    out->klass = kin.klass;
    out->ok = kin.ok && pap.ok;
    out->v_d_kinematic = kin.v_d;
    out->v_d_paper = pap.v_d;
    rattle_ref_rebound_t reb;
    rattle_ref_rebound_eval(v_amp, out->big_omega, out->a_w, p->half_backlash, p->zeta,
                            out->coef.omega_n, &reb);
    out->v_d_rebound = reb.v_d;
    out->rms_paper = pap.v_d * out->coef.omega_n * out->coef.g;
    out->rms_kinematic = kin.v_d * out->coef.omega_n * out->coef.g;
    out->rms_rebound = reb.rms;
    if (p->impact_model == (int)RATTLE_IMPACT_REBOUND) {
        out->v_d = reb.v_d;
        out->rms = reb.rms;
    } else {
        out->v_d = (p->impact_model == (int)RATTLE_IMPACT_KINEMATIC) ? kin.v_d : pap.v_d;
        out->rms = out->v_d * out->coef.omega_n * out->coef.g;
    }
}

/* Scale parameter `which` of (p, op) by f. */
static void scale(calib_pair_si_t *p, calib_op_t *op, int which, double f)
{
    switch (which) {
    case CALIB_S_B:
        p->half_backlash *= f;
        break;
    case CALIB_S_KG:
        p->stiffness *= f;
        break;
    case CALIB_S_IW:
        p->inertia_w *= f;
        break;
    case CALIB_S_ZETA:
        p->zeta *= f;
        break;
    case CALIB_S_RBW:
        p->rb_wheel *= f;
        break;
    case CALIB_S_RBP:
        p->rb_pinion *= f;
        break;
    default:
        op->delta *= f;
        break;
    }
}

static double rms_of(const calib_pair_si_t *p0, const calib_op_t *op0, int which, double f,
                     int model)
{
    calib_pair_si_t p = *p0;
    calib_op_t op = *op0;
    scale(&p, &op, which, f);
    p.impact_model = model;
    calib_eval_t e;
    calib_evaluate(&p, &op, &e);
    return e.rms;
}

void calib_sensitivities(const calib_pair_si_t *p, const calib_op_t *op, double rel,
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
            double rp = rms_of(p, op, i, hi, m);
            double rm = rms_of(p, op, i, lo, m);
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
    double z = p->zeta;
    double h = z * rel;
    double (*g)(double) = (p->rms_model == (int)RATTLE_RMS_EXACT) ? calib_g_exact : calib_g_approx;
    out[CALIB_S_ZETA].eq19 = (log(g(z + h)) - log(g(z - h))) / (log(z + h) - log(z - h));
}
