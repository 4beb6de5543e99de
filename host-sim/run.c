/* rattle-sim run: simulate a scenario, write the ground truth, traces, sensor samples and the
 * bus frames (candump -L log and/or SocketCAN). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bus_out.h"
#include "flatten.h"
#include "commands.h"
#include "plant_setup.h"
#include "sensor.h"
#include "sim_drv.h"
#include "textout.h"
#include "truth.h"
#include "wheel.h"

const char *sim_default_scenario(void)
{
    return RATTLE_SIM_SOURCE_DIR "/scenarios/table1.ini";
}

bool sim_help_arg(const char *arg)
{
    return strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0;
}

static const char *class_name(int c)
{
    return c == SIM_CLASS_DOUBLE ? "double" : (c == SIM_CLASS_SINGLE ? "single" : "none");
}

/* Close an output file; false (and a message naming it) if any write to it failed. */
static bool close_out(FILE *f, const char *path)
{
    if (f == NULL) {
        return true;
    }
    errno = 0;
    bool failed = ferror(f) != 0;
    if (fclose(f) != 0 || failed) {
        fprintf(stderr, "rattle-sim: cannot write %s: %s\n", path,
                errno != 0 ? strerror(errno) : "write error");
        return false;
    }
    return true;
}

/* Sensor samples and bus frames of the measured shaft speed (kinematic: the prescribed drive). */
SIM_FLATTEN static int emit_bus(const sim_plant_t *pl, const sim_run_args_t *a, const char *log,
                                sim_bus_t *bus, const sim_shaft_trace_t *shaft)
{
    char path[SIM_PATH_LEN + 64], err[1024];
    snprintf(path, sizeof path, "%s/sensor.csv", a->out);
    sim_out_t *sf = sim_out_open(path, a->ref, err, sizeof err);
    if (sf == NULL) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        sim_bus_close(bus, NULL, err, sizeof err);
        return 1;
    }
    sim_out_str(sf, "t,speed_true,speed_meas,valid\n");
    const sim_scenario_t *sc = &pl->sc;
    sim_sensor_t sen;
    sim_sensor_init(&sen, pl->sample_rate, sc->noise, sc->missing, sc->quantum, sc->seed);
    sim_rng_t trng;
    sim_rng_seed(&trng, sc->seed * 7919u + 13u);
    unsigned long n = (unsigned long)floor(sc->duration * pl->sample_rate);
    double v3[3];
    bool ok3[3];
    unsigned k3 = 0;
    double next_state = 0.0;
    int rc = 0;
    for (unsigned long k = 0; k < n && rc == 0; ++k) {
        double t = (double)k / pl->sample_rate;
        while (bus != NULL && next_state <= t) {
            double oil = pl->oil_temp + sc->oil_temp_noise * sim_rng_normal(&trng);
            if (!sim_bus_gearbox_state(bus, next_state, oil, true, sc->trans_state,
                                       sc->clutch_engaged, sc->idle, err, sizeof err)) {
                fprintf(stderr, "rattle-sim: %s\n", err);
                rc = 1;
                break;
            }
            next_state += 0.1;
        }
        double truth = shaft != NULL ? sim_shaft_speed(shaft, t) : sim_drive_speed(&pl->drive, t);
        double m = 0.0;
        bool ok = sim_sensor_sample(&sen, truth, &m);
        /* "%.6f,%.6f,%.2f,%d\n" */
        sim_out_fixed(sf, t, 6);
        sim_out_chr(sf, ',');
        sim_out_fixed(sf, truth, 6);
        sim_out_chr(sf, ',');
        sim_out_fixed(sf, ok ? m : (double)NAN, 2);
        sim_out_str(sf, ok ? ",1\n" : ",0\n");
        v3[k3] = m;
        ok3[k3] = ok;
        if (++k3 == 3) {
            k3 = 0;
            if (bus != NULL && !sim_bus_pinion_speed(bus, t, v3, ok3, err, sizeof err)) {
                fprintf(stderr, "rattle-sim: %s\n", err);
                rc = 1;
            }
        }
    }
    if (!sim_out_close(sf, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        rc = 1;
    }
    sim_bus_stats_t st = {0, 0, 0};
    if (!sim_bus_close(bus, &st, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        rc = 1;
    }
    if (a->msg != NULL) {
        fprintf(a->msg, "sensor: %lu samples (%lu missing) at %g Hz -> %s/sensor.csv\n", sen.n,
                sen.n_missing, pl->sample_rate, a->out);
        if (bus != NULL) {
            fprintf(a->msg, "bus: %lu frames (%lu saturated, %lu ENOBUFS waits) -> %s%s%s\n",
                    st.frames, st.saturated, st.enobufs_waits, log, a->can ? " and " : "",
                    a->can ? a->can : "");
        }
    }
    return rc;
}

static double kin_speed(const void *ctx, double t)
{
    return sim_drive_speed(ctx, t);
}

/* The orders drive's shaft angle from 0 at t = 0. */
typedef struct kin_angle_ctx {
    const sim_drive_t *d;
    double th0; /* sim_drive_angle at t = 0, rad */
} kin_angle_ctx_t;

static double kin_angle(const void *ctx, double t, double *omega)
{
    const kin_angle_ctx_t *k = ctx;
    return sim_drive_angle(k->d, t, omega) - k->th0;
}

static double shaft_speed(const void *ctx, double t)
{
    return sim_shaft_speed(ctx, t);
}

/* edges.csv: the measured shaft's toothed wheel ([wheel], wheel.h). */
static int emit_edges(const sim_plant_t *pl, const sim_run_args_t *a,
                      const sim_shaft_trace_t *shaft)
{
    const sim_scenario_t *sc = &pl->sc;
    char path[SIM_PATH_LEN + 64], err[1024];
    snprintf(path, sizeof path, "%s/edges.csv", a->out);
    sim_out_t *f = sim_out_open(path, a->ref, err, sizeof err);
    if (f == NULL) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        return 1;
    }
    sim_wheel_t *w = malloc(sizeof *w);
    if (w == NULL) {
        (void)sim_out_close(f, err, sizeof err);
        return 1;
    }
    sim_wheel_init(w, (unsigned)sc->wheel_teeth, (unsigned)sc->wheel_gap, sc->wheel_pitch,
                   sc->wheel_runout, sc->wheel_clock, sc->wheel_jitter, (uint32_t)sc->wheel_count0,
                   sc->wheel_seed_set ? sc->wheel_seed : sc->seed,
                   shaft != NULL ? shaft_speed : kin_speed,
                   shaft != NULL ? (const void *)shaft : (const void *)&pl->drive);
    kin_angle_ctx_t kc = {&pl->drive, 0.0};
    if (shaft == NULL && pl->drive.prof_t == NULL) {
        /* the orders drive's angle is known: each edge by Newton on it (no integration);
         * ignored when the speed can reach 0 (the speed is integrated then) */
        double w0 = 0.0;
        kc.th0 = sim_drive_angle(&pl->drive, 0.0, &w0);
        (void)sim_wheel_use_angle(w, kin_angle, &kc, sim_drive_speed_min(&pl->drive));
    }
    const unsigned long n = sim_wheel_write(w, f, sc->duration);
    if (a->msg != NULL) {
        fprintf(a->msg,
                "wheel: %lu edges, %u-%u teeth, pitch errors +-%.3g deg (worst %.3g deg), runout "
                "%.3g, timer %.6g Hz, jitter %.3g s -> %s\n",
                n, w->teeth, w->gap, sc->wheel_pitch, w->worst_pitch * 360.0 / 6.283185307179586,
                sc->wheel_runout, sc->wheel_clock, sc->wheel_jitter, path);
        /* the matching analysis, and what it needs: the edge input's first valid output comes
         * after about 15 revolutions (7 blocks of 2 plus finding the gap, docs/tooth-wheel.md) */
        const double revs = sc->duration * pl->drive.omega_m / 6.283185307179586;
        fprintf(a->msg,
                "wheel: analyse with rattle-analyze -c %s --edges %s --teeth %u --gap %u "
                "--clock %.0f%s\n",
                sc->gearbox, path, w->teeth, w->gap, sc->wheel_clock,
                revs < 15.0 ? " (this run is under 15 revolutions: no valid edge output yet)" : "");
    }
    free(w);
    if (!sim_out_close(f, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        return 1;
    }
    return 0;
}

/* impacts_<i>.csv: "%.9f,%s,%.6g,%.6g\n" per impact. */
SIM_FLATTEN static bool write_impacts(const char *path, const sim_drv_result_t *r, bool ref)
{
    char err[1024];
    sim_out_t *f = sim_out_open(path, ref, err, sizeof err);
    if (f == NULL) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        return false;
    }
    sim_out_str(f, "t,flank,v_d,rms_window\n");
    for (size_t j = 0; j < r->n_impacts; ++j) {
        const sim_impact_t *im = &r->impacts[j];
        sim_out_fixed(f, im->t, 9);
        sim_out_str(f, im->flank > 0 ? ",drive," : ",coast,");
        sim_out_gen(f, im->v_d, 6);
        sim_out_chr(f, ',');
        sim_out_gen(f, im->rms_win, 6);
        sim_out_chr(f, '\n');
    }
    if (!sim_out_close(f, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        return false;
    }
    return true;
}

#define RUN_USAGE                                                                                  \
    "usage: rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE] "            \
    "[--trace | --no-trace] [--printf]\n"

int sim_run_scenario(const sim_run_args_t *a)
{
    int rc;
    sim_plant_t *pl = sim_plant_open(a->scen, a->out, &rc);
    char err[1024];
    if (pl == NULL) {
        return rc;
    }
    /* open the bus first: a missing CAN interface fails before any work is done */
    char logpath[SIM_PATH_LEN + 64];
    const char *log = a->log;
    if (log == NULL) {
        snprintf(logpath, sizeof logpath, "%s/bus.log", a->out);
        log = logpath;
    }
    sim_bus_t *bus = sim_bus_open(log, a->can, a->realtime, 1700000000.0, a->ref, err, sizeof err);
    if (bus == NULL) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        if (a->can != NULL || log != logpath) { /* an output that was asked for */
            sim_plant_close(pl);
            return 1;
        }
        fprintf(stderr, "rattle-sim: continuing without bus output\n");
    }
    char path[SIM_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/truth.csv", a->out);
    FILE *tf = fopen(path, "w");
    if (tf == NULL) {
        fprintf(stderr, "%s: cannot create\n", path);
        sim_bus_close(bus, NULL, err, sizeof err);
        sim_plant_close(pl);
        return 1;
    }
    fprintf(tf, "pair,name,rms_first,rms_overall,vd_mean,vd_cv,rms_cv,regime,stable,periods,"
                "periods_impact,periods_double,n_impacts\n");
    if (a->msg != NULL) {
        fprintf(a->msg,
                "scenario %s: %s, %u pair(s), %s drive, omega_m %.4g rad/s, %.4g s (steady from "
                "%.4g s)\n",
                pl->sc.name, pl->sc.gearbox, pl->n_pairs,
                pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? "driveline" : "kinematic",
                pl->drive.omega_m, pl->sc.duration, pl->sc.settle);
    }
    rc = 0;
    sim_drv_result_t res[SIM_MAX_PAIRS];
    memset(res, 0, sizeof res);
    sim_shaft_trace_t shaft = {0};
    sim_out_t *trf[SIM_MAX_PAIRS] = {NULL};
    for (unsigned i = 0; i < pl->n_pairs && a->trace && pl->sc.trace_rate > 0.0 && rc == 0; ++i) {
        snprintf(path, sizeof path, "%s/trace_%u.csv", a->out, i);
        trf[i] = sim_out_open(path, a->ref, err, sizeof err);
        if (trf[i] == NULL) {
            fprintf(stderr, "rattle-sim: %s\n", err);
            rc = 1;
        } else {
            sim_out_str(trf[i], "t,xi,xi_dot,acc_w,force,omega_p,omega_w,mode\n");
        }
    }
    if (rc == 0 && !sim_drv_run(pl, trf, &shaft, res, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        rc = 1;
    }
    for (unsigned i = 0; i < pl->n_pairs; ++i) {
        if (!sim_out_close(trf[i], err, sizeof err)) {
            fprintf(stderr, "rattle-sim: %s\n", err);
            rc = 1;
        }
    }
    for (unsigned i = 0; i < pl->n_pairs && rc == 0; ++i) {
        const sim_truth_t *tr = &res[i].truth;
        fprintf(tf, "%u,%s,%.6g,%.6g,%.6g,%.4g,%.4g,%s,%d,%lu,%lu,%lu,%lu\n", i, pl->names[i],
                tr->rms_first, tr->rms_overall, tr->vd_mean, tr->vd_cv, tr->rms_cv,
                class_name(tr->regime), tr->stable ? 1 : 0, tr->periods, tr->periods_impact,
                tr->periods_double, tr->n_impacts);
        if (a->msg != NULL) {
            fprintf(a->msg,
                    "pair %u %s: %s rattle%s, rms_first %.5g m/s^2, rms_overall %.5g m/s^2, v_d "
                    "%.5g m/s (cv %.2g), %lu impacts\n",
                    i, pl->names[i], class_name(tr->regime),
                    tr->stable ? " (stable)" : " (unsteady)", tr->rms_first, tr->rms_overall,
                    tr->vd_mean, tr->vd_cv, tr->n_impacts);
        }
        snprintf(path, sizeof path, "%s/impacts_%u.csv", a->out, i);
        if (!write_impacts(path, &res[i], a->ref)) {
            rc = 1;
        }
    }
    for (unsigned i = 0; i < pl->n_pairs; ++i) {
        free(res[i].impacts);
    }
    snprintf(path, sizeof path, "%s/truth.csv", a->out);
    if (!close_out(tf, path)) {
        rc = 1;
    }
    if (rc == 0) {
        rc = emit_bus(pl, a, log, bus, pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? &shaft : NULL);
        if (rc == 0) {
            rc = emit_edges(pl, a, pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? &shaft : NULL);
        }
    } else {
        sim_bus_close(bus, NULL, err, sizeof err);
    }
    sim_shaft_free(&shaft);
    sim_plant_close(pl);
    return rc;
}

int sim_cmd_run(int argc, char **argv)
{
    /* the 20 kHz trace is opt-in (--trace): it costs more than the rest of the run together */
    sim_run_args_t a = {NULL, NULL, NULL, NULL, false, false, false, stdout};
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            a.out = argv[++i];
        } else if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            a.can = argv[++i];
        } else if (strcmp(argv[i], "--log") == 0 && i + 1 < argc) {
            a.log = argv[++i];
        } else if (strcmp(argv[i], "--realtime") == 0) {
            a.realtime = true;
        } else if (strcmp(argv[i], "--fast") == 0) {
            a.realtime = false;
        } else if (strcmp(argv[i], "--trace") == 0) {
            a.trace = true;
        } else if (strcmp(argv[i], "--no-trace") == 0) {
            a.trace = false; /* the default; kept for the scripts that say it */
        } else if (strcmp(argv[i], "--printf") == 0) {
            a.ref = true;
        } else if (sim_help_arg(argv[i])) {
            printf(RUN_USAGE);
            return 0;
        } else if (argv[i][0] != '-' && a.scen == NULL) {
            a.scen = argv[i];
        } else {
            fprintf(stderr, "rattle-sim run: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (a.scen == NULL || a.out == NULL) {
        fprintf(stderr, RUN_USAGE);
        return 2;
    }
    return sim_run_scenario(&a);
}
