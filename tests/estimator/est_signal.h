/* Synthetic pinion speed for the estimator tests (host only, double):
 *   w(t) = w_m(t) + dw cos(n_o theta(t) + phi0) + sum_k a_k cos(o_k theta(t) + p_k) + noise,
 *   theta(t) = integral of w_m (the measured shaft's mean angle), o_k engine orders of the
 *   nuisance components (harmonics of the firing order, cylinder-imbalance half orders, order 1
 *   of sensor-wheel runout), plus optional non-periodic content: a chirp (a component whose
 *   frequency sweeps independently of the shaft) and a step of the mean speed,
 *   w_m(t) = w0 + drift t + wander_amp sin(2 pi t / wander_period),
 * quantized to `quant` rad/s (the DBC resolution, 0.01 rad/s) and converted to Q15.16.
 * Gaussian noise from a fixed-seed xorshift generator, so every run is reproducible. */
#ifndef EST_SIGNAL_H
#define EST_SIGNAL_H

#include <math.h>
#include <stdint.h>

#include "rattle/advanced/estimator.h"

#define EST_TWO_PI 6.283185307179586476925286766559

typedef struct est_rng {
    uint64_t s;
} est_rng_t;

static inline double est_urand(est_rng_t *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return ((double)(r->s >> 11) + 0.5) / 9007199254740992.0;
}

static inline double est_grand(est_rng_t *r)
{
    const double u = est_urand(r);
    const double v = est_urand(r);
    return sqrt(-2.0 * log(u)) * cos(EST_TWO_PI * v);
}

typedef struct est_signal {
    double fs;                        /* Hz */
    double order;                     /* n_o */
    double w0;                        /* rad/s */
    double dw;                        /* rad/s, true amplitude */
    double drift;                     /* rad/s^2 */
    double wander_amp, wander_period; /* rad/s, s (0 = none) */
    double noise;                     /* standard deviation, rad/s */
    double quant;                     /* rad/s per bit, 0 = none */
    double phi0;                      /* rad */
    unsigned n_extra;                 /* nuisance components used (0 .. 8) */
    struct {
        double order, amp, phase; /* engine order, rad/s, rad */
    } extra[8];
    double chirp_amp;            /* rad/s, 0 = none */
    double chirp_f0, chirp_rate; /* Hz at t = 0, Hz/s */
    double step_amp, step_t;     /* rad/s added to the mean from t = step_t s ... */
    double step_ramp;            /* ... linearly over step_ramp s (0: at once) */
    double lp_rms, lp_fc;        /* low-pass (one pole at lp_fc Hz) noise of RMS lp_rms rad/s */
    double lp_y;                 /* its state */
    /* running (set theta before the first sample to start the acquisition at another point of
     * the engine cycle) */
    double t, theta; /* s, rad of the measured shaft (integral of w_m) */
    est_rng_t rng;
} est_signal_t;

static inline double est_signal_mean(const est_signal_t *g, double t)
{
    double w = g->w0 + g->drift * t;
    if (g->step_amp != 0.0 && t >= g->step_t) {
        const double f = (g->step_ramp > 0.0) ? (t - g->step_t) / g->step_ramp : 1.0;
        w += g->step_amp * (f < 1.0 ? f : 1.0);
    }
    if (g->wander_period > 0.0) {
        w += g->wander_amp * sin(EST_TWO_PI * t / g->wander_period);
    }
    return w;
}

/* Next sample in rad/s (after noise and quantization). */
static inline double est_signal_next(est_signal_t *g)
{
    const double wm = est_signal_mean(g, g->t);
    double w = wm + g->dw * cos(g->order * g->theta + g->phi0);
    for (unsigned k = 0; k < g->n_extra; k++) {
        w += g->extra[k].amp * cos(g->extra[k].order * g->theta + g->extra[k].phase);
    }
    if (g->lp_rms > 0.0) {
        const double a = 1.0 - exp(-EST_TWO_PI * g->lp_fc / g->fs);
        const double sigma = g->lp_rms / sqrt(a / (2.0 - a));
        g->lp_y += a * (sigma * est_grand(&g->rng) - g->lp_y);
        w += g->lp_y;
    }
    if (g->chirp_amp != 0.0) {
        w += g->chirp_amp *
             cos(EST_TWO_PI * (g->chirp_f0 * g->t + 0.5 * g->chirp_rate * g->t * g->t));
    }
    if (g->noise > 0.0) {
        w += g->noise * est_grand(&g->rng);
    }
    if (g->quant > 0.0) {
        w = round(w / g->quant) * g->quant;
    }
    /* advance theta by the exact integral of w_m over one sample (midpoint is exact for the
     * linear part; the wander is slow so midpoint error is < 1e-12 rad) */
    const double dt = 1.0 / g->fs;
    g->theta += est_signal_mean(g, g->t + dt / 2.0) * dt;
    g->t += dt;
    return w;
}

static inline rattle_q16_t est_to_q16(double w)
{
    return (rattle_q16_t)lround(w * 65536.0);
}

/* Sort helper and percentile for error reports. */
static inline int est_cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a;
    const double y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif /* EST_SIGNAL_H */
