/* Double-precision rebound model: impact-oscillator orbit and impact window (ref_rebound.h). */
#include "rattle_ref/ref_rebound.h"

#include <math.h>
#include <string.h>

#include "rattle/advanced/impact.h"
#include "rattle_ref/ref_impact.h"

#define RB_PI       3.14159265358979323846
#define RB_2PI      (2.0 * RB_PI)
#define RB_STEP     0.05     /* longest flight step, rad of phase */
#define RB_GUARD    4000000L /* flights + contacts per orbit */
#define RB_GL_PIECE 64       /* quadrature pieces of the window */
#define RB_QUASI    1e-10    /* decayed homogeneous contact response, relative to the forced */

/* h - sin h and 1 - cos h - h^2/2 without cancellation. */
static double rb_s(double h)
{
    if (h < 1.0) {
        double z = h * h;
        double t = h * z / 6.0;
        double s = 0.0;
        for (int n = 0; n < 12; n++) {
            s += t;
            t *= -z / (double)((2 * n + 4) * (2 * n + 5));
        }
        return s;
    }
    return h - sin(h);
}

static double rb_c(double h)
{
    if (h < 1.0) {
        double z = h * h;
        double t = -z * z / 24.0;
        double s = 0.0;
        for (int n = 0; n < 12; n++) {
            s += t;
            t *= -z / (double)((2 * n + 5) * (2 * n + 6));
        }
        return s;
    }
    return 1.0 - cos(h) - 0.5 * h * h;
}

typedef struct rb_flight {
    double x0, u0, p0, rho, beta;
} rb_flight_t;

static double rb_x(const rb_flight_t *f, double h)
{
    double a0 = sin(f->p0) - f->rho;
    return f->x0 + f->u0 * h + 0.5 * a0 * h * h + cos(f->p0) * rb_s(h) + sin(f->p0) * rb_c(h);
}

static double rb_u(const rb_flight_t *f, double h)
{
    double a0 = sin(f->p0) - f->rho;
    return f->u0 + a0 * h + cos(f->p0) * (rb_c(h) + 0.5 * h * h) - sin(f->p0) * rb_s(h);
}

/* Bisection for the crossing of the flank `side` (1 drive x = 0, 2 coast x = beta) in [lo, hi]. */
static double rb_refine(const rb_flight_t *f, int side, double lo, double hi)
{
    for (int i = 0; i < 200 && hi - lo > 1e-15 * (1.0 + hi); i++) {
        double m = 0.5 * (lo + hi);
        double x = rb_x(f, m);
        int out = (side == 1) ? (x <= 0.0) : (x >= f->beta);
        if (out) {
            hi = m;
        } else {
            lo = m;
        }
    }
    return hi;
}

/* First h in (0, hmax] where the lead leaves [0, beta]: 0 none, 1 drive, 2 coast. Steps of at most
 * RB_STEP, shortened to 3 |u| / |a| when the acceleration turns the motion back, and every
 * extremum of the lead inside a step checked, so no return to a flank is missed. */
static int rb_next_hit(const rb_flight_t *f, double hmax, double *hit)
{
    double h = 0.0;
    double ua = f->u0;
    while (h < hmax) {
        double a = sin(f->p0 + h) - f->rho;
        double step = RB_STEP;
        if (ua * a < 0.0) {
            step = fmax(fmin(step, 3.0 * fabs(ua) / fabs(a)), 1e-14);
        }
        double hb = fmin(h + step, hmax);
        double xb = rb_x(f, hb);
        double ub = rb_u(f, hb);
        int side = (xb <= 0.0) ? 1 : ((xb >= f->beta) ? 2 : 0);
        double hi = hb;
        if (side == 0 && ua != 0.0 && ((ua > 0.0) != (ub > 0.0))) {
            double l = h;
            double r = hb;
            for (int i = 0; i < 100; i++) {
                double m = 0.5 * (l + r);
                if ((rb_u(f, m) > 0.0) == (ua > 0.0)) {
                    l = m;
                } else {
                    r = m;
                }
            }
            double xe = rb_x(f, l);
            side = (xe <= 0.0) ? 1 : ((xe >= f->beta) ? 2 : 0);
            hi = l;
        }
        if (side != 0) {
            *hit = rb_refine(f, side, h, hi);
            return side;
        }
        h = hb;
        ua = ub;
    }
    *hit = hmax;
    return 0;
}

typedef struct rb_stats {
    int settle;
    long kcur;
    double vmax, fmax_, smax;
    int flank[2];
    double s_u, s_u2, s_f, s_side;
    long n, cls[3];
} rb_stats_t;

