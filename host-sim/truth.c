/* Ground-truth metrics accumulated along the event-driven run (see truth.h). */
#include "truth.h"

#include <math.h>
#include <stdlib.h>

#define PI          3.14159265358979323846
#define MAX_WINDOWS 32

static const double gl_x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                               0.9061798459386640};
static const double gl_w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                               0.2369268850560399, 0.2369268850560399};

double sim_acc2_integral(const sim_pair_t *p, double a, double b)
{
    if (!(b > a)) {
        return 0.0;
    }
    return sim_lin2_int_sq_mode(&p->seg, &p->modes[p->mode != SIM_FREE], a, b, 2.0 * p->seg.alpha,
                                p->seg.kappa, -p->a_w, -p->a_w1);
}

double sim_acc2_integral_gl(const sim_pair_t *p, double a, double b)
{
    if (!(b > a)) {
        return 0.0;
    }
    double len = p->num.quad_len;
    unsigned long n = (unsigned long)ceil((b - a) / len);
    if (n < 1) {
        n = 1;
    }
    double h = (b - a) / (double)n, sum = 0.0;
    for (unsigned long i = 0; i < n; ++i) {
        double c = a + ((double)i + 0.5) * h;
        for (unsigned j = 0; j < 5; ++j) {
            sim_pair_state_t s = sim_pair_eval(p, c + 0.5 * h * gl_x[j]);
            sum += gl_w[j] * s.acc_w * s.acc_w;
        }
    }
    return sum * 0.5 * h;
}

typedef struct window {
    double t0, t1, sum;
    size_t impact;
} window_t;

typedef struct acc {
    const sim_run_opts_t *o;
    window_t win[MAX_WINDOWS];
    unsigned n_win;
    double overall;
    double next_sample;
    sim_impact_t *imp;
    size_t n_imp, cap_imp;
    bool oom;
} acc_t;

/* The integrals of the squared wheel acceleration from the segment start ta = seg.t0 to tb and
 * to every window end before tb, with one call (the closed form's coefficients shared): the
 * windows' sums and the overall sum updated, closed windows stored. */
static void from_start(acc_t *a, const sim_pair_t *p, double ta, double tb)
{
    double ends[MAX_WINDOWS + 1], val[MAX_WINDOWS + 1];
    unsigned n = 0;
    ends[n++] = tb;
    for (unsigned i = 0; i < a->n_win; ++i) {
        if (a->win[i].t1 < tb && a->win[i].t1 > ta) {
            ends[n++] = a->win[i].t1;
        }
    }
    sim_lin2_int_sq_ends(&p->seg, &p->modes[p->mode != SIM_FREE], n, ends, 2.0 * p->seg.alpha,
                         p->seg.kappa, -p->a_w, -p->a_w1, val, &p->at);
    unsigned k = 1;
    for (unsigned i = 0; i < a->n_win;) {
        window_t *w = &a->win[i];
        if (w->t1 < tb && w->t1 > ta) {
            w->sum += val[k++];
        } else if (w->t1 >= tb) {
            w->sum += val[0];
        }
        if (w->t1 <= tb) {
            a->imp[w->impact].rms_win = sqrt(w->sum / (w->t1 - w->t0));
            a->win[i] = a->win[--a->n_win];
        } else {
            ++i;
        }
    }
    if (a->o->t_steady <= ta) {
        a->overall += val[0];
    } else {
        a->overall += sim_acc2_integral(p, a->o->t_steady, tb);
    }
}

/* The windows' and the overall sums over [ta, tb] by one integral per piece. */
static void by_pieces(acc_t *a, const sim_pair_t *p, double ta, double tb)
{
    double full = -1.0; /* integral over the whole interval, computed once when needed */
    for (unsigned i = 0; i < a->n_win;) {
        window_t *w = &a->win[i];
        double lo = ta > w->t0 ? ta : w->t0, hi = tb < w->t1 ? tb : w->t1;
        if (lo == ta && hi == tb) {
            if (full < 0.0) {
                full = sim_acc2_integral(p, ta, tb);
            }
            w->sum += full;
        } else {
            w->sum += sim_acc2_integral(p, lo, hi);
        }
        if (w->t1 <= tb) {
            a->imp[w->impact].rms_win = sqrt(w->sum / (w->t1 - w->t0));
            a->win[i] = a->win[--a->n_win];
        } else {
            ++i;
        }
    }
    double lo = ta > a->o->t_steady ? ta : a->o->t_steady;
    if (lo == ta && full >= 0.0) {
        a->overall += full;
    } else {
        a->overall += sim_acc2_integral(p, lo, tb);
    }
}

static void on_interval(void *ctx, const sim_pair_t *p, double ta, double tb)
{
    acc_t *a = ctx;
    bool from_t0 = ta == p->seg.t0 && tb > ta;
    for (unsigned i = 0; i < a->n_win && from_t0; ++i) {
        from_t0 = a->win[i].t0 <= ta; /* every window open over the whole interval's start */
    }
    if (from_t0) {
        from_start(a, p, ta, tb);
    } else {
        by_pieces(a, p, ta, tb);
    }
    if (a->o->sample != NULL) {
        while (a->next_sample <= tb) {
            if (a->next_sample >= ta) {
                sim_pair_state_t s = sim_pair_eval(p, a->next_sample);
                a->o->sample(a->o->sample_ctx, a->next_sample, &s);
            }
            a->next_sample += a->o->sample_dt;
        }
    }
}

