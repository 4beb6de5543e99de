/* Double-precision reference of rattle/advanced/impact.h: the same dimensionless free-flight
 * algorithm (regimes, brackets, closed-form cycle count) in double with a tolerance of 1e-14, plus
 * a brute-force scan used by tests to validate the algorithm itself. Host only. */
#ifndef RATTLE_REF_IMPACT_H
#define RATTLE_REF_IMPACT_H

#ifdef __cplusplus
extern "C" {
#endif

/* Result of the dimensionless solve. */
typedef struct rattle_ref_impact_nd {
    int klass;      /* rattle_impact_class_t: 1 single, 2 double (0 on error) */
    int regime;     /* 1 one excursion, 2 several cycles */
    long cycle;     /* excitation cycle of the impact after separation */
    double psi;     /* phase of the impact after separation, rad */
    double u;       /* v_d / V */
    double margin;  /* (largest maximum of the lead) / beta - 1: > 0 double, < 0 single */
    int iterations; /* Newton/bisection iterations, all roots */
    int ok;         /* 1 if every root converged */
} rattle_ref_impact_nd_t;

/* Solve for eps = 1 - rho (0 < eps < 1) and beta > 0. */
void rattle_ref_impact_solve_nd(double eps, double beta, rattle_ref_impact_nd_t *out);

/* Brute force: scan d(psi) with step dpsi up to psi_max for the first crossing of beta or 0,
 * refine by bisection. Returns klass 0 if neither happened before psi_max. */
void rattle_ref_impact_brute_nd(double eps, double beta, double dpsi, double psi_max,
                                rattle_ref_impact_nd_t *out);

/* One evaluation in SI: V (m/s), Omega (rad/s), a_w (m/s^2), b (m), model
 * (rattle_impact_model_t). */
typedef struct rattle_ref_impact {
    int rattle;      /* 1 iff A > a_w */
    int klass;       /* rattle_impact_class_t */
    int regime;      /* kinematic regime, 0 without rattle */
    long cycle;      /* as rattle_ref_impact_nd_t */
    double a_pinion; /* A = V Omega, m/s^2 */
    double rho;      /* a_w / A */
    double beta;     /* 2 b Omega / V */
    double v_d;      /* m/s */
    double margin;   /* as rattle_ref_impact_nd_t (0 without rattle) */
    int ok;          /* 1 if the solve converged */
} rattle_ref_impact_t;

void rattle_ref_impact_eval(double v_amp, double omega, double a_w, double b, int model,
                            rattle_ref_impact_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_IMPACT_H */
