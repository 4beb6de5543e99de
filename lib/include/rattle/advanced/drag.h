/* rattle drag on a free wheel gear: Palmgren bearing torque (Eq. 1), churning (Eq. 2-3, Changenet
 * and Velex 2007, with the corrections of docs/physics.md) and the two-point Walther / ASTM D341
 * oil viscosity against temperature. Fixed point only; power laws are evaluated in the log2
 * domain (Q7.24), see docs/drag.md for the derivation and the measured error budget.
 *
 * Envelope of the runtime inputs (outside it the functions return an error, outputs are zero):
 *   wheel speed  0 .. 2000 rad/s  (Q15.16)
 *   oil temp   -20 .. 120 degC    (Q15.16)
 * Parameters: rattle_drag_params_t / rattle_oil_params_t in rattle/advanced/params.h, ranges
 * checked by rattle_drag_check() / rattle_oil_check(). */
#ifndef RATTLE_DRAG_H
#define RATTLE_DRAG_H

#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Torque, UQ4.28 N m: [0, 16) N m, LSB 2^-28 N m = 3.73e-9 N m. */
typedef uint32_t rattle_torque_t;
#define RATTLE_TORQUE_FRAC 28u

/* Kinematic viscosity, UQ16.16 mm^2/s: [0, 65536) mm^2/s, LSB 2^-16 = 1.53e-5 mm^2/s. */
typedef uint32_t rattle_visc_t;
#define RATTLE_VISC_FRAC 16u

/* Runtime input envelope (Q15.16). */
#define RATTLE_DRAG_SPEED_MAX ((rattle_q16_t)(2000 * 65536)) /* rad/s */
#define RATTLE_OIL_TEMP_MIN   ((rattle_q16_t)(-20 * 65536))  /* degC */
#define RATTLE_OIL_TEMP_MAX   ((rattle_q16_t)(120 * 65536))  /* degC */

/* Drag torque on one wheel gear and its components, all rattle_torque_t (UQ4.28 N m).
 * total = bearing + churn (saturating). In RATTLE_DRAG_CONSTANT mode total = t_const and the
 * components are 0. */
typedef struct rattle_drag_out {
    rattle_torque_t total;   /* T_drag = T_bf + T_ch */
    rattle_torque_t bearing; /* T_bf = T_0 + T_1 (Palmgren) */
    rattle_torque_t churn;   /* T_ch (churning) */
} rattle_drag_out_t;

/* Check an oil description: nu40 in 2000 .. 2000000 (1e-3 mm^2/s), nu100 in 1000 .. nu40 - 1.
 * Returns RATTLE_OK, RATTLE_ERR_NULL, RATTLE_ERR_BELOW_MIN, RATTLE_ERR_ABOVE_MAX or
 * RATTLE_ERR_INCONSISTENT (nu100 >= nu40); *diag (may be NULL) names the field. */
rattle_err_t rattle_oil_check(const rattle_oil_params_t *oil, rattle_diag_t *diag);

/* Check drag parameters against the ranges documented in rattle/advanced/params.h. Only the fields
 * the mode uses are checked: t_const in constant mode; f0, dm, t1, density, area, depth, diameter,
 * volume, radius in model mode. Also RATTLE_ERR_INCONSISTENT if depth > diameter (a gear cannot
 * be immersed deeper than its diameter). mode outside the enum: RATTLE_FIELD_DRAG_MODE,
 * RATTLE_ERR_ABOVE_MAX. diag->index is left 0 (the caller sets the pair index). */
rattle_err_t rattle_drag_check(const rattle_drag_params_t *p, rattle_diag_t *diag);

/* log2 of the kinematic viscosity nu (mm^2/s) at temp_c, Q7.24, by the Walther line through
 * (40 degC, nu40) and (100 degC, nu100): log log (nu + 0.7) = A - B log T_K. Defined for every
 * temperature of the envelope; the result is always > log2(0.3). Relative error of 2^result
 * against the double reference <= 2e-5 (docs/drag.md). Returns RATTLE_ERR_NULL, the
 * rattle_oil_check() error (no diag), RATTLE_ERR_BELOW_MIN / ABOVE_MAX for temp_c outside
 * -20 .. 120 degC (*log2_nu = INT32_MIN), else RATTLE_OK. */
