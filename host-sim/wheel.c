/* Toothed-wheel sensor model (see wheel.h). */
#include "wheel.h"

#include <math.h>

#include "flatten.h"

#define TWO_PI 6.283185307179586476925286766559

void sim_wheel_init(sim_wheel_t *w, unsigned teeth, unsigned gap, double pitch_error_deg,
                    double runout, double clock, double jitter, uint32_t count0, uint64_t seed,
                    sim_speed_fn speed, const void *ctx)
{
    w->teeth = teeth > SIM_WHEEL_TEETH_MAX ? SIM_WHEEL_TEETH_MAX : teeth;
    w->gap = gap;
    sim_rng_t prng;
    sim_rng_seed(&prng, seed * 2654435761u + 17u);
    w->worst_pitch = 0.0;
    for (unsigned k = 0; k < w->teeth; k++) {
        w->pitch[k] = (2.0 * sim_rng_uniform(&prng) - 1.0) * pitch_error_deg * (TWO_PI / 360.0);
        w->worst_pitch = fmax(w->worst_pitch, fabs(w->pitch[k]));
    }
    w->runout = runout;
    w->runout_phase = TWO_PI * sim_rng_uniform(&prng);
    w->clock = clock;
    w->jitter = jitter;
    w->count0 = count0;
    sim_rng_seed(&w->rng, seed * 40503u + 101u);
    w->speed = speed;
    w->ctx = ctx;
    w->angle = NULL;
    w->angle_ctx = NULL;
    w->omega_min = 0.0;
    w->step = SIM_WHEEL_STEP;
    w->n_edges = 0;
    sim_wheel_start(w, 0.0);
}

void sim_wheel_start(sim_wheel_t *w, double theta0)
{
    w->t = 0.0;
    w->th = theta0;
    w->th0 = theta0;
    w->w = w->speed(w->ctx, 0.0);
    w->pos = (unsigned long)ceil(theta0 * w->teeth / TWO_PI);
}

/* The edge of the current position at true time te: the capture (jitter, timer count), the
 * tooth; the next position. Returns te < t_end. */
static bool edge(sim_wheel_t *w, double te, double t_end, double *t_true, double *t_meas,
                 uint32_t *count, unsigned *tooth)
{
    const double tm = te + (w->jitter > 0.0 ? w->jitter * sim_rng_normal(&w->rng) : 0.0);
    const double ticks = floor(tm * w->clock);
    *t_true = te;
    *t_meas = ticks / w->clock;
    *count = w->count0 + (uint32_t)((uint64_t)(int64_t)ticks & 0xFFFFFFFFu);
    *tooth = (unsigned)(w->pos % w->teeth);
    w->pos++;
    w->n_edges++;
    return te < t_end;
}

/* The shaft angle at which the sensor sees position pos (its error and the runout included):
 * th + runout sin(th + phase) = the position's angle, by Newton. */
static double target(const sim_wheel_t *w, unsigned long pos)
{
    /* (double) of pos through long (pos < 2^63): the same value, one instruction */
    const double a = (double)(long)pos * TWO_PI / w->teeth + w->pitch[pos % w->teeth];
    double th = a;
    for (int i = 0; i < 8 && w->runout != 0.0; i++) { /* no runout: th = a exactly */
        const double f = th + w->runout * sin(th + w->runout_phase) - a;
        th -= f / (1.0 + w->runout * cos(th + w->runout_phase));
    }
    return th;
}

/* The crossing of angle a in the step [t, t + h] (angles th0, th1, speeds w0, w1): Newton on
 * the cubic Hermite, as a fraction of the step. */
static double crossing(double th0, double th1, double w0, double w1, double h, double a)
{
    double s = (a - th0) / (th1 - th0);
    for (int i = 0; i < 20; i++) {
        const double s2 = s * s, s3 = s2 * s;
        const double f = (2 * s3 - 3 * s2 + 1) * th0 + (s3 - 2 * s2 + s) * h * w0 +
                         (-2 * s3 + 3 * s2) * th1 + (s3 - s2) * h * w1 - a;
        const double df = (6 * s2 - 6 * s) * th0 + (3 * s2 - 4 * s + 1) * h * w0 +
                          (-6 * s2 + 6 * s) * th1 + (3 * s2 - 2 * s) * h * w1;
        s -= f / df;
    }
    return s;
}

