/* The design report: one block per gear pair, in engineering units. */
#include <math.h>
#include <string.h>

#include "calib_tool.h"
#include "rattle/advanced/drag.h"
#include "rattle/advanced/impact.h"
#include "rattle/advanced/report.h"
#include "rattle/codec.h"

#define CALIB_PI 3.14159265358979323846

static const char *class_name(int k)
{
    return k == 2 ? "double-sided" : (k == 1 ? "single-sided" : "none");
}

static void report_drag_fixed(FILE *f, const calib_job_t *job, unsigned i, const calib_eval_t *e)
{
    rattle_drag_out_t fx;
    rattle_q16_t w = (rattle_q16_t)nearbyint(e->omega_w * 65536.0);
    rattle_q16_t t = (rattle_q16_t)nearbyint(job->op.oil_temp * 65536.0);
    rattle_err_t err = rattle_drag_torque(&job->image.pair[i].drag, &job->image.oil, w, t, &fx);
    if (err != RATTLE_OK) {
        fprintf(f,
                "  fixed-point drag  rattle_drag_torque: %s at wheel speed %.1f rad/s, oil %.1f "
                "degC (outside lib's drag envelope, rattle/advanced/drag.h): the ECU reports this "
                "pair invalid here\n",
                rattle_err_str(err), e->omega_w, job->op.oil_temp);
        return;
    }
    double tf = ldexp((double)fx.total, -(int)RATTLE_TORQUE_FRAC);
    fprintf(f,
            "  fixed-point drag  T_drag %.4f mN m from lib (rattle_drag_torque), %+.1e relative\n",
            tf * 1e3, (tf - e->drag.total) / e->drag.total);
}

/* What the ECU computes at the report's operating point: lib's fixed-point per-pair update
 * (rattle_report_update) on the sealed calibration, the path of rattlemon and the ECU image. */
static rattle_err_t ecu_update(const calib_job_t *job, unsigned i, rattle_report_t *rep)
{
    rattle_report_in_t in;
    memset(&in, 0, sizeof in);
    in.omega_m = (rattle_q16_t)nearbyint(job->op.shaft_speed * 65536.0);
    in.delta_omega = (rattle_q16_t)nearbyint(job->op.delta * 65536.0);
    in.half_order = (uint32_t)nearbyint(2.0 * job->op.order);
    in.oil_temp = (rattle_q16_t)nearbyint(job->op.oil_temp * 65536.0);
    in.speed_valid = 1u;
    in.oil_valid = 1u;
    in.state_ok = 1u;
    memset(rep, 0, sizeof *rep);
    return rattle_report_update(&job->image.pair[i], &job->image.oil, NULL, &in, rep);
}

static void report_ecu(FILE *f, const calib_job_t *job, unsigned i, double rms_host)
{
    rattle_report_t rep;
    rattle_err_t err = ecu_update(job, i, &rep);
    calib_report_ecu_line(f, err, &rep, rms_host);
}

/* 1 if the ECU's update of pair i at the report's operating point has a valid RMS flagged
 * RATTLE_REPORT_S_UNCERTAIN (the pair block's ECU line then prints RATTLE_CODEC_UNCERTAIN_TEXT). */
static int ecu_uncertain(const calib_job_t *job, unsigned i)
{
    rattle_report_t rep;
    rattle_err_t err = ecu_update(job, i, &rep);
    return err == RATTLE_OK && (rep.valid & RATTLE_REPORT_V_RMS) != 0u &&
           (rep.status & RATTLE_REPORT_S_UNCERTAIN) != 0u;
}

