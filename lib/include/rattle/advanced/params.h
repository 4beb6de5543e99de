/* rattle configuration structs: the gearbox as the library sees it.
 *
 * All fields are integers in SI sub-units (chosen so that the documented ranges fit with margin and
 * resolution far below the accuracy budget). Every range below is checked by the corresponding
 * *_check() function, which returns a rattle_diag_t naming the field; nothing is clamped silently.
 * The gearbox INI file (docs/gearbox-ini.md) uses plain SI numbers and is converted to these. */
#ifndef RATTLE_PARAMS_H
#define RATTLE_PARAMS_H

#include <stdint.h>

#include "rattle/advanced/fix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How drag torque on the free wheel is obtained. */
typedef enum rattle_drag_mode {
    RATTLE_DRAG_CONSTANT = 0, /* t_const, independent of speed and temperature */
    RATTLE_DRAG_MODEL = 1     /* Palmgren bearing (Eq. 1) + churning (Eq. 2-3), oil-dependent */
} rattle_drag_mode_t;

/* How the impact speed v_d is computed. */
typedef enum rattle_impact_model {
    RATTLE_IMPACT_PAPER = 0,     /* Eq. 19 triangle reading: v_d = sqrt(4 b (A - a_w)) */
    RATTLE_IMPACT_KINEMATIC = 1, /* exact free-flight kinematics (physics.md) */
    RATTLE_IMPACT_REBOUND = 2    /* kinematics corrected to the steady rebound orbit, impact window
                                    with the pinion's forced motion (physics.md; the default) */
} rattle_impact_model_t;

/* How the first-half-period RMS factor is computed from zeta. */
typedef enum rattle_rms_model {
    RATTLE_RMS_APPROX = 0, /* the paper's g(zeta) */
    RATTLE_RMS_EXACT = 1   /* closed-form integral over [0, pi/omega_d] */
} rattle_rms_model_t;

/* Drag on one wheel gear. */
typedef struct rattle_drag_params {
    uint8_t mode;      /* rattle_drag_mode_t */
    uint32_t t_const;  /* constant drag torque, 1e-6 N m: 1000 .. 5000000 (1 mN m .. 5 N m) */
    uint32_t f0;       /* Palmgren f_0, 1e-3: 500 .. 20000 (0.5 .. 20) */
    uint32_t dm;       /* bearing pitch diameter d_m, 1e-6 m: 5000 .. 200000 (5 .. 200 mm) */
    uint32_t t1;       /* load torque T_1 = f_1 P_1 d_m, 1e-6 N m: 0 .. 1000000 */
    uint32_t density;  /* oil density rho, 1e-3 kg/m^3: 600000 .. 1200000 */
    uint32_t area;     /* immersed area S_m, 1e-6 m^2 (mm^2): 10 .. 200000 */
    uint32_t depth;    /* immersion depth h, 1e-6 m: 0 .. 300000 (0 disables churning) */
    uint32_t diameter; /* pitch diameter d_c, 1e-6 m: 10000 .. 400000 */
    uint32_t volume;   /* oil volume V_0, 1e-9 m^3 (mm^3): 1e4 .. 2e9 */
    uint32_t radius;   /* pitch radius r_p = r_c for Re, Fr, 1e-6 m: 5000 .. 200000 */
} rattle_drag_params_t;

/* One gear pair: a pinion on the driven (counter) shaft and a free wheel gear. */
typedef struct rattle_gear_params {
    uint32_t inertia_w;     /* wheel inertia I_w, 1e-9 kg m^2: 100000 .. 10000000 (1e-4 .. 1e-2) */
    uint32_t stiffness;     /* mesh stiffness k_g, N/m: 50000000 .. 1000000000 */
    uint32_t zeta;          /* mesh damping factor, 1e-6: 10000 .. 200000 (0.01 .. 0.2) */
    uint32_t half_backlash; /* half backlash b, 1e-9 m: 5000 .. 300000 (5 .. 300 um) */
    uint32_t rb_pinion;     /* pinion base radius r_bp, 1e-6 m: 10000 .. 150000 */
    uint32_t rb_wheel;      /* wheel base radius r_bw, 1e-6 m: 10000 .. 150000 */
    uint32_t pinion_ratio;  /* pinion / measured shaft speed, UQ16.16: 6553 .. 655360 (0.1 .. 10) */
    uint32_t rms_ref;       /* RMS_ref for index and dB, 1e-3 m/s^2: 1 .. 4000000000 */
    uint8_t impact_model;   /* rattle_impact_model_t */
    uint8_t rms_model;      /* rattle_rms_model_t */
    rattle_drag_params_t drag;
} rattle_gear_params_t;

/* Oil of the gearbox, for the Walther / ASTM D341 viscosity-temperature line. */
typedef struct rattle_oil_params {
    uint32_t nu40;  /* kinematic viscosity at 40 degC, 1e-3 mm^2/s: 2000 .. 2000000 */
    uint32_t nu100; /* kinematic viscosity at 100 degC, 1e-3 mm^2/s: 1000 .. nu40 - 1 */
} rattle_oil_params_t;

/* Engine excitation and the speed sensor, for the streaming estimator (rattle/advanced/estimator.h;
 * rattle_est_check() gives the field and reason of the first violated range). */
typedef struct rattle_est_config {
    uint16_t sample_rate_hz; /* pinion speed sample rate: 500 .. 5000 Hz */
    uint8_t cylinders;       /* engine cylinders: 1 .. 16 */
    uint8_t strokes;         /* 2 or 4; excitation order n_o = 2 * cylinders / strokes:
                                0.5 .. 16 in half orders */
    rattle_q16_t speed_min;  /* lowest plausible sample, rad/s Q15.16: 1 .. speed_max - 1 LSB */
    rattle_q16_t speed_max;  /* highest plausible sample, rad/s Q15.16: .. 1000, and at most
                                2 pi fs / (4 n_o) (>= 4 samples per excitation period) */
    rattle_q16_t step_max;   /* largest plausible change between consecutive samples, rad/s
                                Q15.16: 1 LSB .. speed_max - speed_min */
    uint8_t avg_periods;     /* excitation periods averaged in one output: 1 .. 64 */
    uint8_t settle_periods;  /* periods after a reset that only lock the tracker: 1 .. 64
                                (4 recommended; outputs are valid after settle + avg periods) */
} rattle_est_config_t;

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_PARAMS_H */
