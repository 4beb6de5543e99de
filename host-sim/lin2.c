/* Closed-form linear second-order segment: homogeneous + particular solution (see lin2.h). */
#include "lin2.h"

#include <complex.h>
#include <math.h>

#include "fastmath.h"

enum { KIND_OSC = 0, KIND_DAMPED_FREE = 1, KIND_FREE = 2 };

/* Particular solution (constant and sinusoids) and its two derivatives at time t; at != NULL: the
 * first sinusoid's cos and sin of W tau kept there when the kernels gave them. */
static inline sim_y3_t particular(const sim_lin2_t *s, double t, sim_lin2_at_t *at)
{
    double tau = t - s->t0;
    sim_y3_t r = {0.0, 0.0, 0.0};
    if (s->kind == KIND_OSC) {
        r.y = s->yc + s->yr * tau;
        r.v = s->yr;
    } else if (s->kind == KIND_DAMPED_FREE) {
        r.y = (s->pa + s->pb * tau) * tau;
        r.v = s->pa + 2.0 * s->pb * tau;
        r.a = 2.0 * s->pb;
    } else {
        r.a = s->c0 + s->c1 * tau;
        r.v = (s->c0 + 0.5 * s->c1 * tau) * tau;
        r.y = (0.5 * s->c0 + s->c1 * tau / 6.0) * tau * tau;
    }
    for (unsigned k = 0; k < s->n; ++k) {
        double sn, cs, x = s->omega[k] * tau;
        if (tau == 0.0) { /* what the kernels give at 0: sin 0 = 0, cos 0 = 1 exactly */
            sn = s->ph_im[k];
            cs = s->ph_re[k];
        } else if (fabs(x) <= 0.78) {
            /* the phase at t0 rotated by W tau (|W tau| <= pi/4: the kernels alone, no
             * reduction; tau = 0 gives the phase at t0 exactly) */
            double sx = sim_ksin(x, 0.0), cx = sim_kcos(x, 0.0);
            if (at != NULL && k == 0) {
                at->cw = cx;
                at->sw = sx;
                at->w_ok = 1;
            }
            sn = s->ph_im[k] * cx + s->ph_re[k] * sx;
            cs = s->ph_re[k] * cx - s->ph_im[k] * sx;
        } else {
            sim_sincos(s->omega[k] * t + s->phase[k], &sn, &cs);
        }
        double w = s->omega[k];
        double yk = s->P[k] * sn + s->Q[k] * cs;
        r.y += yk;
        r.v += w * (s->P[k] * cs - s->Q[k] * sn);
        r.a -= w * w * yk;
    }
    return r;
}

static inline void add_homogeneous(const sim_lin2_t *s, double tau, double e, double cs, double sn,
                                   sim_y3_t *r);

/* 1 / z of a complex z != 0 as (re, im); 0 for z = 0 */
static void inv_c(double re, double im, double out[2])
{
    double m2 = re * re + im * im;
    out[0] = m2 > 0.0 ? re / m2 : 0.0;
    out[1] = m2 > 0.0 ? -im / m2 : 0.0;
}

/* *mu_min = the smaller of itself (0: none yet) and |re| + |im| of a nonzero exponent */
static void mu_min_add(double *mu_min, double re, double im)
{
    double a = fabs(re) + fabs(im);
    if (a > 0.0 && (*mu_min == 0.0 || a < *mu_min)) {
        *mu_min = a;
    }
}

