/* A complete plant: the scenario, the gearbox file (conf/) and the per-pair simulator
 * configuration derived from them, including the Eq. 1-3 drag of ref/. */
#ifndef RATTLE_SIM_PLANT_SETUP_H
#define RATTLE_SIM_PLANT_SETUP_H

#include <stdbool.h>
#include <stddef.h>

#include "pair.h"
#include "scenario.h"

#include "rattle_conf/gearbox.h"
#include "rattle_ref/ref_drag.h"

#define SIM_MAX_PAIRS 8

#define SIM_DRAG_TAB 4096 /* drag table points (linear interpolation in wheel speed) */

/* Context of the speed-dependent drag of one wheel: the ref/ model, tabulated per plant over
 * 0 .. tab_max rad/s (interpolation error < 1e-7 relative; beyond: direct call). A table point
 * is computed when the interpolation first needs it (a run at idle uses a few dozen of the 4096;
 * computing all of them cost more than the Table 1 run's integrator). */
typedef struct sim_drag_ctx {
    double tab[SIM_DRAG_TAB]; /* N m at i * tab_step, NAN until first needed */
    double *fill;             /* = tab: the cache is written through the callback's const ctx */
    double tab_step;          /* rad/s, 0: no table */
    rattle_ref_drag_t drag;
    rattle_ref_oil_t oil;
    double temp_c;               /* oil temperature, degC */
    rattle_ref_drag_prep_t prep; /* what the table's points share: ref/'s temperature-only and
                                  * geometry-only factors (rattle_ref_drag_prepare) */
} sim_drag_ctx_t;

typedef struct sim_plant {
    sim_scenario_t sc;
    rattle_conf_gearbox_t gb;
    unsigned n_pairs;
    char names[SIM_MAX_PAIRS][32];
    sim_pair_cfg_t cfg[SIM_MAX_PAIRS];
    sim_drag_ctx_t drag[SIM_MAX_PAIRS];
    double inertia_p[SIM_MAX_PAIRS]; /* kg m^2 */
    double rms_ref[SIM_MAX_PAIRS];   /* m/s^2 */
    sim_drive_t drive;
    sim_num_t num;   /* from the scenario (0 = default) */
    double oil_temp; /* degC */
    unsigned cylinders, strokes;
    double sample_rate; /* Hz */
    char warn[768];     /* sim_plant_load's warning about the scenario ("" none), for stderr */
} sim_plant_t;

/* Load a scenario and its gearbox. err receives "file:line: [section] key: reason". The gearbox
 * file gets the checks of the other tools (rattle_conf_to_calib); the scenario's omega_m and rate
 * the gearbox idle point's (rattle_conf_check_speed); an order1 other than the engine's firing
 * order leaves a warning in pl->warn. */
bool sim_plant_load(const char *scenario_path, sim_plant_t *pl, char *err, size_t errlen);

/* Re-derive the drive and the pair configurations after pl->sc was changed (e.g. oil_temp,
 * omega_m, amplitude in the validation grid). */
bool sim_plant_apply(sim_plant_t *pl, char *err, size_t errlen);

/* Drag torque of pair i at wheel speed omega_w (rad/s), N m. */
double sim_plant_drag(const sim_plant_t *pl, unsigned i, double omega_w);

/* pl->warn, if any, on stderr as "rattle-sim: warning: ...". */
void sim_plant_print_warn(const sim_plant_t *pl);

void sim_plant_free(sim_plant_t *pl);

/* The start of every command that simulates a scenario: a plant allocated and loaded from
 * scenario_path (its warning on stderr) and, if out is not NULL, the output folder created (an
 * existing one is used). NULL on failure, with the message on stderr and *rc the exit status (1:
 * no memory or no folder, 2: the scenario or its gearbox refused). Release with sim_plant_close().
 */
sim_plant_t *sim_plant_open(const char *scenario_path, const char *out, int *rc);

/* sim_plant_free() and the allocation of sim_plant_open() (NULL: nothing). */
void sim_plant_close(sim_plant_t *pl);

/* Drag callback for sim_pair_cfg_t (ctx = sim_drag_ctx_t): table lookup. */
double sim_drag_model(const void *ctx, double omega_w);

/* sim_drag3_fn of sim_drag_model: the three lookups in one call. */
double sim_drag_model3(const void *ctx, double omega_w, double *torque);

/* The same evaluated directly by ref/ (no table). */
double sim_drag_model_direct(const void *ctx, double omega_w);

/* sim_drag_model_direct bit for bit with c->prep (rattle_ref_drag_prepare of c's drag, oil and
 * temp_c) instead of its recomputation (the oil viscosity's four logarithms and two powers, two of
 * the churning powers): ref/'s rattle_ref_drag_eval, what a table point costs. */
double sim_drag_model_prepared(const sim_drag_ctx_t *c, double omega_w);

#endif /* RATTLE_SIM_PLANT_SETUP_H */
