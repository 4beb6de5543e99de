/* rattle-sim bench: real-time factors, from one run, of
 *  - a full `rattle-sim run` of the scenario with its default outputs (plant load, integration,
 *    every file written to a fresh directory: on the disk's file system under --dir, default
 *    /tmp, and on the memory file system /dev/shm when there is one), and the same with the
 *    opt-in 20 kHz trace;
 *  - the event-driven integrator alone (pair 0, 1 s of plant time, no outputs);
 *  - the fair baseline: a plain fixed-step RK4 of the same kinematic model (200 steps per
 *    natural period, each force evaluated once per stage) and RK4 with event location;
 * with the accuracy of each against a converged reference (the event-driven integrator with
 * every tolerance tightened). Times are process CPU time (user + system: the machine is shared),
 * wall time beside the full runs. Prints figures; never fails on timing. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <time.h>
#include <unistd.h>

#include "commands.h"
#include "driveline.h"
#include "plant_setup.h"
#include "sim_drv.h"

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double now(void)
{
    return clock_s(CLOCK_PROCESS_CPUTIME_ID); /* CPU time: the machine may be shared */
}

/* System CPU seconds of the process so far (the rest of the CPU time is user time). */
static double sys_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* Remove the files of dir (the outputs of one run), keep dir. */
static void clear_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return;
    }
    char path[1024 + 256 + 2];
    for (struct dirent *e = readdir(d); e != NULL; e = readdir(d)) {
        if (e->d_name[0] != '.') {
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            (void)unlink(path);
        }
    }
    closedir(d);
}

/* The file system type of path, as a name. */
static const char *fs_name(const char *path)
{
    struct statfs st;
    if (statfs(path, &st) != 0) {
        return "unknown file system";
    }
    switch ((unsigned long)st.f_type) {
    case 0x01021994ul:
        return "tmpfs, in memory";
    case 0xEF53ul:
        return "ext4";
    case 0x58465342ul:
        return "xfs";
    case 0x9123683Eul:
        return "btrfs";
    case 0x794C7630ul:
        return "overlayfs";
    default:
        return "other file system";
    }
}

/* Full runs of `rattle-sim run SCEN --out DIR [--trace]` in-process for >= 0.3 s of CPU, DIR a
 * fresh directory under parent, emptied after each run; CPU and wall seconds per run; false if a
 * run failed. */
static bool time_full(const char *scen, const char *parent, bool trace, double *cpu, double *sys,
                      double *wall, unsigned *reps)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/rattle_sim_bench_XXXXXX", parent);
    if (mkdtemp(dir) == NULL) {
        fprintf(stderr, "rattle-sim bench: cannot create a directory in %s\n", parent);
        return false;
    }
    sim_run_args_t a = {scen, dir, NULL, NULL, false, trace, false, NULL};
    double el = 0.0, es = 0.0, ew = 0.0;
    unsigned n = 0;
    bool ok = true;
    do {
        /* each run into the emptied directory, as a first run writes its files (the removal of
         * the previous run's files is not timed) */
        double c0 = now(), s0 = sys_s(), w0 = clock_s(CLOCK_MONOTONIC);
        ok = sim_run_scenario(&a) == 0;
        el += now() - c0;
        es += sys_s() - s0;
        ew += clock_s(CLOCK_MONOTONIC) - w0;
        ++n;
        clear_dir(dir);
    } while (ok && el < 0.3 && n < 10000);
    *wall = ew / n;
    *cpu = el / n;
    *sys = es / n;
    *reps = n;
    (void)rmdir(dir);
    return ok;
}

/* The fixed part of a full run: CPU seconds per plant load (the scenario and gearbox INI files
 * read and parsed, the plant and its drag set up), repeated for >= 0.1 s; < 0 if it failed. */
static double time_load(const char *scen)
{
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    if (pl == NULL) {
        return -1.0;
    }
    double t0 = now(), el = 0.0;
    unsigned n = 0;
    do { /* sim_plant_load clears what it uses, as in a run */
        if (!sim_plant_load(scen, pl, err, sizeof err)) {
            free(pl);
            return -1.0;
        }
        sim_plant_free(pl);
        ++n;
        el = now() - t0;
    } while (el < 0.1 && n < 10000);
    free(pl);
    return el / n;
}

/* The file system's part of a full run: CPU and system seconds to create and close a run's five
 * default output files (empty) in a fresh directory under parent, repeated for >= 0.1 s (their
 * removal not timed); false if it failed. */