bool sim_lin2_mode_init(sim_lin2_mode_t *m, double alpha, double kappa, const sim_forcing_t *f)
{
    if (!(alpha >= 0.0) || !(kappa >= 0.0) || f->n > SIM_MAX_ORDERS) {
        return false;
    }
    m->alpha = alpha;
    m->kappa = kappa;
    m->wd = 0.0;
    m->n = f->n;
    if (kappa > 0.0) {
        if (alpha * alpha >= kappa) {
            return false; /* overdamped or critical: not a mesh regime */
        }
        m->kind = KIND_OSC;
        m->wd = sqrt(kappa - alpha * alpha);
    } else if (alpha > 0.0) {
        m->kind = KIND_DAMPED_FREE;
    } else {
        m->kind = KIND_FREE;
    }
    for (unsigned k = 0; k < f->n; ++k) {
        double w = f->omega[k];
        double re = kappa - w * w, im = 2.0 * alpha * w;
        double d = re * re + im * im;
        if (!(w > 0.0) || !(d > 0.0)) {
            return false;
        }
        m->omega[k] = w;
        m->phase[k] = f->phase[k];
        m->P[k] = f->amp[k] * re / d;
        m->Q[k] = -f->amp[k] * im / d;
        m->p2sin[k] = w * w * sqrt(m->P[k] * m->P[k] + m->Q[k] * m->Q[k]);
    }
    /* the exponents of the exact integral, in sim_lin2_int_sq's order */
    double l[SIM_MAX_ORDERS + 1][2];
    unsigned n = 0;
    if (m->kind == KIND_OSC) {
        l[n][0] = -alpha;
        l[n][1] = m->wd;
        ++n;
    } else if (m->kind == KIND_DAMPED_FREE) {
        l[n][0] = -2.0 * alpha;
        l[n][1] = 0.0;
        ++n;
    }
    for (unsigned k = 0; k < f->n; ++k) {
        l[n][0] = 0.0;
        l[n][1] = f->omega[k];
        ++n;
    }
    m->n_exp = n;
    m->mu_min = 0.0;
    unsigned q = 0;
    for (unsigned j = 0; j < n; ++j) {
        inv_c(l[j][0], l[j][1], m->inv_l[j]);
        mu_min_add(&m->mu_min, l[j][0], l[j][1]);
        for (unsigned k = j; k < n; ++k, ++q) {
            inv_c(l[j][0] + l[k][0], l[j][1] + l[k][1], m->inv_pair[q][0]);
            inv_c(l[j][0] + l[k][0], l[j][1] - l[k][1], m->inv_pair[q][1]);
            mu_min_add(&m->mu_min, l[j][0] + l[k][0], l[j][1] + l[k][1]);
            mu_min_add(&m->mu_min, l[j][0] + l[k][0], l[j][1] - l[k][1]);
        }
    }
    return true;
}

bool sim_lin2_start(sim_lin2_t *s, const sim_lin2_mode_t *m, double t0, double y0, double v0,
                    double c0, double c1, double tau_max, const double *sn, const double *cs)
{
    double alpha = m->alpha, kappa = m->kappa;
    s->t0 = t0;
    s->alpha = alpha;
    s->kappa = kappa;
    s->c0 = c0;
    s->c1 = c1;
    s->tau_max = tau_max;
    s->n = m->n;
    s->yc = s->yr = s->pa = s->pb = 0.0;
    s->wd = m->wd;
    s->kind = m->kind;
    if (c1 != 0.0 && !(tau_max < HUGE_VAL)) {
        return false; /* a ramp needs a finite validity for the acceleration bound */
    }
    if (s->kind == KIND_OSC) {
        s->yr = c1 / kappa;
        s->yc = c0 / kappa - 2.0 * alpha * c1 / (kappa * kappa);
    } else if (s->kind == KIND_DAMPED_FREE) {
        s->pb = c1 / (4.0 * alpha);
        s->pa = (c0 - 2.0 * s->pb) / (2.0 * alpha);
    }
    if (s->kind == KIND_FREE) {
        s->p2max = fabs(c0) + (c1 != 0.0 ? fabs(c1) * tau_max : 0.0);
    } else {
        s->p2max = 2.0 * fabs(s->pb);
    }
    for (unsigned k = 0; k < m->n; ++k) {
        s->omega[k] = m->omega[k];
        s->phase[k] = m->phase[k];
        if (sn != NULL) {
            s->ph_im[k] = sn[k];
            s->ph_re[k] = cs[k];
        } else {
            sim_sincos(m->omega[k] * t0 + m->phase[k], &s->ph_im[k], &s->ph_re[k]);
        }
        s->P[k] = m->P[k];
        s->Q[k] = m->Q[k];
        s->p2max += m->p2sin[k];
    }
    sim_y3_t p = particular(s, t0, NULL);
    double h0 = y0 - p.y, h1 = v0 - p.v;
    if (s->kind == KIND_OSC) {
        s->hA = h0;
        s->hB = (h1 + alpha * h0) / s->wd;
        double a1 = -alpha * s->hA + s->wd * s->hB, b1 = -alpha * s->hB - s->wd * s->hA;
        double a2 = -alpha * a1 + s->wd * b1, b2 = -alpha * b1 - s->wd * a1;
        s->h2max0 = sqrt(a2 * a2 + b2 * b2);
    } else if (s->kind == KIND_DAMPED_FREE) {
        s->hB = -h1 / (2.0 * alpha);
        s->hA = h0 - s->hB;
        s->h2max0 = 4.0 * alpha * alpha * fabs(s->hB);
    } else {
        s->hA = h0;
        s->hB = h1;
        s->h2max0 = 0.0;
    }
    /* the value at t0, as sim_lin2_eval computes it at tau = 0: exp(-0) = cos(0) = 1, sin(0) = 0
     * exactly, so the same arithmetic without the calls gives the same bits */
    s->y_t0 = p;
    add_homogeneous(s, 0.0, 1.0, 1.0, 0.0, &s->y_t0);
    return true;
}

