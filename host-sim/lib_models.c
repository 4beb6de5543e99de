/* Library models for the comparisons (see lib_models.h). */
#include "lib_models.h"

#include <stdio.h>

bool sim_lib_rms(const sim_pair_cfg_t *cfg, double dw, double W, double drag_torque,
                 sim_pred_out_t *out, char *err, unsigned long errlen)
{
    (void)err;
    (void)errlen;
    sim_pred_in_t in = {cfg->inertia_w,     cfg->stiffness,         cfg->zeta,
                        cfg->half_backlash, cfg->rb_pinion,         cfg->rb_wheel,
                        drag_torque,        dw * cfg->pinion_ratio, W};
    sim_predict(&in, out);
    return true;
}

const char *sim_lib_models_source(void)
{
    return "host-sim double (predict.c)";
}
