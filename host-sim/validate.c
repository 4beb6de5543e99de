/* rattle-sim validate: the library's estimate against the simulated truth.
 *
 * Over a grid of operating points (omega_m 60 .. 150 rad/s, dw 2 .. 25 rad/s, oil 20 .. 90 degC)
 * and gear variants (Table 1; b, k_g, I_w at 2/3 and 4/3; and a constant drag of 1.5 and 3 N m
 * instead of the file's Eq. 1-3 drag, for single-sided and threshold cases), the plant is simulated
 * (kinematic drive, truth = first-impact-window RMS, truth.h), its sampled shaft speed (sensor
 * model of the scenario: rate, quantisation, noise) is fed to the library monitor (estimator +
 * per-pair reports) with three pairs: the paper's impact model, the kinematic one and the rebound
 * model (the default). The relative RMS error of each against the truth is written to
 * DIR/validate.csv, and its distribution over the cases with a stable rattle regime to
 * DIR/validate_summary.txt (and stdout). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/codec.h"

#include "commands.h"
#include "lib_models.h"
#include "plant_setup.h"
#include "sensor.h"
#include "sim_drv.h"

typedef struct vcase {
    const char *variant;
    double wm, dw, oil;
    int regime;
    bool stable;
    double rms_sim, vd_sim, est_wm, est_dw;
    double rms[SIM_LIB_MODELS]; /* paper, kinematic, rebound (through the estimator) */
    double direct;              /* kinematic at the true omega_m, dw (no estimator) */
    int cls_lib;
    int uncertain; /* 1 if the rebound report is flagged RATTLE_REPORT_S_UNCERTAIN */
    bool lib_ok;
    double err[SIM_LIB_MODELS], err_direct;
} vcase_t;

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double pct(double *v, size_t n, double p)
{
    if (n == 0) {
        return (double)NAN;
    }
    qsort(v, n, sizeof *v, cmp_dbl);
    size_t i = (size_t)ceil(p * (double)n) - 1;
    return v[i < n ? i : n - 1];
}

static void summary(FILE *f, const vcase_t *c, size_t n, const char *title, int regime_filter)
{
    enum { NE = 4 };
    double *e[NE];
    size_t m = 0, within[NE] = {0, 0, 0, 0};
    bool oom = false;
    for (int k = 0; k < NE; ++k) {
        e[k] = malloc(n * sizeof(double));
        oom |= e[k] == NULL;
    }
    if (oom) {
        for (int k = 0; k < NE; ++k) {
            free(e[k]);
        }
        return;
    }
    for (size_t i = 0; i < n; ++i) {
        if (!c[i].lib_ok || !c[i].stable || c[i].regime == 0 ||
            (regime_filter && c[i].regime != regime_filter)) {
            continue;
        }
        double v[NE] = {fabs(c[i].err[2]), fabs(c[i].err[0]), fabs(c[i].err[1]),
                        fabs(c[i].err_direct)};
        for (int k = 0; k < NE; ++k) {
            e[k][m] = v[k];
            within[k] += v[k] <= 0.10;
        }
        ++m;
    }
    fprintf(f, "%s: %zu cases\n", title, m);
    static const char *const names[NE] = {
        "rebound (default), estimator  ", "paper (Eq. 19), via estimator ",
        "kinematic, via estimator      ", "kinematic, true omega_m and dw"};
    fprintf(f, "  %-30s %8s %8s %8s %8s %8s  %s\n", "model |RMS/RMS_sim - 1|", "median", "p90",
            "p99", "max", "mean", "within 10 %");
    for (int k = 0; k < NE && m > 0; ++k) {
        double mean = 0.0;
        for (size_t i = 0; i < m; ++i) {
            mean += e[k][i];
        }
        mean /= (double)m;
        double med = pct(e[k], m, 0.5), p90 = pct(e[k], m, 0.9), p99 = pct(e[k], m, 0.99);
        double mx = pct(e[k], m, 1.0);
        fprintf(f, "  %-30s %7.2f%% %7.2f%% %7.2f%% %7.2f%% %7.2f%%  %zu/%zu (%.1f %%)\n", names[k],
                100 * med, 100 * p90, 100 * p99, 100 * mx, 100 * mean, within[k], m,
                100.0 * (double)within[k] / (double)m);
    }
    for (int k = 0; k < NE; ++k) {
        free(e[k]);
    }
}