static void rb_close_periods(rb_stats_t *st, long k)
{
    for (long kk = st->kcur; kk < k; kk++) {
        if (kk < st->settle) {
            /* transient */
        } else if (kk == st->kcur && st->vmax > 0.0) {
            st->s_u += st->vmax;
            st->s_u2 += st->vmax * st->vmax;
            st->s_f += st->fmax_;
            st->s_side += st->smax;
            st->n++;
            st->cls[(st->flank[0] && st->flank[1]) ? 2 : 1]++;
        } else {
            st->cls[0]++;
        }
        st->vmax = 0.0;
        st->flank[0] = 0;
        st->flank[1] = 0;
    }
    st->kcur = k;
}

/* Contact phase of the finite-contact orbit: penetration y >= 0 beyond the flank (units V / Omega)
 * under y'' + 2 zeta kappa y' + kappa^2 y = s (sin phi - rho), s = +1 coast flank, -1 drive flank,
 * y(phi0) = y0 >= 0, y'(phi0) = v0 (an impact: y0 = 0, v0 > 0). Particular response
 * s (pa sin phi + pb cos phi - rho / kappa^2) plus the damped homogeneous response, all in closed
 * form. */
typedef struct rb_contact {
    double phi0, s, zeta, kappa, kd, rho, pa, pb, c1, c2;
} rb_contact_t;

static void rb_contact_init(rb_contact_t *c, double phi0, double y0, double v0, double s,
                            double zeta, double kappa, double rho)
{
    double k2 = kappa * kappa;
    double den = (k2 - 1.0) * (k2 - 1.0) + 4.0 * zeta * zeta * k2;
    c->phi0 = phi0;
    c->s = s;
    c->zeta = zeta;
    c->kappa = kappa;
    c->kd = kappa * sqrt(1.0 - zeta * zeta);
    c->rho = rho;
    c->pa = (k2 - 1.0) / den;
    c->pb = -2.0 * zeta * kappa / den;
    double yp0 = s * (c->pa * sin(phi0) + c->pb * cos(phi0) - rho / k2);
    double vp0 = s * (c->pa * cos(phi0) - c->pb * sin(phi0));
    c->c1 = y0 - yp0;
    c->c2 = (v0 - vp0 + zeta * kappa * c->c1) / c->kd;
}

/* y and y' at tau = phi - phi0. */
static void rb_contact_at(const rb_contact_t *c, double tau, double *y, double *v)
{
    double phi = c->phi0 + tau;
    double ex = exp(-c->zeta * c->kappa * tau);
    double cs = cos(c->kd * tau);
    double sn = sin(c->kd * tau);
    double yh = ex * (c->c1 * cs + c->c2 * sn);
    double vh = ex * ((c->c2 * c->kd - c->zeta * c->kappa * c->c1) * cs -
                      (c->c1 * c->kd + c->zeta * c->kappa * c->c2) * sn);
    *y = yh + c->s * (c->pa * sin(phi) + c->pb * cos(phi) - c->rho / (c->kappa * c->kappa));
    *v = vh + c->s * (c->pa * cos(phi) - c->pb * sin(phi));
}

/* Phase after phi0 where the contact ends (y back to 0), at most tmax later; speed y' there. */
static double rb_contact_exit(const rb_contact_t *c, double tmax, double *v_exit)
{
    const double step = RB_PI / (12.0 * c->kd);
    double t = 0.0;
    double y;
    double v;
    const double ps = sqrt(c->pa * c->pa + c->pb * c->pb);
    const double lvl = c->rho / (c->kappa * c->kappa * ps);
    const double hom = fabs(c->c1) + fabs(c->c2);
    while (t < tmax) {
        if (hom * exp(-c->zeta * c->kappa * t) < RB_QUASI * ps && lvl < 1.0) {
            /* homogeneous part decayed: the contact ends where the quasi-static particular
             * response s (ps sin(phi + dl) - rho / kappa^2) falls to zero */
            double dl = atan2(c->pb, c->pa);
            double as = asin(lvl);
            double target = (c->s > 0.0) ? RB_PI - as : as;
            double ph = c->phi0 + t + dl;
            double n = ceil((ph - target) / RB_2PI);
            double tz = target + n * RB_2PI - dl - c->phi0;
            if (tz > tmax) {
                break;
            }
            rb_contact_at(c, tz, &y, &v);
            *v_exit = v;
            return tz;
        }
        double tb = fmin(t + step, tmax);
        rb_contact_at(c, tb, &y, &v);
        if (y <= 0.0) {
            double lo = t;
            double hi = tb;
            for (int i = 0; i < 200 && hi - lo > 1e-15 * (1.0 + hi); i++) {
                double m = 0.5 * (lo + hi);
                rb_contact_at(c, m, &y, &v);
                if (y <= 0.0) {
                    hi = m;
                } else {
                    lo = m;
                }
            }
            rb_contact_at(c, hi, &y, &v);
            *v_exit = v;
            return hi;
        }
        t = tb;
    }
    *v_exit = 0.0;
    return tmax;
}

