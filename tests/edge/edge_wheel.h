/* Toothed-wheel model for the edge tests (host only, double): a shaft speed
 *   w(t) = w_m(t) + dw(t) cos(n_o theta_m(t) + phi0) + sum_k a_k cos(o_k theta_m(t) + p_k)
 *          + chirp(t),
 *   w_m(t) = w0 + drift t + wander_amp sin(2 pi t / wander_period), theta_m = integral of w_m,
 * dw(t) = dw from t_fire on (ramped over 0.2 s before it, 0 earlier: a learning phase without
 * firing), the shaft angle theta(t) = integral of w (Simpson steps of 50 us, cubic Hermite
 * crossings), and a wheel of `teeth` positions, `gap` of them missing before tooth 0, tooth k's
 * edge displaced by pitch[k] rad, a runout of `runout` rad (the apparent angle theta +
 * runout sin(theta + runout_phase): an apparent speed error of runout x w), timing jitter
 * `jitter` s (Gaussian), and a timer of `clock` Hz starting at count `count0` (wrapping).
 * Deterministic for a seed. */
#ifndef EDGE_WHEEL_H
#define EDGE_WHEEL_H

#include <math.h>
#include <stdint.h>

#define EW_TWO_PI 6.283185307179586476925286766559
#define EW_STEP   5e-5

typedef struct ew_rng {
    uint64_t s;
} ew_rng_t;

static inline double ew_urand(ew_rng_t *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return ((double)(r->s >> 11) + 0.5) / 9007199254740992.0;
}

static inline double ew_grand(ew_rng_t *r)
{
    const double u = ew_urand(r);
    const double v = ew_urand(r);
    return sqrt(-2.0 * log(u)) * cos(EW_TWO_PI * v);
}

typedef struct ew {
    /* speed */
    double order, w0, dw, drift, wander_amp, wander_period, phi0, t_fire;
    double t_drift; /* the drift ramp starts here (s) */
    unsigned n_extra;
    struct {
        double order, amp, phase;
    } extra[8];
    double chirp_amp, chirp_f0, chirp_rate;
    /* wheel and timer */
    unsigned teeth, gap;
    double pitch[256]; /* rad */
    double runout, runout_phase, jitter, clock;
    uint32_t count0;
    ew_rng_t rng;
    /* integration state */
    double t, th, w;
    unsigned long pos; /* next tooth position (0, 1, ...: tooth pos % teeth) */
} ew_t;

static inline double ew_mean(const ew_t *g, double t)
{
    double w = g->w0 + ((t > g->t_drift) ? g->drift * (t - g->t_drift) : 0.0);
    if (g->wander_period > 0.0) {
        w += g->wander_amp * sin(EW_TWO_PI * t / g->wander_period);
    }
    return w;
}

static inline double ew_theta_m(const ew_t *g, double t)
{
    const double td = (t > g->t_drift) ? t - g->t_drift : 0.0;
    double th = g->w0 * t + 0.5 * g->drift * td * td;
    if (g->wander_period > 0.0) {
        th += g->wander_amp * g->wander_period / EW_TWO_PI *
              (1.0 - cos(EW_TWO_PI * t / g->wander_period));
    }
    return th;
}

static inline double ew_dw(const ew_t *g, double t)
{
    if (t >= g->t_fire) {
        return g->dw;
    }
    return (t > g->t_fire - 0.2) ? g->dw * (t - (g->t_fire - 0.2)) / 0.2 : 0.0;
}

static inline double ew_speed(const ew_t *g, double t)
{
    const double thm = ew_theta_m(g, t);
    double w = ew_mean(g, t) + ew_dw(g, t) * cos(g->order * thm + g->phi0);
    /* the firing order's nuisances scale with it (none while it does not fire) */
    const double fire = (g->dw > 0.0) ? ew_dw(g, t) / g->dw : 1.0;
    for (unsigned k = 0; k < g->n_extra; k++) {
        w += fire * g->extra[k].amp * cos(g->extra[k].order * thm + g->extra[k].phase);
    }
    if (g->chirp_amp != 0.0) {
        w += g->chirp_amp * cos(EW_TWO_PI * (g->chirp_f0 * t + 0.5 * g->chirp_rate * t * t));
    }
    return w;
}

/* Start at shaft angle theta0 (the start phase) at t = 0. */
static inline void ew_start(ew_t *g, double theta0)
{
    g->t = 0.0;
    g->th = theta0;
    g->w = ew_speed(g, 0.0);
    const double d = EW_TWO_PI / g->teeth;
    g->pos = (unsigned long)ceil(theta0 / d);
}

/* Shaft angle of the next edge's position (with its pitch error and the runout). */
static inline double ew_target(const ew_t *g, unsigned long pos)
{
    const double target = (double)pos * EW_TWO_PI / g->teeth + g->pitch[pos % g->teeth];
    /* solve th + runout sin(th + phase) = target */
    double th = target;
    for (int i = 0; i < 8; i++) {
        const double f = th + g->runout * sin(th + g->runout_phase) - target;
        th -= f / (1.0 + g->runout * cos(th + g->runout_phase));
    }
    return th;
}

/* Next edge: true time (s) and timer count; returns the tooth position. */
static inline unsigned long ew_next(ew_t *g, double *t_true, uint32_t *count)
{
    for (;;) {
        while ((g->pos % g->teeth) >= g->teeth - g->gap) {
            g->pos++;
        }
        const double target = ew_target(g, g->pos);
        const double h = EW_STEP;
        const double wm = ew_speed(g, g->t + 0.5 * h);
        const double w1 = ew_speed(g, g->t + h);
        const double th1 = g->th + h / 6.0 * (g->w + 4.0 * wm + w1);
        if (target <= th1) {
            /* cubic Hermite on [t, t + h], Newton for the crossing */
            double s = (target - g->th) / (th1 - g->th);
            for (int i = 0; i < 20; i++) {
                const double s2 = s * s, s3 = s2 * s;
                const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
                const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
                const double f = h00 * g->th + h10 * h * g->w + h01 * th1 + h11 * h * w1 - target;
                const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
                const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
                const double df = d00 * g->th + d10 * h * g->w + d01 * th1 + d11 * h * w1;
                s -= f / df;
            }
            const double te = g->t + s * h;
            *t_true = te;
            const double tm = te + ((g->jitter > 0.0) ? g->jitter * ew_grand(&g->rng) : 0.0);
            *count = g->count0 + (uint32_t)(int64_t)floor(tm * g->clock);
            return g->pos++;
        }
        g->t += h;
        g->th = th1;
        g->w = w1;
    }
}

#endif /* EDGE_WHEEL_H */