/* Kinematic-model error of the stable rattle cases grouped by one grid coordinate. */
static void by_group(FILE *f, const vcase_t *c, size_t n, const char *name, int which,
                     const double *vals, size_t nv)
{
    double *e = malloc(n * sizeof *e);
    if (e == NULL) {
        return;
    }
    fprintf(f, "kinematic |error| by %s:", name);
    for (size_t j = 0; j < nv; ++j) {
        size_t m = 0, within = 0;
        for (size_t i = 0; i < n; ++i) {
            double x = which == 0 ? c[i].wm : (which == 1 ? c[i].dw : c[i].oil);
            if (!c[i].lib_ok || !c[i].stable || c[i].regime == 0 || x != vals[j]) {
                continue;
            }
            e[m++] = fabs(c[i].err[1]);
            within += fabs(c[i].err[1]) <= 0.10;
        }
        if (m > 0) {
            double med = pct(e, m, 0.5), mx = pct(e, m, 1.0);
            fprintf(f, "  %g: median %.1f%% max %.1f%% (%zu/%zu within 10%%)", vals[j], 100 * med,
                    100 * mx, within, m);
        }
    }
    fprintf(f, "\n");
    free(e);
}

/* The stable rattle cases where model m (1 kinematic, 2 rebound) misses by more than 10 %: the
 * first 25 listed, then the count. */
static void list_misses(FILE *o, const vcase_t *cs, size_t nc, int m, const char *name)
{
    unsigned long shown = 0, total = 0;
    for (size_t i = 0; i < nc; ++i) {
        const vcase_t *v = &cs[i];
        if (v->lib_ok && v->stable && v->regime != 0 && fabs(v->err[m]) > 0.10) {
            if (shown < 25) {
                fprintf(o,
                        "  %s > 10 %%: %-7s wm %6.2f dw %5.2f oil %3.0f %s-sided: sim %.4g, "
                        "model %.4g (%+.1f %%), kinematic direct %+.1f %%, paper %+.1f %%%s%s\n",
                        name, v->variant, v->wm, v->dw, v->oil,
                        v->regime == 1 ? "single" : "double", v->rms_sim, v->rms[m],
                        100 * v->err[m], 100 * v->err_direct, 100 * v->err[0],
                        (m == 2 && v->uncertain) ? "; flagged " : "",
                        (m == 2 && v->uncertain) ? RATTLE_CODEC_UNCERTAIN_TEXT : "");
                shown++;
            }
            total++;
        }
    }
    fprintf(o, "%s model outside 10 %% in %lu stable cases (%lu listed)\n", name, total, shown);
}

#define VALIDATE_USAGE "usage: rattle-sim validate --out DIR [--scenario FILE] [--quick]\n"

