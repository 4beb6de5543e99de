/* rattle impact model: the rattle flag (Eq. 8), the impact speed v_d and the impact class.
 *
 * Tangential quantities at the mesh: V = r_bp dw (pinion speed amplitude), Omega = n_o omega_m,
 * A = V Omega (pinion deceleration amplitude), a_w = r_bw T_drag / I_w (drag deceleration of the
 * free wheel). Rattle iff A > a_w. Two dimensionless numbers fix the free flight (docs/physics.md):
 *   rho = a_w / A = sin(phi_s) (eps = 1 - rho is carried separately for accuracy near the
 *   threshold), beta = 2 b Omega / V (the backlash 2b in units of V / Omega).
 * With psi = Omega t - phi_s, the wheel's lead over the pinion in units of V / Omega is
 *   d(psi) = c (psi - sin psi) - rho (psi^2/2 - 1 + cos psi),  c = cos(phi_s),
 * and the relative speed (wheel - pinion) in units of V is u = d'(psi).
 *   double-sided: d reaches beta first (coast flank hit), v_d = V u there;
 *   single-sided: d returns to 0 first (drive flank hit), v_d = -V u there.
 * Paper model (Eq. 19, triangle reading): v_d = sqrt(4 b (A - a_w)) = V sqrt(2 beta eps); its
 * class is still taken from the kinematics.
 * Rebound model: v_d = the paper's v_d times ratio(rho, beta, zeta, kappa) =
 * u_rebound / sqrt(2 beta eps), where u_rebound is the mean dominant impact speed of the steady
 * orbit of the backlash oscillator whose contacts are damped mesh oscillations of finite duration
 * (kappa = omega_n / Omega, docs/physics.md), quadrilinear in tables generated on the host
 * (impact_rebound_table.h); the paper's v_d is the scale because it is continuous in rho and
 * beta (the kinematic v_d jumps at the single/double-sided boundary, the orbit's does not). The
 * RMS then carries the window factor W of rattle_impact_window(). The class stays the kinematic
 * one.
 *
 * The kinematic solver (impact_kinematic.c) is closed-form in the number of excitation cycles and
 * uses Newton (Halley for the lead) iterations safeguarded by bisection (at most
 * RATTLE_IMPACT_MAX_ITER per root) in int64 Q24.39. */
#ifndef RATTLE_IMPACT_H
#define RATTLE_IMPACT_H

#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/gear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Impact class; values are stable (they travel on the bus). */
typedef enum rattle_impact_class {
    RATTLE_IMPACT_NONE = 0,   /* no rattle: A <= a_w, the wheel follows the pinion */
    RATTLE_IMPACT_SINGLE = 1, /* single-sided: the pinion catches the wheel on the drive flank */
    RATTLE_IMPACT_DOUBLE =
        2 /* double-sided: the wheel crosses the backlash, hits the coast flank */
} rattle_impact_class_t;

/* Largest Newton/bisection iterations per root; a root not met within it gives
 * RATTLE_ERR_NO_CONVERGE. */
#define RATTLE_IMPACT_MAX_ITER 48u
/* Smallest rho (a_w / A) the kinematic solver accepts, 2^-26 = 1.5e-8 (RATTLE_ERR_DOMAIN below). */
#define RATTLE_IMPACT_RHO_MIN_Q62 ((uint64_t)1 << 36)
/* Largest beta accepted, 2^23 (larger values saturate: the case is then single-sided). */
#define RATTLE_IMPACT_BETA_MAX_Q40 ((uint64_t)1 << 63)

/* Result of the dimensionless kinematic solver. */
typedef struct rattle_impact_nd {
    uint8_t klass;        /* rattle_impact_class_t (SINGLE or DOUBLE) */
    uint8_t regime;       /* 1: one excursion (no maximum of the lead on the falling pinion
                             half-cycles); 2: several cycles (docs/physics.md) */
    uint16_t iterations;  /* Newton/bisection iterations used, all roots */
    uint32_t cycle;       /* excitation cycle of the impact after separation (0 = first) */
    rattle_log2_t log2_u; /* log2(v_d / V), Q7.24 */
} rattle_impact_nd_t;

