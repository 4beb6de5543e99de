/* Scenario + gearbox file -> simulator configuration (see plant_setup.h). */
#include "plant_setup.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

double sim_drag_model_prepared(const sim_drag_ctx_t *c, double omega_w)
{
    rattle_ref_drag_out_t out;
    rattle_ref_drag_eval(&c->drag, &c->prep, fabs(omega_w), &out);
    return omega_w >= 0.0 ? out.total : -out.total;
}

/* Table point k (< SIM_DRAG_TAB), computed on first use. */
static inline double tab_at(const sim_drag_ctx_t *c, size_t k)
{
    if (isnan(c->tab[k])) {
        c->fill[k] = sim_drag_model_prepared(c, c->tab_step * (double)k);
    }
    return c->tab[k];
}

/* The table's interpolation at omega_w (the direct model beyond the table). */
static inline double lookup(const sim_drag_ctx_t *c, double omega_w)
{
    double w = fabs(omega_w);
    if (c->tab_step > 0.0) {
        double x = w / c->tab_step;
        if (x < (double)(SIM_DRAG_TAB - 1)) {
            /* through long: 0 <= x < 4095, the same integer as (size_t)x, but one instruction
             * each way (the unsigned 64-bit conversions are a compare-and-branch sequence) */
            long i = (long)x;
            double f = x - (double)i;
            double t0 = tab_at(c, (size_t)i), t1 = tab_at(c, (size_t)i + 1u);
            double t = t0 + f * (t1 - t0);
            return omega_w >= 0.0 ? t : -t;
        }
    }
    return sim_drag_model_direct(c, omega_w);
}

double sim_drag_model(const void *ctx, double omega_w)
{
    return lookup(ctx, omega_w);
}

double sim_drag_model3(const void *ctx, double omega_w, double *torque)
{
    const sim_drag_ctx_t *c = ctx;
    *torque = lookup(c, omega_w);
    return lookup(c, omega_w + 0.5) - lookup(c, omega_w - 0.5);
}

double sim_drag_model_direct(const void *ctx, double omega_w)
{
    const sim_drag_ctx_t *c = ctx;
    rattle_ref_drag_out_t out;
    rattle_ref_drag_torque(&c->drag, &c->oil, fabs(omega_w), c->temp_c, &out);
    return omega_w >= 0.0 ? out.total : -out.total;
}

double sim_plant_drag(const sim_plant_t *pl, unsigned i, double omega_w)
{
    const sim_pair_cfg_t *c = &pl->cfg[i];
    return c->drag != NULL ? c->drag(c->drag_ctx, omega_w) : c->drag_torque;
}

