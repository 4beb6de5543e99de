/* Library models for the comparisons (see lib_models.h). */
#include "lib_models.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/calib.h"
#include "rattle/monitor.h"
#include "rattle/advanced/report.h"
#include "rattle_conf/gearbox.h"

const char *sim_lib_models_source(void)
{
    return "lib fixed-point (rattle_gear_coef_init + rattle_report_update)";
}

static rattle_q16_t q16(double x)
{
    return (rattle_q16_t)llround(x * 65536.0);
}

static double uq32(rattle_uq32_t x)
{
    return (double)x / 4294967296.0;
}

/* Library parameters of pair `pair`, with cfg's mechanical values and the model. */
static bool lib_params(const sim_plant_t *pl, unsigned pair, const sim_pair_cfg_t *cfg, int model,
                       rattle_gear_params_t *gp, char *err, size_t errlen)
{
    rattle_diag_t d;
    rattle_err_t e = rattle_conf_to_params(&pl->gb, (uint8_t)pair, gp, &d);
    if (e != RATTLE_OK) {
        char buf[256];
        snprintf(err, errlen, "%s", rattle_conf_diag_str(&pl->gb, &d, buf, sizeof buf));
        return false;
    }
    gp->inertia_w = (uint32_t)llround(cfg->inertia_w * 1e9);
    gp->stiffness = (uint32_t)llround(cfg->stiffness);
    gp->zeta = (uint32_t)llround(cfg->zeta * 1e6);
    gp->half_backlash = (uint32_t)llround(cfg->half_backlash * 1e9);
    gp->impact_model = (uint8_t)model;
    gp->rms_model = RATTLE_RMS_APPROX;
    if (cfg->drag == NULL) { /* the simulation uses a constant drag: give the library the same */
        gp->drag.mode = RATTLE_DRAG_CONSTANT;
        gp->drag.t_const = (uint32_t)llround(cfg->drag_torque * 1e6);
    }
    return true;
}

static void from_report(const rattle_report_t *r, sim_lib_eval_t *o)
{
    o->rattle = (r->valid & RATTLE_REPORT_V_FLAG) && r->rattle;
    o->cls = (r->valid & RATTLE_REPORT_V_CLASS) ? r->impact_class : -1;
    o->v_d = (r->valid & RATTLE_REPORT_V_VD) ? uq32(r->v_d) : (double)NAN;
    o->rms = (r->valid & RATTLE_REPORT_V_RMS) ? uq32(r->rms) : (double)NAN;
    o->t_drag = (r->valid & RATTLE_REPORT_V_DRAG) ? (double)r->t_drag / 268435456.0 : (double)NAN;
    o->uncertain = (r->status & RATTLE_REPORT_S_UNCERTAIN) ? 1 : 0;
}

bool sim_lib_eval(const sim_plant_t *pl, unsigned pair, const sim_pair_cfg_t *cfg, double omega_m,
                  double dw, int model, sim_lib_eval_t *out, char *err, size_t errlen)
{
    rattle_gear_params_t gp;
    if (!lib_params(pl, pair, cfg, model, &gp, err, errlen)) {
        return false;
    }
    rattle_gear_coef_t coef;
    rattle_diag_t d;
    if (rattle_gear_coef_init(&gp, &coef, &d) != RATTLE_OK) {
        snprintf(err, errlen, "rattle_gear_coef_init: %s %s", rattle_field_str(d.field),
                 rattle_err_str(d.why));
        return false;
    }
    rattle_oil_params_t oil;
    if (rattle_conf_to_oil(&pl->gb, &oil, &d) != RATTLE_OK) {
        snprintf(err, errlen, "oil: %s", rattle_err_str(d.why));
        return false;
    }
    rattle_report_in_t in;
    memset(&in, 0, sizeof in);
    in.omega_m = q16(omega_m);
    in.delta_omega = q16(dw);
    in.half_order = (uint32_t)llround(2.0 * sim_drive_excitation(&pl->drive) / pl->drive.omega_m);
    in.oil_temp = q16(pl->oil_temp);
    in.speed_valid = 1;
    in.oil_valid = 1;
    in.state_ok = 1;
    rattle_report_t rep;
    rattle_err_t e = rattle_report_update(&coef, &oil, NULL, &in, &rep);
    if (e != RATTLE_OK) {
        snprintf(err, errlen, "rattle_report_update: %s (status 0x%x)", rattle_err_str(e),
                 (unsigned)rep.status);
        return false;
    }
    from_report(&rep, out);
    return true;
}