static bool time_files(const char *parent, double *cpu, double *sys)
{
    static const char *const names[] = {"truth.csv", "impacts_0.csv", "sensor.csv", "bus.log",
                                        "edges.csv"};
    char dir[1024], path[1024 + 32];
    snprintf(dir, sizeof dir, "%s/rattle_sim_bench_XXXXXX", parent);
    if (mkdtemp(dir) == NULL) {
        return false;
    }
    double el = 0.0, es = 0.0;
    unsigned n = 0;
    bool ok = true;
    do {
        double c0 = now(), s0 = sys_s();
        for (size_t i = 0; i < sizeof names / sizeof names[0] && ok; ++i) {
            snprintf(path, sizeof path, "%s/%s", dir, names[i]);
            FILE *f = fopen(path, "w");
            ok = f != NULL && fclose(f) == 0;
        }
        el += now() - c0;
        es += sys_s() - s0;
        ++n;
        clear_dir(dir);
    } while (ok && el < 0.1 && n < 10000);
    (void)rmdir(dir);
    *cpu = el / n;
    *sys = es / n;
    return ok;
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
    const char *parent = "/tmp";
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
            scen = argv[++i];
        } else if (strcmp(argv[i], "--dir") == 0 && i + 1 < argc) {
            parent = argv[++i];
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
    sim_plant_print_warn(pl);
    FILE *la = fopen("/proc/loadavg", "r");
    char load[64] = "unknown";
    if (la != NULL) {
        if (fgets(load, sizeof load, la) != NULL) {
            load[strcspn(load, "\n")] = '\0';
        }
        fclose(la);
    }
    printf("load average at the start: %s (the figures are CPU time; other work on the machine "
           "still slows them through shared caches and cores)\n",
           load);
    /* the whole command first, on the scenario as it is: default outputs on the disk's and on
     * the memory file system, then with the opt-in trace */
    double plant_s = pl->sc.duration;
    double trace_hz = pl->sc.trace_rate;
    struct stat shm;
    bool have_shm = stat("/dev/shm", &shm) == 0 && S_ISDIR(shm.st_mode) &&
                    strcmp(fs_name(parent), "tmpfs, in memory") != 0;
    double rtf[2] = {0.0, 0.0}; /* default outputs: under parent, on /dev/shm */
    for (int k = 0; k < 3; ++k) {
        const char *where = k == 1 ? "/dev/shm" : parent;
        double cpu = 0.0, sys = 0.0, wall = 0.0;
        unsigned reps = 0;
        if (k == 1 && !have_shm) {
            continue;
        }
        if (!time_full(scen, where, k == 2, &cpu, &sys, &wall, &reps)) {
            fprintf(stderr, "rattle-sim bench: the full run failed\n");
            sim_plant_free(pl);
            free(pl);
            return 1;
        }
        printf("full run `rattle-sim run %s --out DIR%s` (%u pair(s), %.3g s of plant time, %s; "
               "DIR in %s, %s): %.3f ms CPU per run (%.3f ms of it system), real-time factor "
               "%.0fx (wall %.3f ms, %.0fx; %u runs)\n",
               scen, k == 2 ? " --trace" : "", pl->n_pairs, plant_s,
               k == 2 ? "default outputs and the opt-in trace"
                      : "default outputs: truth, impacts, sensor, bus.log, edges",
               where, fs_name(where), cpu * 1e3, sys * 1e3, plant_s / cpu, wall * 1e3,
               plant_s / wall, reps);
        if (k < 2) {
            rtf[k] = plant_s / cpu;
        }
        if (k == 1 || (k == 2 && !have_shm)) {
            double best = rtf[0] > rtf[1] ? rtf[0] : rtf[1];
            printf("  goal (issue 15): >= 2000x for a full run with the default outputs: %s "
                   "(%.0fx in %s%s)\n",
                   best >= 2000.0 ? "met" : "not met", best, rtf[1] > rtf[0] ? "/dev/shm" : parent,
                   rtf[1] > rtf[0] ? "; the disk's file system adds the system time above" : "");
        }
        if (k == 1 || (k == 0 && !have_shm)) {
            double fc = 0.0, fs = 0.0, ld = time_load(scen);
            bool fok = time_files(where, &fc, &fs);
            if (ld >= 0.0 && fok) {
                printf("  fixed part of it: plant load (scenario and gearbox INI read and parsed, "
                       "plant and drag set up) %.3f ms CPU; creating and closing the 5 output "
                       "files (empty) in DIR %.3f ms CPU (%.3f ms of it system)\n",
                       ld * 1e3, fc * 1e3, fs * 1e3);
            }
        }
        if (k == 2) {
            printf("  (the trace samples the state at %.0f Hz: one closed-form evaluation and one "
                   "CSV row per sample)\n",
                   trace_hz);
        }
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
    printf("integrators: %s pair %s, 1 s of plant time (steady state from %.3g s), omega_n %.0f "
           "rad/s, drag %s, no outputs\n",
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
           "rms_overall %.7g m/s^2, v_d %.7g m/s, %lu impacts, regime %s\n",
           ref.dt_min, ref.drag_dt, ref.drag_tol, tref.rms_first, tref.rms_overall, tref.vd_mean,
           tref.n_impacts, tref.stable ? "stable" : "unsteady");

    sim_truth_t tev;
    unsigned reps = 0;
    double s_ev = time_event(pl, cfg, &def, &tev, &reps);
    printf("event-driven integrator alone (defaults tol_t %.2g s, drag_dt %.2g s, drag_tol %.2g): "
           "%.3f ms per plant second, "
           "real-time factor %.0fx (%u runs, %lu closed-form evaluations per run); "
           "rms_first %+.4f %%, rms_overall %+.4f %%, v_d %+.5f %% vs reference\n",
           def.tol_t, def.drag_dt, def.drag_tol, s_ev * 1e3, 1.0 / s_ev, reps, tev.n_eval,
           rel(tev.rms_first, tref.rms_first), rel(tev.rms_overall, tref.rms_overall),
           rel(tev.vd_mean, tref.vd_mean));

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

    /* the fair baseline: plain RK4 of the same kinematic model at a fixed step, RK4 with event
     * location (driveline.c), and the same at a 10x smaller step: the independent check of the
     * closed forms' rms_first and v_d */
    for (int k = 0; k < 3; ++k) {
        sim_rk4_opts_t o;
        memset(&o, 0, sizeof o);
        o.kinematic = true;
        o.locate_events = k >= 1;
        o.steps_per_tn = k == 2 ? 2000.0 : 200.0;
        sim_drv_result_t res[SIM_MAX_PAIRS];
        double t0 = now();
        bool ok = sim_rk4_run(pl, &o, NULL, NULL, res, err, sizeof err);
        double el = now() - t0;
        if (!ok) {
            fprintf(stderr, "rattle-sim bench: %s\n", err);
            break;
        }
        const sim_truth_t *tr = &res[0].truth;
        double h = 2.0 * 3.14159265358979 / wn / o.steps_per_tn;
        printf("RK4 %s, fixed step h = %.3g s (%.0f per natural period, %.0f steps; per step 4 "
               "stages, each evaluating the mesh force and the drive's acceleration once, the "
               "drag once at the step's start%s): %.1f ms per plant second, real-time factor "
               "%.1fx; rms_first %.7g m/s^2 (%+.4f %%), rms_overall %.7g (%+.4f %%), v_d %.7g m/s "
               "(%+.4f %%), %lu impacts\n",
               k == 0 ? "plain (the baseline: contact switches at step ends)"
                      : "with event location",
               h, o.steps_per_tn, 1.0 / h, k == 0 ? "" : "; crossings located by secant re-steps",
               el * 1e3, 1.0 / el, tr->rms_first, rel(tr->rms_first, tref.rms_first),
               tr->rms_overall, rel(tr->rms_overall, tref.rms_overall), tr->vd_mean,
               rel(tr->vd_mean, tref.vd_mean), tr->n_impacts);
        if (k < 2) {
            printf("  ratio: the event-driven integrator is %.0fx faster than this RK4\n",
                   el / s_ev);
        } else {
            printf("  event-driven integrator vs this RK4: rms_first %+.4f %%, rms_overall %+.4f "
                   "%%, v_d %+.4f %%, %lu vs %lu impacts\n",
                   rel(tev.rms_first, tr->rms_first), rel(tev.rms_overall, tr->rms_overall),
                   rel(tev.vd_mean, tr->vd_mean), tev.n_impacts, tr->n_impacts);
        }
        free(res[0].impacts);
    }
    sim_plant_free(pl);
    free(pl);
    return 0;
}
