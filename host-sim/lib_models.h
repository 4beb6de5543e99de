/* The analytic models the simulation is compared with, as computed by the rattle library in
 * fixed point (gear.h coefficients + report.h per-pair update, and the whole monitor with its
 * estimator): the daemon's path, so that what is validated is what runs. */
#ifndef RATTLE_SIM_LIB_MODELS_H
#define RATTLE_SIM_LIB_MODELS_H

#include <stdbool.h>
#include <stddef.h>

#include "pair.h"
#include "plant_setup.h"
#include "predict.h"

/* One model evaluation of pair `pair` of pl with cfg's mechanical parameters (I_w, k_g, zeta, b
 * override the gearbox file), at shaft speed omega_m, order amplitude dw (rad/s) and the plant's
 * oil temperature. model: 0 paper (Eq. 19 triangle reading), 1 kinematic, 2 rebound. */
typedef struct sim_lib_eval {
    bool rattle;
    int cls;       /* 0 none, 1 single, 2 double */
    double v_d;    /* m/s */
    double rms;    /* m/s^2 (0 without rattle) */
    double t_drag; /* N m */
    int uncertain; /* 1 if the report is flagged RATTLE_REPORT_S_UNCERTAIN (rebound model) */
} sim_lib_eval_t;

bool sim_lib_eval(const sim_plant_t *pl, unsigned pair, const sim_pair_cfg_t *cfg, double omega_m,
                  double dw, int model, sim_lib_eval_t *out, char *err, size_t errlen);

/* Which library path computes the models (printed in the reports). */
const char *sim_lib_models_source(void);

/* Report pairs of sim_lib_monitor_run: one per impact model, indexed by its value
 * (rattle/advanced/params.h: 0 paper, 1 kinematic, 2 rebound). */
#define SIM_LIB_MODELS 3

/* Run the library monitor on a stream of samples (rad/s, NAN = missing) at the plant's sensor
 * rate, for pair `pair` with cfg's parameters, with one report pair per impact model: [0] paper,
 * [1] kinematic, [2] rebound.
 * The reports are taken at the end of the stream. est_dw / est_wm receive the estimator's
 * omega_m and delta_omega. Returns false with a message if the monitor is not ready or
 * rejected the configuration. */
bool sim_lib_monitor_run(const sim_plant_t *pl, unsigned pair, const sim_pair_cfg_t *cfg,
                         const double *samples, size_t n, sim_lib_eval_t out[SIM_LIB_MODELS],
                         double *est_wm, double *est_dw, char *err, size_t errlen);

#endif /* RATTLE_SIM_LIB_MODELS_H */