bool sim_lin2_init(sim_lin2_t *s, double t0, double y0, double v0, double alpha, double kappa,
                   const sim_forcing_t *f)
{
    sim_lin2_mode_t m;
    if (!sim_lin2_mode_init(&m, alpha, kappa, f)) {
        return false;
    }
    return sim_lin2_start(s, &m, t0, y0, v0, f->c0, f->c1, f->tau_max, NULL, NULL);
}

/* Add the homogeneous solution at tau = t - t0 to r, given e = its decay factor, cs, sn = cos and
 * sin of wd tau (the eval computes them; at tau = 0 they are exactly 1, 1, 0). */
static inline void add_homogeneous(const sim_lin2_t *s, double tau, double e, double cs, double sn,
                                   sim_y3_t *r)
{
    if (s->kind == KIND_OSC) {
        double h = e * (s->hA * cs + s->hB * sn);
        double hv = e * ((-s->alpha * s->hA + s->wd * s->hB) * cs +
                         (-s->alpha * s->hB - s->wd * s->hA) * sn);
        r->y += h;
        r->v += hv;
        r->a += -2.0 * s->alpha * hv - s->kappa * h;
    } else if (s->kind == KIND_DAMPED_FREE) {
        r->y += s->hA + s->hB * e;
        r->v += -2.0 * s->alpha * s->hB * e;
        r->a += 4.0 * s->alpha * s->alpha * s->hB * e;
    } else {
        r->y += s->hA + s->hB * tau;
        r->v += s->hB;
    }
}

sim_y3_t sim_lin2_eval(const sim_lin2_t *s, double t)
{
    double decay;
    return sim_lin2_eval_d(s, t, &decay);
}

sim_y3_t sim_lin2_eval_d(const sim_lin2_t *s, double t, double *decay)
{
    return sim_lin2_eval_at(s, t, decay, NULL);
}

sim_y3_t sim_lin2_eval_at(const sim_lin2_t *s, double t, double *decay, sim_lin2_at_t *at)
{
    double tau = t - s->t0;
    if (at != NULL) {
        at->tau = tau;
        at->w_ok = 0;
    }
    if (t == s->t0) {
        *decay = 1.0;   /* exp(-0) */
        return s->y_t0; /* what the general case gives at tau = 0 */
    }
    sim_y3_t r = particular(s, t, at);
    double e = 1.0, cs = 1.0, sn = 0.0;
    if (s->kind == KIND_OSC) {
        e = sim_exp(-s->alpha * tau);
        sim_sincos(s->wd * tau, &sn, &cs);
    } else if (s->kind == KIND_DAMPED_FREE) {
        e = sim_exp(-2.0 * s->alpha * tau);
    }
    add_homogeneous(s, tau, e, cs, sn, &r);
    *decay = e;
    if (at != NULL) {
        at->e = e;
        at->cs = cs;
        at->sn = sn;
    }
    return r;
}

double sim_lin2_accel_bound(const sim_lin2_t *s, double t)
{
    double tau = t - s->t0;
    if (tau < 0.0) {
        tau = 0.0;
    }
    double decay = 0.0;
    if (s->kind == KIND_OSC) {
        decay = sim_exp(-s->alpha * tau);
    } else if (s->kind == KIND_DAMPED_FREE) {
        decay = sim_exp(-2.0 * s->alpha * tau);
    }
    return s->h2max0 * decay + s->p2max;
}

/* re + i im without CMPLX (missing for clang with glibc) or the float constant I (C11 6.2.5:
 * a complex number has the layout of an array of its two parts) */
