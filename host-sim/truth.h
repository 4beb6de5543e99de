/* Ground truth of one simulated gear pair: impacts, first-impact-window RMS, overall RMS.
 *
 * Definitions (docs/simulation.md):
 *  - impact: contact entry; flank +1 drive (xi = +b), -1 coast (xi = -b); v_d = |xi'| at entry.
 *  - window RMS of an impact: RMS of the wheel tangential acceleration over [t_i, t_i + pi/omega_d]
 *    (whatever the contact state inside the window), integrated exactly from the closed form.
 *  - excitation period k: [k T, (k+1) T), T = 2 pi / (order_0 omega_m). Its dominant impact is the
 *    one with the largest v_d. Steady-state periods lie completely inside [t_steady, t_end].
 *  - rms_first: mean over steady-state periods that have an impact of the dominant impact's
 *    window RMS. rms_overall: RMS of the wheel acceleration over [t_steady, t_end]. */
#ifndef RATTLE_SIM_TRUTH_H
#define RATTLE_SIM_TRUTH_H

#include <stdbool.h>
#include <stddef.h>

#include "pair.h"

typedef struct sim_impact {
    double t;       /* s */
    int flank;      /* +1 drive, -1 coast */
    double v_d;     /* m/s */
    double rms_win; /* m/s^2, NAN if the window did not close before the end */
} sim_impact_t;

enum { SIM_CLASS_NONE = 0, SIM_CLASS_SINGLE = 1, SIM_CLASS_DOUBLE = 2 };

typedef struct sim_truth {
    double rms_first;             /* m/s^2 */
    double rms_overall;           /* m/s^2 */
    double vd_mean;               /* mean v_d of the dominant impacts, m/s */
    double vd_cv;                 /* coefficient of variation of those v_d */
    double rms_cv;                /* coefficient of variation of the dominant window RMS */
    unsigned long periods;        /* steady-state periods */
    unsigned long periods_impact; /* ... with at least one impact */
    unsigned long periods_double; /* ... with impacts on both flanks */
    int regime;                   /* SIM_CLASS_*: majority class of the steady-state periods */
    bool stable;                  /* every steady period has the regime's class, cv(v_d) < 5 % */
    unsigned long n_impacts;      /* all impacts, whole run */
    unsigned long n_eval;         /* closed-form evaluations, whole run */
} sim_truth_t;

/* A periodic observer of the state (traces). */
typedef void (*sim_sample_fn)(void *ctx, double t, const sim_pair_state_t *s);

typedef struct sim_run_opts {
    double t_end;         /* s, > 0 */
    double t_steady;      /* start of the steady state, s, < t_end */
    double sample_dt;     /* > 0 enables sample(): every sample_dt from 0 */
    sim_sample_fn sample; /* may be NULL */
    void *sample_ctx;
    sim_impact_t **impacts_out; /* if not NULL: receives a malloc'd array of every impact */
    size_t *n_impacts_out;
} sim_run_opts_t;

/* Run p (initialised at t = 0) to t_end and fill truth. Returns false on allocation failure. */
bool sim_run_pair(sim_pair_t *p, const sim_run_opts_t *o, sim_truth_t *truth);

/* Period statistics from a time-ordered impact list (rms_win filled) and the integral of the
 * squared wheel acceleration over [t_steady, t_end]; period = excitation period T, s. */
void sim_truth_stats(const sim_impact_t *imp, size_t n_imp, double t_steady, double t_end,
                     double period, double overall_sq, sim_truth_t *tr);

/* Integral of the squared wheel acceleration over [a, b] with the current closed form of p:
 * exact (complex-exponential form). */
double sim_acc2_integral(const sim_pair_t *p, double a, double b);

/* The same by composite 5-point Gauss-Legendre on pieces of num.quad_len (cross-check). */
double sim_acc2_integral_gl(const sim_pair_t *p, double a, double b);

#endif /* RATTLE_SIM_TRUTH_H */
