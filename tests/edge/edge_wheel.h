/* Toothed-wheel model for the edge tests (host only, double): the speed below, driving
 * rattle-sim's wheel (host-sim/wheel.c: the shaft angle, the edge crossings, the errors and the
 * timer live there, in one place); a shaft speed
 *   w(t) = w_m(t) + dw(t) cos(n_o theta_m(t) + phi0) + sum_k a_k cos(o_k theta_m(t) + p_k)
 *          + chirp(t),
 *   w_m(t) = w0 + drift t + wander_amp sin(2 pi t / wander_period), theta_m = integral of w_m,
 * the drift from t_drift on (for t_drift_len s when set, then held),
 * dw(t) = dw from t_fire on (ramped over 0.2 s before it, 0 earlier: a learning phase without
 * firing), the shaft angle theta(t) = integral of w (sim_wheel: Simpson steps, here of 50 us,
 * cubic Hermite crossings), and a wheel of `teeth` positions, `gap` of them missing before tooth 0,
 * tooth k's edge displaced by pitch[k] rad, a runout of `runout` rad (the apparent angle theta +
 * runout sin(theta + runout_phase): an apparent speed error of runout x w), timing jitter
 * `jitter` s (Gaussian), and a timer of `clock` Hz starting at count `count0` (wrapping).
 * Deterministic for a seed. */
#ifndef EDGE_WHEEL_H
#define EDGE_WHEEL_H

#include <math.h>
#include <stdint.h>

#include "rattle/edge.h"
#include "wheel.h"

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

typedef struct ew {
    /* speed */
    double order, w0, dw, drift, wander_amp, wander_period, phi0, t_fire;
    double t_drift;     /* the drift ramp starts here (s) */
    double t_drift_len; /* and lasts this long, the mean then constant (s; 0: no end) */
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
    /* rattle-sim's wheel driven by ew_speed(), set up by ew_start() */
    sim_wheel_t wheel;
} ew_t;

/* Time into the drift ramp at t (s), at most t_drift_len when set. */
static inline double ew_drift_t(const ew_t *g, double t)
{
    const double td = (t > g->t_drift) ? t - g->t_drift : 0.0;
    return (g->t_drift_len > 0.0 && td > g->t_drift_len) ? g->t_drift_len : td;
}

static inline double ew_mean(const ew_t *g, double t)
{
    double w = g->w0 + ((t > g->t_drift) ? g->drift * ew_drift_t(g, t) : 0.0);
    if (g->wander_period > 0.0) {
        w += g->wander_amp * sin(EW_TWO_PI * t / g->wander_period);
    }
    return w;
}

static inline double ew_theta_m(const ew_t *g, double t)
{
    const double td = (t > g->t_drift) ? t - g->t_drift : 0.0;
    const double tr = ew_drift_t(g, t);
    /* the ramp; after it the constant mean it reached */
    double th =
        g->w0 * t + ((tr < td) ? g->drift * tr * (td - 0.5 * tr) : 0.5 * g->drift * td * td);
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

static inline double ew_speed_cb(const void *ctx, double t)
{
    return ew_speed((const ew_t *)ctx, t);
}

/* Start at shaft angle theta0 (the start phase) at t = 0: rattle-sim's wheel with this model's
 * teeth, gap, pitch errors, runout, jitter (its generator seeded from rng) and timer. g must
 * not move afterwards (the wheel calls back into it). */
static inline void ew_start(ew_t *g, double theta0)
{
    sim_wheel_init(&g->wheel, g->teeth, g->gap, 0.0, g->runout, g->clock, g->jitter, g->count0,
                   g->rng.s, ew_speed_cb, g);
    for (unsigned k = 0; k < g->teeth; k++) {
        g->wheel.pitch[k] = g->pitch[k];
    }
    g->wheel.runout_phase = g->runout_phase;
    g->wheel.step = EW_STEP;
    sim_wheel_start(&g->wheel, theta0);
}

/* Next edge: true time (s) and timer count; returns the tooth position (0, 1, ...: the tooth is
 * the position % teeth). */
static inline unsigned long ew_next(ew_t *g, double *t_true, uint32_t *count)
{
    double t_meas;
    unsigned tooth;
    (void)sim_wheel_next(&g->wheel, INFINITY, t_true, &t_meas, count, &tooth);
    return g->wheel.pos - 1u;
}

/* The edge configuration the tests share for this wheel: 4-stroke, 20 .. 400 rad/s, windows of
 * 2 blocks, 3 blocks settling. */
static inline rattle_edge_config_t ew_edge_config(const ew_t *g, unsigned cylinders,
                                                  unsigned learn_shift)
{
    const rattle_edge_config_t c = {
        .clock_hz = (uint32_t)g->clock,
        .teeth = (uint8_t)g->teeth,
        .gap = (uint8_t)g->gap,
        .cylinders = (uint8_t)cylinders,
        .strokes = 4u,
        .speed_min = 20 << 16,
        .speed_max = 400 << 16,
        .win_blocks = 2u,
        .settle_blocks = 3u,
        .learn_shift = (uint8_t)learn_shift,
    };
    return c;
}

#endif /* EDGE_WHEEL_H */
