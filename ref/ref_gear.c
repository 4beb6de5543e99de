/* Double-precision reference of the gear-pair coefficients. */
#include "rattle_ref/ref_gear.h"

#include <math.h>
#include <string.h>

#define REF_PI 3.14159265358979323846

double rattle_ref_g_approx(double zeta)
{
    double z4 = zeta * zeta * zeta * zeta;
    return sqrt(-expm1(-2.0 * REF_PI * zeta) * (1.0 + 4.0 * z4) / (4.0 * REF_PI * zeta));
}

double rattle_ref_g_exact(double zeta)
{
    double s1 = sqrt(1.0 - zeta * zeta);
    double p = 2.0 * zeta / s1;
    double a = (1.0 - 2.0 * zeta * zeta) / s1;
    double e = -expm1(-p * REF_PI);
    double q = p * p + 4.0;
    double iss = 2.0 * e / (p * q);
    double icc = e * (p * p + 2.0) / (p * q);
    double isc = e / q;
    return sqrt((a * a * iss + 4.0 * zeta * zeta * icc + 4.0 * a * zeta * isc) / REF_PI);
}

double rattle_ref_g_numeric(double zeta, int n)
{
    /* x''(tau) / (v_d omega_n) over s = omega_d tau in [0, pi] */
    double s1 = sqrt(1.0 - zeta * zeta);
    double lam = zeta / s1;
    double a = (1.0 - 2.0 * zeta * zeta) / s1;
    double h = REF_PI / (double)n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        double s = h * (double)i;
        double f = exp(-lam * s) * (a * sin(s) + 2.0 * zeta * cos(s));
        double w = (i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0);
        sum += w * f * f;
    }
    return sqrt(sum * h / 3.0 / REF_PI);
}

double rattle_ref_base_radius(double teeth, double module_m, double alpha_rad)
{
    return module_m * teeth * cos(alpha_rad) / 2.0;
}

void rattle_ref_gear_derive(rattle_ref_gear_t *g)
{
    g->omega_n = g->rb_w * sqrt(g->stiffness / g->inertia_w);
    g->omega_d = g->omega_n * sqrt(1.0 - g->zeta * g->zeta);
    g->c_g = 2.0 * g->zeta * sqrt(g->stiffness * g->inertia_w) / g->rb_w;
    g->g_approx = rattle_ref_g_approx(g->zeta);
    g->g_exact = rattle_ref_g_exact(g->zeta);
    g->g = (g->rms_model == RATTLE_RMS_EXACT) ? g->g_exact : g->g_approx;
    g->c19 = g->omega_n * g->g * sqrt(2.0);
    g->aw_per_torque = g->rb_w / g->inertia_w;
    g->crit_per_torque = g->rb_w / (g->rb_p * g->inertia_w);
}

void rattle_ref_gear_from_params(const rattle_gear_params_t *p, rattle_ref_gear_t *o)
{
    memset(o, 0, sizeof(*o));
    o->inertia_w = (double)p->inertia_w * 1e-9;
    o->stiffness = (double)p->stiffness;
    o->zeta = (double)p->zeta * 1e-6;
    o->b = (double)p->half_backlash * 1e-9;
    o->rb_p = (double)p->rb_pinion * 1e-6;
    o->rb_w = (double)p->rb_wheel * 1e-6;
    o->ratio = (double)p->pinion_ratio / 65536.0;
    o->rms_ref = (double)p->rms_ref * 1e-3;
    o->impact_model = p->impact_model;
    o->rms_model = p->rms_model;
    rattle_ref_drag_from_params(&p->drag, &o->drag);
    rattle_ref_gear_derive(o);
}

static uint64_t ref_uq(double x, int frac)
{
    double v = nearbyint(ldexp(x, frac));
    if (v <= 0.0) {
        return 0u;
    }
    if (v >= 18446744073709551615.0) {
        return UINT64_MAX;
    }
    return (uint64_t)v;
}

static int32_t ref_l2(double x)
{
    return (int32_t)nearbyint(ldexp(log2(x), 24));
}

void rattle_ref_gear_to_coef(const rattle_gear_params_t *p, rattle_gear_coef_t *c)
{
    rattle_ref_gear_t r;
    rattle_ref_gear_from_params(p, &r);
    /* the parameter fields as the library copies them (zeroed if p fails rattle_gear_check);
     * every derived field is overwritten below from double arithmetic */
    (void)rattle_gear_coef_init(p, c, NULL);
    /* the coefficients' g: exact for the exact RMS model and for the rebound impact model (its
     * window factor is relative to the exact g), as rattle_gear_coef_init chooses it */
    double g = ((p->rms_model == RATTLE_RMS_EXACT) || (p->impact_model == RATTLE_IMPACT_REBOUND))
                   ? r.g_exact
                   : r.g_approx;
    c->omega_n = ref_uq(r.omega_n, 32);
    c->omega_d = ref_uq(r.omega_d, 32);
    c->c_g = ref_uq(r.c_g, 32);
    c->g_approx = (uint32_t)ref_uq(r.g_approx, 30);
    c->g_exact = (uint32_t)ref_uq(r.g_exact, 30);
    c->c19 = ref_uq(r.omega_n * g * sqrt(2.0), 32);
    c->aw_per_torque = ref_uq(r.aw_per_torque, 32);
    c->crit_per_torque = ref_uq(r.crit_per_torque, 32);
    c->rb_pinion_m = ref_uq(r.rb_p, 32);
    c->backlash_q64 = ref_uq(r.b, 64);
    c->wheel_per_pinion = (uint32_t)ref_uq(r.rb_p / r.rb_w, 24);
    c->log2_omega_n_g = ref_l2(r.omega_n * g);
    c->log2_rms_ref = ref_l2(r.rms_ref);
    c->log2_4b = ref_l2(4.0 * r.b);
    c->log2_omega_n = ref_l2(r.omega_n);
}
