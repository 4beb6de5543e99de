/* rattle-sim sweep: the paper's Fig. 9 parameter sweeps (docs/simulation.md).
 *
 * b, k_g and I_w at 1/3 .. 5/3 of Table 1 and zeta 0.02 .. 0.10, one at a time; every RMS is
 * normalised to the Table 1 case. Columns of DIR/fig9.csv:
 *   rms_sim       first-impact-window RMS of the simulation (truth.h), m/s^2
 *   rms_sim_norm  rms_sim / rms_sim(Table 1)
 *   rms_eq19_norm Eq. 19 with k_d constant: C19 sqrt(b) / (C19 sqrt(b))_Table1,
 *                 C19 = omega_n g(zeta) sqrt(2)
 *   rms_kin_norm  exact free-flight kinematics v_d omega_n g(zeta), normalised (lib_models.h)
 *   rms_sim_sem   standard error of rms_sim relative to it (period-to-period spread / sqrt(n))
 *   stable        1 if every steady period had the regime's class and cv(v_d) < 5 % (truth.h)
 *   rms_reb, rms_reb_norm  the rebound model (the default) through the library, m/s^2 and
 *                 normalised; rms_paper the paper model (Eq. 19 triangle) through the library;
 *                 rms_kin_lib the kinematic model through the library, m/s^2 (rms_kin_norm x its
 *                 Table 1 value; fig9_detail.csv's column of the same name)
 *   omega_m, dw, order, drag, oil_temp  the operating point (rad/s, rad/s, 1, N m, degC)
 *   uncertain     1 if the library's rebound report is flagged RATTLE_REPORT_S_UNCERTAIN, else 0
 * DIR/fig9_detail.csv adds the impact speeds, the regime and the triangle reading of Eq. 19
 * (last column: the same uncertain flag). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "rattle/codec.h"

#include "commands.h"
#include "lib_models.h"
#include "plant_setup.h"
#include "predict.h"
#include "sim_drv.h"
#include "sweep.h"

static const char *const param_names[4] = {"backlash", "stiffness", "inertia", "damping"};

void sim_sweep_case(const sim_pair_cfg_t *base, int param, unsigned idx, sim_pair_cfg_t *out,
                    double *factor, double *value)
{
    *out = *base;
    if (param == 3) {
        double z = 0.02 * (double)(idx + 1);
        out->zeta = z;
        *factor = z / base->zeta;
        *value = z;
        return;
    }
    double f = (double)(idx + 1) / 3.0;
    *factor = f;
    if (param == 0) {
        out->half_backlash = base->half_backlash * f;
        *value = out->half_backlash;
    } else if (param == 1) {
        out->stiffness = base->stiffness * f;
        *value = out->stiffness;
    } else {
        out->inertia_w = base->inertia_w * f;
        *value = out->inertia_w;
    }
}

double sim_eq19_coeff(const sim_pair_cfg_t *c)
{
    double wn = c->rb_wheel * sqrt(c->stiffness / c->inertia_w);
    return wn * sim_g_zeta(c->zeta) * sqrt(2.0) * sqrt(c->half_backlash);
}

#define SWEEP_USAGE                                                                                \
    "usage: rattle-sim sweep --out DIR [--scenario FILE] [--duration S] [--no-plot]\n"

int sim_cmd_sweep(int argc, char **argv)
{
    const char *out = NULL, *scen = sim_default_scenario();
    bool plot = true;
    double duration = 3.0;
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
            scen = argv[++i];
        } else if (strcmp(argv[i], "--no-plot") == 0) {
            plot = false;
        } else if (sim_help_arg(argv[i])) {
            fputs(SWEEP_USAGE, stdout);
            return 0;
        } else if (strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
            char *end;
            duration = strtod(argv[++i], &end);
            if (*end != '\0' || !(duration > 0.0 && duration <= 3600.0)) {
                fprintf(stderr, "rattle-sim sweep: --duration: seconds in (0, 3600] expected\n");
                return 2;
            }
        } else {
            fprintf(stderr, "rattle-sim sweep: unexpected argument '%s'\n", argv[i]);
            return 2;
        }
    }
    if (out == NULL) {
        fputs(SWEEP_USAGE, stderr);
        return 2;
    }
    int rc;
    sim_plant_t *pl = sim_plant_open(scen, out, &rc);
    char err[1024];
    if (pl == NULL) {
        return rc;
    }
    if (!(pl->sc.settle < duration)) {
        fprintf(stderr,
                "rattle-sim sweep: --duration %g s must exceed the scenario's settle %g s\n",
                duration, pl->sc.settle);
        sim_plant_close(pl);
        return 2;
    }
    pl->sc.duration = duration; /* long runs: the irregular regimes need many periods */
    rc = sim_sweep_write(pl, out, stdout, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "rattle-sim: %s\n", err);
    }
    if (rc == 0 && plot) {
        fflush(stdout);
        char cmd[4096];
        snprintf(cmd, sizeof cmd, "'%s' '%s' '%s/fig9.csv' '%s'", RATTLE_SIM_PYTHON,
                 RATTLE_SIM_PLOT_SCRIPT, out, out);
        int st = system(cmd);
        if (st != 0) {
            fprintf(stderr, "rattle-sim: plotting failed (%s)\n", cmd);
            rc = 1;
        }
    }
    sim_plant_close(pl);
    return rc;
}