static void add_impact(acc_t *a, const sim_pair_t *p, const sim_event_t *ev)
{
    if (a->n_imp == a->cap_imp) {
        size_t cap = a->cap_imp ? 2 * a->cap_imp : 256;
        sim_impact_t *n = realloc(a->imp, cap * sizeof *n);
        if (n == NULL) {
            a->oom = true;
            return;
        }
        a->imp = n;
        a->cap_imp = cap;
    }
    sim_impact_t *im = &a->imp[a->n_imp];
    im->t = ev->t;
    im->flank = ev->flank;
    im->v_d = ev->v_d;
    im->rms_win = (double)NAN;
    if (a->n_win < MAX_WINDOWS) {
        window_t *w = &a->win[a->n_win++];
        w->t0 = ev->t;
        w->t1 = ev->t + PI / p->wd;
        w->sum = 0.0;
        w->impact = a->n_imp;
    }
    a->n_imp++;
}

void sim_truth_stats(const sim_impact_t *imp, size_t n_imp, double t_steady, double t_end,
                     double period, double overall_sq, sim_truth_t *tr)
{
    double T = period;
    long k0 = (long)ceil(t_steady / T - 1e-9);
    long k1 = (long)floor(t_end / T + 1e-9); /* periods k0 .. k1-1 */
    double s_rms = 0.0, s_rms2 = 0.0, s_vd = 0.0, s_vd2 = 0.0;
    unsigned long n_cls[3] = {0, 0, 0};
    size_t j = 0;
    tr->periods = 0;
    tr->periods_impact = 0;
    tr->periods_double = 0;
    while (j < n_imp && imp[j].t < (double)k0 * T) {
        ++j;
    }
    for (long k = k0; k < k1; ++k) {
        double end = (double)(k + 1) * T;
        bool drive = false, coast = false;
        const sim_impact_t *dom = NULL;
        for (; j < n_imp && imp[j].t < end; ++j) {
            const sim_impact_t *im = &imp[j];
            drive = drive || im->flank > 0;
            coast = coast || im->flank < 0;
            if (dom == NULL || im->v_d > dom->v_d) {
                dom = im;
            }
        }
        if (dom != NULL && isnan(dom->rms_win)) {
            continue; /* window runs past the end: period not usable */
        }
        tr->periods++;
        int cls =
            dom == NULL ? SIM_CLASS_NONE : (drive && coast ? SIM_CLASS_DOUBLE : SIM_CLASS_SINGLE);
        n_cls[cls]++;
        if (dom != NULL) {
            tr->periods_impact++;
            s_rms += dom->rms_win;
            s_rms2 += dom->rms_win * dom->rms_win;
            s_vd += dom->v_d;
            s_vd2 += dom->v_d * dom->v_d;
        }
    }
    tr->periods_double = n_cls[SIM_CLASS_DOUBLE];
    double n = (double)tr->periods_impact;
    tr->rms_first = n > 0 ? s_rms / n : 0.0;
    tr->vd_mean = n > 0 ? s_vd / n : 0.0;
    tr->vd_cv = n > 1 ? sqrt(fmax(0.0, s_vd2 / n - tr->vd_mean * tr->vd_mean)) / tr->vd_mean : 0.0;
    tr->rms_cv =
        n > 1 ? sqrt(fmax(0.0, s_rms2 / n - tr->rms_first * tr->rms_first)) / tr->rms_first : 0.0;
    tr->regime = SIM_CLASS_NONE;
    for (int c = 1; c < 3; ++c) {
        if (n_cls[c] > n_cls[tr->regime]) {
            tr->regime = c;
        }
    }
    tr->stable = tr->periods > 0 && n_cls[tr->regime] == tr->periods &&
                 (tr->regime == SIM_CLASS_NONE || tr->vd_cv < 0.05);
    double span = t_end - t_steady;
    tr->rms_overall = span > 0.0 ? sqrt(overall_sq / span) : 0.0;
    tr->n_impacts = n_imp;
}

bool sim_run_pair(sim_pair_t *p, const sim_run_opts_t *o, sim_truth_t *truth)
{
    acc_t a = {0};
    a.o = o;
    a.next_sample = p->seg.t0;
    p->on_interval = on_interval;
    p->on_interval_ctx = &a;
    sim_event_t ev;
    unsigned long n_imp = 0;
    do {
        sim_pair_step(p, o->t_end, &ev);
        if (ev.kind == SIM_EV_IMPACT) {
            add_impact(&a, p, &ev);
            n_imp++;
        }
    } while (ev.kind != SIM_EV_NONE && !a.oom);
    p->on_interval = NULL;
    sim_truth_stats(a.imp, a.n_imp, o->t_steady, o->t_end,
                    2.0 * PI / sim_drive_excitation(p->drive), a.overall, truth);
    truth->n_impacts = n_imp;
    truth->n_eval = p->n_eval;
    if (o->impacts_out != NULL && !a.oom) {
        *o->impacts_out = a.imp;
        *o->n_impacts_out = a.n_imp;
    } else {
        free(a.imp);
    }
    return !a.oom;
}
