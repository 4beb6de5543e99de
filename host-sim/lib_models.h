/* The analytic models the simulation is compared with, as computed by the rattle library
 * (fixed point, lib/include/rattle/impact.h, gear.h, monitor.h) when those parts are built, or
 * else by the simulator's double-precision transcription (predict.h). sim_lib_models_source()
 * says which one is in use; docs/simulation.md records it with every table. */
#ifndef RATTLE_SIM_LIB_MODELS_H
#define RATTLE_SIM_LIB_MODELS_H

#include <stdbool.h>

#include "pair.h"
#include "predict.h"

/* RMS of the paper's model (Eq. 19 triangle reading) and of the exact-kinematics model for one
 * pair at pinion amplitude dw (rad/s), excitation frequency W (rad/s) and drag torque T (N m).
 * Returns false if the library rejected the parameters (message in err). */
bool sim_lib_rms(const sim_pair_cfg_t *cfg, double dw, double W, double drag_torque,
                 sim_pred_out_t *out, char *err, unsigned long errlen);

/* "lib fixed-point (impact.h)" or "host-sim double (predict.c)". */
const char *sim_lib_models_source(void);

#endif /* RATTLE_SIM_LIB_MODELS_H */