void calib_report_ecu_line(FILE *f, rattle_err_t err, const rattle_report_t *rep, double rms_host)
{
    const char *ind = "                    ";
    if (err != RATTLE_OK || (rep->valid & RATTLE_REPORT_V_RMS) == 0u) {
        fprintf(f, "%sECU (lib, fixed point): no valid RMS (%s, valid bits 0x%02x)\n", ind,
                rattle_err_str(err), (unsigned)rep->valid);
        return;
    }
    double rms = ldexp((double)rep->rms, -32);
    fprintf(f, "%sECU (lib, fixed point, as the ECU evaluates it): %.1f m/s^2", ind, rms);
    if (rms_host > 0.0) {
        fprintf(f, ", %+.2f %% against the selected model above", 100.0 * (rms / rms_host - 1.0));
    }
    if ((rep->status & RATTLE_REPORT_S_UNCERTAIN) != 0u) {
        fprintf(f, "\n%s%s: the RattleStatus frame carries Uncertain = 1", ind,
                RATTLE_CODEC_UNCERTAIN_TEXT);
    }
    fprintf(f, "\n");
}

static void report_pair(FILE *f, const calib_job_t *job, unsigned i)
{
    const rattle_conf_pair_t *cp = &job->conf->pairs[i];
    const rattle_ref_gear_t *p = &job->ref[i];
    const rattle_ref_gear_t *k = p; /* ref/ coefficients */
    calib_eval_t e;
    calib_evaluate(p, &job->op, &e);
    fprintf(f, "\n== pair %s ", cp->name);
    if (cp->teeth_pinion > 0.0) {
        fprintf(f, "(%g/%g teeth, module %g mm, %g deg)", cp->teeth_pinion, cp->teeth_wheel,
                cp->module * 1e3, cp->pressure_angle);
    }
    const char *rms_model = p->rms_model == (int)RATTLE_RMS_EXACT ? "exact" : "approx";
    if (p->impact_model == (int)RATTLE_IMPACT_REBOUND) {
        rms_model = "the rebound window (rms_model is not used by the rebound model)";
    }
    fprintf(f, "  impact model %s, RMS model %s, drag %s\n",
            rattle_impact_model_name((uint8_t)p->impact_model), rms_model,
            p->drag.mode == (int)RATTLE_DRAG_CONSTANT ? "constant" : "model");
    const char *ind = "                    "; /* continuation indent */
    fprintf(f, "  parameters        I_w %.4g kg m^2, k_g %.4g N/m, zeta %.4g, b %.4g um\n",
            p->inertia_w, p->stiffness, p->zeta, p->b * 1e6);
    fprintf(f, "%sr_bp %.3f mm, r_bw %.3f mm, pinion ratio %.6f\n", ind, p->rb_p * 1e3,
            p->rb_w * 1e3, p->ratio);
    fprintf(f, "  mesh              omega_n %.1f rad/s (%.1f Hz), omega_d %.1f rad/s\n", k->omega_n,
            k->omega_n / (2.0 * CALIB_PI), k->omega_d);
    fprintf(f, "%sc_g %.2f N s/m\n", ind, k->c_g);
    fprintf(f, "  RMS factor        g(zeta) paper %.6f, exact integral %.6f (%+.2f %%)\n",
            k->g_approx, k->g_exact, 100.0 * (k->g_exact / k->g_approx - 1.0));
    fprintf(f, "  Eq. 19            C19 = omega_n g sqrt(2) = %.1f 1/s with the %s g\n", k->c19,
            p->rms_model == (int)RATTLE_RMS_EXACT ? "exact" : "paper's");
    fprintf(f, "%s(%.1f 1/s with the %s); RMS = k_d C19 sqrt(b), k_d = v_d / sqrt(2 b)\n", ind,
            k->omega_n * (p->rms_model == (int)RATTLE_RMS_EXACT ? k->g_approx : k->g_exact) *
                sqrt(2.0),
            p->rms_model == (int)RATTLE_RMS_EXACT ? "paper's g" : "exact integral");
    fprintf(f, "  operating point   pinion %.2f rad/s (%.0f rpm), wheel %.2f rad/s\n", e.omega_p,
            e.omega_p * 60.0 / (2.0 * CALIB_PI), e.omega_w);
    fprintf(f, "%sdw_p %.3f rad/s at Omega %.1f rad/s (%.1f Hz)\n", ind, job->op.delta * p->ratio,
            e.big_omega, e.big_omega / (2.0 * CALIB_PI));
    if (p->drag.mode == (int)RATTLE_DRAG_CONSTANT) {
        fprintf(f, "  drag              constant T_drag %.4f mN m\n", e.drag.total * 1e3);
    } else {
        fprintf(f, "  oil               %.1f degC: nu %.3f mm^2/s\n", job->op.oil_temp, e.drag.nu);
        fprintf(f,
                "  drag              T_bf %8.4f mN m  (T_0 %.4f + T_1 %.4f; nu n %.0f %s 2000)\n",
                e.drag.bearing * 1e3, e.drag.t0 * 1e3, e.drag.t1 * 1e3, e.drag.nu_n,
                e.drag.nu_n >= 2000.0 ? ">=" : "<");
        fprintf(f, "%sT_ch %8.4f mN m  (Re %.4g, Fr %.4g, C_m %.4g)\n", ind, e.drag.churn * 1e3,
                e.drag.re, e.drag.fr, e.drag.cm);
        fprintf(f, "%sT_drag %6.4f mN m  (bearing/churning %.2f)\n", ind, e.drag.total * 1e3,
                e.drag.churn > 0.0 ? e.drag.bearing / e.drag.churn : (double)INFINITY);
        if (e.drag.re > 6000.0) {
            fprintf(f, "%snote: Re > 6000 is beyond the low-speed range of Eq. 3\n", ind);
            fprintf(f, "%s(Changenet and Velex); the paper's form is used\n", ind);
        }
    }
    report_drag_fixed(f, job, i, &e);
    fprintf(f, "  Eq. 8 threshold   theta_ddot_crit = r_bw T_drag / (r_bp I_w) = %.3f rad/s^2\n",
            e.crit);
    fprintf(f, "%spinion dw_p Omega = %.1f rad/s^2 -> %s", ind, e.pinion_decel,
            e.rattle ? "RATTLE" : "no rattle");
    if (e.crit > 0.0) {
        fprintf(f, " (%.1f x threshold)", e.pinion_decel / e.crit);
    }
    fprintf(f, "\n%s(at the mesh: a_w %.4f m/s^2 against A = r_bp dw_p Omega %.3f m/s^2)\n", ind,
            e.a_w, e.a_pinion);
    if (e.rattle) {
        fprintf(
            f,
            "  impact            %s; v_d paper %.5f m/s, kinematic %.5f m/s, rebound %.5f m/s%s\n",
            class_name(e.klass), e.v_d_paper, e.v_d_kinematic, e.v_d_rebound,
            e.ok ? "" : " (NOT CONVERGED)");
        fprintf(f,
                "  RMS acceleration  paper %.1f m/s^2, kinematic %.1f m/s^2, rebound %.1f m/s^2\n",
                e.rms_paper, e.rms_kinematic, e.rms_rebound);
        if (e.rms_rebound > 0.0) {
            fprintf(f,
                    "%spaper vs rebound (the accurate model, docs/physics.md): %+.1f %%, "
                    "kinematic vs rebound %+.1f %%\n",
                    ind, 100.0 * (e.rms_paper / e.rms_rebound - 1.0),
                    100.0 * (e.rms_kinematic / e.rms_rebound - 1.0));
        }
        fprintf(f, "%sselected (%s): %.1f m/s^2, index %.3f, %+.2f dB re %.4g m/s^2\n", ind,
                rattle_impact_model_name((uint8_t)p->impact_model), e.rms, e.rms / p->rms_ref,
                20.0 * log10(e.rms / p->rms_ref), p->rms_ref);
        report_ecu(f, job, i, e.rms);
    } else {
        fprintf(f, "  impact            none: the wheel follows the pinion (RMS 0)\n");
    }
    calib_sens_t s[CALIB_S_COUNT];
    calib_sensitivities(p, &job->op, 1e-3, s);
    fprintf(f,
            "  sensitivity d ln RMS / d ln p at this point (Eq. 19: analytic at fixed k_d;\n"
            "  paper, kinematic: central differences +-0.1 %% through drag, threshold and v_d)\n");
    fprintf(f, "      %-6s %9s %9s %10s\n", "p", "Eq. 19", "paper", "kinematic");
    for (int j = 0; j < (int)CALIB_S_COUNT; j++) {
        char eq[16];
        if (s[j].has_eq19) {
            snprintf(eq, sizeof(eq), "%+.4f", s[j].eq19);
        } else {
            snprintf(eq, sizeof(eq), "-");
        }
        fprintf(f, "      %-6s %9s %+9.4f %+10.4f\n", s[j].name, eq, s[j].paper, s[j].kinematic);
    }
}

