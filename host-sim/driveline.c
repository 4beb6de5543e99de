/* Fixed-step RK4 plant: driveline drive and the plain RK4 baseline (see driveline.h). */
#include "driveline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI      3.14159265358979323846
#define NX      (2 + 2 * SIM_MAX_PAIRS)
#define MAX_WIN 32

typedef struct model {
    const sim_plant_t *pl;
    const sim_rk4_opts_t *o;
    unsigned n;
    double g[SIM_MAX_PAIRS], me[SIM_MAX_PAIRS], k[SIM_MAX_PAIRS], c[SIM_MAX_PAIRS];
    double b[SIM_MAX_PAIRS], rbw[SIM_MAX_PAIRS], aw[SIM_MAX_PAIRS];
    int mode[SIM_MAX_PAIRS];
    double js;
} model_t;

static double mesh_force(const model_t *m, unsigned i, const double *x)
{
    double xi = x[2 + 2 * i], v = x[3 + 2 * i];
    if (m->mode[i] != SIM_FREE) {
        return m->k[i] * (xi - (double)m->mode[i] * m->b[i]) + m->c[i] * v;
    }
    return m->pl->cfg[i].damping_always ? m->c[i] * v : 0.0;
}

/* ws and ws' at (t, x) */
static void shaft(const model_t *m, double t, const double *x, double *ws, double *wsd)
{
    if (m->o->kinematic) {
        *ws = sim_drive_speed(&m->pl->drive, t);
        *wsd = sim_drive_accel(&m->pl->drive, t);
        return;
    }
    double wf = sim_drive_speed(&m->pl->drive, t);
    double tq = m->o->clutch_k * x[0] + m->o->clutch_c * (wf - x[1]);
    for (unsigned i = 0; i < m->n; ++i) {
        tq -= m->g[i] * mesh_force(m, i, x);
    }
    *ws = x[1];
    *wsd = tq / m->js;
}

/* The right-hand side evaluates each force once: in kinematic mode only the prescribed shaft
 * acceleration (its speed enters nowhere), in driveline mode the shaft torque, whose mesh forces
 * are reused for the wheels. A fair RK4 baseline for the event-driven integrator (bench). */
static void rhs(const model_t *m, double t, const double *x, double *dx)
{
    double f[SIM_MAX_PAIRS];
    for (unsigned i = 0; i < m->n; ++i) {
        f[i] = mesh_force(m, i, x);
    }
    double wsd;
    if (m->o->kinematic) {
        wsd = sim_drive_accel(&m->pl->drive, t);
        dx[0] = dx[1] = 0.0;
    } else {
        double wf = sim_drive_speed(&m->pl->drive, t);
        double tq = m->o->clutch_k * x[0] + m->o->clutch_c * (wf - x[1]);
        for (unsigned i = 0; i < m->n; ++i) {
            tq -= m->g[i] * f[i];
        }
        wsd = tq / m->js;
        dx[0] = wf - x[1];
        dx[1] = wsd;
    }
    for (unsigned i = 0; i < m->n; ++i) {
        dx[2 + 2 * i] = x[3 + 2 * i];
        dx[3 + 2 * i] = m->g[i] * wsd - f[i] / m->me[i] + m->aw[i];
    }
}

