/* rattle-sim run: simulate a scenario, write the ground truth, traces, sensor samples and the
 * bus frames (candump -L log and/or SocketCAN). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bus_out.h"
#include "commands.h"
#include "plant_setup.h"
#include "sensor.h"
#include "sim_drv.h"
#include "truth.h"
#include "wheel.h"

const char *sim_default_scenario(void)
{
    return RATTLE_SIM_SOURCE_DIR "/scenarios/table1.ini";
}

static bool make_dir(const char *dir)
{
    return mkdir(dir, 0777) == 0 || errno == EEXIST;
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
static int emit_bus(const sim_plant_t *pl, const char *out, const char *log, const char *can,
                    sim_bus_t *bus, const sim_shaft_trace_t *shaft)
{
    char path[SIM_PATH_LEN + 64], err[512];
    (void)can;
    snprintf(path, sizeof path, "%s/sensor.csv", out);
    FILE *sf = fopen(path, "w");
    if (sf == NULL) {
        fprintf(stderr, "%s: cannot create\n", path);
        sim_bus_close(bus, NULL, err, sizeof err);
        return 1;
    }
    fprintf(sf, "t,speed_true,speed_meas,valid\n");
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
        fprintf(sf, "%.6f,%.6f,%.2f,%d\n", t, truth, ok ? m : (double)NAN, ok ? 1 : 0);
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
    if (!close_out(sf, path)) {
        rc = 1;
    }
    sim_bus_stats_t st = {0, 0, 0};
    if (!sim_bus_close(bus, &st, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        rc = 1;
    }
    printf("sensor: %lu samples (%lu missing) at %g Hz -> %s/sensor.csv\n", sen.n, sen.n_missing,
           pl->sample_rate, out);
    if (bus != NULL) {
        printf("bus: %lu frames (%lu saturated, %lu ENOBUFS waits) -> %s%s%s\n", st.frames,
               st.saturated, st.enobufs_waits, log, can ? " and " : "", can ? can : "");
    }
    return rc;
}

static double kin_speed(const void *ctx, double t)
{
    return sim_drive_speed(ctx, t);
}

static double shaft_speed(const void *ctx, double t)
{
    return sim_shaft_speed(ctx, t);
}

/* edges.csv: the measured shaft's toothed wheel ([wheel], wheel.h). */
static int emit_edges(const sim_plant_t *pl, const char *out, const sim_shaft_trace_t *shaft)
{
    const sim_scenario_t *sc = &pl->sc;
    char path[SIM_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/edges.csv", out);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "%s: cannot create\n", path);
        return 1;
    }
    sim_wheel_t *w = malloc(sizeof *w);
    if (w == NULL) {
        fclose(f);
        return 1;
    }
    sim_wheel_init(w, (unsigned)sc->wheel_teeth, (unsigned)sc->wheel_gap, sc->wheel_pitch,
                   sc->wheel_runout, sc->wheel_clock, sc->wheel_jitter, (uint32_t)sc->wheel_count0,
                   sc->wheel_seed_set ? sc->wheel_seed : sc->seed,
                   shaft != NULL ? shaft_speed : kin_speed,
                   shaft != NULL ? (const void *)shaft : (const void *)&pl->drive);
    const unsigned long n = sim_wheel_write(w, f, sc->duration);
    printf("wheel: %lu edges, %u-%u teeth, pitch errors +-%.3g deg (worst %.3g deg), runout %.3g, "
           "timer %.6g Hz, jitter %.3g s -> %s\n",
           n, w->teeth, w->gap, sc->wheel_pitch, w->worst_pitch * 360.0 / 6.283185307179586,
           sc->wheel_runout, sc->wheel_clock, sc->wheel_jitter, path);
    free(w);
    return close_out(f, path) ? 0 : 1;
}