void calib_report(FILE *f, const calib_job_t *job)
{
    const rattle_conf_gearbox_t *g = job->conf;
    fprintf(f, "rattle-calib design report: %s  (%s)\n", g->name, g->path);
    fprintf(f,
            "engine  %u cylinders, %u-stroke: excitation order n_o = %g; idle %.2f rad/s "
            "(%.0f rpm) +- %.2f rad/s\n",
            g->cylinders, g->strokes, job->op.order, job->op.shaft_speed,
            job->op.shaft_speed * 60.0 / (2.0 * CALIB_PI), job->op.delta);
    fprintf(f, "oil     nu40 %.2f mm^2/s, nu100 %.2f mm^2/s, %.0f kg/m^3; report at %.1f degC\n",
            g->nu40 * 1e6, g->nu100 * 1e6, g->density, job->op.oil_temp);
    fprintf(f,
            "sensor  %.0f Hz, plausible %.1f .. %.1f rad/s, step <= %.2f rad/s; average %u, "
            "settle %u periods\n",
            g->sample_rate, g->speed_min, g->speed_max, g->speed_step_max, g->avg_periods,
            g->settle_periods);
    for (unsigned i = 0u; i < g->n_pairs; i++) {
        report_pair(f, job, i);
    }
    fprintf(f, "\n== summary at %.2f rad/s +- %.2f rad/s, oil %.1f degC\n", job->op.shaft_speed,
            job->op.delta, job->op.oil_temp);
    fprintf(f, "  (a row ending in \"uncertain\": the ECU flags that pair's severity %s)\n",
            RATTLE_CODEC_UNCERTAIN_TEXT);
    fprintf(f, "  (RMS m/s^2: the double reference (ref/) of the selected model; ECU m/s^2: lib's "
               "fixed-point value at the same point, ECU %%: its difference to the reference)\n");
    fprintf(f, "  %-12s %10s %10s %10s %7s %13s %10s %10s %8s %8s\n", "pair", "C19 1/s",
            "T_drag mNm", "crit r/s^2", "x crit", "class", "RMS m/s^2", "ECU m/s^2", "ECU %", "dB");
    for (unsigned i = 0u; i < g->n_pairs; i++) {
        calib_eval_t e;
        calib_evaluate(&job->ref[i], &job->op, &e);
        double ratio = e.crit > 0.0 ? e.pinion_decel / e.crit : 0.0;
        fprintf(f, "  %-12s %10.1f %10.4f %10.3f %7.1f %13s %10.1f", g->pairs[i].name,
                job->ref[i].c19, e.drag.total * 1e3, e.crit, ratio,
                class_name(e.rattle ? e.klass : 0), e.rms);
        rattle_report_t rep;
        const rattle_err_t err = ecu_update(job, i, &rep);
        if (err == RATTLE_OK && (rep.valid & RATTLE_REPORT_V_RMS) != 0u) {
            const double ecu = ldexp((double)rep.rms, -32);
            fprintf(f, " %10.1f", ecu);
            if (e.rms > 0.0) {
                fprintf(f, " %+8.2f", 100.0 * (ecu / e.rms - 1.0));
            } else {
                fprintf(f, " %8s", "-");
            }
        } else {
            fprintf(f, " %10s %8s", "invalid", "-"); /* the pair block's ECU line says why */
        }
        if (e.rms > 0.0) {
            fprintf(f, " %+8.2f", 20.0 * log10(e.rms / job->ref[i].rms_ref));
        } else {
            fprintf(f, " %8s", "-");
        }
        fprintf(f, "%s\n", ecu_uncertain(job, i) ? " uncertain" : "");
    }
}
