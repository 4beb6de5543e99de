/* Double-precision reference of rattle/advanced/gear.h: gear-pair coefficients in SI. Host only.
 * Also rounds the double coefficients to the formats of rattle_gear_coef_t (the reference the
 * fixed-point rattle_gear_coef_init is tested against). rattle-calib's design report is built on
 * these functions. */
#ifndef RATTLE_REF_GEAR_H
#define RATTLE_REF_GEAR_H

#include "rattle/advanced/gear.h"
#include "rattle/advanced/params.h"
#include "rattle_ref/ref_drag.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One gear pair in SI with its derived coefficients. */
typedef struct rattle_ref_gear {
    double inertia_w; /* kg m^2 */
    double stiffness; /* N/m */
    double zeta;      /* 1 */
    double b;         /* half backlash, m */
    double rb_p;      /* m */
    double rb_w;      /* m */
    double ratio;     /* pinion speed / measured shaft speed */
    double rms_ref;   /* m/s^2 */
    int impact_model; /* rattle_impact_model_t */
    int rms_model;    /* rattle_rms_model_t */
    rattle_ref_drag_t drag;
    double omega_n;         /* rad/s */
    double omega_d;         /* rad/s */
    double c_g;             /* N s/m */
    double g_approx;        /* paper's g(zeta) */
    double g_exact;         /* exact first-half-period RMS factor */
    double g;               /* g of rms_model */
    double c19;             /* omega_n g sqrt 2, 1/s */
    double aw_per_torque;   /* r_bw / I_w, 1/(kg m) */
    double crit_per_torque; /* r_bw / (r_bp I_w), 1/(kg m^2) */
} rattle_ref_gear_t;

/* The paper's g(zeta) = sqrt((1 - e^(-2 pi zeta)) (1 + 4 zeta^4) / (4 pi zeta)). */
double rattle_ref_g_approx(double zeta);
/* Exact factor, closed form (docs/physics.md). */
double rattle_ref_g_exact(double zeta);
/* Exact factor by Simpson integration of the acceleration squared (n intervals, even). */
double rattle_ref_g_numeric(double zeta, int n);

/* Base radius m z cos(alpha) / 2, m. */
double rattle_ref_base_radius(double teeth, double module_m, double alpha_rad);

/* Integer parameters to SI and the coefficients (no range check). */
void rattle_ref_gear_from_params(const rattle_gear_params_t *p, rattle_ref_gear_t *out);

/* Recompute the derived coefficients (omega_n .. crit_per_torque) of g from its SI parameters
 * (inertia_w, stiffness, zeta, rb_p, rb_w, rms_model), e.g. after scaling one of them. */
void rattle_ref_gear_derive(rattle_ref_gear_t *g);

/* The fixed-point coefficient struct computed in double and rounded to its formats (g of the
 * exact model for rms_model EXACT or impact_model REBOUND, as the library chooses it); the
 * parameter fields as rattle_gear_coef_init copies them. p must pass rattle_gear_check (else
 * the parameter fields are 0). */
void rattle_ref_gear_to_coef(const rattle_gear_params_t *p, rattle_gear_coef_t *coef);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_GEAR_H */
