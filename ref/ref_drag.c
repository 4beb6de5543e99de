/* Double reference of the drag model (see rattle_ref/ref_drag.h). */
#include "rattle_ref/ref_drag.h"

#include <math.h>
#include <string.h>

#define REF_PI 3.14159265358979323846

void rattle_ref_drag_from_params(const rattle_drag_params_t *p, rattle_ref_drag_t *out)
{
    out->mode = (int)p->mode;
    out->t_const = (double)p->t_const * 1e-6;
    out->f0 = (double)p->f0 * 1e-3;
    out->dm = (double)p->dm * 1e-6;
    out->t1 = (double)p->t1 * 1e-6;
    out->density = (double)p->density * 1e-3;
    out->area = (double)p->area * 1e-6;
    out->depth = (double)p->depth * 1e-6;
    out->diameter = (double)p->diameter * 1e-6;
    out->volume = (double)p->volume * 1e-9;
    out->radius = (double)p->radius * 1e-6;
}

void rattle_ref_oil_from_params(const rattle_oil_params_t *p, rattle_ref_oil_t *out)
{
    out->nu40 = (double)p->nu40 * 1e-3;
    out->nu100 = (double)p->nu100 * 1e-3;
}

void rattle_ref_oil_walther(const rattle_ref_oil_t *oil, double *a, double *b)
{
    double x40 = log10(40.0 + 273.15);
    double x100 = log10(100.0 + 273.15);
    double y40 = log10(log10(oil->nu40 + 0.7));
    double y100 = log10(log10(oil->nu100 + 0.7));
    double slope = (y40 - y100) / (x100 - x40); /* B */
    *b = slope;
    *a = y40 + slope * x40;
}

double rattle_ref_oil_viscosity(const rattle_ref_oil_t *oil, double temp_c)
{
    double a;
    double b;
    rattle_ref_oil_walther(oil, &a, &b);
    double y = a - b * log10(temp_c + 273.15);
    return pow(10.0, pow(10.0, y)) - 0.7;
}

void rattle_ref_drag_prepare(const rattle_ref_drag_t *p, const rattle_ref_oil_t *oil, double temp_c,
                             rattle_ref_drag_prep_t *out)
{
    memset(out, 0, sizeof(*out));
    if (p->mode == (int)RATTLE_DRAG_CONSTANT) {
        return;
    }
    out->nu = rattle_ref_oil_viscosity(oil, temp_c); /* mm^2/s */
    out->dm_mm = p->dm * 1e3;
    out->f0_scaled = 1e-7 * p->f0;
    out->t0_low = 160e-7 * p->f0 * out->dm_mm * out->dm_mm * out->dm_mm;
    if (p->depth > 0.0) {
        double d = p->diameter;
        out->cm_geometry = 1.36 * pow(p->depth / d, 0.45) * pow(p->volume / (d * d * d), 0.1);
    }
}

void rattle_ref_drag_eval(const rattle_ref_drag_t *p, const rattle_ref_drag_prep_t *f, double w,
                          rattle_ref_drag_out_t *out)
{
    memset(out, 0, sizeof(*out));
    if (p->mode == (int)RATTLE_DRAG_CONSTANT) {
        out->total = p->t_const;
        return;
    }
    double nu = f->nu; /* mm^2/s */
    double n_rpm = w * 60.0 / (2.0 * REF_PI);
    out->nu = nu;
    out->nu_n = nu * n_rpm;
    double t0_nmm = f->t0_low;
    if (out->nu_n >= 2000.0) {
        t0_nmm = f->f0_scaled * pow(out->nu_n, 2.0 / 3.0) * f->dm_mm * f->dm_mm * f->dm_mm;
    }
    out->t0 = t0_nmm * 1e-3;
    out->t1 = p->t1;
    out->bearing = out->t0 + out->t1;

    if (w > 0.0) {
        double nu_si = nu * 1e-6; /* m^2/s */
        double r = p->radius;
        out->re = w * r * r / nu_si;
        out->fr = w * w * r / RATTLE_REF_G;
        if (p->depth > 0.0) {
            out->cm = f->cm_geometry * pow(out->re, -0.21) * pow(out->fr, -0.6);
            out->churn = 0.5 * p->density * w * w * r * r * r * p->area * out->cm;
        }
    }
    out->total = out->bearing + out->churn;
}

void rattle_ref_drag_torque(const rattle_ref_drag_t *p, const rattle_ref_oil_t *oil, double w,
                            double temp_c, rattle_ref_drag_out_t *out)
{
    rattle_ref_drag_prep_t f;
    rattle_ref_drag_prepare(p, oil, temp_c, &f);
    rattle_ref_drag_eval(p, &f, w, out);
}