bool sim_plant_apply(sim_plant_t *pl, char *err, size_t errlen)
{
    const sim_scenario_t *sc = &pl->sc;
    const rattle_conf_gearbox_t *gb = &pl->gb;
    pl->n_pairs = gb->n_pairs;
    pl->cylinders = gb->cylinders;
    pl->strokes = gb->strokes;
    pl->oil_temp = isnan(sc->oil_temp) ? gb->oil_temp : sc->oil_temp;
    pl->sample_rate = isnan(sc->rate) ? gb->sample_rate : sc->rate;
    pl->drive = sc->drive;
    if (!sc->omega_m_set) {
        pl->drive.omega_m = gb->idle_speed;
    }
    if (!sc->orders_set) {
        pl->drive.n = 1;
        pl->drive.order[0] = 2.0 * (double)gb->cylinders / (double)gb->strokes;
        pl->drive.amp[0] = gb->idle_delta;
        pl->drive.phase[0] = 0.0;
    }
    if (sc->prof_t != NULL) {
        pl->drive.prof_t = sc->prof_t;
        pl->drive.prof_w = sc->prof_w;
        pl->drive.prof_n = sc->prof_n;
        if (!sc->omega_m_set) {
            double s = 0.0;
            for (size_t i = 0; i < sc->prof_n; ++i) {
                s += sc->prof_w[i];
            }
            pl->drive.omega_m = s / (double)sc->prof_n;
        }
    }
    pl->num = (sim_num_t){sc->tol_t, sc->dt_min, sc->drag_dt, 0.0, 0.0};
    for (unsigned i = 0; i < gb->n_pairs; ++i) {
        const rattle_conf_pair_t *p = &gb->pairs[i];
        sim_pair_cfg_t *c = &pl->cfg[i];
        _Static_assert(sizeof pl->names[i] == sizeof p->name, "pair name sizes");
        memcpy(pl->names[i], p->name, sizeof pl->names[i]);
        pl->names[i][sizeof pl->names[i] - 1] = '\0';
        memset(c, 0, sizeof *c);
        c->inertia_w = p->inertia_w;
        c->stiffness = p->stiffness;
        c->zeta = p->zeta;
        c->half_backlash = p->half_backlash;
        c->rb_pinion = p->rb_pinion;
        c->rb_wheel = p->rb_wheel;
        c->pinion_ratio = p->pinion_ratio;
        c->damping_always = sc->damping_always;
        pl->inertia_p[i] = p->inertia_p;
        pl->rms_ref[i] = p->rms_ref;
        sim_drag_ctx_t *d = &pl->drag[i];
        d->temp_c = pl->oil_temp;
        if (sc->drag == SIM_DRAG_CONSTANT) {
            c->drag_torque = sc->drag_torque;
        } else if (p->drag_mode == RATTLE_DRAG_CONSTANT) {
            c->drag_torque = p->drag_torque;
        } else {
            d->drag.mode = p->drag_mode;
            d->drag.t_const = p->drag_torque;
            d->drag.f0 = p->bearing_f0;
            d->drag.dm = p->bearing_dm;
            d->drag.t1 = p->bearing_t1;
            d->drag.density = gb->density;
            d->drag.area = p->churn_area;
            d->drag.depth = p->churn_depth;
            d->drag.diameter = p->churn_diameter;
            d->drag.volume = p->oil_volume;
            d->drag.radius = p->churn_radius;
            d->oil.nu40 = gb->nu40 * 1e6; /* m^2/s -> mm^2/s */
            d->oil.nu100 = gb->nu100 * 1e6;
            c->drag = sim_drag_model;
            c->drag3 = sim_drag_model3;
            c->drag_ctx = d;
            /* table up to 3x the largest nominal wheel speed */
            double wmax = pl->drive.omega_m;
            for (unsigned k = 0; k < pl->drive.n; ++k) {
                wmax += pl->drive.amp[k];
            }
            wmax *= 3.0 * p->rb_pinion * p->pinion_ratio / p->rb_wheel;
            d->tab_step = wmax / (double)(SIM_DRAG_TAB - 1);
            d->fill = d->tab;
            rattle_ref_drag_prepare(&d->drag, &d->oil, d->temp_c, &d->prep);
            for (unsigned k = 0; k < SIM_DRAG_TAB; ++k) {
                d->tab[k] = (double)NAN;
            }
        }
        char why[200];
        if (!sim_pair_cfg_check(c, why, sizeof why)) {
            snprintf(err, errlen, "%s: [pair %s] %s", gb->path, p->name, why);
            return false;
        }
    }
    return true;
}

/* The scenario's drive against the gearbox (after sim_plant_apply): a mean speed the monitor cannot
 * measure with the file's sensor at the scenario's rate is refused (the check of the gearbox's
 * idle_speed, with its rpm hint); an order1 other than the engine's firing order is a warning in
 * pl->warn (the monitor expects the firing order). */
