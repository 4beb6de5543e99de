/* Event-driven, piecewise-analytic integrator of one gear pair (see pair.h). */
#include "pair.h"

#include <math.h>
#include <stdio.h>

#include "flatten.h"

#define PI 3.14159265358979323846
/* A falling guard's step reaches this many times the estimated crossing (the second-order
 * estimate is within about 1 % of it at the step lengths the search takes): it lands just past
 * the crossing, where the root finder's first second-order step is within tol_t */
#define SIM_OVERSHOOT 1.02

void sim_num_defaults(sim_num_t *num, const sim_pair_cfg_t *cfg, const sim_drive_t *drive)
{
    double wn = cfg->rb_wheel * sqrt(cfg->stiffness / cfg->inertia_w);
    double wd = wn * sqrt(1.0 - cfg->zeta * cfg->zeta);
    double wex = sim_drive_excitation(drive);
    if (!(num->tol_t > 0.0)) {
        num->tol_t = 1e-11;
    }
    if (!(num->dt_min > 0.0)) {
        num->dt_min = 1e-3 / wn;
    }
    if (!(num->drag_dt > 0.0)) {
        num->drag_dt = wex > 0.0 ? 2.0 * PI / wex / 20.0 : 1e-3;
    }
    if (!(num->drag_tol > 0.0)) {
        num->drag_tol = 1e-3;
    }
    if (!(num->quad_len > 0.0)) {
        num->quad_len = PI / (4.0 * wd);
    }
}

static bool bad(char *err, size_t errlen, const char *field, const char *why)
{
    if (err != NULL && errlen > 0) {
        snprintf(err, errlen, "%s: %s", field, why);
    }
    return false;
}

bool sim_pair_cfg_check(const sim_pair_cfg_t *c, char *err, size_t errlen)
{
    if (!(c->inertia_w > 0.0 && isfinite(c->inertia_w))) {
        return bad(err, errlen, "inertia_w", "must be > 0 kg m^2");
    }
    if (!(c->stiffness > 0.0 && isfinite(c->stiffness))) {
        return bad(err, errlen, "stiffness", "must be > 0 N/m");
    }
    if (!(c->zeta >= 0.0 && c->zeta < 1.0)) {
        return bad(err, errlen, "zeta", "must be in [0, 1)");
    }
    if (!(c->half_backlash > 0.0 && c->half_backlash < 0.01)) {
        return bad(err, errlen, "half_backlash", "must be in (0, 0.01) m");
    }
    if (!(c->rb_pinion > 0.0 && c->rb_pinion < 10.0)) {
        return bad(err, errlen, "rb_pinion", "must be in (0, 10) m");
    }
    if (!(c->rb_wheel > 0.0 && c->rb_wheel < 10.0)) {
        return bad(err, errlen, "rb_wheel", "must be in (0, 10) m");
    }
    if (!(c->pinion_ratio > 0.0 && isfinite(c->pinion_ratio))) {
        return bad(err, errlen, "pinion_ratio", "must be > 0");
    }
    if (c->drag == NULL && !(c->drag_torque >= 0.0 && isfinite(c->drag_torque))) {
        return bad(err, errlen, "drag_torque", "must be >= 0 N m");
    }
    return true;
}

double sim_pair_pinion_v(const sim_pair_t *p, double t)
{
    return p->up_gain * sim_drive_speed(p->drive, t);
}