static double complex cplx(double re, double im)
{
    union {
        double complex z;
        double d[2];
    } u;
    u.d[0] = re;
    u.d[1] = im;
    return u.z;
}

/* e^(l tau) for real tau: e^(Re l tau) (cos, sin)(Im l tau) by the inline functions */
static double complex cexp_fast(double complex l, double tau)
{
    double sn = 0.0, cs = 1.0;
    if (cimag(l) != 0.0) {
        sim_sincos(cimag(l) * tau, &sn, &cs);
    }
    double e = creal(l) != 0.0 ? sim_exp(creal(l) * tau) : 1.0;
    return cplx(e * cs, e * sn);
}

/* 1 / mu: from the mode's table (inv != NULL) or by one division */
static inline double complex recip(double complex mu, const double *inv)
{
    if (inv != NULL) {
        return cplx(inv[0], inv[1]);
    }
    double m2 = creal(mu) * creal(mu) + cimag(mu) * cimag(mu); /* no __divdc3 call */
    return conj(mu) / m2;
}

/* integral over [a, b] of e^(mu tau) d tau, given ea = e^(mu a), eb = e^(mu b), d = b - a;
 * inv: 1 / mu or NULL */
static double complex int_exp(double complex mu, double complex ea, double complex eb, double d,
                              const double *inv)
{
    double complex x = mu * d;
    if (fabs(creal(x)) + fabs(cimag(x)) < 1e-3) {
        return ea * d * (1.0 + x / 2.0 + x * x / 6.0 + x * x * x / 24.0 + x * x * x * x / 120.0);
    }
    if (inv != NULL) {
        return (eb - ea) * cplx(inv[0], inv[1]);
    }
    double m2 = creal(mu) * creal(mu) + cimag(mu) * cimag(mu); /* no __divdc3 call */
    return (eb - ea) * conj(mu) / m2;
}

/* integral over [a, b] of tau e^(mu tau) d tau (a = ta, b = tb), given ea, eb as int_exp */
static double complex int_texp(double complex mu, double complex ea, double complex eb, double ta,
                               double tb, const double *inv_mu)
{
    double d = tb - ta;
    double complex x = mu * d;
    if (fabs(creal(x)) + fabs(cimag(x)) < 1e-3) {
        double complex s0 =
            d * (1.0 + x / 2.0 + x * x / 6.0 + x * x * x / 24.0 + x * x * x * x / 120.0);
        double complex s1 =
            d * d * (0.5 + x / 3.0 + x * x / 8.0 + x * x * x / 30.0 + x * x * x * x / 144.0);
        return ea * (ta * s0 + s1);
    }
    double complex inv = recip(mu, inv_mu); /* 1 / mu */
    return eb * (tb * inv - inv * inv) - ea * (ta * inv - inv * inv);
}

