/* Synthetic pinion speed for the estimator tests (host only, double):
 *   w(t) = w_m(t) + dw cos(n_o theta(t) + phi0) + noise,   theta(t) = integral of w_m,
 *   w_m(t) = w0 + drift t + wander_amp sin(2 pi t / wander_period),
 * quantized to `quant` rad/s (the DBC resolution, 0.01 rad/s) and converted to Q16.16.
 * Gaussian noise from a fixed-seed xorshift generator, so every run is reproducible. */
#ifndef EST_SIGNAL_H
#define EST_SIGNAL_H

#include <math.h>
#include <stdint.h>

#include "rattle/estimator.h"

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
    /* running */
    double t, theta; /* s, rad of the measured shaft (integral of w_m) */
    est_rng_t rng;
} est_signal_t;

static inline double est_signal_mean(const est_signal_t *g, double t)
{
    double w = g->w0 + g->drift * t;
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