/* Solve the closed form from state (xi, xi_dot) at t0 in the current mode. */
static bool build_seg(sim_pair_t *p, double t0, double xi, double xi_dot)
{
    const sim_drive_t *d = p->drive;
    double torque = p->cfg.drag_torque, slope = 0.0; /* N m, N m/s */
    double piece_dt = p->num.drag_dt;
    double sn[SIM_MAX_ORDERS], cs[SIM_MAX_ORDERS]; /* the drive's phases at t0 */
    bool have_sc = false;
    if (p->cfg.drag != NULL) {
        /* speed-dependent drag, linear in time over the piece: T(t) = T0 + T' w_w' (t - t0),
         * with the wheel's acceleration w_w' of the phase (free flight: the drag deceleration;
         * contact: the wheel follows the pinion). In contact the piece ends when the neglected
         * curvature (the pinion's jerk) may have moved the drag by drag_tol (relative). */
        double rb = p->cfg.rb_wheel, acc_s = 0.0;
        double omega_w =
            (p->up_gain * sim_drive_speed_accel_sc(d, t0, &acc_s, sn, cs) - xi_dot) / rb;
        have_sc = d->prof_t == NULL;
        double dtdw; /* N m per rad/s */
        if (p->cfg.drag3 != NULL) {
            dtdw = p->cfg.drag3(p->cfg.drag_ctx, omega_w, &torque);
        } else {
            torque = p->cfg.drag(p->cfg.drag_ctx, omega_w);
            dtdw = p->cfg.drag(p->cfg.drag_ctx, omega_w + 0.5) -
                   p->cfg.drag(p->cfg.drag_ctx, omega_w - 0.5);
        }
        double wdot = p->mode == SIM_FREE ? -torque / p->cfg.inertia_w : p->up_gain * acc_s / rb;
        slope = dtdw * wdot;
        if (p->mode != SIM_FREE && dtdw != 0.0) {
            double jerk = p->up_gain * p->drive_jerk_max / rb; /* bound of |w_w''|, rad/s^3 */
            double lim = sqrt(2.0 * p->num.drag_tol * fabs(torque) / (fabs(dtdw) * jerk));
            piece_dt = lim < piece_dt ? lim : piece_dt;
        }
        if (piece_dt < 1e-3 * p->num.drag_dt) {
            piece_dt = 1e-3 * p->num.drag_dt;
        }
    }
    p->a_w = p->cfg.rb_wheel * torque / p->cfg.inertia_w;
    p->a_w1 = p->cfg.rb_wheel * slope / p->cfg.inertia_w;
    p->piece = sim_drive_piece(d, t0, p->piece);
    double c0 = p->a_w + p->up_gain * sim_drive_piece_accel(d, p->piece, t0);
    double y0 = xi - (double)p->mode * p->cfg.half_backlash;
    if (!sim_lin2_start(&p->seg, &p->modes[p->mode != SIM_FREE], t0, y0, xi_dot, c0, p->a_w1,
                        piece_dt, have_sc ? sn : NULL, have_sc ? cs : NULL)) {
        return false;
    }
    p->seg_limit = sim_drive_piece_end(d, p->piece, t0);
    if (p->cfg.drag != NULL && t0 + piece_dt < p->seg_limit) {
        p->seg_limit = t0 + piece_dt;
    }
    p->search_t = t0;
    return true;
}

bool sim_pair_init_state(sim_pair_t *p, const sim_pair_cfg_t *cfg, const sim_drive_t *drive,
                         const sim_num_t *num, double t0, double xi, double xi_dot, int mode)
{
    if (!sim_pair_cfg_check(cfg, NULL, 0)) {
        return false;
    }
    p->cfg = *cfg;
    p->drive = drive;
    if (num != NULL) {
        p->num = *num;
    } else {
        p->num = (sim_num_t){0.0, 0.0, 0.0, 0.0, 0.0};
    }
    sim_num_defaults(&p->num, cfg, drive);
    p->m_e = cfg->inertia_w / (cfg->rb_wheel * cfg->rb_wheel);
    p->wn = sqrt(cfg->stiffness / p->m_e);
    p->wd = p->wn * sqrt(1.0 - cfg->zeta * cfg->zeta);
    p->alpha = cfg->zeta * p->wn;
    p->up_gain = cfg->rb_pinion * cfg->pinion_ratio;
    p->drive_jerk_max = 0.0;
    for (unsigned k = 0; k < drive->n; ++k) {
        double w = drive->order[k] * drive->omega_m;
        p->drive_jerk_max += drive->amp[k] * w * w;
    }
    if (drive->prof_t != NULL) {
        p->drive_jerk_max = 0.0; /* constant acceleration per piece; pieces end at breakpoints */
    }
    p->mode = mode;
    p->a_w = 0.0;
    p->a_w1 = 0.0;
    p->piece = 0;
    p->n_eval = 0;
    p->on_interval = NULL;
    p->on_interval_ctx = NULL;
    p->at.tau = (double)NAN; /* no evaluation's factors yet */
    p->at.w_ok = 0;
    /* the two equations (free flight, contact) with the drive's sinusoids as forcing */
    sim_forcing_t f = {0};
    if (drive->prof_t == NULL) {
        f.n = drive->n;
        for (unsigned k = 0; k < drive->n; ++k) {
            double w = drive->order[k] * drive->omega_m;
            f.omega[k] = w;
            f.phase[k] = drive->phase[k];
            f.amp[k] = -p->up_gain * drive->amp[k] * w;
        }
    }
    if (!sim_lin2_mode_init(&p->modes[0], cfg->damping_always ? p->alpha : 0.0, 0.0, &f) ||
        !sim_lin2_mode_init(&p->modes[1], p->alpha, p->wn * p->wn, &f)) {
        return false;
    }
    return build_seg(p, t0, xi, xi_dot);
}

