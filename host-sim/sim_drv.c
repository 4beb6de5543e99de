/* Plant runner (see sim_drv.h). */
#include "sim_drv.h"

#include <math.h>
#include <stdlib.h>

#include "driveline.h"

double sim_shaft_speed(const sim_shaft_trace_t *s, double t)
{
    if (s->n == 0) {
        return (double)NAN;
    }
    double x = t / s->dt;
    if (x <= 0.0) {
        return s->w[0];
    }
    size_t i = (size_t)x;
    if (i + 1 >= s->n) {
        return s->w[s->n - 1];
    }
    double f = x - (double)i;
    return s->w[i] + f * (s->w[i + 1] - s->w[i]);
}

void sim_shaft_free(sim_shaft_trace_t *s)
{
    free(s->w);
    s->w = NULL;
    s->n = 0;
}

void sim_trace_row(sim_out_t *o, double t, const sim_pair_state_t *s)
{
    /* "%.9f,%.6e,%.6e,%.6e,%.6e,%.6f,%.6f,%d\n" */
    sim_out_fixed(o, t, 9);
    sim_out_chr(o, ',');
    sim_out_exp(o, s->xi, 6);
    sim_out_chr(o, ',');
    sim_out_exp(o, s->xi_dot, 6);
    sim_out_chr(o, ',');
    sim_out_exp(o, s->acc_w, 6);
    sim_out_chr(o, ',');
    sim_out_exp(o, s->force, 6);
    sim_out_chr(o, ',');
    sim_out_fixed(o, s->omega_p, 6);
    sim_out_chr(o, ',');
    sim_out_fixed(o, s->omega_w, 6);
    sim_out_chr(o, ',');
    sim_out_int(o, s->mode);
    sim_out_chr(o, '\n');
}

static void trace_row(void *ctx, double t, const sim_pair_state_t *s)
{
    sim_trace_row(ctx, t, s);
}

bool sim_drv_run_pair(const sim_plant_t *pl, const sim_pair_cfg_t *cfg, const sim_num_t *num,
                      sim_truth_t *truth)
{
    sim_pair_t p;
    if (!sim_pair_init(&p, cfg, &pl->drive, num, 0.0)) {
        return false;
    }
    sim_run_opts_t o = {0};
    o.t_end = pl->sc.duration;
    o.t_steady = pl->sc.settle;
    return sim_run_pair(&p, &o, truth);
}

bool sim_drv_run(const sim_plant_t *pl, sim_out_t *const trace[SIM_MAX_PAIRS],
                 sim_shaft_trace_t *shaft, sim_drv_result_t res[SIM_MAX_PAIRS], char *err,
                 size_t errlen)
{
    if (pl->sc.drive_mode == SIM_DRIVE_DRIVELINE) {
        return sim_driveline_run(pl, trace, shaft, res, err, errlen);
    }
    for (unsigned i = 0; i < pl->n_pairs; ++i) {
        sim_pair_t p;
        if (!sim_pair_init(&p, &pl->cfg[i], &pl->drive, &pl->num, 0.0)) {
            snprintf(err, errlen, "pair %u: invalid configuration", i);
            return false;
        }
        sim_run_opts_t o = {0};
        o.t_end = pl->sc.duration;
        o.t_steady = pl->sc.settle;
        if (trace != NULL && trace[i] != NULL) {
            o.sample_dt = 1.0 / pl->sc.trace_rate;
            o.sample = trace_row;
            o.sample_ctx = trace[i];
        }
        o.impacts_out = &res[i].impacts;
        o.n_impacts_out = &res[i].n_impacts;
        res[i].impacts = NULL;
        res[i].n_impacts = 0;
        if (!sim_run_pair(&p, &o, &res[i].truth)) {
            snprintf(err, errlen, "pair %u: out of memory", i);
            return false;
        }
    }
    return true;
}