void rattle_ref_rebound_nd_contact(double rho, double beta, double zeta, double kappa, int settle,
                                   int periods, rattle_ref_rebound_nd_t *out)
{
    memset(out, 0, sizeof(*out));
    rb_stats_t st;
    memset(&st, 0, sizeof(st));
    st.settle = settle;
    const double pend = RB_2PI * (double)(settle + periods);
    /* start where the plant starts (rattle-sim's pair: sim_pair_init): at phase 0 (the pinion's
     * deceleration is zero there), in contact with the drive flank at the static deflection of the
     * drag, y = rho / kappa^2, at rest relative to the pinion; the first contact ends where the
     * dynamic response of the mesh releases the wheel (near phi = asin rho) */
    double phi = 0.0;
    double y0 = rho / (kappa * kappa);
    double x = 0.0;
    double u = 0.0;
    int side = 1;
    double vin = 0.0;
    long guard = 0;
    while (phi < pend && guard < RB_GUARD) {
        if (guard > 0) {
            rb_flight_t f = {x, u, phi, rho, beta};
            double h;
            side = rb_next_hit(&f, pend - phi, &h);
            if (side == 0) {
                break;
            }
            vin = fabs(rb_u(&f, h));
            phi += h;
            out->n_impact++;
            rb_close_periods(&st, (long)floor(phi / RB_2PI));
            double a = sin(phi) - rho;
            double press = (side == 2) ? a : -a;
            if (vin > st.vmax) {
                st.vmax = vin;
                st.fmax_ = press;
                st.smax = (side == 2) ? 1.0 : -1.0;
            }
            st.flank[side - 1] = 1;
        }
        guard++;
        rb_contact_t c;
        double s = (side == 2) ? 1.0 : -1.0;
        rb_contact_init(&c, phi, y0, vin, s, zeta, kappa, rho);
        y0 = 0.0;
        double vex;
        double tau = rb_contact_exit(&c, pend - phi, &vex);
        phi += tau;
        x = (side == 2) ? beta : 0.0;
        u = -s * fabs(vex);
        if (u == 0.0) {
            u = -s * 1e-300;
        }
    }
    rb_close_periods(&st, (long)floor(pend / RB_2PI));
    out->ok = guard < RB_GUARD;
    double n = (double)st.n;
    if (st.n > 0) {
        out->u = st.s_u / n;
        out->f = st.s_f / n;
        out->side = st.s_side / n;
        out->cv = (st.n > 1) ? sqrt(fmax(0.0, st.s_u2 / n - out->u * out->u)) / out->u : 0.0;
    }
    int best = 0;
    for (int k = 1; k < 3; k++) {
        if (st.cls[k] > st.cls[best]) {
            best = k;
        }
    }
    out->klass = best;
}

double rattle_ref_restitution(double zeta)
{
    return exp(-RB_PI * zeta / sqrt(1.0 - zeta * zeta));
}

/* Integrands at s = omega_d tau: h1 (homogeneous, per v_d omega_n) and 1 - h2 (step response). */
static void rb_window_terms(double zeta, double s, double *h1, double *r2)
{
    double sq = sqrt(1.0 - zeta * zeta);
    double ex = exp(-zeta / sq * s);
    double sn = sin(s);
    double cs = cos(s);
    *h1 = ex * ((1.0 - 2.0 * zeta * zeta) / sq * sn + 2.0 * zeta * cs);
    *r2 = 1.0 - ex * (cs - zeta / sq * sn);
}