int sim_sweep_write(const sim_plant_t *pl, const char *out, FILE *report, char *err, size_t errlen)
{
    const sim_pair_cfg_t *base = &pl->cfg[0];
    double W = sim_drive_excitation(&pl->drive);
    double dw = pl->drive.n > 0 ? pl->drive.amp[0] : 0.0;
    double ww = base->rb_pinion * base->pinion_ratio * pl->drive.omega_m / base->rb_wheel;
    double T = sim_plant_drag(pl, 0, ww);
    char path[SIM_PATH_LEN + 64];
    snprintf(path, sizeof path, "%s/fig9.csv", out);
    FILE *f = fopen(path, "w");
    snprintf(path, sizeof path, "%s/fig9_detail.csv", out);
    FILE *fd = fopen(path, "w");
    if (f == NULL || fd == NULL) {
        snprintf(err, errlen, "%s: cannot create", path);
        if (f) {
            fclose(f);
        }
        if (fd) {
            fclose(fd);
        }
        return 1;
    }
    fprintf(f, "param,factor,value,rms_sim,rms_sim_norm,rms_eq19_norm,rms_kin_norm,rms_sim_sem,"
               "stable,rms_reb,rms_reb_norm,rms_paper,rms_kin_lib,omega_m,dw,order,drag,oil_temp,"
               "uncertain\n");
    fprintf(
        fd,
        "param,factor,value,rms_sim,rms_kin,rms_eq19_tri,vd_sim,vd_kin,vd_eq19_tri,"
        "regime_sim,class_kin,stable,rms_cv,rms_eq19_tri_norm,rms_overall,rms_kin_lib,vd_kin_lib,"
        "class_kin_lib,uncertain\n");
    sim_truth_t tb;
    sim_pred_out_t pb;
    sim_lib_eval_t lb;
    sim_lib_eval_t lrb;
    sim_pred_in_t pin = {base->inertia_w,
                         base->stiffness,
                         base->zeta,
                         base->half_backlash,
                         base->rb_pinion,
                         base->rb_wheel,
                         T,
                         dw * base->pinion_ratio,
                         W};
    sim_predict(&pin, &pb);
    if (!sim_drv_run_pair(pl, base, &pl->num, &tb) ||
        !sim_lib_eval(pl, 0, base, pl->drive.omega_m, dw, 1, &lb, err, errlen) ||
        !sim_lib_eval(pl, 0, base, pl->drive.omega_m, dw, 2, &lrb, err, errlen)) {
        fclose(f);
        fclose(fd);
        return 1;
    }
    double e19_base = sim_eq19_coeff(base);
    if (report != NULL) {
        fprintf(report,
                "Fig. 9 sweeps: %s, omega_m %.4g rad/s, dw %.4g rad/s, Omega %.4g rad/s, drag "
                "%.4g N m at %.4g degC, %.3g s per case (steady from %.3g s); kinematic model: "
                "%s\n",
                pl->names[0], pl->drive.omega_m, dw, W, T, pl->oil_temp, pl->sc.duration,
                pl->sc.settle, sim_lib_models_source());
        fprintf(report,
                "columns: rms_sim and sem (m/s^2, standard error of the period mean); sim, eq19, "
                "kin, reb normalized to the Table 1 case; rebound and paper: the library's "
                "absolute RMS against rms_sim\n");
        fprintf(report, "%-9s %7s %10s %10s %6s %8s %8s %8s %8s %8s %8s  %s\n", "param", "factor",
                "value", "rms_sim", "sem", "sim", "eq19", "kin", "reb", "rebound", "paper",
                "regime");
    }
    double lx[5], ly[4][5]; /* log factor, log norms (sim, eq19, kin, reb) of the backlash rows */
    for (int p = 0; p < 4; ++p) {
        for (unsigned i = 0; i < 5; ++i) {
            sim_pair_cfg_t c;
            double factor, value;
            sim_sweep_case(base, p, i, &c, &factor, &value);
            sim_truth_t tr;
            sim_pred_out_t po;
            sim_lib_eval_t lk;
            sim_lib_eval_t lr;
            sim_lib_eval_t lp;
            sim_pred_in_t in = {
                c.inertia_w, c.stiffness,         c.zeta, c.half_backlash, c.rb_pinion, c.rb_wheel,
                T,           dw * c.pinion_ratio, W};
            sim_predict(&in, &po);
            if (!sim_drv_run_pair(pl, &c, &pl->num, &tr) ||
                !sim_lib_eval(pl, 0, &c, pl->drive.omega_m, dw, 1, &lk, err, errlen) ||
                !sim_lib_eval(pl, 0, &c, pl->drive.omega_m, dw, 2, &lr, err, errlen) ||
                !sim_lib_eval(pl, 0, &c, pl->drive.omega_m, dw, 0, &lp, err, errlen)) {
                fclose(f);
                fclose(fd);
                return 1;
            }
            double sn = tr.rms_first / tb.rms_first;
            double en = sim_eq19_coeff(&c) / e19_base;
            double kn = lk.rms / lb.rms;
            if (p == 0) {
                lx[i] = log(factor);
                ly[0][i] = log(sn);
                ly[1][i] = log(en);
                ly[2][i] = log(kn);
                ly[3][i] = log(lr.rms / lrb.rms);
            }
            double sem_rel =
                tr.periods_impact > 1 ? tr.rms_cv / sqrt((double)tr.periods_impact) : 0.0;
            fprintf(f,
                    "%s,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.4g,%d,%.8g,%.8g,%.8g,%.8g,%.6g,%.6g,%.4g,"
                    "%.6g,%.4g,%d\n",
                    param_names[p], factor, value, tr.rms_first, sn, en, kn, sem_rel,
                    tr.stable ? 1 : 0, lr.rms, lr.rms / lrb.rms, lp.rms, lk.rms, pl->drive.omega_m,
                    dw, W / pl->drive.omega_m, T, pl->oil_temp, lr.uncertain);
            const char *reg = tr.regime == SIM_CLASS_DOUBLE
                                  ? "double"
                                  : (tr.regime == SIM_CLASS_SINGLE ? "single" : "none");
            fprintf(fd,
                    "%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%s,%d,%d,%.4g,%.6g,%.6g,%.6g,%.6g,"
                    "%d,%d\n",
                    param_names[p], factor, value, tr.rms_first, po.rms_kin, po.rms_eq19,
                    tr.vd_mean, po.vd_kin, po.vd_eq19, reg, po.cls, tr.stable ? 1 : 0, tr.rms_cv,
                    po.rms_eq19 / pb.rms_eq19, tr.rms_overall, lk.rms, lk.v_d, lk.cls,
                    lr.uncertain);
            if (report != NULL) {
                /* standard error of the period mean (periods taken as independent) */
                double sem = tr.periods_impact > 1
                                 ? 100.0 * tr.rms_cv / sqrt((double)tr.periods_impact)
                                 : 0.0;
                fprintf(report,
                        "%-9s %7.4f %10.4g %10.5g %5.2f%% %8.4f %8.4f %8.4f %8.4f %+7.1f%% "
                        "%+7.1f%%  %s%s%s%s\n",
                        param_names[p], factor, value, tr.rms_first, sem, sn, en, kn,
                        lr.rms / lrb.rms, 100.0 * (lr.rms / tr.rms_first - 1.0),
                        100.0 * (lp.rms / tr.rms_first - 1.0), reg, tr.stable ? "" : " (unsteady)",
                        lr.uncertain ? "; rebound " : "",
                        lr.uncertain ? RATTLE_CODEC_UNCERTAIN_TEXT : "");
            }
        }
    }
    fclose(f);
    fclose(fd);
    if (report != NULL) {
        /* least-squares exponent of RMS ~ b^n over the five backlash cases */
        double n[4];
        for (int k = 0; k < 4; ++k) {
            double mx = 0.0, my = 0.0, sxy = 0.0, sxx = 0.0;
            for (int i = 0; i < 5; ++i) {
                mx += lx[i] / 5.0;
                my += ly[k][i] / 5.0;
            }
            for (int i = 0; i < 5; ++i) {
                sxy += (lx[i] - mx) * (ly[k][i] - my);
                sxx += (lx[i] - mx) * (lx[i] - mx);
            }
            n[k] = sxy / sxx;
        }
        fprintf(report,
                "backlash exponent n of RMS ~ b^n (log-log fit, b/3 .. 5b/3): simulation %.3f, "
                "Eq. 19 %.3f, kinematic %.3f, rebound %.3f\n",
                n[0], n[1], n[2], n[3]);
    }
    return 0;
}