rattle_err_t rattle_oil_log2_viscosity(const rattle_oil_params_t *oil, rattle_q16_t temp_c,
                                       rattle_log2_t *log2_nu);

/* Kinematic viscosity at temp_c (degC Q15.16) in UQ16.16 mm^2/s. Errors as
 * rattle_oil_log2_viscosity() (*nu = 0); RATTLE_ERR_OVERFLOW with *nu = UINT32_MAX when nu >=
 * 65536 mm^2/s (very thick oils near -20 degC; the drag functions do not have this limit). */
rattle_err_t rattle_oil_viscosity(const rattle_oil_params_t *oil, rattle_q16_t temp_c,
                                  rattle_visc_t *nu);

/* Palmgren bearing torque T_bf = T_0 + T_1 for the viscosity given as log2(nu / (mm^2/s)) in
 * Q7.24 (from rattle_oil_log2_viscosity) at wheel speed `speed` (rad/s Q15.16, 0 .. 2000).
 *   T_0 = 1e-7 f0 (nu n)^(2/3) dm^3 [N mm] if nu n >= 2000, else 160e-7 f0 dm^3 (n in rpm).
 * Parameters are not re-checked (call rattle_drag_check first). RATTLE_ERR_OVERFLOW with
 * *t_bf = UINT32_MAX when T_bf >= 16 N m. */
rattle_err_t rattle_drag_bearing(const rattle_drag_params_t *p, rattle_log2_t log2_nu,
                                 rattle_q16_t speed, rattle_torque_t *t_bf);

/* Churning torque T_ch = 0.5 rho w^2 r^3 S_m C_m, C_m = 1.36 (h/d)^0.45 (V0/d^3)^0.1 Re^-0.21
 * Fr^-0.6, Re = w r^2 / nu, Fr = w^2 r / g, evaluated as the single power law
 * T_ch = K w^0.59 nu^0.21 (exponents of w combined: 2 - 0.21 - 1.2), so the limit w -> 0 is
 * exactly 0 (speed == 0 gives 0). depth == 0 gives 0. Parameters are not re-checked.
 * RATTLE_ERR_OVERFLOW with *t_ch = UINT32_MAX when T_ch >= 16 N m. */
rattle_err_t rattle_drag_churn(const rattle_drag_params_t *p, rattle_log2_t log2_nu,
                               rattle_q16_t speed, rattle_torque_t *t_ch);

/* Drag torque on the wheel at wheel speed `speed` (rad/s Q15.16, 0 .. 2000) and oil temperature
 * temp_c (degC Q15.16, -20 .. 120). In RATTLE_DRAG_CONSTANT mode oil and temp_c are not used
 * (oil may be NULL) and out->total = t_const. Checks and prepares p (and oil in model mode)
 * every call: rattle_drag_prepare + rattle_drag_torque_prep.
 * Returns: RATTLE_ERR_NULL; the check error of p or oil; RATTLE_ERR_BELOW_MIN / ABOVE_MAX for
 * speed or temp_c outside the envelope (out all 0); RATTLE_ERR_OVERFLOW if a torque reaches
 * 16 N m (that value saturated to UINT32_MAX: not a valid result); else RATTLE_OK.
 * Relative error of total against ref/, measured by tests/drag over the envelope: max
 * 4.7e-5, p99 8.4e-6 (docs/drag.md). */
rattle_err_t rattle_drag_torque(const rattle_drag_params_t *p, const rattle_oil_params_t *oil,
                                rattle_q16_t speed, rattle_q16_t temp_c, rattle_drag_out_t *out);

/* Drag parameters and oil prepared for repeated evaluation: every term that depends on the
 * parameters only, folded in the log2 domain (Q24), so that one evaluation costs 3 log2 and 4
 * exp2 instead of 16 log2 and 4 exp2 (docs/drag.md). Filled by rattle_drag_prepare(); fields
 * are internal (stable across calls, not part of the configuration). */