bool sim_pair_init(sim_pair_t *p, const sim_pair_cfg_t *cfg, const sim_drive_t *drive,
                   const sim_num_t *num, double t0)
{
    if (!sim_pair_cfg_check(cfg, NULL, 0)) {
        return false;
    }
    double torque = cfg->drag_torque;
    if (cfg->drag != NULL) {
        double omega_w =
            cfg->rb_pinion * cfg->pinion_ratio * sim_drive_speed(drive, t0) / cfg->rb_wheel;
        torque = cfg->drag(cfg->drag_ctx, omega_w);
    }
    /* static deflection: k (xi - b) = m_e a_w, i.e. xi = b + a_w / omega_n^2 */
    double a_w = cfg->rb_wheel * torque / cfg->inertia_w;
    double wn2 = cfg->stiffness * cfg->rb_wheel * cfg->rb_wheel / cfg->inertia_w;
    return sim_pair_init_state(p, cfg, drive, num, t0, cfg->half_backlash + a_w / wn2, 0.0,
                               SIM_DRIVE);
}

sim_pair_state_t sim_pair_eval(const sim_pair_t *p, double t)
{
    sim_y3_t y = sim_lin2_eval(&p->seg, t);
    sim_pair_state_t s;
    double fm = 2.0 * p->seg.alpha * y.v + p->seg.kappa * y.y; /* mesh force / m_e */
    s.xi = y.y + (double)p->mode * p->cfg.half_backlash;
    s.xi_dot = y.v;
    s.acc_w = fm - (p->a_w + p->a_w1 * (t - p->seg.t0));
    s.force = p->m_e * fm;
    double vp = sim_pair_pinion_v(p, t);
    s.omega_p = vp / p->cfg.rb_pinion;
    s.omega_w = (vp - y.v) / p->cfg.rb_wheel;
    s.mode = p->mode;
    return s;
}

/* Guard values (distance to the next boundary, positive inside the current mode). */
typedef struct guard2 {
    unsigned n;
    double g[2], dg[2], ddg[2];
    int flank[2]; /* which contact a zero crossing enters (free flight) */
} guard2_t;

static guard2_t guards(const sim_pair_t *p, sim_y3_t y)
{
    guard2_t g;
    double b = p->cfg.half_backlash;
    if (p->mode == SIM_FREE) {
        g.n = 2;
        g.g[0] = b - y.y;
        g.dg[0] = -y.v;
        g.ddg[0] = -y.a;
        g.flank[0] = SIM_DRIVE;
        g.g[1] = y.y + b;
        g.dg[1] = y.v;
        g.ddg[1] = y.a;
        g.flank[1] = SIM_COAST;
    } else {
        g.n = 1;
        double s = (double)p->mode;
        g.g[0] = s * y.y;
        g.dg[0] = s * y.v;
        g.ddg[0] = s * y.a;
        g.flank[0] = p->mode;
        g.g[1] = 0.0;
        g.dg[1] = 0.0;
        g.ddg[1] = 0.0;
        g.flank[1] = 0;
    }
    return g;
}

/* The step s of the root of the guard's second-order Taylor polynomial g + g' s + g'' s^2 / 2
 * nearest 0 (Newton's g / g' corrected for the curvature; Newton's step itself where the
 * polynomial has no real root); NAN for g' = 0 without a root. */
