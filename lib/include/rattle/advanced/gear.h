/* rattle gear-pair coefficients ("Eq. 19 coefficients") from SI parameters, fixed point.
 *
 * Dimensionally consistent form (docs/physics.md): omega_n = r_bw sqrt(k_g / I_w),
 * omega_d = omega_n sqrt(1 - zeta^2), c_g = 2 zeta sqrt(k_g I_w) / r_bw, and the RMS of the
 * first-half-period impact acceleration RMS = v_d * omega_n * g(zeta), with either the paper's
 * approximation g(zeta) = sqrt((1 - e^(-2 pi zeta)) (1 + 4 zeta^4) / (4 pi zeta)) or the exact
 * closed-form integral g_exact(zeta). C19 = omega_n g(zeta) sqrt(2) (RMS = k_d C19 sqrt(b)).
 * The Eq. 8 threshold: rattle iff r_bp dw Omega > a_w = r_bw T_drag / I_w.
 *
 * Formats: UQ32.32 (uint64_t, [0, 4.29e9), LSB 2^-32 = 2.3e-10) for every wide physical value;
 * UQ2.30 (uint32_t, [0, 4), LSB 9.3e-10) for the dimensionless factors g; log2 values in Q7.24. */
#ifndef RATTLE_GEAR_H
#define RATTLE_GEAR_H

#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Unsigned Q32.32: [0, 4294967296), LSB 2^-32 = 2.33e-10. */
typedef uint64_t rattle_uq32_t;
#define RATTLE_UQ32_FRAC 32u
#define RATTLE_UQ32_ONE  ((rattle_uq32_t)1 << 32)

/* Documented ranges of rattle_gear_params_t (inclusive), checked by rattle_gear_check(). */
#define RATTLE_GEAR_INERTIA_MIN   100000u   /* I_w, 1e-9 kg m^2 (1e-4 kg m^2) */
#define RATTLE_GEAR_INERTIA_MAX   10000000u /* (1e-2 kg m^2) */
#define RATTLE_GEAR_STIFFNESS_MIN 50000000u /* k_g, N/m */
#define RATTLE_GEAR_STIFFNESS_MAX 1000000000u
#define RATTLE_GEAR_ZETA_MIN      10000u  /* zeta, 1e-6 (0.01) */
#define RATTLE_GEAR_ZETA_MAX      200000u /* (0.2) */
#define RATTLE_GEAR_BACKLASH_MIN  5000u   /* b, 1e-9 m (5 um) */
#define RATTLE_GEAR_BACKLASH_MAX  300000u /* (300 um) */
#define RATTLE_GEAR_RB_MIN        10000u  /* r_bp, r_bw, 1e-6 m (10 mm) */
#define RATTLE_GEAR_RB_MAX        150000u /* (150 mm) */
#define RATTLE_GEAR_RATIO_MIN     6553u   /* pinion_ratio UQ16.16 (0.09999) */
#define RATTLE_GEAR_RATIO_MAX     655360u /* (10) */
#define RATTLE_GEAR_RMS_REF_MIN   1u      /* RMS_ref, 1e-3 m/s^2 */
#define RATTLE_GEAR_RMS_REF_MAX   4000000000u
#define RATTLE_GEAR_TEETH_MIN     6u
#define RATTLE_GEAR_TEETH_MAX     400u
#define RATTLE_GEAR_MODULE_MIN    250u /* module, 1e-6 m */
#define RATTLE_GEAR_MODULE_MAX    50000u
#define RATTLE_GEAR_ALPHA_MIN     244346u /* pressure angle, 1e-6 rad (14 deg) */
#define RATTLE_GEAR_ALPHA_MAX     436332u /* (25 deg) */

/* Coefficients of one gear pair: everything a per-pair update needs (the parameters it uses are
 * copied in, so a calibration image of coefficients is self-contained). */
