/* Run every gear pair of a plant over the scenario's duration and collect the ground truth:
 * kinematic drive -> the event-driven closed-form integrator per pair (pair.h);
 * driveline drive -> the coupled flywheel/clutch/shaft/wheels model (driveline.h). */
#ifndef RATTLE_SIM_SIM_DRV_H
#define RATTLE_SIM_SIM_DRV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "plant_setup.h"
#include "textout.h"
#include "truth.h"

typedef struct sim_drv_result {
    sim_truth_t truth;
    sim_impact_t *impacts; /* malloc'd, caller frees */
    size_t n_impacts;
} sim_drv_result_t;

/* Simulated speed of the measured shaft (driveline drive), sampled every dt from 0. */
typedef struct sim_shaft_trace {
    double dt;
    double *w; /* rad/s */
    size_t n;
} sim_shaft_trace_t;

/* Linear interpolation in the shaft trace (clamped at the ends). */
double sim_shaft_speed(const sim_shaft_trace_t *s, double t);
void sim_shaft_free(sim_shaft_trace_t *s);

/* One row of trace_<i>.csv: t (s), xi (m), xi' (m/s), wheel acceleration (m/s^2), mesh force (N),
 * pinion and wheel speed (rad/s), mode. */
void sim_trace_row(sim_out_t *o, double t, const sim_pair_state_t *s);

/* Run. trace[i] (may be NULL) receives CSV rows of pair i at sc.trace_rate. shaft is filled in
 * driveline mode. Returns false with a message on failure. */
bool sim_drv_run(const sim_plant_t *pl, sim_out_t *const trace[SIM_MAX_PAIRS],
                 sim_shaft_trace_t *shaft, sim_drv_result_t res[SIM_MAX_PAIRS], char *err,
                 size_t errlen);

/* Run pair i of pl kinematically with a modified configuration (sweeps, validation). */
bool sim_drv_run_pair(const sim_plant_t *pl, const sim_pair_cfg_t *cfg, const sim_num_t *num,
                      sim_truth_t *truth);

#endif /* RATTLE_SIM_SIM_DRV_H */
