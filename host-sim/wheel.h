/* Toothed-wheel sensor model of rattle-sim (docs/tooth-wheel.md, docs/simulation.md): the edges
 * a Hall / VR sensor over a toothed wheel on the measured shaft gives a timer-capture channel.
 *
 * The shaft angle is the integral of the shaft speed (Simpson steps of 20 us, the edge crossing
 * by Newton on the cubic Hermite through the step ends). The wheel has `teeth` positions per
 * revolution, `gap` of them missing just before tooth 0 (the reference gap, e.g. 60-2), tooth k
 * displaced by a position error uniform in +-pitch_error (from the seed, the same every
 * revolution), a runout (the sensor sees the angle theta + runout sin(theta + phase): an apparent
 * speed error of runout x omega once per revolution), Gaussian capture jitter, and a free-running
 * 32-bit timer at `clock` Hz starting at count0 (wrapping). Deterministic for a seed. */
#ifndef RATTLE_SIM_WHEEL_H
#define RATTLE_SIM_WHEEL_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "sensor.h"
#include "textout.h"

#define SIM_WHEEL_TEETH_MAX 200u
#define SIM_WHEEL_STEP      2e-5 /* s, integration step of the shaft angle */

/* The shaft speed at t (rad/s). */
typedef double (*sim_speed_fn)(const void *ctx, double t);

/* The shaft angle at t (rad, 0 at t = 0) and its speed *omega (rad/s). ctx is caller data. */
typedef double (*sim_angle_fn)(const void *ctx, double t, double *omega);

/* Wheel, timer and integration state; sim_wheel_init() first. */
typedef struct sim_wheel {
    unsigned teeth, gap;
    double pitch[SIM_WHEEL_TEETH_MAX]; /* position error of tooth k, rad */
    double runout, runout_phase;       /* rad (= relative speed error), rad */
    double clock, jitter;              /* Hz, s RMS */
    uint32_t count0;                   /* timer count at t = 0 */
    sim_rng_t rng;                     /* jitter */
    sim_speed_fn speed;
    const void *ctx;
    sim_angle_fn angle;    /* closed-form angle (sim_wheel_use_angle), or NULL: Simpson */
    const void *angle_ctx; /* passed to angle */
    double omega_min;      /* lower bound of the speed (> 0) when angle is set, rad/s */
    double th0;            /* start phase added to the closed-form angle, rad (sim_wheel_start) */
    double step;           /* integration step, s (SIM_WHEEL_STEP from sim_wheel_init) */
    double t, th, w;       /* integration: time s, angle rad, speed rad/s at t */
    unsigned long pos;     /* next tooth position (tooth = pos % teeth) */
    unsigned long n_edges; /* edges produced */
    double worst_pitch;    /* largest |position error|, rad */
} sim_wheel_t;

/* Set up a wheel: pitch_error deg (uniform +-), runout 1, clock Hz, jitter s; the errors and the
 * runout phase are drawn from seed. The shaft is at angle 0 (tooth 0's nominal angle) at t = 0. */
void sim_wheel_init(sim_wheel_t *w, unsigned teeth, unsigned gap, double pitch_error_deg,
                    double runout, double clock, double jitter, uint32_t count0, uint64_t seed,
                    sim_speed_fn speed, const void *ctx);

/* Use a closed-form shaft angle instead of integrating the speed (the kinematic drive, whose
 * angle is known): each edge is the root of angle(t) = the position's angle, by Newton
 * bracketed by [previous edge, + remaining angle / omega_min], to 1e-15 s. omega_min (rad/s)
 * must bound the speed from below and be > 0 (the angle then rises strictly and every
 * position is crossed once); otherwise the call is ignored (false) and the speed is
 * integrated. */
bool sim_wheel_use_angle(sim_wheel_t *w, sim_angle_fn angle, const void *ctx, double omega_min);

/* Restart the shaft at angle theta0 rad (a start phase) at t = 0: the next edge is the first
 * tooth position at or after it. Keeps the wheel, its errors and the timer. */
void sim_wheel_start(sim_wheel_t *w, double theta0);

/* The next edge before t_end s: its true time (s), the time the timer measured (s, the count's
 * time), the timer count latched, and the tooth (0 .. teeth - 1, 0 = the first after the gap).
 * false: no edge before t_end (the shaft turned too little). */
bool sim_wheel_next(sim_wheel_t *w, double t_end, double *t_true, double *t_meas, uint32_t *count,
                    unsigned *tooth);

/* Write every edge before duration s to f as CSV rows "t,count,tooth,t_true" (header
 * included; "%.10f,%lu,%u,%.10f", the fast formats of textout.h). Returns the number of
 * edges. */
unsigned long sim_wheel_write(sim_wheel_t *w, sim_out_t *f, double duration);

#endif /* RATTLE_SIM_WHEEL_H */
