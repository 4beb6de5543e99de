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

/* What a segment's closed form takes from its equation alone (alpha, kappa and the sinusoids'
 * frequencies and amplitudes), the same for every segment of one contact state of a pair:
 * solved once (sim_lin2_mode_init) instead of at every segment start. */
typedef struct sim_lin2_mode {
    double alpha, kappa, wd;      /* as sim_lin2_t */
    int kind;                     /* as sim_lin2_t */
    unsigned n;                   /* sinusoid count */
    double P[SIM_MAX_ORDERS];     /* particular sin coefficient */
    double Q[SIM_MAX_ORDERS];     /* particular cos coefficient */
    double omega[SIM_MAX_ORDERS]; /* W_k, rad/s */
    double phase[SIM_MAX_ORDERS]; /* phi_k, rad */
    double p2sin[SIM_MAX_ORDERS]; /* W_k^2 |P_k - i Q_k|: term k of the bound of |y_p''| */
    /* 1 / mu of every exponent of the exact integral of a squared segment (see sim_lin2_int_sq):
     * the exponents l_j (l_0 = -alpha + i wd or -2 alpha, then i W_k), and l_j + l_k, l_j +
     * conj(l_k) for j <= k, stored in the order the integral visits them; 0 for mu = 0 */
    unsigned n_exp; /* exponents l_j */
    double mu_min;  /* the smallest |Re mu| + |Im mu| of the nonzero exponents (0: none) */
    double inv_l[SIM_MAX_ORDERS + 1][2];                                    /* 1 / l_j (re, im) */
    double inv_pair[(SIM_MAX_ORDERS + 1) * (SIM_MAX_ORDERS + 2) / 2][2][2]; /* [jk][sum, conj] */
} sim_lin2_mode_t;

/* Solve the mode of y'' + 2 alpha y' + kappa y = f (f's c0, c1 and tau_max are ignored). False
 * for the cases sim_lin2_init refuses. */
bool sim_lin2_mode_init(sim_lin2_mode_t *m, double alpha, double kappa, const sim_forcing_t *f);

/* Start a segment of mode m at t0 from y(t0) = y0, y'(t0) = v0 with the constant c0 and the ramp
 * c1 (valid for t - t0 <= tau_max); sn, cs: sin and cos of W_k t0 + phi_k if the caller has
 * them (exactly what sim_sincos gives), else NULL. The same closed form, bit for bit, as
 * sim_lin2_init with the same equation. False if c1 != 0 with an infinite tau_max. */
bool sim_lin2_start(sim_lin2_t *s, const sim_lin2_mode_t *m, double t0, double y0, double v0,
                    double c0, double c1, double tau_max, const double *sn, const double *cs);

/* Solve the segment. Returns false if the coefficients are outside the supported regimes
 * (kappa < 0, alpha < 0, overdamped, kappa = 0 with the particular term undefined, n too large). */
bool sim_lin2_init(sim_lin2_t *s, double t0, double y0, double v0, double alpha, double kappa,
                   const sim_forcing_t *f);

/* Evaluate y, y', y'' at absolute time t (t >= t0 expected; the closed form is valid anywhere). */
sim_y3_t sim_lin2_eval(const sim_lin2_t *s, double t);

/* sim_lin2_eval, and *decay = the homogeneous part's decay factor at t (e^(-alpha (t - t0)),
 * e^(-2 alpha (t - t0)) damped free, 1 undamped): sim_lin2_bound_at(s, *decay) is then
 * sim_lin2_accel_bound(s, t) without a second exponential. */
sim_y3_t sim_lin2_eval_d(const sim_lin2_t *s, double t, double *decay);

/* The transcendental factors of one evaluation at tau = t - t0, which the exact integral from t0
 * to the same t needs again (sim_lin2_int_sq_ends): kept by the caller instead of computed twice.
 */
typedef struct sim_lin2_at {
    double tau;    /* t - t0 they belong to; NAN (or any other tau) = not this end */
    double e;      /* oscillator: e^(-alpha tau) */
    double cs, sn; /* oscillator: cos, sin (wd tau) */
    double cw, sw; /* cos, sin (W_0 tau) of the first sinusoid, if w_ok */
    int w_ok;      /* 1: cw, sw hold the kernels' value (|W_0 tau| <= 0.78), 0: not kept */
} sim_lin2_at_t;

/* sim_lin2_eval_d, and *at = the factors at t (at may be NULL). */
sim_y3_t sim_lin2_eval_at(const sim_lin2_t *s, double t, double *decay, sim_lin2_at_t *at);

/* sim_lin2_accel_bound at the time whose decay factor sim_lin2_eval_d gave. */
static inline double sim_lin2_bound_at(const sim_lin2_t *s, double decay)
{
    return s->h2max0 * decay + s->p2max;
}

/* Upper bound of |y''| valid for every time >= t (t >= t0). */
double sim_lin2_accel_bound(const sim_lin2_t *s, double t);

/* Exact integral over [a, b] of (wv y' + wy y + wc + wr (t - t0))^2 (e.g. the squared wheel
 * acceleration 2 alpha y' + kappa y - a_w(t)), from the complex-exponential form of the closed
 * solution. NAN for the combinations the simulator never needs (wy != 0 without stiffness, or
 * wv, wy != 0 without damping). */
double sim_lin2_int_sq(const sim_lin2_t *s, double a, double b, double wv, double wy, double wc,
                       double wr);

/* The integrals of sim_lin2_int_sq from the segment start t0 to each of b[0 .. n-1] (> t0) into
 * out, with the segment's mode m: what the ends share (the coefficients, their products) is done
 * once, and no division is left. Equal to sim_lin2_int_sq to rounding. at (or NULL): the factors
 * of an evaluation of this segment (sim_lin2_eval_at), used, bit for bit the same, for the end
 * b[i] - t0 == at->tau. */
void sim_lin2_int_sq_ends(const sim_lin2_t *s, const sim_lin2_mode_t *m, unsigned n,
                          const double *b, double wv, double wy, double wc, double wr, double *out,
                          const sim_lin2_at_t *at);

/* The same with the segment's mode m (the one it was started with): the reciprocal exponents
 * come from m instead of a division per term; equal to sim_lin2_int_sq to rounding. */
double sim_lin2_int_sq_mode(const sim_lin2_t *s, const sim_lin2_mode_t *m, double a, double b,
                            double wv, double wy, double wc, double wr);

#endif /* RATTLE_SIM_LIN2_H */
