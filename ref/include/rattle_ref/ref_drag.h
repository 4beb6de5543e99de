/* Double-precision reference of rattle/advanced/drag.h: Palmgren bearing torque, churning torque
 * and the Walther / ASTM D341 oil viscosity, in plain SI. Host only. The formulas are evaluated in
 * their textbook form (Re, Fr and C_m computed explicitly) so that the fixed-point power-law form
 * of lib/src/drag_*.c is checked against an independent evaluation of the same model. */
#ifndef RATTLE_REF_DRAG_H
#define RATTLE_REF_DRAG_H

#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Oil: kinematic viscosities at 40 and 100 degC, mm^2/s (nu40 > nu100 > 0.3). */
typedef struct rattle_ref_oil {
    double nu40;  /* mm^2/s */
    double nu100; /* mm^2/s */
} rattle_ref_oil_t;

/* Drag parameters of one wheel gear in SI. */
typedef struct rattle_ref_drag {
    int mode;        /* rattle_drag_mode_t */
    double t_const;  /* constant drag torque, N m */
    double f0;       /* Palmgren f_0, 1 */
    double dm;       /* bearing pitch diameter, m */
    double t1;       /* load torque T_1, N m */
    double density;  /* oil density, kg/m^3 */
    double area;     /* immersed area S_m, m^2 */
    double depth;    /* immersion depth h, m (0 disables churning) */
    double diameter; /* pitch diameter d_c, m */
    double volume;   /* oil volume V_0, m^3 */
    double radius;   /* pitch radius r_p = r_c, m */
} rattle_ref_drag_t;

/* Result and intermediate values of one evaluation. */
typedef struct rattle_ref_drag_out {
    double total;   /* T_drag = bearing + churn, N m */
    double bearing; /* T_bf = t0 + t1, N m */
    double churn;   /* T_ch, N m */
    double t0;      /* Palmgren load-independent part, N m */
    double t1;      /* load part, N m */
    double nu;      /* kinematic viscosity, mm^2/s */
    double nu_n;    /* nu * n (mm^2/s * rpm), the Palmgren regime variable */
    double re;      /* Reynolds number w r^2 / nu (0 at w = 0) */
    double fr;      /* Froude number w^2 r / g (0 at w = 0) */
    double cm;      /* dimensionless churning torque C_m (0 when undefined: w = 0 or h = 0) */
} rattle_ref_drag_out_t;

/* Standard gravity used in Fr, m/s^2. */
#define RATTLE_REF_G 9.80665

/* Integer library parameters to SI (exact up to double rounding). */
void rattle_ref_drag_from_params(const rattle_drag_params_t *p, rattle_ref_drag_t *out);
void rattle_ref_oil_from_params(const rattle_oil_params_t *p, rattle_ref_oil_t *out);

/* Walther line through (40 degC, nu40), (100 degC, nu100): log10 log10 (nu + 0.7) = A - B log10
 * T_K. Returns nu in mm^2/s at temp_c (degC). No range check. */
double rattle_ref_oil_viscosity(const rattle_ref_oil_t *oil, double temp_c);

/* Walther constants A, B of the line (log10 log10 (nu + 0.7) = A - B log10 T_K). */
void rattle_ref_oil_walther(const rattle_ref_oil_t *oil, double *a, double *b);

/* The factors of the drag that depend only on the oil temperature and the geometry (set by
 * rattle_ref_drag_prepare; all 0 in constant mode). */
typedef struct rattle_ref_drag_prep {
    double nu;          /* kinematic viscosity at the oil temperature, mm^2/s */
    double dm_mm;       /* bearing pitch diameter, mm */
    double f0_scaled;   /* 1e-7 f_0, the Palmgren factor above nu n = 2000 */
    double t0_low;      /* Palmgren t0 below nu n = 2000 (160e-7 f_0 dm^3), N mm */
    double cm_geometry; /* 1.36 (h / d_c)^0.45 (V_0 / d_c^3)^0.1, 1 (0 when h = 0) */
} rattle_ref_drag_prep_t;

/* The speed-independent part of rattle_ref_drag_torque at oil temperature temp_c (degC): the
 * viscosity and the geometry factors, into out. No range check; in constant mode oil may be NULL
 * (out all 0). */
void rattle_ref_drag_prepare(const rattle_ref_drag_t *p, const rattle_ref_oil_t *oil, double temp_c,
                             rattle_ref_drag_prep_t *out);

/* The speed-dependent part: the drag at wheel speed w (rad/s, >= 0) from f (rattle_ref_drag_prepare
 * of the same p), bit for bit rattle_ref_drag_torque's. Constant mode: only total is set. */
void rattle_ref_drag_eval(const rattle_ref_drag_t *p, const rattle_ref_drag_prep_t *f, double w,
                          rattle_ref_drag_out_t *out);

/* Drag at wheel speed w (rad/s, >= 0) and oil temperature temp_c (degC): rattle_ref_drag_prepare
 * then rattle_ref_drag_eval. No range check; in constant mode oil may be NULL and only total is set
 * (others 0). */
void rattle_ref_drag_torque(const rattle_ref_drag_t *p, const rattle_ref_oil_t *oil, double w,
                            double temp_c, rattle_ref_drag_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_DRAG_H */