static void rk4(const model_t *m, double t, const double *x, double h, double *out)
{
    unsigned nx = 2 + 2 * m->n;
    double k1[NX], k2[NX], k3[NX], k4[NX], y[NX] = {0};
    rhs(m, t, x, k1);
    for (unsigned j = 0; j < nx; ++j) {
        y[j] = x[j] + 0.5 * h * k1[j];
    }
    rhs(m, t + 0.5 * h, y, k2);
    for (unsigned j = 0; j < nx; ++j) {
        y[j] = x[j] + 0.5 * h * k2[j];
    }
    rhs(m, t + 0.5 * h, y, k3);
    for (unsigned j = 0; j < nx; ++j) {
        y[j] = x[j] + h * k3[j];
    }
    rhs(m, t + h, y, k4);
    for (unsigned j = 0; j < nx; ++j) {
        out[j] = x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

/* Guard of pair i in its current mode: > 0 while the mode holds. */
static double guard(const model_t *m, unsigned i, const double *x)
{
    double xi = x[2 + 2 * i], b = m->b[i];
    switch (m->mode[i]) {
    case SIM_DRIVE:
        return xi - b;
    case SIM_COAST:
        return -b - xi;
    default:
        return fmin(b - xi, xi + b);
    }
}

/* Wheel tangential acceleration of pair i with the step's mode. */
static double acc_w(const model_t *m, unsigned i, const double *x)
{
    return mesh_force(m, i, x) / m->me[i] - m->aw[i];
}

typedef struct pacc {
    sim_impact_t *imp;
    size_t n, cap;
    double w0[MAX_WIN], w1[MAX_WIN], ws[MAX_WIN];
    size_t wi[MAX_WIN];
    unsigned nw;
    double overall;
} pacc_t;

static bool add_impact(pacc_t *a, double t, int flank, double vd, double win)
{
    if (a->n == a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 256;
        sim_impact_t *p = realloc(a->imp, cap * sizeof *p);
        if (p == NULL) {
            return false;
        }
        a->imp = p;
        a->cap = cap;
    }
    a->imp[a->n] = (sim_impact_t){t, flank, vd, (double)NAN};
    if (a->nw < MAX_WIN) {
        a->w0[a->nw] = t;
        a->w1[a->nw] = t + win;
        a->ws[a->nw] = 0.0;
        a->wi[a->nw] = a->n;
        a->nw++;
    }
    a->n++;
    return true;
}

/* Trapezoid of the linear interpolation of f between (ta, fa) and (tb, fb) over [lo, hi]. */
static double lin_int(double ta, double fa, double tb, double fb, double lo, double hi)
{
    if (!(hi > lo)) {
        return 0.0;
    }
    double s = (fb - fa) / (tb - ta);
    return (hi - lo) * (fa + s * (0.5 * (lo + hi) - ta));
}

static void accumulate(pacc_t *a, double ta, double fa, double tb, double fb, double t_steady)
{
    for (unsigned w = 0; w < a->nw;) {
        double lo = fmax(ta, a->w0[w]), hi = fmin(tb, a->w1[w]);
        a->ws[w] += lin_int(ta, fa, tb, fb, lo, hi);
        if (a->w1[w] <= tb) {
            a->imp[a->wi[w]].rms_win = sqrt(a->ws[w] / (a->w1[w] - a->w0[w]));
            --a->nw;
            a->w0[w] = a->w0[a->nw];
            a->w1[w] = a->w1[a->nw];
            a->ws[w] = a->ws[a->nw];
            a->wi[w] = a->wi[a->nw];
        } else {
            ++w;
        }
    }
    a->overall += lin_int(ta, fa, tb, fb, fmax(ta, t_steady), tb);
}

bool sim_rk4_run(const sim_plant_t *pl, const sim_rk4_opts_t *o,
                 sim_out_t *const trace[SIM_MAX_PAIRS], sim_shaft_trace_t *shaft_out,
                 sim_drv_result_t res[SIM_MAX_PAIRS], char *err, size_t errlen)
{
    model_t m;
    memset(&m, 0, sizeof m);
    m.pl = pl;
    m.o = o;
    m.n = pl->n_pairs;
    double wn_max = 0.0;
    double x[NX] = {0}, x1[NX], xe[NX];
    double load = 0.0;
    for (unsigned i = 0; i < m.n; ++i) {
        const sim_pair_cfg_t *c = &pl->cfg[i];
        m.g[i] = c->rb_pinion * c->pinion_ratio;
        m.me[i] = c->inertia_w / (c->rb_wheel * c->rb_wheel);
        m.k[i] = c->stiffness;
        m.c[i] = 2.0 * c->zeta * sqrt(c->stiffness * m.me[i]);
        m.b[i] = c->half_backlash;
        m.rbw[i] = c->rb_wheel;
        double wn = sqrt(m.k[i] / m.me[i]);
        wn_max = fmax(wn_max, wn);
        double ww = m.g[i] * sim_drive_speed(&pl->drive, 0.0) / c->rb_wheel;
        double tq = sim_plant_drag(pl, i, ww);
        m.aw[i] = c->rb_wheel * tq / c->inertia_w;
        m.mode[i] = SIM_DRIVE;
        x[2 + 2 * i] = m.b[i] + m.aw[i] / (wn * wn);
        load += m.g[i] * m.me[i] * m.aw[i];
    }
    m.js = o->inertia_shaft;
    if (!o->kinematic) {
        if (!(m.js > 0.0) || !(o->clutch_k > 0.0)) {
            snprintf(err, errlen, "driveline: clutch stiffness and shaft inertia must be > 0");
            return false;
        }
        x[0] = load / o->clutch_k;
        x[1] = sim_drive_speed(&pl->drive, 0.0);
    }
    double h = 2.0 * PI / wn_max / o->steps_per_tn;
    double t_end = pl->sc.duration, t_steady = pl->sc.settle;
    pacc_t acc[SIM_MAX_PAIRS];
    memset(acc, 0, sizeof acc);
    double win[SIM_MAX_PAIRS];
    for (unsigned i = 0; i < m.n; ++i) {
        double wn = sqrt(m.k[i] / m.me[i]);
        win[i] = PI / (wn * sqrt(1.0 - pl->cfg[i].zeta * pl->cfg[i].zeta));
    }
    double sample_dt = pl->sc.trace_rate > 0.0 ? 1.0 / pl->sc.trace_rate : 0.0;
    double next_sample = 0.0;
    double shaft_dt = 1e-5, next_shaft = 0.0;
    size_t shaft_cap = 0;
    if (shaft_out != NULL) {
        shaft_out->dt = shaft_dt;
        shaft_out->n = 0;
        shaft_out->w = NULL;
        shaft_cap = (size_t)(t_end / shaft_dt) + 2;
        shaft_out->w = malloc(shaft_cap * sizeof(double));
        if (shaft_out->w == NULL) {
            snprintf(err, errlen, "out of memory");
            return false;
        }
    }
    bool ok = true;
    double t = 0.0;
    while (t < t_end && ok) {
        double hs = fmin(h, t_end - t);
        /* drag frozen over the step, at the shaft speed of its start (kinematic: the drive's
         * speed alone; its acceleration is not needed here) */
        double ws_step = o->kinematic ? sim_drive_speed(&pl->drive, t) : x[1];
        for (unsigned i = 0; i < m.n; ++i) {
            if (pl->cfg[i].drag != NULL) {
                double ww = (m.g[i] * ws_step - x[3 + 2 * i]) / m.rbw[i];
                m.aw[i] = m.rbw[i] * sim_plant_drag(pl, i, ww) / pl->cfg[i].inertia_w;
            }
        }
        rk4(&m, t, x, hs, x1);
        int ev_pair = -1;
        double h_ev = hs;
        for (unsigned i = 0; i < m.n; ++i) {
            if (guard(&m, i, x1) > 0.0) {
                continue;
            }
            double he = hs;
            if (o->locate_events) {
                double a = 0.0, ga = guard(&m, i, x), b = hs, gb = guard(&m, i, x1);
                int side = 0;
                for (int it = 0; it < 60; ++it) {
                    double hm = (ga - gb) != 0.0 ? a + ga * (b - a) / (ga - gb) : 0.5 * (a + b);
                    if (!(hm > a && hm < b)) {
                        hm = 0.5 * (a + b);
                    }
                    rk4(&m, t, x, hm, xe);
                    double gm = guard(&m, i, xe);
                    if (gm > 0.0) {
                        a = hm;
                        ga = gm;
                        if (side == 1) {
                            gb *= 0.5; /* Illinois */
                        }
                        side = 1;
                    } else {
                        b = hm;
                        gb = gm;
                        if (side == -1) {
                            ga *= 0.5;
                        }
                        side = -1;
                    }
                    if (fabs(gm) < 1e-15 * m.b[i] || b - a < 1e-15) {
                        break;
                    }
                }
                he = b;
            }
            if (he < h_ev || ev_pair < 0) {
                h_ev = he;
                ev_pair = (int)i;
            }
        }
        if (ev_pair >= 0 && h_ev < hs) {
            rk4(&m, t, x, h_ev, x1);
        }
        double t1 = t + (ev_pair >= 0 ? h_ev : hs);
        for (unsigned i = 0; i < m.n; ++i) {
            double fa = acc_w(&m, i, x), fb = acc_w(&m, i, x1);
            accumulate(&acc[i], t, fa * fa, t1, fb * fb, t_steady);
        }
        if (trace != NULL && sample_dt > 0.0) {
            while (next_sample <= t1) {
                double f = (next_sample - t) / (t1 - t);
                for (unsigned i = 0; i < m.n; ++i) {
                    if (trace[i] == NULL) {
                        continue;
                    }
                    double xi = x[2 + 2 * i] + f * (x1[2 + 2 * i] - x[2 + 2 * i]);
                    double v = x[3 + 2 * i] + f * (x1[3 + 2 * i] - x[3 + 2 * i]);
                    double ws, wsd;
                    shaft(&m, next_sample, x1, &ws, &wsd);
                    double a0 = acc_w(&m, i, x), a1 = acc_w(&m, i, x1);
                    sim_pair_state_t st;
                    st.xi = xi;
                    st.xi_dot = v;
                    st.acc_w = a0 + f * (a1 - a0);
                    st.force = (a0 + f * (a1 - a0) + m.aw[i]) * m.me[i];
                    st.omega_p = ws * pl->cfg[i].pinion_ratio;
                    st.omega_w = (m.g[i] * ws - v) / m.rbw[i];
                    st.mode = m.mode[i];
                    sim_trace_row(trace[i], next_sample, &st);
                }
                next_sample += sample_dt;
            }
        }
        if (shaft_out != NULL) {
            while (next_shaft <= t1 && shaft_out->n < shaft_cap) {
                double f = (next_shaft - t) / (t1 - t);
                double ws0, ws1, d0;
                shaft(&m, t, x, &ws0, &d0);
                shaft(&m, t1, x1, &ws1, &d0);
                shaft_out->w[shaft_out->n++] = ws0 + f * (ws1 - ws0);
                next_shaft += shaft_dt;
            }
        }
        /* mode changes at t1 */
        for (unsigned i = 0; i < m.n; ++i) {
            bool is_ev = o->locate_events ? (int)i == ev_pair : guard(&m, i, x1) <= 0.0;
            if (!is_ev) {
                continue;
            }
            double xi = x1[2 + 2 * i], v = x1[3 + 2 * i];
            if (m.mode[i] == SIM_FREE) {
                int fl = xi > 0.0 ? SIM_DRIVE : SIM_COAST;
                if (o->locate_events) {
                    x1[2 + 2 * i] = (double)fl * m.b[i];
                }
                m.mode[i] = fl;
                ok = ok && add_impact(&acc[i], t1, fl, fabs(v), win[i]);
            } else {
                if (o->locate_events) {
                    x1[2 + 2 * i] = (double)m.mode[i] * m.b[i];
                }
                m.mode[i] = SIM_FREE;
            }
        }
        memcpy(x, x1, sizeof x);
        t = t1;
    }
    double T = 2.0 * PI / sim_drive_excitation(&pl->drive);
    for (unsigned i = 0; i < m.n; ++i) {
        sim_truth_stats(acc[i].imp, acc[i].n, t_steady, t_end, T, acc[i].overall, &res[i].truth);
        res[i].impacts = acc[i].imp;
        res[i].n_impacts = acc[i].n;
    }
    if (!ok) {
        snprintf(err, errlen, "out of memory");
    }
    return ok;
}

bool sim_driveline_run(const sim_plant_t *pl, sim_out_t *const trace[SIM_MAX_PAIRS],
                       sim_shaft_trace_t *shaft, sim_drv_result_t res[SIM_MAX_PAIRS], char *err,
                       size_t errlen)
{
    sim_rk4_opts_t o;
    o.kinematic = false;
    o.locate_events = true;
    o.steps_per_tn = pl->sc.rk4_steps > 0.0 ? pl->sc.rk4_steps : 200.0;
    o.clutch_k = pl->sc.clutch_k;
    o.clutch_c = isnan(pl->sc.clutch_c) ? 0.0 : pl->sc.clutch_c;
    double r = pl->cfg[0].pinion_ratio;
    o.inertia_shaft = isnan(pl->sc.inertia_shaft) ? pl->inertia_p[0] * r * r : pl->sc.inertia_shaft;
    return sim_rk4_run(pl, &o, trace, shaft, res, err, errlen);
}
