/* Fixed-step RK4 plant: the driveline drive (flywheel at prescribed speed -> clutch
 * spring-damper -> shaft inertia carrying every pinion -> meshes -> free wheels), and the plain
 * RK4 baseline of the kinematic drive used by `rattle-sim bench`.
 *
 * State: clutch wind-up theta_f - theta_s, shaft speed w_s, and (xi_i, xi_i') per pair.
 *   J_s w_s' = k_c (theta_f - theta_s) + c_c (w_f - w_s) - sum_i g_i F_i,  g_i = ratio_i r_bp,i
 *   xi_i''   = g_i w_s' - F_i / m_e,i + a_w,i(w_w,i)
 * (kinematic: w_s prescribed, no shaft state). The mesh mode (free / drive / coast) is frozen
 * during a step; with event location on, a step that crosses |xi| = b is shortened to the crossing
 * (secant on the step length, |g| tolerance 1e-15 b), so the force law is never integrated across
 * its kink. Drag is evaluated at the start of each step. Window RMS by the trapezoidal rule. */
#ifndef RATTLE_SIM_DRIVELINE_H
#define RATTLE_SIM_DRIVELINE_H

#include <stdbool.h>
#include <stdio.h>

#include "plant_setup.h"
#include "sim_drv.h"

typedef struct sim_rk4_opts {
    bool kinematic;       /* true: shaft speed prescribed by the drive (baseline) */
    bool locate_events;   /* false: plain RK4, contact changes at step ends only */
    double steps_per_tn;  /* steps per natural period 2 pi / omega_n of the stiffest pair */
    double clutch_k;      /* N m/rad (driveline) */
    double clutch_c;      /* N m s/rad (driveline) */
    double inertia_shaft; /* kg m^2 (driveline) */
} sim_rk4_opts_t;

/* Run all pairs of pl with the RK4 plant; traces / shaft as in sim_drv_run. */
bool sim_rk4_run(const sim_plant_t *pl, const sim_rk4_opts_t *o,
                 sim_out_t *const trace[SIM_MAX_PAIRS], sim_shaft_trace_t *shaft,
                 sim_drv_result_t res[SIM_MAX_PAIRS], char *err, size_t errlen);

/* The driveline drive of a scenario (clutch and shaft from [drive]). */
bool sim_driveline_run(const sim_plant_t *pl, sim_out_t *const trace[SIM_MAX_PAIRS],
                       sim_shaft_trace_t *shaft, sim_drv_result_t res[SIM_MAX_PAIRS], char *err,
                       size_t errlen);

#endif /* RATTLE_SIM_DRIVELINE_H */
