/* rattle-calib's design figures of one gear pair at an operating point, in double, built on the
 * library's double reference (ref/) alone: coefficients (rattle_ref_gear_t), drag
 * (rattle_ref_drag_torque), the Eq. 8 threshold and the impact of each model
 * (rattle_ref_impact_eval, rattle_ref_rebound_eval), and the sensitivities d ln RMS / d ln p. */
#ifndef RATTLE_CALIB_EVAL_H
#define RATTLE_CALIB_EVAL_H

#include "rattle_ref/ref_drag.h"
#include "rattle_ref/ref_gear.h"

/* Operating point. */
typedef struct calib_op {
    double shaft_speed; /* measured shaft speed omega_m, rad/s */
    double delta;       /* order amplitude of the measured shaft, rad/s */
    double order;       /* n_o = 2 cylinders / strokes */
    double oil_temp;    /* degC */
    rattle_ref_oil_t oil;
} calib_op_t;

typedef struct calib_eval {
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
    double rms;           /* of impact_model, m/s^2 */
    int ok;               /* 1 if the kinematic and paper solves converged */
} calib_eval_t;

/* The figures of pair g (ref/ coefficients) at op. */
void calib_evaluate(const rattle_ref_gear_t *g, const calib_op_t *op, calib_eval_t *out);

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

/* d ln RMS / d ln p by central differences of +-rel (e.g. 1e-3); the coefficients of each
 * scaled pair are re-derived by rattle_ref_gear_derive. */
void calib_sensitivities(const rattle_ref_gear_t *g, const calib_op_t *op, double rel,
                         calib_sens_t out[CALIB_S_COUNT]);

#endif