/* Dimensionless free-flight solve. eps_q62 = 1 - rho in UQ2.62 (0 < eps < 1, rho >= 2^-26),
 * beta_q40 = beta in UQ24.40 (> 0; values >= 2^23 are treated as 2^23). Returns RATTLE_OK,
 * RATTLE_ERR_NULL, RATTLE_ERR_DOMAIN (eps or beta out of domain, out zeroed) or
 * RATTLE_ERR_NO_CONVERGE (out zeroed). */
rattle_err_t rattle_impact_solve_nd(uint64_t eps_q62, uint64_t beta_q40, rattle_impact_nd_t *out);

/* Inputs of one impact evaluation, all UQ32.32. */
typedef struct rattle_impact_in {
    rattle_uq32_t v_amp;        /* V = r_bp dw, m/s */
    rattle_uq32_t omega;        /* Omega = n_o omega_m, rad/s */
    rattle_uq32_t a_w;          /* drag deceleration r_bw T_drag / I_w, m/s^2 */
    rattle_uq32_t backlash_q64; /* b in m, UQ0.64 (rattle_gear_coef_t.backlash_q64) */
    uint32_t zeta_q30;          /* zeta, UQ2.30 (rebound model only; rattle_gear_zeta_q30()) */
    rattle_uq32_t omega_n;      /* mesh natural frequency, rad/s (rebound model only; > 0) */
} rattle_impact_in_t;

/* Result of one impact evaluation. */
typedef struct rattle_impact {
    uint8_t rattle;    /* 1 iff A > a_w (Eq. 8) */
    uint8_t klass;     /* rattle_impact_class_t */
    uint8_t regime;    /* as rattle_impact_nd_t (0 without rattle, and for the paper and rebound
                          models, which read the class from its tabulated boundary) */
    uint8_t uncertain; /* rebound model: 1 if the table cell of this point holds an irregular
                          orbit (v_d may be off by more than 10 %), else 0 */
    uint32_t cycle;    /* as rattle_impact_nd_t */
    rattle_uq32_t a_pinion;   /* A = V Omega, m/s^2, UQ32.32 (saturated) */
    rattle_uq32_t v_d;        /* impact speed, m/s, UQ32.32 (0 without rattle) */
    rattle_log2_t log2_v_d;   /* log2(v_d / (m/s)), Q7.24 (INT32_MIN without rattle) */
    rattle_log2_t log2_ratio; /* rebound model: log2(v_d / v_d paper), Q7.24 (else 0) */
    int16_t press; /* rebound model: F / A pressing into the flank at the impact, Q1.14 (else 0) */
    int16_t side;  /* rebound model: mean flank sign, Q1.14 (+1 coast, -1 drive; else 0) */
    /* paper and rebound models, with rattle: the logs the window factor reads again
     * (rattle_impact_window_of), Q7.24; INT32_MIN when not taken (no rattle, kinematic model,
     * a_w = 0, omega_n = 0) */
    rattle_log2_t log2_a;       /* log2(A / (m/s^2)) */
    rattle_log2_t log2_a_w;     /* log2(a_w / (m/s^2)) */
    rattle_log2_t log2_omega_n; /* log2(omega_n / (rad/s)) */
} rattle_impact_t;

/* Rebound corrections at one point (rattle_impact_rebound_lookup). */
typedef struct rattle_impact_rebound {
    rattle_log2_t log2_ratio; /* log2(u_rebound / sqrt(2 beta eps)), Q7.24: -12 .. +4 */
    int16_t press;            /* F / A at the dominant impact, Q1.14 (-2 .. 2) */
    int16_t side;             /* mean flank sign, Q1.14 (-1 .. 1) */
    uint8_t klass;     /* rattle_impact_class_t of the kinematic model, from its tabulated boundary
                          sqrt(rho*)(beta) (beta clamped to 2^-9 .. 8); NONE on error */
    uint8_t uncertain; /* 1 if the table cell of the point (after clamping) has a corner node
                          with an irregular orbit (cv > 0.10, docs/physics.md), else 0 (also on
                          error) */
} rattle_impact_rebound_t;

/* Table lookup of the rebound corrections for eps = 1 - rho (UQ2.62, 0 < eps <= 1), beta
 * (UQ24.40, > 0; clamped to the grid 2^-9 .. 4), zeta (UQ2.30, clamped to 0.01 .. 0.2) and
 * log2 kappa = log2(omega_n / Omega) (Q7.24, clamped to 2 .. 10). Returns RATTLE_OK,
 * RATTLE_ERR_NULL or RATTLE_ERR_DOMAIN (out zeroed). */
