/* Closed-form solution of one linear second-order segment with constant coefficients:
 *
 *     y'' + 2 alpha y' + kappa y = c0 + c1 (t - t0) + sum_k F_k sin(W_k t + phi_k)
 *
 * with initial values y(t0) = y0, y'(t0) = v0. Three regimes are supported: underdamped oscillator
 * (kappa > 0, alpha^2 < kappa), damped free motion (kappa = 0, alpha > 0) and undamped free motion
 * (kappa = alpha = 0). This is the building block of the event-driven integrator: between two
 * events (contact entry or exit, drag refresh, profile breakpoint) the relative mesh coordinate of
 * a gear pair obeys exactly such an equation. Double precision, host only. */
#ifndef RATTLE_SIM_LIN2_H
#define RATTLE_SIM_LIN2_H

#include <stdbool.h>

#define SIM_MAX_ORDERS 8 /* sinusoidal forcing terms per segment */

/* Right-hand side of the segment equation. */
typedef struct sim_forcing {
    double c0;                    /* constant term, units of y / s^2 */
    double c1;                    /* ramp term c1 (t - t0), units of y / s^3 (0: none) */
    double tau_max;               /* the segment is used for t - t0 <= tau_max (bounds c1 t) */
    unsigned n;                   /* number of sinusoids, 0 .. SIM_MAX_ORDERS */
    double amp[SIM_MAX_ORDERS];   /* F_k, units of y / s^2 */
    double omega[SIM_MAX_ORDERS]; /* W_k, rad/s, > 0 */
    double phase[SIM_MAX_ORDERS]; /* phi_k, rad, at absolute time t = 0 */
} sim_forcing_t;

/* Value, first and second derivative of y at one time. */
typedef struct sim_y3 {
    double y, v, a; /* y, y', y'' */
} sim_y3_t;

/* One solved segment. */
typedef struct sim_lin2 {
    double t0;                    /* start time, s */
    double alpha;                 /* damping rate alpha, 1/s, >= 0 */
    double kappa;                 /* stiffness term kappa, 1/s^2, >= 0 */
    double wd;                    /* damped frequency sqrt(kappa - alpha^2), rad/s (0 if kappa=0) */
    int kind;                     /* 0 oscillator, 1 damped free, 2 undamped free */
    double hA, hB;                /* homogeneous coefficients (meaning depends on kind) */
    double c0, c1;                /* constant and ramp forcing */
    double tau_max;               /* validity of the ramp bound */
    double yc, yr;                /* oscillator particular yc + yr tau */
    double pa, pb;                /* damped free particular pa tau + pb tau^2 */
    unsigned n;                   /* sinusoid count */
    double P[SIM_MAX_ORDERS];     /* particular sin coefficient */
    double Q[SIM_MAX_ORDERS];     /* particular cos coefficient */
    double omega[SIM_MAX_ORDERS]; /* W_k, rad/s */
    double phase[SIM_MAX_ORDERS]; /* phi_k, rad */
    double ph_re[SIM_MAX_ORDERS]; /* cos(W_k t0 + phi_k) (for the exact integral) */
    double ph_im[SIM_MAX_ORDERS]; /* sin(W_k t0 + phi_k) */
    double h2max0;                /* bound of |h''| at t0 (decays for t > t0) */
    double p2max;                 /* bound of |y_p''| for all t */
    sim_y3_t y_t0;                /* y, y', y'' at t0 (the integrator starts every search there) */
} sim_lin2_t;

/* Solve the segment. Returns false if the coefficients are outside the supported regimes
 * (kappa < 0, alpha < 0, overdamped, kappa = 0 with the particular term undefined, n too large). */
bool sim_lin2_init(sim_lin2_t *s, double t0, double y0, double v0, double alpha, double kappa,
                   const sim_forcing_t *f);

/* Evaluate y, y', y'' at absolute time t (t >= t0 expected; the closed form is valid anywhere). */
sim_y3_t sim_lin2_eval(const sim_lin2_t *s, double t);

/* Upper bound of |y''| valid for every time >= t (t >= t0). */
double sim_lin2_accel_bound(const sim_lin2_t *s, double t);

/* Exact integral over [a, b] of (wv y' + wy y + wc + wr (t - t0))^2 (e.g. the squared wheel
 * acceleration 2 alpha y' + kappa y - a_w(t)), from the complex-exponential form of the closed
 * solution. NAN for the combinations the simulator never needs (wy != 0 without stiffness, or
 * wv, wy != 0 without damping). */
double sim_lin2_int_sq(const sim_lin2_t *s, double a, double b, double wv, double wy, double wc,
                       double wr);

#endif /* RATTLE_SIM_LIN2_H */