/* sim_lin2_int_sq and sim_lin2_int_sq_mode: m NULL or the segment's mode */
static double int_sq(const sim_lin2_t *s, const sim_lin2_mode_t *m, double a, double b, double wv,
                     double wy, double wc, double wr)
{
    /* f(tau) = sum_j Re(c_j e^(l_j tau)) + p0 + p1 tau, tau = t - t0 */
    double complex c[SIM_MAX_ORDERS + 2], l[SIM_MAX_ORDERS + 2];
    unsigned n = 0;
    double p0 = wc, p1 = wr;
    if (s->kind == KIND_OSC) {
        p0 += wy * s->yc + wv * s->yr;
        p1 += wy * s->yr;
        l[n] = -s->alpha + cplx(0.0, 1.0) * s->wd;
        c[n] = (wv * l[n] + wy) * (s->hA - cplx(0.0, 1.0) * s->hB);
        ++n;
    } else if (s->kind == KIND_DAMPED_FREE) {
        if (wy != 0.0) { /* y contains polynomial terms */
            return (double)NAN;
        }
        p0 += wv * s->pa;
        p1 += 2.0 * wv * s->pb;
        l[n] = -2.0 * s->alpha;
        c[n] = wv * l[n] * s->hB;
        ++n;
    } else if (wy != 0.0 || wv != 0.0) {
        return (double)NAN; /* polynomial terms: not needed by the simulator */
    }
    if (wv == 0.0 && wy == 0.0) { /* the integrand is the polynomial alone */
        double ta = a - s->t0, tb = b - s->t0;
        return p0 * p0 * (b - a) + p0 * p1 * (tb * tb - ta * ta) +
               p1 * p1 * (tb * tb * tb - ta * ta * ta) / 3.0;
    }
    for (unsigned k = 0; k < s->n; ++k) {
        double w = s->omega[k];
        l[n] = cplx(0.0, 1.0) * w;
        c[n] = (wv * l[n] + wy) * (s->Q[k] - cplx(0.0, 1.0) * s->P[k]) *
               cplx(s->ph_re[k], s->ph_im[k]);
        ++n;
    }
    if (m != NULL && m->n_exp != n) {
        m = NULL; /* not this segment's mode: divide */
    }
    double ta = a - s->t0, tb = b - s->t0, d = b - a;
    double complex ea[SIM_MAX_ORDERS + 2], eb[SIM_MAX_ORDERS + 2];
    for (unsigned j = 0; j < n; ++j) {
        ea[j] = ta == 0.0 ? cplx(1.0, 0.0) : cexp_fast(l[j], ta); /* e^0 = 1 exactly */
        eb[j] = cexp_fast(l[j], tb);
    }
    /* polynomial part squared */
    double sum =
        p0 * p0 * d + p0 * p1 * (tb * tb - ta * ta) + p1 * p1 * (tb * tb * tb - ta * ta * ta) / 3.0;
    unsigned q = 0;
    for (unsigned j = 0; j < n; ++j) {
        /* cross terms with the polynomial */
        const double *il = m != NULL ? m->inv_l[j] : NULL;
        double complex i0 = int_exp(l[j], ea[j], eb[j], d, il);
        double complex cr = p0 * i0;
        if (p1 != 0.0) {
            cr += p1 * int_texp(l[j], ea[j], eb[j], ta, tb, il);
        }
        sum += 2.0 * creal(c[j] * cr);
        for (unsigned k = j; k < n; ++k, ++q) { /* the (j, k) and (k, j) terms are equal */
            const double *i1m = m != NULL ? m->inv_pair[q][0] : NULL;
            const double *i2m = m != NULL ? m->inv_pair[q][1] : NULL;
            double complex i1 = int_exp(l[j] + l[k], ea[j] * ea[k], eb[j] * eb[k], d, i1m);
            double complex i2 =
                int_exp(l[j] + conj(l[k]), ea[j] * conj(ea[k]), eb[j] * conj(eb[k]), d, i2m);
            sum += (k == j ? 0.5 : 1.0) * creal(c[j] * c[k] * i1 + c[j] * conj(c[k]) * i2);
        }
    }
    return sum;
}

double sim_lin2_int_sq(const sim_lin2_t *s, double a, double b, double wv, double wy, double wc,
                       double wr)
{
    return int_sq(s, NULL, a, b, wv, wy, wc, wr);
}

double sim_lin2_int_sq_mode(const sim_lin2_t *s, const sim_lin2_mode_t *m, double a, double b,
                            double wv, double wy, double wc, double wr)
{
    return int_sq(s, m, a, b, wv, wy, wc, wr);
}

/* integral over [0, d] of e^(mu tau), E = e^(mu d), inv = 1 / mu */
static inline double complex int0_exp(double complex mu, double complex E, double d,
                                      const double *inv)
{
    double complex x = mu * d;
    if (fabs(creal(x)) + fabs(cimag(x)) < 1e-3) {
        return d * (1.0 + x / 2.0 + x * x / 6.0 + x * x * x / 24.0 + x * x * x * x / 120.0);
    }
    return (E - 1.0) * cplx(inv[0], inv[1]);
}

/* integral over [0, d] of tau e^(mu tau), E = e^(mu d), inv = 1 / mu */
static inline double complex int0_texp(double complex mu, double complex E, double d,
                                       const double *inv)
{
    double complex x = mu * d;
    if (fabs(creal(x)) + fabs(cimag(x)) < 1e-3) {
        return d * d * (0.5 + x / 3.0 + x * x / 8.0 + x * x * x / 30.0 + x * x * x * x / 144.0);
    }
    double complex iv = cplx(inv[0], inv[1]);
    return E * (d * iv - iv * iv) + iv * iv;
}

/* Re(a b) */
static inline double re_mul(double complex a, double complex b)
{
    return creal(a) * creal(b) - cimag(a) * cimag(b);
}

