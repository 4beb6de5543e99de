/* Analytic predictions the simulation is compared with, in double precision (physics.md):
 * the paper's Eq. 18-19 and the exact free-flight kinematics. These are the simulator's own
 * straightforward transcription; the library's fixed-point implementation is compared in
 * validate (lib_models.c). */
#ifndef RATTLE_SIM_PREDICT_H
#define RATTLE_SIM_PREDICT_H

/* Inputs of the analytic models, SI. */
typedef struct sim_pred_in {
    double inertia_w, stiffness, zeta, half_backlash, rb_pinion, rb_wheel;
    double drag_torque; /* N m on the wheel */
    double dw_pinion;   /* pinion speed amplitude, rad/s */
    double omega_exc;   /* excitation frequency Omega, rad/s */
} sim_pred_in_t;

typedef struct sim_pred_out {
    double A;             /* pinion tangential deceleration amplitude r_bp dw Omega, m/s^2 */
    double a_w;           /* drag deceleration r_bw T / I_w, m/s^2 */
    double wn;            /* omega_n, rad/s */
    int cls;              /* 0 none, 1 single-sided, 2 double-sided (kinematic) */
    double vd_eq19;       /* sqrt(4 b (A - a_w)), m/s (0 if no rattle) */
    double vd_kin;        /* exact free-flight kinematics, m/s (0 if no rattle) */
    double rms_eq19;      /* vd_eq19 omega_n g(zeta), m/s^2 */
    double rms_kin;       /* vd_kin omega_n g(zeta), m/s^2 */
    double rms_kin_exact; /* vd_kin omega_n g_exact(zeta), m/s^2 */
} sim_pred_out_t;

/* The paper's g(zeta) = sqrt((1 - e^(-2 pi zeta)) (1 + 4 zeta^4) / (4 pi zeta)). */
double sim_g_zeta(double zeta);

/* The exact RMS over [0, pi/omega_d] of the homogeneous impact response per unit v_d omega_n. */
double sim_g_zeta_exact(double zeta);

/* Evaluate both models. */
void sim_predict(const sim_pred_in_t *in, sim_pred_out_t *out);

#endif /* RATTLE_SIM_PREDICT_H */