int sim_cmd_validate(int argc, char **argv)
{
    const char *out = NULL, *scen = sim_default_scenario();
    bool quick = false;
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
            scen = argv[++i];
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = true;
        } else if (sim_help_arg(argv[i])) {
            fputs(VALIDATE_USAGE, stdout);
            return 0;
        } else {
            fprintf(stderr, "rattle-sim validate: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (out == NULL) {
        fputs(VALIDATE_USAGE, stderr);
        return 2;
    }
    int rc;
    sim_plant_t *pl = sim_plant_open(scen, out, &rc);
    char err[1024];
    if (pl == NULL) {
        return rc;
    }
    static const double wm_full[] = {60.0, 83.78, 105.0, 127.5, 150.0};
    static const double dw_full[] = {2.0, 5.0, 8.0, 12.57, 18.0, 25.0};
    static const double oil_full[] = {20.0, 45.0, 70.0, 90.0};
    static const double wm_q[] = {60.0, 83.78, 150.0};
    static const double dw_q[] = {5.0, 12.57, 25.0};
    static const double oil_q[] = {20.0, 70.0};
    const double *wms = quick ? wm_q : wm_full, *dws = quick ? dw_q : dw_full;
    const double *oils = quick ? oil_q : oil_full;
    size_t nwm = quick ? 3 : 5, ndw = quick ? 3 : 6, noil = quick ? 2 : 4;
    static const char *const vnames[9] = {"table1", "b*2/3", "b*4/3",   "k*2/3", "k*4/3",
                                          "I*2/3",  "I*4/3", "T=1.5Nm", "T=3Nm"};
    unsigned nvar = quick ? 3 : 9;
    size_t ncases = nwm * ndw * noil * nvar, nc = 0;
    vcase_t *cs = calloc(ncases, sizeof *cs);
    const double duration = 1.5, settle = 0.5;
    size_t nsamp = (size_t)(duration * pl->sample_rate);
    double *samples = malloc(nsamp * sizeof *samples);
    char path[SIM_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/validate.csv", out);
    FILE *f = fopen(path, "w");
    if (cs == NULL || samples == NULL || f == NULL) {
        fprintf(stderr, "rattle-sim: cannot create %s\n", path);
        free(cs);
        free(samples);
        sim_plant_close(pl);
        return 1;
    }
    fprintf(f, "variant,omega_m,dw,oil,regime_sim,stable,rms_sim,vd_sim,est_omega_m,est_dw,"
               "class_lib,rms_paper,rms_kin,err_paper,err_kin,rms_kin_direct,err_kin_direct,"
               "rms_rebound,err_rebound,uncertain\n");
    pl->sc.duration = duration;
    pl->sc.settle = settle;
    unsigned long n_fail = 0;
    for (size_t io = 0; io < noil; ++io) {
        for (size_t iw = 0; iw < nwm; ++iw) {
            for (size_t id = 0; id < ndw; ++id) {
                pl->sc.oil_temp = oils[io];
                pl->sc.drive.omega_m = wms[iw];
                pl->sc.drive.amp[0] = dws[id];
                pl->sc.omega_m_set = pl->sc.orders_set = true;
                if (!sim_plant_apply(pl, err, sizeof err)) {
                    fprintf(stderr, "rattle-sim: %s\n", err);
                    continue;
                }
                sim_sensor_t sen;
                sim_sensor_init(&sen, pl->sample_rate, pl->sc.noise, pl->sc.missing, pl->sc.quantum,
                                pl->sc.seed + nc);
                for (size_t k = 0; k < nsamp; ++k) {
                    double v;
                    double t = (double)k / pl->sample_rate;
                    samples[k] = sim_sensor_sample(&sen, sim_drive_speed(&pl->drive, t), &v)
                                     ? v
                                     : (double)NAN;
                }
                for (unsigned iv = 0; iv < nvar; ++iv) {
                    if (iv >= 7 && io > 0) {
                        continue; /* constant drag: the oil temperature does not matter */
                    }
                    sim_pair_cfg_t c = pl->cfg[0];
                    if (iv >= 7) { /* higher constant drag: single-sided and threshold cases */
                        c.drag = NULL;
                        c.drag_ctx = NULL;
                        c.drag_torque = iv == 7 ? 1.5 : 3.0;
                    }
                    double fv = (iv % 2 == 1) ? 2.0 / 3.0 : 4.0 / 3.0;
                    if (iv == 1 || iv == 2) {
                        c.half_backlash *= fv;
                    } else if (iv == 3 || iv == 4) {
                        c.stiffness *= fv;
                    } else if (iv == 5 || iv == 6) {
                        c.inertia_w *= fv;
                    }
                    vcase_t *v = &cs[nc++];
                    v->variant = vnames[iv];
                    v->wm = wms[iw];
                    v->dw = dws[id];
                    v->oil = oils[io];
                    sim_truth_t tr;
                    if (!sim_drv_run_pair(pl, &c, &pl->num, &tr)) {
                        continue;
                    }
                    v->regime = tr.regime;
                    v->stable = tr.stable;
                    v->rms_sim = tr.rms_first;
                    v->vd_sim = tr.vd_mean;
                    sim_lib_eval_t le[SIM_LIB_MODELS], ld;
                    v->lib_ok = sim_lib_monitor_run(pl, 0, &c, samples, nsamp, le, &v->est_wm,
                                                    &v->est_dw, err, sizeof err) &&
                                sim_lib_eval(pl, 0, &c, wms[iw], dws[id], 1, &ld, err, sizeof err);
                    if (!v->lib_ok) {
                        n_fail++;
                        fprintf(stderr, "case %s wm %.4g dw %.4g oil %.0f: %s\n", v->variant, v->wm,
                                v->dw, v->oil, err);
                        continue;
                    }
                    v->cls_lib = le[1].cls;
                    v->uncertain = le[2].uncertain;
                    for (int m = 0; m < SIM_LIB_MODELS; ++m) {
                        v->rms[m] = isnan(le[m].rms) ? 0.0 : le[m].rms;
                        v->err[m] = v->rms_sim > 0.0 ? v->rms[m] / v->rms_sim - 1.0 : (double)NAN;
                    }
                    v->direct = isnan(ld.rms) ? 0.0 : ld.rms;
                    v->err_direct = v->rms_sim > 0.0 ? v->direct / v->rms_sim - 1.0 : (double)NAN;
                    fprintf(f,
                            "%s,%.4g,%.4g,%.0f,%d,%d,%.6g,%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.5f,%.5f,"
                            "%.6g,%.5f,%.6g,%.5f,%d\n",
                            v->variant, v->wm, v->dw, v->oil, v->regime, v->stable ? 1 : 0,
                            v->rms_sim, v->vd_sim, v->est_wm, v->est_dw, v->cls_lib, v->rms[0],
                            v->rms[1], v->err[0], v->err[1], v->direct, v->err_direct, v->rms[2],
                            v->err[2], v->uncertain);
                }
            }
        }
    }
    fclose(f);
    snprintf(path, sizeof path, "%s/validate_summary.txt", out);
    FILE *fs = fopen(path, "w");
    FILE *dst[2] = {stdout, fs};
    unsigned long n_rattle = 0, n_stable = 0, flag_mismatch = 0, cls_mismatch = 0, n_ok = 0;
    unsigned long n_unc = 0, n_unc_stable = 0; /* rebound reports flagged uncertain */
    for (size_t i = 0; i < nc; ++i) {
        if (!cs[i].lib_ok) {
            continue;
        }
        n_rattle += cs[i].regime != 0;
        n_stable += cs[i].regime != 0 && cs[i].stable;
        flag_mismatch += (cs[i].regime != 0) != (cs[i].cls_lib > 0);
        cls_mismatch += cs[i].regime != 0 && cs[i].stable && cs[i].cls_lib != cs[i].regime;
        n_ok++;
        n_unc += cs[i].uncertain != 0;
        n_unc_stable += cs[i].uncertain != 0 && cs[i].regime != 0 && cs[i].stable;
    }
    for (int d = 0; d < 2; ++d) {
        FILE *o = dst[d];
        if (o == NULL) {
            continue;
        }
        fprintf(o,
                "validate: %zu cases (%s grid), %lu library failures; models: %s; sensor %.0f Hz, "
                "quantum %.3g rad/s, noise %.3g rad/s; sim %.2g s, steady from %.2g s\n",
                nc, quick ? "quick" : "full", n_fail, sim_lib_models_source(), pl->sample_rate,
                pl->sc.quantum, pl->sc.noise, duration, settle);
        fprintf(o,
                "simulated rattle in %lu cases, stable regime in %lu; rattle flag mismatches "
                "(sim vs lib kinematic) %lu; class mismatches in stable cases %lu\n",
                n_rattle, n_stable, flag_mismatch, cls_mismatch);
        fprintf(o,
                "rebound model %s in %lu of %lu cases (%lu of the %lu stable rattle cases; "
                "column uncertain of validate.csv)\n",
                RATTLE_CODEC_UNCERTAIN_TEXT, n_unc, n_ok, n_unc_stable, n_stable);
        summary(o, cs, nc, "stable rattle, all", 0);
        summary(o, cs, nc, "stable rattle, single-sided", 1);
        summary(o, cs, nc, "stable rattle, double-sided", 2);
        by_group(o, cs, nc, "omega_m (rad/s)", 0, wms, nwm);
        by_group(o, cs, nc, "dw (rad/s)", 1, dws, ndw);
        by_group(o, cs, nc, "oil (degC)", 2, oils, noil);
        {
            unsigned long unst = 0;
            for (size_t i = 0; i < nc; ++i) {
                unst += cs[i].lib_ok && cs[i].regime != 0 && !cs[i].stable;
            }
            double *e = malloc(nc * sizeof *e);
            size_t m = 0, within = 0;
            for (size_t i = 0; e != NULL && i < nc; ++i) {
                if (cs[i].lib_ok && cs[i].regime != 0 && !cs[i].stable) {
                    e[m++] = fabs(cs[i].err[1]);
                    within += fabs(cs[i].err[1]) <= 0.10;
                }
            }
            if (m > 0) {
                fprintf(o,
                        "unsteady rattle (class changes or cv(v_d) >= 5 %%): %lu cases, kinematic "
                        "|error| median %.1f%%, max %.1f%%, %zu within 10%%\n",
                        unst, 100 * pct(e, m, 0.5), 100 * pct(e, m, 1.0), within);
            }
            free(e);
        }
        list_misses(o, cs, nc, 1, "kinematic");
        list_misses(o, cs, nc, 2, "rebound");
    }
    if (fs != NULL) {
        fclose(fs);
    }
    free(cs);
    free(samples);
    sim_plant_close(pl);
    return 0;
}