static bool check_drive(sim_plant_t *pl, char *err, size_t errlen)
{
    const sim_scenario_t *sc = &pl->sc;
    const rattle_conf_gearbox_t *gb = &pl->gb;
    if (sc->omega_m_set || sc->rate_line != 0u) {
        char msg[300];
        rattle_conf_speed_t r = rattle_conf_check_speed_rate(
            gb, pl->drive.omega_m, pl->sample_rate,
            sc->omega_m_set ? "[drive] omega_m" : "[engine] idle_speed", msg, sizeof msg);
        if (r != RATTLE_CONF_SPEED_OK) {
            unsigned line = r == RATTLE_CONF_SPEED_RATE && sc->rate_line != 0u ? sc->rate_line
                                                                               : sc->omega_m_line;
            snprintf(err, errlen, "%s:%u: %s (gearbox %s)", sc->path, line, msg, gb->path);
            return false;
        }
    }
    const double firing = 2.0 * (double)pl->cylinders / (double)pl->strokes;
    if (sc->orders_set && sc->order1_line != 0u && fabs(pl->drive.order[0] - firing) > 1e-9) {
        snprintf(pl->warn, sizeof pl->warn,
                 "%s:%u: [drive] order1: %g is not the firing order %g of the gearbox's engine "
                 "(%u cylinders, %u strokes): the monitor (rattlemon, rattle-analyze) expects "
                 "order %g",
                 sc->path, sc->order1_line, pl->drive.order[0], firing, pl->cylinders, pl->strokes,
                 firing);
    }
    return true;
}

bool sim_plant_load(const char *scenario_path, sim_plant_t *pl, char *err, size_t errlen)
{
    /* everything but the drag tables (256 KiB, most of the struct: sim_plant_apply sets each
     * used pair's table to NAN, the others are never read), so that a run touches only the
     * pages it uses */
    memset(pl, 0, offsetof(sim_plant_t, drag));
    for (unsigned i = 0; i < SIM_MAX_PAIRS; ++i) {
        memset(&pl->drag[i].fill, 0, sizeof pl->drag[i] - offsetof(sim_drag_ctx_t, fill));
    }
    memset(pl->inertia_p, 0, sizeof *pl - offsetof(sim_plant_t, inertia_p));
    if (!sim_scenario_load(scenario_path, &pl->sc, err, errlen)) {
        return false;
    }
    if (rattle_conf_load(pl->sc.gearbox, &pl->gb, err, errlen) != RATTLE_OK) {
        return false;
    }
    /* the gearbox file gets the checks of rattle-calib, rattlemon and rattle-analyze (the
     * library's ranges, e.g. zeta 0.01 .. 0.2), with their "file:line: [section] key" message: a
     * file the simulator runs is one the monitor accepts. Studies beyond these ranges change the
     * configuration in memory (sweep, validate, fidelity), where sim_pair_cfg_check's wider
     * physical limits apply. */
    rattle_calib_t cal;
    rattle_diag_t diag;
    if (rattle_conf_to_calib(&pl->gb, &cal, &diag) != RATTLE_OK) {
        (void)rattle_conf_diag_str(&pl->gb, &diag, err, errlen);
        return false;
    }
    return sim_plant_apply(pl, err, errlen) && check_drive(pl, err, errlen);
}

void sim_plant_print_warn(const sim_plant_t *pl)
{
    if (pl->warn[0] != '\0') {
        fprintf(stderr, "rattle-sim: warning: %s\n", pl->warn);
    }
}

void sim_plant_free(sim_plant_t *pl)
{
    sim_scenario_free(&pl->sc);
}

sim_plant_t *sim_plant_open(const char *scenario_path, const char *out, int *rc)
{
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    if (pl == NULL) {
        fprintf(stderr, "rattle-sim: out of memory for the plant\n");
        *rc = 1;
        return NULL;
    }
    if (!sim_plant_load(scenario_path, pl, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        free(pl);
        *rc = 2;
        return NULL;
    }
    sim_plant_print_warn(pl);
    if (out != NULL && mkdir(out, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "rattle-sim: cannot create %s: %s\n", out, strerror(errno));
        sim_plant_close(pl);
        *rc = 1;
        return NULL;
    }
    *rc = 0;
    return pl;
}

void sim_plant_close(sim_plant_t *pl)
{
    if (pl != NULL) {
        sim_plant_free(pl);
        free(pl);
    }
}
