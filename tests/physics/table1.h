/* The paper's Table 1 gear pair as rattle_gear_params_t (shared by the physics unit tests). */
#ifndef TABLE1_H
#define TABLE1_H

#include <string.h>

#include "rattle/advanced/params.h"

static inline void table1_params(rattle_gear_params_t *p)
{
    memset(p, 0, sizeof(*p));
    p->inertia_w = 1160000u;   /* 1.16e-3 kg m^2 */
    p->stiffness = 240000000u; /* 2.4e8 N/m */
    p->zeta = 60000u;          /* 0.06 */
    p->half_backlash = 50000u; /* 50 um */
    p->rb_pinion = 46985u;     /* 46.985 mm */
    p->rb_wheel = 46985u;
    p->pinion_ratio = 65536u; /* 1 */
    p->rms_ref = 1000000u;    /* 1000 m/s^2 */
    p->impact_model = 1u;     /* kinematic */
    p->rms_model = 0u;        /* paper g */
    p->drag.mode = 0u;        /* constant */
    p->drag.t_const = 50000u; /* 0.05 N m */
}

#endif /* TABLE1_H */