void rattle_ref_window_coef(double zeta, double c[5])
{
    static const double gx[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                 0.9061798459386640};
    static const double gw[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850560399, 0.2369268850560399};
    double i00 = 0.0;
    double i0 = 0.0;
    double i1 = 0.0;
    double i2 = 0.0;
    double i3 = 0.0;
    const double hw = RB_PI / RB_GL_PIECE;
    for (int k = 0; k < RB_GL_PIECE; k++) {
        double mid = ((double)k + 0.5) * hw;
        for (int j = 0; j < 5; j++) {
            double h1;
            double r2;
            rb_window_terms(zeta, mid + 0.5 * hw * gx[j], &h1, &r2);
            double wgt = gw[j] * 0.5 * hw / RB_PI;
            i00 += wgt * h1 * h1;
            i0 += wgt * h1;
            i1 += wgt * h1 * r2;
            i2 += wgt * r2 * r2;
            i3 += wgt * r2;
        }
    }
    c[0] = i0 / i00;
    c[1] = i1 / i00;
    c[2] = i2 / i00;
    c[3] = i3 / i00;
    c[4] = 1.0 / i00;
}

double rattle_ref_window_factor(double zeta, double q, double w)
{
    double c[5];
    rattle_ref_window_coef(zeta, c);
    double w2 =
        1.0 + 2.0 * q * c[1] + q * q * c[2] + 2.0 * w * c[0] + 2.0 * q * w * c[3] + w * w * c[4];
    return sqrt(fmax(w2, 1e-6));
}

void rattle_ref_rebound_eval(double v_amp, double omega, double a_w, double b, double zeta,
                             double omega_n, rattle_ref_rebound_t *out)
{
    memset(out, 0, sizeof(*out));
    double a = v_amp * omega;
    if (!(a > a_w)) {
        return;
    }
    out->rattle = 1;
    double rho = a_w / a;
    double beta = 2.0 * b * omega / v_amp;
    rattle_ref_impact_nd_t kin;
    rattle_ref_impact_solve_nd(1.0 - rho, beta, &kin);
    out->klass = kin.klass;
    rattle_ref_rebound_nd_t nd;
    rattle_ref_rebound_nd_contact(rho, beta, zeta, omega_n / omega, RATTLE_REF_REBOUND_SETTLE,
                                  RATTLE_REF_REBOUND_PERIODS, &nd);
    out->v_d = nd.u * v_amp;
    out->cv = nd.cv;
    if (!(out->v_d > 0.0)) {
        return;
    }
    out->q = nd.f * a / (out->v_d * omega_n);
    out->w = nd.side * a_w / (out->v_d * omega_n);
    double g = 0.0;
    double c[5];
    rattle_ref_window_coef(zeta, c);
    g = sqrt(1.0 / c[4]);
    out->rms = out->v_d * omega_n * g * rattle_ref_window_factor(zeta, out->q, out->w);
}

/* index and fraction of x on ascending nodes n[0 .. m-1], clamped to the last interval (a point
 * beyond an end lies in the end cell, fraction 0 or 1) */
static void rb_locate(const double *n, int m, double x, int *i, double *f)
{
    int k = 0;
    while (k < m - 2 && x >= n[k + 1]) {
        k++;
    }
    *i = k;
    *f = fmin(fmax((x - n[k]) / (n[k + 1] - n[k]), 0.0), 1.0);
}

void rattle_ref_rebound_cell(double rho, double beta, double zeta, double kappa, int cell[4],
                             double frac[4])
{
    double nk[RATTLE_REF_REBOUND_NK];
    double nz[RATTLE_REF_REBOUND_NZ];
    double nb[RATTLE_REF_REBOUND_NB];
    double nr[RATTLE_REF_REBOUND_NR];
    for (int k = 0; k < RATTLE_REF_REBOUND_NK; k++) {
        nk[k] = 2.0 + k; /* log2 kappa */
    }
    for (int z = 0; z < RATTLE_REF_REBOUND_NZ; z++) {
        nz[z] = 0.01 + 0.019 * z;
    }
    for (int b = 0; b < RATTLE_REF_REBOUND_NB; b++) {
        nb[b] = -9.0 + 0.5 * b; /* log2 beta */
    }
    for (int r = 0; r < 10; r++) {
        nr[r] = 0.1 * r; /* sqrt(rho) */
    }
    nr[10] = 0.95;
    nr[11] = 0.975;
    nr[12] = sqrt(0.99);
    rb_locate(nk, RATTLE_REF_REBOUND_NK, log2(kappa), &cell[0], &frac[0]);
    rb_locate(nz, RATTLE_REF_REBOUND_NZ, zeta, &cell[1], &frac[1]);
    rb_locate(nb, RATTLE_REF_REBOUND_NB, log2(beta), &cell[2], &frac[2]);
    rb_locate(nr, RATTLE_REF_REBOUND_NR, sqrt(rho), &cell[3], &frac[3]);
}