bool sim_lib_monitor_run(const sim_plant_t *pl, unsigned pair, const sim_pair_cfg_t *cfg,
                         const double *samples, size_t n, sim_lib_eval_t out[SIM_LIB_MODELS],
                         double *est_wm, double *est_dw, char *err, size_t errlen)
{
    rattle_gear_params_t gp[SIM_LIB_MODELS];
    for (int m = 0; m < SIM_LIB_MODELS; ++m) {
        if (!lib_params(pl, pair, cfg, m, &gp[m], err, errlen)) {
            return false;
        }
    }
    rattle_est_config_t est;
    rattle_oil_params_t oil;
    rattle_diag_t d;
    if (rattle_conf_to_est_config(&pl->gb, &est, &d) != RATTLE_OK ||
        rattle_conf_to_oil(&pl->gb, &oil, &d) != RATTLE_OK) {
        char buf[256];
        snprintf(err, errlen, "%s", rattle_conf_diag_str(&pl->gb, &d, buf, sizeof buf));
        return false;
    }
    /* the one coefficient path, as rattlemon and the ECU image: the sealed calibration image */
    rattle_calib_t calib;
    if (rattle_calib_build(&est, &oil, gp, SIM_LIB_MODELS, &calib, &d) != RATTLE_OK) {
        snprintf(err, errlen, "rattle_calib_build: %s %s (pair %u)", rattle_field_str(d.field),
                 rattle_err_str(d.why), (unsigned)d.index);
        return false;
    }
    const rattle_monitor_config_t mc = {.calib = &calib};
    rattle_monitor_t *mon = malloc(sizeof *mon);
    rattle_pair_t pairs[SIM_LIB_MODELS];
    if (mon == NULL) {
        snprintf(err, errlen, "out of memory");
        return false;
    }
    if (rattle_monitor_init(mon, &mc, pairs, SIM_LIB_MODELS, &d) != RATTLE_OK) {
        snprintf(err, errlen, "rattle_monitor_init: %s %s (pair %u)", rattle_field_str(d.field),
                 rattle_err_str(d.why), (unsigned)d.index);
        free(mon);
        return false;
    }
    rattle_err_t e = rattle_monitor_set_state(mon, RATTLE_TRANS_NEUTRAL);
    if (e == RATTLE_OK) {
        e = rattle_monitor_set_oil(mon, q16(pl->oil_temp), 1);
    }
    for (size_t i = 0; i < n && e == RATTLE_OK; ++i) {
        rattle_q16_t s = isnan(samples[i]) ? RATTLE_SAMPLE_MISSING : q16(samples[i]);
        e = rattle_monitor_push(mon, &s, 1);
    }
    rattle_est_out_t eo;
    if (e == RATTLE_OK) {
        e = rattle_monitor_est(mon, &eo); /* NOT_READY still writes the output: judged below */
        e = (e == RATTLE_ERR_NOT_READY) ? RATTLE_OK : e;
    }
    if (e != RATTLE_OK) {
        snprintf(err, errlen, "monitor input: %s", rattle_err_str(e));
        free(mon);
        return false;
    }
    rattle_report_t rep[SIM_LIB_MODELS];
    e = rattle_monitor_update(mon, rep, SIM_LIB_MODELS);
    free(mon);
    *est_wm = (double)eo.omega_m / 65536.0;
    *est_dw = (double)eo.delta_omega / 65536.0;
    if (e == RATTLE_ERR_NOT_READY) {
        snprintf(err, errlen, "estimator not valid at the end of the stream");
        return false;
    }
    for (int m = 0; m < SIM_LIB_MODELS; ++m) {
        from_report(&rep[m], &out[m]);
    }
    return true;
}