bool sim_wheel_use_angle(sim_wheel_t *w, sim_angle_fn angle, const void *ctx, double omega_min)
{
    if (angle == NULL || !(omega_min > 0.0) || !isfinite(omega_min)) {
        return false;
    }
    w->angle = angle;
    w->angle_ctx = ctx;
    w->omega_min = omega_min;
    return true;
}

/* The closed-form shaft angle at t (rad, from the start phase th0) and *om its speed. */
static double shaft_angle(const sim_wheel_t *w, double t, double *om)
{
    return w->th0 + w->angle(w->angle_ctx, t, om);
}

/* The time in [t0, t1] at which the closed-form angle reaches a (angle(t0) <= a <= angle(t1)),
 * with *th the angle and *om the speed there: Newton from t, kept inside the bracket (bisection
 * when it would leave it), to 1e-15 s. */
static double angle_root(const sim_wheel_t *w, double t0, double t1, double t, double a, double *th,
                         double *om)
{
    double f = shaft_angle(w, t, om) - a;
    for (int i = 0; i < 60 && f != 0.0; i++) {
        if (f < 0.0) {
            t0 = t;
        } else {
            t1 = t;
        }
        double tn = t - f / *om;
        if (!(tn > t0 && tn < t1)) {
            tn = 0.5 * (t0 + t1);
        }
        const double step = fabs(tn - t);
        t = tn;
        f = shaft_angle(w, t, om) - a;
        if (step < 1e-15) {
            break;
        }
    }
    *th = f + a;
    return t;
}

/* The next edge by the closed-form angle (sim_wheel_next with angle set): w->t is the previous
 * edge, w->th its angle, w->w its speed. Since the speed is >= omega_min, the crossing of a lies
 * within (a - th) / omega_min of w->t, on the side the sign gives (before t = 0 for a first
 * position behind the start: that edge is then not captured). Newton starts from the linear
 * estimate. false: the crossing is not before t_end. */
static bool next_by_angle(sim_wheel_t *w, double a, double t_end, double *te)
{
    const double d = (a - w->th) / w->omega_min;
    const double lo = d < 0.0 ? w->t + d : w->t, hi = d > 0.0 ? w->t + d : w->t;
    double t = w->t + (a - w->th) / w->w;
    if (!(t > lo && t < hi)) {
        t = lo;
    }
    double th = 0.0, om = 0.0;
    *te = angle_root(w, lo, hi, t, a, &th, &om);
    if (!(*te < t_end)) {
        return false;
    }
    w->t = *te;
    w->th = th;
    w->w = om;
    return true;
}

bool sim_wheel_next(sim_wheel_t *w, double t_end, double *t_true, double *t_meas, uint32_t *count,
                    unsigned *tooth)
{
    while ((w->pos % w->teeth) >= w->teeth - w->gap) {
        w->pos++; /* the missing teeth of the gap */
    }
    const double a = target(w, w->pos);
    const double h = w->step;
    while (w->angle == NULL && w->t < t_end) {
        const double wm = w->speed(w->ctx, w->t + 0.5 * h);
        const double w1 = w->speed(w->ctx, w->t + h);
        const double th1 = w->th + h / 6.0 * (w->w + 4.0 * wm + w1);
        if (a <= th1) {
            const double te = w->t + crossing(w->th, th1, w->w, w1, h, a) * h;
            return edge(w, te, t_end, t_true, t_meas, count, tooth);
        }
        w->t += h;
        w->th = th1;
        w->w = w1;
    }
    double te = 0.0;
    if (w->angle != NULL && next_by_angle(w, a, t_end, &te)) {
        return edge(w, te, t_end, t_true, t_meas, count, tooth);
    }
    return false;
}

SIM_FLATTEN unsigned long sim_wheel_write(sim_wheel_t *w, sim_out_t *f, double duration)
{
    sim_out_str(f, "t,count,tooth,t_true\n");
    unsigned long n = 0;
    for (;;) {
        double tt, tm;
        uint32_t c;
        unsigned k;
        if (!sim_wheel_next(w, duration, &tt, &tm, &c, &k)) {
            return n;
        }
        if (tm < 0.0) {
            continue; /* jitter before t = 0: not captured */
        }
        /* "%.10f,%lu,%u,%.10f\n" */
        sim_out_fixed(f, tm, 10);
        sim_out_chr(f, ',');
        sim_out_int(f, (long)c);
        sim_out_chr(f, ',');
        sim_out_int(f, (long)k);
        sim_out_chr(f, ',');
        sim_out_fixed(f, tt, 10);
        sim_out_chr(f, '\n');
        n++;
    }
}