typedef struct rattle_gear_coef {
    /* parameters, as in rattle_gear_params_t (units there) */
    uint32_t rb_pinion;        /* r_bp, 1e-6 m */
    uint32_t rb_wheel;         /* r_bw, 1e-6 m */
    uint32_t half_backlash;    /* b, 1e-9 m */
    uint32_t pinion_ratio;     /* pinion speed / measured shaft speed, UQ16.16 */
    uint32_t rms_ref;          /* RMS_ref, 1e-3 m/s^2 */
    uint8_t impact_model;      /* rattle_impact_model_t */
    uint8_t rms_model;         /* rattle_rms_model_t */
    uint8_t reserved0;         /* 0 */
    uint8_t reserved1;         /* 0 */
    rattle_drag_params_t drag; /* drag of the wheel (rattle/advanced/drag.h) */
    /* derived */
    rattle_uq32_t omega_n;         /* natural frequency r_bw sqrt(k_g/I_w), rad/s: ~700 .. 4.8e5 */
    rattle_uq32_t omega_d;         /* damped natural frequency omega_n sqrt(1-zeta^2), rad/s */
    rattle_uq32_t c_g;             /* mesh damping 2 zeta sqrt(k_g I_w)/r_bw, N s/m: ~9 .. 1.3e5 */
    uint32_t g_approx;             /* paper's g(zeta), UQ2.30: 0.53 .. 0.71 */
    uint32_t g_exact;              /* exact first-half-period RMS factor, UQ2.30: 0.53 .. 0.71 */
    rattle_uq32_t c19;             /* C19 = omega_n g sqrt 2 (g of rms_model), 1/s: ~500 .. 4.8e5 */
    rattle_uq32_t aw_per_torque;   /* r_bw / I_w, 1/(kg m): 1 .. 1500 (a_w = T_drag * this) */
    rattle_uq32_t crit_per_torque; /* r_bw / (r_bp I_w), 1/(kg m^2): 6.7 .. 1.5e5
                                      (theta_ddot_crit = T_drag * this, rad/s^2, Eq. 8) */
    rattle_uq32_t rb_pinion_m;     /* r_bp in m, UQ32.32 (V = r_bp * dw) */
    rattle_uq32_t backlash_q64;    /* b in m, UQ0.64 (LSB 5.4e-20 m) */
    uint32_t wheel_per_pinion;     /* omega_w / omega_p = r_bp / r_bw, UQ8.24: 0.067 .. 15 */
    rattle_log2_t log2_omega_n_g;  /* log2(omega_n * g / (1/s)), g of rms_model, Q7.24 */
    rattle_log2_t log2_rms_ref;    /* log2(RMS_ref / (m/s^2)), Q7.24 */
    rattle_log2_t log2_4b;         /* log2(4 b / m), Q7.24 (paper impact model) */
    rattle_log2_t log2_omega_n;    /* log2(omega_n / (rad/s)), Q7.24: 9.4 .. 18.9 (rebound model:
                                      kappa and the window, no log per update) */
} rattle_gear_coef_t;

/* Check every field of a gear pair against the ranges of rattle/advanced/params.h (and the drag
 * parameters through rattle_drag_check()). Returns RATTLE_OK, RATTLE_ERR_NULL (params NULL) or
 * the first failing field in *diag (diag may be NULL): RATTLE_ERR_BELOW_MIN / ABOVE_MAX;
 * impact_model / rms_model outside their enum give ABOVE_MAX. diag->index is left 0. */
rattle_err_t rattle_gear_check(const rattle_gear_params_t *params, rattle_diag_t *diag);

/* Check params and derive the coefficients in fixed point (on-target path). On error *coef is
 * zeroed and *diag names the field. Relative error against the double reference: see
 * docs/physics.md (measured by tests/accuracy). */
rattle_err_t rattle_gear_coef_init(const rattle_gear_params_t *params, rattle_gear_coef_t *coef,
                                   rattle_diag_t *diag);

/* zeta of a pair recovered from its coefficients, zeta = c_g (r_bw / I_w) r_bw / (2 omega_n),
 * UQ2.30 (0.01 .. 0.2 for checked parameters; relative error below 1e-6, limited by the UQ32.32
 * rounding of c_g). 0 for NULL or omega_n == 0. */
uint32_t rattle_gear_zeta_q30(const rattle_gear_coef_t *c);

/* The paper's g(zeta) for zeta in 1e-6 units (10000 .. 200000), UQ2.30. Out of range:
 * RATTLE_ERR_BELOW_MIN / ABOVE_MAX with *g = 0. */
rattle_err_t rattle_gear_g_approx(uint32_t zeta_u, uint32_t *g);

/* The exact RMS factor g_exact(zeta) = sqrt((1/pi) int_0^pi e^(-2 lambda s)
 * (a sin s + 2 zeta cos s)^2 ds), lambda = zeta/sqrt(1-zeta^2), a = (1-2 zeta^2)/sqrt(1-zeta^2);
 * zeta and errors as rattle_gear_g_approx(). UQ2.30. */
rattle_err_t rattle_gear_g_exact(uint32_t zeta_u, uint32_t *g);

/* Base radius r_b = m z cos(alpha) / 2 from teeth z (6 .. 400), module m in 1e-6 m
 * (250 .. 50000) and pressure angle alpha in 1e-6 rad (0.2443 .. 0.4363 rad = 14 .. 25 deg),
 * rounded to 1e-6 m. Errors name RATTLE_FIELD_TEETH / MODULE / PRESSURE_ANGLE with
 * BELOW_MIN / ABOVE_MAX; a result outside 10000 .. 150000 um gives RATTLE_FIELD_RB_PINION with
 * BELOW_MIN / ABOVE_MAX (the caller re-labels it for the wheel). */
rattle_err_t rattle_gear_base_radius(uint32_t teeth, uint32_t module_um, uint32_t alpha_urad,
                                     uint32_t *rb_um, rattle_diag_t *diag);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_GEAR_H */
