/* Double-precision reference of rattle/advanced/report.h: one full per-pair update in SI. Host
 * only. */
#ifndef RATTLE_REF_REPORT_H
#define RATTLE_REF_REPORT_H

#include "rattle_ref/ref_drag.h"
#include "rattle_ref/ref_gear.h"
#include "rattle_ref/ref_impact.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Inputs: measured shaft speed, its order amplitude, the order, the oil temperature. */
typedef struct rattle_ref_report_in {
    double omega_m;     /* rad/s */
    double delta_omega; /* rad/s */
    double n_o;         /* excitation order (half orders allowed) */
    double oil_temp;    /* degC */
} rattle_ref_report_in_t;

/* Every value of rattle_report_t in SI plus the dimensionless numbers. */
typedef struct rattle_ref_report {
    int rattle;      /* 1 iff A > a_w */
    int klass;       /* rattle_impact_class_t */
    int regime;      /* kinematic regime */
    long cycle;      /* cycle of the impact */
    double omega_p;  /* pinion mean speed, rad/s */
    double dw_p;     /* pinion fluctuation amplitude, rad/s */
    double omega_w;  /* wheel mean speed, rad/s */
    double t_drag;   /* N m */
    double a_w;      /* m/s^2 */
    double a_pinion; /* m/s^2 */
    double v_amp;    /* V = r_bp dw_p, m/s */
    double rho;      /* a_w / A */
    double beta;     /* 2 b Omega / V */
    double margin;   /* largest lead maximum / beta - 1 */
    double v_d;      /* m/s */
    double rms;      /* m/s^2 */
    double index;    /* rms / rms_ref */
    double level_db; /* dB re rms_ref (-inf when rms = 0) */
    int ok;          /* 1 if the impact solve converged */
} rattle_ref_report_t;

void rattle_ref_report_update(const rattle_ref_gear_t *g, const rattle_ref_oil_t *oil,
                              const rattle_ref_report_in_t *in, rattle_ref_report_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_REPORT_H */