int sim_cmd_run(int argc, char **argv)
{
    const char *scen = NULL, *out = NULL, *can = NULL, *log = NULL;
    bool realtime = false, trace = true;
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--can") == 0 && i + 1 < argc) {
            can = argv[++i];
        } else if (strcmp(argv[i], "--log") == 0 && i + 1 < argc) {
            log = argv[++i];
        } else if (strcmp(argv[i], "--realtime") == 0) {
            realtime = true;
        } else if (strcmp(argv[i], "--fast") == 0) {
            realtime = false;
        } else if (strcmp(argv[i], "--no-trace") == 0) {
            trace = false;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] "
                   "[--log FILE] [--no-trace]\n");
            return 0;
        } else if (argv[i][0] != '-' && scen == NULL) {
            scen = argv[i];
        } else {
            fprintf(stderr, "rattle-sim run: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (scen == NULL || out == NULL) {
        fprintf(stderr, "usage: rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] "
                        "[--log FILE] [--no-trace]\n");
        return 2;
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
    if (!make_dir(out)) {
        fprintf(stderr, "rattle-sim: cannot create %s: %s\n", out, strerror(errno));
        sim_plant_free(pl);
        free(pl);
        return 1;
    }
    /* open the bus first: a missing CAN interface fails before any work is done */
    char logpath[SIM_PATH_LEN + 64];
    if (log == NULL) {
        snprintf(logpath, sizeof logpath, "%s/bus.log", out);
        log = logpath;
    }
    sim_bus_t *bus = sim_bus_open(log, can, realtime, 1700000000.0, err, sizeof err);
    if (bus == NULL) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        if (can != NULL || log != logpath) { /* an output that was asked for */
            sim_plant_free(pl);
            free(pl);
            return 1;
        }
        fprintf(stderr, "rattle-sim: continuing without bus output\n");
    }
    char path[SIM_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/truth.csv", out);
    FILE *tf = fopen(path, "w");
    if (tf == NULL) {
        fprintf(stderr, "%s: cannot create\n", path);
        sim_bus_close(bus, NULL, err, sizeof err);
        sim_plant_free(pl);
        free(pl);
        return 1;
    }
    fprintf(tf, "pair,name,rms_first,rms_overall,vd_mean,vd_cv,rms_cv,regime,stable,periods,"
                "periods_impact,periods_double,n_impacts\n");
    printf("scenario %s: %s, %u pair(s), %s drive, omega_m %.4g rad/s, %.4g s (steady from "
           "%.4g s)\n",
           pl->sc.name, pl->sc.gearbox, pl->n_pairs,
           pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? "driveline" : "kinematic", pl->drive.omega_m,
           pl->sc.duration, pl->sc.settle);
    int rc = 0;
    sim_drv_result_t res[SIM_MAX_PAIRS];
    sim_shaft_trace_t shaft = {0};
    FILE *trf[SIM_MAX_PAIRS] = {NULL};
    for (unsigned i = 0; i < pl->n_pairs && trace && pl->sc.trace_rate > 0.0; ++i) {
        snprintf(path, sizeof path, "%s/trace_%u.csv", out, i);
        trf[i] = fopen(path, "w");
        if (trf[i] != NULL) {
            fprintf(trf[i], "t,xi,xi_dot,acc_w,force,omega_p,omega_w,mode\n");
        }
    }
    if (!sim_drv_run(pl, trf, &shaft, res, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        rc = 1;
    }
    for (unsigned i = 0; i < pl->n_pairs; ++i) {
        snprintf(path, sizeof path, "%s/trace_%u.csv", out, i);
        if (!close_out(trf[i], path)) {
            rc = 1;
        }
    }
    for (unsigned i = 0; i < pl->n_pairs && rc == 0; ++i) {
        const sim_truth_t *tr = &res[i].truth;
        fprintf(tf, "%u,%s,%.6g,%.6g,%.6g,%.4g,%.4g,%s,%d,%lu,%lu,%lu,%lu\n", i, pl->names[i],
                tr->rms_first, tr->rms_overall, tr->vd_mean, tr->vd_cv, tr->rms_cv,
                class_name(tr->regime), tr->stable ? 1 : 0, tr->periods, tr->periods_impact,
                tr->periods_double, tr->n_impacts);
        printf("pair %u %s: %s rattle%s, rms_first %.5g m/s^2, rms_overall %.5g m/s^2, v_d %.5g "
               "m/s (cv %.2g), %lu impacts\n",
               i, pl->names[i], class_name(tr->regime), tr->stable ? " (stable)" : " (unsteady)",
               tr->rms_first, tr->rms_overall, tr->vd_mean, tr->vd_cv, tr->n_impacts);
        snprintf(path, sizeof path, "%s/impacts_%u.csv", out, i);
        FILE *f = fopen(path, "w");
        if (f != NULL) {
            fprintf(f, "t,flank,v_d,rms_window\n");
            for (size_t j = 0; j < res[i].n_impacts; ++j) {
                const sim_impact_t *im = &res[i].impacts[j];
                fprintf(f, "%.9f,%s,%.6g,%.6g\n", im->t, im->flank > 0 ? "drive" : "coast", im->v_d,
                        im->rms_win);
            }
            if (!close_out(f, path)) {
                rc = 1;
            }
        }
        free(res[i].impacts);
    }
    snprintf(path, sizeof path, "%s/truth.csv", out);
    if (!close_out(tf, path)) {
        rc = 1;
    }
    if (rc == 0) {
        rc = emit_bus(pl, out, log, can, bus,
                      pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? &shaft : NULL);
        if (rc == 0) {
            rc = emit_edges(pl, out, pl->sc.drive_mode == SIM_DRIVE_DRIVELINE ? &shaft : NULL);
        }
    } else {
        sim_bus_close(bus, NULL, err, sizeof err);
    }
    sim_shaft_free(&shaft);
    sim_plant_free(pl);
    free(pl);
    return rc;
}