static double taylor2_step(double g, double dg, double ddg)
{
    double disc = dg * dg - 2.0 * g * ddg;
    if (dg == 0.0 && !(disc > 0.0)) {
        return (double)NAN;
    }
    if (!(disc >= 0.0)) {
        return -g / dg;
    }
    double q = dg + (dg < 0.0 ? -sqrt(disc) : sqrt(disc)); /* |q| >= |g'|: no cancellation */
    return -2.0 * g / q;
}

/* Step over which an undetected zero crossing of g is impossible, given |g''| <= g2max:
 *  - the quadratic lower bound g + g' s - g2max s^2 / 2 stays positive up to s_q;
 *  - while g is falling, g' stays negative for s < |g'| / g2max, so g is monotonic there: a step
 *    of that length either keeps g > 0 (no crossing inside) or brackets exactly one crossing.
 *    It is used up to SIM_OVERSHOOT times the estimate of the crossing (the root of the
 *    second-order Taylor polynomial with the guard's g'', else Newton's g / |g'|), which then
 *    lands just past it instead of creeping up from one side. Any length within these two
 *    regions is safe; the estimate only chooses one. */
static double safe_step(double g, double dg, double ddg, double g2max)
{
    if (g < 0.0) {
        g = 0.0;
    }
    if (!(g2max > 0.0)) {
        return dg < 0.0 ? 1.5 * g / -dg : HUGE_VAL;
    }
    double sq = (dg + sqrt(dg * dg + 2.0 * g2max * g)) / g2max;
    if (dg < 0.0) {
        double est = taylor2_step(g, dg, ddg);
        if (!(est > 0.0)) {
            est = g / -dg;
        }
        double mono = 0.9 * -dg / g2max, newton = SIM_OVERSHOOT * est;
        double sm = mono < newton ? mono : newton;
        return sm > sq ? sm : sq;
    }
    return sq;
}

/* Root of guard `which` in [a, b] with g(a) > 0 >= g(b) (values and slopes given, ya and yb
 * the closed form there, ata and atb their factors): safeguarded second-order Newton (the root of
 * the guard's Taylor polynomial to g'', bisection where that leaves the bracket). *y_root is the
 * closed form at the returned time and *at its factors when it was evaluated there (*have_y), else
 * y_root is untouched. */
static double find_root(sim_pair_t *p, unsigned which, const guard2_t *ga_, sim_y3_t ya, double a,
                        const guard2_t *gb_, sim_y3_t yb, double b, sim_y3_t *y_root, bool *have_y,
                        const sim_lin2_at_t *ata, const sim_lin2_at_t *atb, sim_lin2_at_t *at)
{
    bool left = fabs(ga_->g[which]) < fabs(gb_->g[which]);
    double t = left ? a : b;
    *at = left ? *ata : *atb;
    const guard2_t *g0 = left ? ga_ : gb_;
    sim_y3_t y = left ? ya : yb;
    double g = g0->g[which], dg = g0->dg[which], ddg = g0->ddg[which];
    /* g''' estimated from the two latest evaluations' g'' (the bracket's ends first) */
    const guard2_t *g1 = left ? gb_ : ga_;
    double t_prev = left ? b : a, ddg_prev = g1->ddg[which];
    *have_y = false;
    for (int it = 0; it < 100; ++it) {
        double tn = 0.5 * (a + b);
        double s2 = taylor2_step(g, dg, ddg);
        bool newton = t + s2 > a && t + s2 < b;
        if (newton) {
            tn = t + s2;
        }
        if (dg != 0.0 && fabs(g / dg) < p->num.tol_t) {
            /* the Newton estimate says t is within tol_t of the root: the second-order step
             * from there is the root to rounding (its error is about g''' (g / g')^3 / g') */
            if (newton && tn != t) {
                return tn;
            }
            break;
        }
        double step = fabs(tn - t);
        /* the second-order step's error is about |g'''| step^3 / (6 |g'|): if that is well below
         * the tolerance (under tol_t / 60 with the estimated g'''), tn is the root without a
         * further evaluation */
        double g3 = fabs((ddg - ddg_prev) / (t - t_prev));
        if (newton && g3 * step * step * step < 0.1 * fabs(dg) * p->num.tol_t) {
            return tn;
        }
        t_prev = t;
        ddg_prev = ddg;
        t = tn;
        double decay;
        y = sim_lin2_eval_at(&p->seg, t, &decay, at);
        guard2_t gg = guards(p, y);
        g = gg.g[which];
        dg = gg.dg[which];
        ddg = gg.ddg[which];
        p->n_eval++;
        if (g > 0.0) {
            a = t;
        } else {
            b = t;
        }
        if (step < p->num.tol_t || b - a < p->num.tol_t || g == 0.0) {
            break;
        }
    }
    *y_root = y;
    *have_y = true;
    return t;
}

