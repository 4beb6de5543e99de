/* Double-precision design model of one gear pair at an operating point: coefficients, drag,
 * Eq. 8 threshold, impact speed and RMS, and the sensitivities d ln RMS / d ln p. */
#ifndef RATTLE_CALIB_MODEL_H
#define RATTLE_CALIB_MODEL_H

#include "rattle/params.h"
#include "rattle_ref/ref_drag.h"

/* SI parameters of a pair (as the library will see them: from the integer params). */
typedef struct calib_pair_si {
    double inertia_w;     /* kg m^2 */
    double stiffness;     /* N/m */
    double zeta;          /* 1 */
    double half_backlash; /* m */
    double rb_pinion;     /* m */
    double rb_wheel;      /* m */
    double pinion_ratio;  /* 1 */
    double rms_ref;       /* m/s^2 */
    int impact_model;     /* rattle_impact_model_t */
    int rms_model;        /* rattle_rms_model_t */
    rattle_ref_drag_t drag;
} calib_pair_si_t;

/* Operating point. */
typedef struct calib_op {
    double shaft_speed; /* measured shaft speed omega_m, rad/s */
    double delta;       /* order amplitude of the measured shaft, rad/s */
    double order;       /* n_o = 2 cylinders / strokes */
    double oil_temp;    /* degC */
    rattle_ref_oil_t oil;
} calib_op_t;

typedef struct calib_coef {
    double omega_n;    /* rad/s */
    double omega_d;    /* rad/s */
    double c_g;        /* N s/m */
    double g_approx;   /* paper's g(zeta) */
    double g_exact;    /* exact first-half-period RMS factor */
    double g;          /* of rms_model */
    double c19;        /* omega_n g sqrt 2, 1/s */
    double c19_approx; /* with g_approx */
    double c19_exact;  /* with g_exact */
} calib_coef_t;

typedef struct calib_eval {
    calib_coef_t coef;
    double omega_p;   /* pinion speed, rad/s */
    double omega_w;   /* wheel speed, rad/s */
    double big_omega; /* excitation frequency, rad/s */
    rattle_ref_drag_out_t drag;
    double a_w;           /* drag deceleration at the mesh, m/s^2 */
    double crit;          /* theta_ddot_crit (Eq. 8), rad/s^2 */
    double pinion_decel;  /* dw_p Omega, rad/s^2 (compare with crit) */
    double a_pinion;      /* A = r_bp dw_p Omega, m/s^2 */
    int rattle;           /* 1 iff A > a_w */
    int klass;            /* rattle_impact_class_t of the kinematics */
    double v_d_paper;     /* m/s */
    double v_d_kinematic; /* m/s */
    double v_d_rebound;   /* m/s (rebound orbit, ref/ref_rebound.c) */
    double rms_paper;     /* v_d_paper omega_n g, m/s^2 */
    double rms_kinematic; /* v_d_kinematic omega_n g, m/s^2 */
    double rms_rebound;   /* v_d_rebound omega_n g_exact W, m/s^2 (the accurate model) */
    double v_d;           /* of impact_model */
    double rms;           /* v_d omega_n g, m/s^2 */
    int ok;               /* 1 if the kinematic solve converged */
} calib_eval_t;

void calib_pair_from_params(const rattle_gear_params_t *p, calib_pair_si_t *out);
double calib_g_approx(double zeta);
double calib_g_exact(double zeta);
void calib_coef(const calib_pair_si_t *p, calib_coef_t *out);
void calib_evaluate(const calib_pair_si_t *p, const calib_op_t *op, calib_eval_t *out);

/* Parameters of the sensitivity table. */
typedef enum calib_sens_param {
    CALIB_S_B = 0,
    CALIB_S_KG,
    CALIB_S_IW,
    CALIB_S_ZETA,
    CALIB_S_RBW,
    CALIB_S_RBP,
    CALIB_S_DW,
    CALIB_S_COUNT
} calib_sens_param_t;

typedef struct calib_sens {
    const char *name; /* parameter */
    int has_eq19;     /* 1 if Eq. 19 gives an analytic value */
    double eq19;      /* Eq. 19 at fixed k_d (v_d = k_d sqrt(2b)) */
    double paper;     /* central difference through the paper model (drag re-evaluated) */
    double kinematic; /* central difference through the exact kinematics */
} calib_sens_t;

/* d ln RMS / d ln p by central differences of +-rel (e.g. 1e-3). */
void calib_sensitivities(const calib_pair_si_t *p, const calib_op_t *op, double rel,
                         calib_sens_t out[CALIB_S_COUNT]);

#endif