/* sim_lin2_int_sq_ends of an oscillator segment with at most one sinusoid, term by term in
 * scalars: f = Re(C0 e^(l0 tau)) + Re(C1 e^(i W tau)) + p0 + p1 tau, l0 = -alpha + i wd; an end
 * at which some exponent's |mu d| is below 1e-3 (sim_lin2_int_sq's series) goes to int_sq.
 * False if the segment is not of that kind. */
static bool ends_osc1(const sim_lin2_t *s, const sim_lin2_mode_t *m, unsigned n_end,
                      const double *b, double wv, double wy, double wc, double wr, double *out,
                      const sim_lin2_at_t *at)
{
    if (s->kind != KIND_OSC || s->n > 1 || m->n_exp != s->n + 1) {
        return false;
    }
    const double p0 = wc + (wy * s->yc + wv * s->yr), p1 = wr + wy * s->yr;
    const double complex l0 = cplx(-s->alpha, s->wd);
    const double complex C0 = (wv * l0 + wy) * cplx(s->hA, -s->hB);
    const double complex il0 = cplx(m->inv_l[0][0], m->inv_l[0][1]);
    const double complex i2l0 = cplx(m->inv_pair[0][0][0], m->inv_pair[0][0][1]);
    const double i2a = m->inv_pair[0][1][0]; /* 1 / (-2 alpha), 0 for alpha = 0 */
    const double complex A00 = 0.5 * (C0 * C0);
    const double B00 = 0.5 * (creal(C0) * creal(C0) + cimag(C0) * cimag(C0));
    double complex C1 = 0.0, il1 = 0.0, ia = 0.0, ib = 0.0, i2w = 0.0, A01 = 0.0, B01 = 0.0,
                   A11 = 0.0;
    double B11 = 0.0, W = 0.0;
    if (s->n == 1) {
        W = s->omega[0];
        C1 = (wv * cplx(0.0, W) + wy) * cplx(s->Q[0], -s->P[0]) * cplx(s->ph_re[0], s->ph_im[0]);
        il1 = cplx(m->inv_l[1][0], m->inv_l[1][1]);
        ia = cplx(m->inv_pair[1][0][0], m->inv_pair[1][0][1]);  /* 1 / (l0 + i W) */
        ib = cplx(m->inv_pair[1][1][0], m->inv_pair[1][1][1]);  /* 1 / (l0 - i W) */
        i2w = cplx(m->inv_pair[2][0][0], m->inv_pair[2][0][1]); /* 1 / (2 i W) */
        A01 = C0 * C1;
        B01 = C0 * conj(C1);
        A11 = 0.5 * (C1 * C1);
        B11 = 0.5 * (creal(C1) * creal(C1) + cimag(C1) * cimag(C1));
    }
    for (unsigned i = 0; i < n_end; ++i) {
        const double d = b[i] - s->t0;
        if (!(d * m->mu_min >= 1e-3)) {
            out[i] = int_sq(s, m, s->t0, b[i], wv, wy, wc, wr);
            continue;
        }
        /* the evaluation's factors at this end, or computed as it computes them */
        const bool have = at != NULL && at->tau == d;
        double sn, cs, e;
        if (have) {
            sn = at->sn;
            cs = at->cs;
            e = at->e;
        } else {
            sim_sincos(s->wd * d, &sn, &cs);
            e = sim_exp(-s->alpha * d);
        }
        const double complex E0 = cplx(e * cs, e * sn);
        double sum = p0 * p0 * d + p0 * p1 * (d * d) + p1 * p1 * (d * d * d) / 3.0;
        double complex cr0 = p0 * ((E0 - 1.0) * il0);
        if (p1 != 0.0) {
            cr0 += p1 * (E0 * (d * il0 - il0 * il0) + il0 * il0);
        }
        sum += 2.0 * re_mul(C0, cr0);
        sum +=
            re_mul(A00, (E0 * E0 - 1.0) * i2l0) + B00 * (s->alpha != 0.0 ? (e * e - 1.0) * i2a : d);
        if (s->n == 1) {
            double sw, cw;
            if (have && at->w_ok) {
                sw = at->sw; /* sim_sincos reduces |W d| <= 0.78 to the same kernels */
                cw = at->cw;
            } else {
                sim_sincos(W * d, &sw, &cw);
            }
            const double complex E1 = cplx(cw, sw);
            double complex cr1 = p0 * ((E1 - 1.0) * il1);
            if (p1 != 0.0) {
                cr1 += p1 * (E1 * (d * il1 - il1 * il1) + il1 * il1);
            }
            sum += 2.0 * re_mul(C1, cr1);
            sum += re_mul(A01, (E0 * E1 - 1.0) * ia) + re_mul(B01, (E0 * conj(E1) - 1.0) * ib);
            sum += re_mul(A11, (E1 * E1 - 1.0) * i2w) + B11 * d;
        }
        out[i] = sum;
    }
    return true;
}

