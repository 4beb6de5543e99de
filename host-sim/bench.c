/* rattle-sim bench: real-time factor of the event-driven integrator for Table 1 over 1 s of plant
 * time, against a plain fixed-step RK4 (200 steps per natural period) and a converged reference
 * (the event-driven integrator with every tolerance tightened). Prints figures; never fails on
 * timing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "commands.h"
#include "driveline.h"
#include "plant_setup.h"
#include "sim_drv.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts); /* CPU time: the machine may be shared */
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Repeat the event-driven run for at least 0.3 s of wall time; returns seconds per run. */
static double time_event(const sim_plant_t *pl, const sim_pair_cfg_t *cfg, const sim_num_t *num,
                         sim_truth_t *tr, unsigned *reps)
{
    double t0 = now(), el = 0.0;
    unsigned n = 0;
    do {
        if (!sim_drv_run_pair(pl, cfg, num, tr)) {
            return -1.0;
        }
        ++n;
        el = now() - t0;
    } while (el < 0.3 && n < 10000);
    *reps = n;
    return el / n;
}

static double rel(double a, double ref)
{
    return ref != 0.0 ? (a / ref - 1.0) * 100.0 : 0.0;
}

int sim_cmd_bench(int argc, char **argv)
{
    const char *scen = sim_default_scenario();
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
            scen = argv[++i];
        } else {
            fprintf(stderr, "rattle-sim bench: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    if (pl == NULL) {
        return 1;
    }
    if (!sim_plant_load(scen, pl, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        free(pl);
        return 2;
    }
    pl->sc.duration = 1.0;
    if (pl->sc.settle >= 1.0) {
        pl->sc.settle = 0.25;
    }
    pl->n_pairs = 1;
    const sim_pair_cfg_t *cfg = &pl->cfg[0];
    sim_num_t def = pl->num;
    sim_num_defaults(&def, cfg, &pl->drive);
    double wn = cfg->rb_wheel * sqrt(cfg->stiffness / cfg->inertia_w);
    printf("bench: %s pair %s, 1 s of plant time (steady state from %.3g s), omega_n %.0f rad/s, "
           "drag %s\n",
           pl->sc.name, pl->names[0], pl->sc.settle, wn,
           cfg->drag != NULL ? "Eq. 1-3 (speed dependent)" : "constant");

    /* converged reference: every tolerance tightened */
    sim_num_t ref = def;
    ref.tol_t = 1e-15;
    ref.dt_min = def.dt_min / 10.0;
    ref.drag_dt = def.drag_dt / 64.0;
    ref.drag_tol = def.drag_tol / 64.0;
    sim_truth_t tref;
    if (!sim_drv_run_pair(pl, cfg, &ref, &tref)) {
        fprintf(stderr, "rattle-sim bench: reference run failed\n");
        sim_plant_free(pl);
        free(pl);
        return 1;
    }
    printf("reference (tol_t 1e-15 s, dt_min %.2g s, drag_dt %.2g s, drag_tol %.2g): rms_first "
           "%.7g m/s^2, "
           "rms_overall %.7g m/s^2, %lu impacts, regime %s\n",
           ref.dt_min, ref.drag_dt, ref.drag_tol, tref.rms_first, tref.rms_overall, tref.n_impacts,
           tref.stable ? "stable" : "unsteady");

    sim_truth_t tev;
    unsigned reps = 0;
    double s_ev = time_event(pl, cfg, &def, &tev, &reps);
    printf("event-driven (defaults tol_t %.2g s, drag_dt %.2g s, drag_tol %.2g): %.3f ms per plant "
           "second, "
           "real-time factor %.0fx (%u runs, %lu closed-form evaluations per run); "
           "rms_first %+.4f %%, rms_overall %+.4f %% vs reference\n",
           def.tol_t, def.drag_dt, def.drag_tol, s_ev * 1e3, 1.0 / s_ev, reps, tev.n_eval,
           rel(tev.rms_first, tref.rms_first), rel(tev.rms_overall, tref.rms_overall));

    /* the same with a constant drag equal to the drag at the mean wheel speed */
    sim_pair_cfg_t cc = *cfg;
    double ww = cfg->rb_pinion * cfg->pinion_ratio * pl->drive.omega_m / cfg->rb_wheel;
    cc.drag_torque = sim_plant_drag(pl, 0, ww);
    cc.drag = NULL;
    sim_truth_t tcc;
    double s_cc = time_event(pl, &cc, &def, &tcc, &reps);
    printf("event-driven, constant drag %.4g N m: %.3f ms per plant second, real-time factor "
           "%.0fx; rms_first %.7g m/s^2 (%+.3f %% vs speed-dependent drag)\n",
           cc.drag_torque, s_cc * 1e3, 1.0 / s_cc, tcc.rms_first,
           rel(tcc.rms_first, tref.rms_first));

    /* plain RK4 baseline and RK4 with event location, 200 steps per natural period */
    for (int k = 0; k < 2; ++k) {
        sim_rk4_opts_t o;
        memset(&o, 0, sizeof o);
        o.kinematic = true;
        o.locate_events = k == 1;
        o.steps_per_tn = 200.0;
        sim_drv_result_t res[SIM_MAX_PAIRS];
        double t0 = now();
        bool ok = sim_rk4_run(pl, &o, NULL, NULL, res, err, sizeof err);
        double el = now() - t0;
        if (!ok) {
            fprintf(stderr, "rattle-sim bench: %s\n", err);
            break;
        }
        printf("RK4 %s, 200 steps per natural period (h = %.3g s): %.1f ms per plant second, "
               "real-time factor %.1fx; rms_first %.7g m/s^2 (%+.4f %%), rms_overall %.7g "
               "(%+.4f %%), %lu impacts\n",
               k == 0 ? "plain (contact switches at step ends)" : "with event location",
               2.0 * 3.14159265358979 / wn / 200.0, el * 1e3, 1.0 / el, res[0].truth.rms_first,
               rel(res[0].truth.rms_first, tref.rms_first), res[0].truth.rms_overall,
               rel(res[0].truth.rms_overall, tref.rms_overall), res[0].truth.n_impacts);
        printf("  speed-up of the event-driven integrator over this RK4: %.0fx\n", el / s_ev);
        free(res[0].impacts);
    }
    sim_plant_free(pl);
    free(pl);
    return 0;
}