static void report(sim_pair_t *p, double ta, double tb)
{
    if (p->on_interval != NULL && tb > ta) {
        p->on_interval(p->on_interval_ctx, p, ta, tb);
    }
}

/* The integrator's inner loops: every closed-form evaluation and segment start inlined. */
SIM_FLATTEN void sim_pair_step(sim_pair_t *p, double t_limit, sim_event_t *ev)
{
    ev->kind = SIM_EV_NONE;
    ev->flank = 0;
    ev->v_d = 0.0;
    double t_rep = p->search_t; /* start of the not yet reported interval */
    for (;;) {
        double tend = p->seg_limit < t_limit ? p->seg_limit : t_limit;
        double t = p->search_t;
        double decay = 1.0;
        sim_lin2_at_t
            ats[2]; /* the factors of y and of y1 (the exact integral to tend uses them) */
        unsigned iy = 0;
        sim_y3_t y = sim_lin2_eval_at(&p->seg, t, &decay, &ats[iy]);
        p->n_eval++;
        guard2_t g = guards(p, y); /* the guards at t (carried over from the step's end) */
        while (t < tend) {
            double g2 = sim_lin2_bound_at(&p->seg, decay);
            double dt = HUGE_VAL;
            for (unsigned i = 0; i < g.n; ++i) {
                double s = safe_step(g.g[i], g.dg[i], g.ddg[i], g2);
                dt = s < dt ? s : dt;
            }
            if (dt < p->num.dt_min) {
                dt = p->num.dt_min;
            }
            double t1 = (t + dt < tend) ? t + dt : tend;
            double decay1 = 1.0;
            sim_y3_t y1 = sim_lin2_eval_at(&p->seg, t1, &decay1, &ats[1u - iy]);
            p->n_eval++;
            guard2_t g1 = guards(p, y1);
            for (unsigned i = 0; i < g1.n; ++i) {
                if (g1.g[i] <= 0.0) {
                    sim_y3_t s;
                    bool have = false;
                    double te = find_root(p, i, &g, y, t, &g1, y1, t1, &s, &have, &ats[iy],
                                          &ats[1u - iy], &p->at);
                    if (!have) {
                        double dec;
                        s = sim_lin2_eval_at(&p->seg, te, &dec, &p->at); /* y' = xi' */
                        p->n_eval++;
                    }
                    report(p, t_rep, te);
                    ev->t = te;
                    if (p->mode == SIM_FREE) {
                        ev->kind = SIM_EV_IMPACT;
                        ev->flank = g1.flank[i];
                        ev->v_d = fabs(s.v);
                        p->mode = g1.flank[i];
                    } else {
                        ev->kind = SIM_EV_EXIT;
                        ev->flank = p->mode;
                        p->mode = SIM_FREE;
                    }
                    /* the boundary is met exactly: xi = +-b */
                    double xb = (double)g1.flank[i] * p->cfg.half_backlash;
                    (void)build_seg(p, te, xb, s.v);
                    return;
                }
            }
            t = t1;
            y = y1;
            g = g1;
            decay = decay1;
            iy = 1u - iy;
        }
        p->search_t = tend;
        p->at = ats[iy]; /* y is the closed form at tend */
        if (tend >= t_limit) {
            report(p, t_rep, t_limit);
            return;
        }
        /* refresh the closed form (drag update or profile breakpoint); state carried over */
        sim_y3_t s = y; /* the closed form at t = tend */
        report(p, t_rep, tend);
        t_rep = tend;
        (void)build_seg(p, tend, s.y + (double)p->mode * p->cfg.half_backlash, s.v);
    }
}