typedef struct rattle_drag_prep {
    int64_t bear_hi;         /* log2 T_0 constant term, nu n >= 2000 branch, Q24 */
    int64_t bear_lo;         /* log2 T_0, nu n < 2000 branch, Q24 */
    int64_t churn100;        /* 100 x log2 of the parameter part of T_ch, Q24 */
    int64_t slope_q32;       /* Walther line slope d(log2 log2 Z) / d(log2 T_K), Q32 */
    int32_t y40;             /* log2 log2 Z at 40 degC, Q24 */
    rattle_torque_t t1;      /* T_1, UQ4.28 N m */
    rattle_torque_t t_const; /* constant mode torque, UQ4.28 N m */
    uint8_t mode;            /* rattle_drag_mode_t, 0xFF while not prepared */
    uint8_t churn_on;        /* 0 when depth == 0 */
} rattle_drag_prep_t;

/* Check p (and oil in model mode; oil may be NULL in constant mode) and prepare them. Errors as
 * rattle_drag_check / rattle_oil_check, with *diag (may be NULL) naming the field; on error
 * prep is marked unusable (rattle_drag_torque_prep returns RATTLE_ERR_STATE). */
rattle_err_t rattle_drag_prepare(const rattle_drag_params_t *p, const rattle_oil_params_t *oil,
                                 rattle_drag_prep_t *prep, rattle_diag_t *diag);

/* rattle_drag_torque() from prepared parameters: same results, same envelope errors;
 * RATTLE_ERR_STATE if prep was not successfully prepared. */
rattle_err_t rattle_drag_torque_prep(const rattle_drag_prep_t *prep, rattle_q16_t speed,
                                     rattle_q16_t temp_c, rattle_drag_out_t *out);

/* Caller-owned cache: re-evaluates the drag only when speed or temperature moved by more than a
 * step since the cached evaluation, from parameters prepared at the first evaluation after
 * rattle_drag_cache_init. p and oil are therefore read (and checked) only then: they must not
 * change while a cache is in use (call rattle_drag_cache_init again after a change). An error
 * result is never reused; a preparation error is retried at the next call. */
typedef struct rattle_drag_cache {
    rattle_q16_t speed_step; /* re-evaluate when |speed - speed_at| > speed_step (rad/s Q15.16) */
    rattle_q16_t temp_step;  /* re-evaluate when |temp - temp_at| > temp_step (degC Q15.16) */
    rattle_q16_t speed_at;   /* speed of the cached result */
    rattle_q16_t temp_at;    /* temperature of the cached result */
    rattle_drag_out_t out;   /* cached result */
    uint32_t evaluations;    /* number of real evaluations (wraps) */
    uint8_t valid;           /* 1 if out holds a RATTLE_OK result */
    uint8_t prepared;        /* 1 once prep holds the prepared parameters */
    rattle_drag_prep_t prep; /* prepared parameters (rattle_drag_prepare) */
} rattle_drag_cache_t;

/* Default steps: 1/16 rad/s and 1/16 degC. The torque varies at most as w^(2/3) and as
 * nu^(2/3), so a stale result differs from a fresh one by about (2/3) (0.0625 / w) relative for
 * speed, and (2/3) * 0.0625 * |d ln nu / dT| for temperature; tests/drag measures the largest
 * deviation over the envelope and docs/drag.md records it. */
#define RATTLE_DRAG_CACHE_SPEED_STEP ((rattle_q16_t)4096)
#define RATTLE_DRAG_CACHE_TEMP_STEP  ((rattle_q16_t)4096)

/* Reset a cache with the given steps (each 0 .. 65536 * 100; 0 = re-evaluate on any change).
 * Returns RATTLE_ERR_NULL, RATTLE_ERR_BELOW_MIN for a negative step, else RATTLE_OK. */
rattle_err_t rattle_drag_cache_init(rattle_drag_cache_t *cache, rattle_q16_t speed_step,
                                    rattle_q16_t temp_step);

/* rattle_drag_torque() through a cache: returns the cached result if valid and both inputs are
 * within their steps of the cached ones, else evaluates (same errors as rattle_drag_torque; an
 * error invalidates the cache). */
rattle_err_t rattle_drag_torque_cached(const rattle_drag_params_t *p,
                                       const rattle_oil_params_t *oil, rattle_drag_cache_t *cache,
                                       rattle_q16_t speed, rattle_q16_t temp_c,
                                       rattle_drag_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_DRAG_H */