rattle_err_t rattle_impact_rebound_lookup(uint64_t eps_q62, uint64_t beta_q40, uint32_t zeta_q30,
                                          rattle_log2_t log2_kappa, rattle_impact_rebound_t *out);

/* The same lookup from sqrt(rho) in Q31 (0 .. 2^31 = 1) and log2 beta in Q7.24 (the
 * per-update path, which has both in the log domain and needs no 128-bit division). Returns
 * RATTLE_OK, RATTLE_ERR_NULL or RATTLE_ERR_DOMAIN (sqrt_rho above 1 or log2_beta INT32_MIN, out
 * zeroed). */
rattle_err_t rattle_impact_rebound_lookup_log(uint32_t sqrt_rho_q31, rattle_log2_t log2_beta,
                                              uint32_t zeta_q30, rattle_log2_t log2_kappa,
                                              rattle_impact_rebound_t *out);

/* Inputs of the impact window factor. */
typedef struct rattle_impact_window_in {
    uint32_t zeta_q30;      /* zeta, UQ2.30 (clamped to 0.01 .. 0.2) */
    rattle_log2_t log2_v_d; /* log2(v_d / (m/s)), Q7.24 */
    rattle_uq32_t omega_n;  /* natural frequency, rad/s, UQ32.32 (> 0) */
    rattle_uq32_t a_pinion; /* A = V Omega, m/s^2, UQ32.32 (> 0) */
    rattle_uq32_t a_w;      /* drag deceleration, m/s^2, UQ32.32 */
    int16_t press;          /* F / A, Q1.14 (rattle_impact_t.press) */
    int16_t side;           /* flank sign, Q1.14 (rattle_impact_t.side) */
} rattle_impact_window_in_t;

/* log2 W (Q7.24) of the impact window with the forced motion superposed:
 *   W^2 = 1 + 2 q c1 + q^2 c2 + 2 w c0 + 2 q w c3 + w^2 c4, q = press A / (v_d omega_n),
 *   w = side a_w / (v_d omega_n) (each clamped to +-2), c_i(zeta) interpolated in Q3.28,
 *   W^2 in Q4.28 clamped at 2^-20; RMS = v_d omega_n g_exact(zeta) W. Returns RATTLE_OK,
 *   RATTLE_ERR_NULL or RATTLE_ERR_DOMAIN (A or omega_n zero; *log2_w = 0). */
rattle_err_t rattle_impact_window(const rattle_impact_window_in_t *in, rattle_log2_t *log2_w);

/* The same factor from an evaluation's result (rattle_impact_eval with the paper or rebound
 * model, which took the logs of A, a_w and omega_n already) and zeta (UQ2.30): equal to
 * rattle_impact_window() of the same inputs, without taking those logs again (the per-update
 * path). Returns RATTLE_OK, RATTLE_ERR_NULL or RATTLE_ERR_DOMAIN (no logs in `im`: no rattle,
 * the kinematic model, or omega_n = 0; *log2_w = 0). */
rattle_err_t rattle_impact_window_of(const rattle_impact_t *im, uint32_t zeta_q30,
                                     rattle_log2_t *log2_w);

/* Evaluate the flag, the class and v_d by `model` (rattle_impact_model_t). Returns RATTLE_OK,
 * RATTLE_ERR_NULL, RATTLE_ERR_ABOVE_MAX (model), RATTLE_ERR_OVERFLOW (A does not fit UQ32.32),
 * or the solver's error; on error out->v_d = 0, out->klass = NONE and only out->rattle is
 * meaningful if the flag itself was computed (A fitted). Built with RATTLE_NO_KINEMATIC (the ECU
 * configuration, docs/porting.md) the kinematic model gives RATTLE_ERR_NOT_BUILT. */
rattle_err_t rattle_impact_eval(const rattle_impact_in_t *in, uint8_t model, rattle_impact_t *out);

/* Name of an impact model for readouts and reports: "paper", "kinematic", "rebound", or "?"
 * for a value outside rattle_impact_model_t. */
const char *rattle_impact_model_name(uint8_t model);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_IMPACT_H */