void sim_lin2_int_sq_ends(const sim_lin2_t *s, const sim_lin2_mode_t *m, unsigned n_end,
                          const double *b, double wv, double wy, double wc, double wr, double *out,
                          const sim_lin2_at_t *at)
{
    if (m != NULL && (wv != 0.0 || wy != 0.0) &&
        ends_osc1(s, m, n_end, b, wv, wy, wc, wr, out, at)) {
        return;
    }
    unsigned n = 0;
    double complex c[SIM_MAX_ORDERS + 1], l[SIM_MAX_ORDERS + 1];
    double p0 = wc, p1 = wr;
    bool fast = m != NULL && m->n_exp == s->n + 1 && (wv != 0.0 || wy != 0.0);
    if (fast && s->kind == KIND_OSC) {
        p0 += wy * s->yc + wv * s->yr;
        p1 += wy * s->yr;
        l[n] = cplx(-s->alpha, s->wd);
        c[n] = (wv * l[n] + wy) * cplx(s->hA, -s->hB);
        ++n;
    } else if (fast && s->kind == KIND_DAMPED_FREE && wy == 0.0) {
        p0 += wv * s->pa;
        p1 += 2.0 * wv * s->pb;
        l[n] = cplx(-2.0 * s->alpha, 0.0);
        c[n] = wv * l[n] * s->hB;
        ++n;
    } else {
        for (unsigned i = 0; i < n_end; ++i) {
            out[i] = int_sq(s, m, s->t0, b[i], wv, wy, wc, wr);
        }
        return;
    }
    for (unsigned k = 0; k < s->n; ++k) {
        l[n] = cplx(0.0, s->omega[k]);
        c[n] = (wv * l[n] + wy) * cplx(s->Q[k], -s->P[k]) * cplx(s->ph_re[k], s->ph_im[k]);
        ++n;
    }
    /* the coefficient products of the squared terms, shared by every end */
    double complex cc1[(SIM_MAX_ORDERS + 1) * (SIM_MAX_ORDERS + 2) / 2];
    double complex cc2[(SIM_MAX_ORDERS + 1) * (SIM_MAX_ORDERS + 2) / 2];
    unsigned q = 0;
    for (unsigned j = 0; j < n; ++j) {
        for (unsigned k = j; k < n; ++k, ++q) {
            double w = k == j ? 0.5 : 1.0;
            cc1[q] = w * (c[j] * c[k]);
            cc2[q] = w * (c[j] * conj(c[k]));
        }
    }
    for (unsigned i = 0; i < n_end; ++i) {
        double d = b[i] - s->t0;
        double complex E[SIM_MAX_ORDERS + 1];
        for (unsigned j = 0; j < n; ++j) {
            E[j] = cexp_fast(l[j], d);
        }
        double sum = p0 * p0 * d + p0 * p1 * (d * d) + p1 * p1 * (d * d * d) / 3.0;
        q = 0;
        for (unsigned j = 0; j < n; ++j) {
            double complex cr = p0 * int0_exp(l[j], E[j], d, m->inv_l[j]);
            if (p1 != 0.0) {
                cr += p1 * int0_texp(l[j], E[j], d, m->inv_l[j]);
            }
            sum += 2.0 * creal(c[j] * cr);
            for (unsigned k = j; k < n; ++k, ++q) {
                double complex i1 = int0_exp(l[j] + l[k], E[j] * E[k], d, m->inv_pair[q][0]);
                double complex i2 =
                    int0_exp(l[j] + conj(l[k]), E[j] * conj(E[k]), d, m->inv_pair[q][1]);
                sum += creal(cc1[q] * i1 + cc2[q] * i2);
            }
        }
        out[i] = sum;
    }
}
