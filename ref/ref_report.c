/* Double-precision reference of one per-pair update. */
#include "rattle_ref/ref_report.h"

#include <math.h>
#include <string.h>

void rattle_ref_report_update(const rattle_ref_gear_t *g, const rattle_ref_oil_t *oil,
                              const rattle_ref_report_in_t *in, rattle_ref_report_t *o)
{
    memset(o, 0, sizeof(*o));
    o->omega_p = in->omega_m * g->ratio;
    o->dw_p = in->delta_omega * g->ratio;
    o->omega_w = o->omega_p * g->rb_p / g->rb_w;
    rattle_ref_drag_out_t dr;
    rattle_ref_drag_torque(&g->drag, oil, o->omega_w, in->oil_temp, &dr);
    o->t_drag = dr.total;
    o->a_w = g->aw_per_torque * o->t_drag;
    o->v_amp = g->rb_p * o->dw_p;
    double omega = in->n_o * in->omega_m;
    rattle_ref_impact_t im;
    rattle_ref_impact_eval(o->v_amp, omega, o->a_w, g->b, g->impact_model, &im);
    o->rattle = im.rattle;
    o->klass = im.klass;
    o->regime = im.regime;
    o->cycle = im.cycle;
    o->a_pinion = im.a_pinion;
    o->rho = im.rho;
    o->beta = im.beta;
    o->margin = im.margin;
    o->ok = im.ok;
    o->v_d = im.v_d;
    o->rms = o->v_d * g->omega_n * g->g;
    o->index = o->rms / g->rms_ref;
    o->level_db = 20.0 * log10(o->index);
}
