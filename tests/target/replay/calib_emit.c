/* Build and emit a calibration image (see calib_emit.h). Host only. */
#include "calib_emit.h"

#include <inttypes.h>
#include <string.h>

#include "rattle_conf/gearbox.h"

int calib_from_ini(const char *ini_path, rattle_calib_t *calib)
{
    static rattle_conf_gearbox_t conf; /* large; one per process */
    char err[256];
    rattle_diag_t d = {RATTLE_FIELD_NONE, RATTLE_OK, 0u};
    memset(calib, 0, sizeof *calib);
    if (rattle_conf_load(ini_path, &conf, err, sizeof err) != RATTLE_OK) {
        fprintf(stderr, "calib: %s\n", err);
        return -1;
    }
    /* the one coefficient path (rattlemon and rattle-calib build their image with it too) */
    if (rattle_conf_to_calib(&conf, calib, &d) != RATTLE_OK) {
        fprintf(stderr, "calib: %s\n", rattle_conf_diag_str(&conf, &d, err, sizeof err));
        return -1;
    }
    return 0;
}

#define U(x) ((uint64_t)(x))

static void emit_drag(FILE *f, const rattle_drag_params_t *d)
{
    fprintf(f,
            "{.mode = %" PRIu64 "u, .t_const = %" PRIu64 "u, .f0 = %" PRIu64 "u, .dm = %" PRIu64
            "u, .t1 = %" PRIu64 "u, .density = %" PRIu64 "u, .area = %" PRIu64
            "u, .depth = %" PRIu64 "u, .diameter = %" PRIu64 "u, .volume = %" PRIu64
            "u, .radius = %" PRIu64 "u}",
            U(d->mode), U(d->t_const), U(d->f0), U(d->dm), U(d->t1), U(d->density), U(d->area),
            U(d->depth), U(d->diameter), U(d->volume), U(d->radius));
}

static void emit_coef(FILE *f, const rattle_gear_coef_t *c)
{
    fprintf(f,
            "        {.rb_pinion = %" PRIu64 "u, .rb_wheel = %" PRIu64
            "u, .half_backlash = %" PRIu64 "u, .pinion_ratio = %" PRIu64 "u, .rms_ref = %" PRIu64
            "u,\n"
            "         .impact_model = %" PRIu64 "u, .rms_model = %" PRIu64
            "u, .reserved0 = %" PRIu64 "u, .reserved1 = %" PRIu64 "u,\n         .drag = ",
            U(c->rb_pinion), U(c->rb_wheel), U(c->half_backlash), U(c->pinion_ratio), U(c->rms_ref),
            U(c->impact_model), U(c->rms_model), U(c->reserved0), U(c->reserved1));
    emit_drag(f, &c->drag);
    fprintf(f,
            ",\n         .omega_n = %" PRIu64 "u, .omega_d = %" PRIu64 "u, .c_g = %" PRIu64
            "u, .g_approx = %" PRIu64 "u, .g_exact = %" PRIu64 "u,\n"
            "         .c19 = %" PRIu64 "u, .aw_per_torque = %" PRIu64
            "u, .crit_per_torque = %" PRIu64 "u, .rb_pinion_m = %" PRIu64 "u,\n"
            "         .backlash_q64 = %" PRIu64 "u, .wheel_per_pinion = %" PRIu64 "u,\n"
            "         .log2_omega_n_g = %" PRId32 ", .log2_rms_ref = %" PRId32
            ", .log2_4b = %" PRId32 "},\n",
            U(c->omega_n), U(c->omega_d), U(c->c_g), U(c->g_approx), U(c->g_exact), U(c->c19),
            U(c->aw_per_torque), U(c->crit_per_torque), U(c->rb_pinion_m), U(c->backlash_q64),
            U(c->wheel_per_pinion), c->log2_omega_n_g, c->log2_rms_ref, c->log2_4b);
}

void calib_emit_c(FILE *f, const rattle_calib_t *c, const char *name)
{
    const rattle_est_config_t *e = &c->est;
    fprintf(
        f,
        "/* Calibration image: in its own flash section, so that it can be located at a fixed\n"
        " * address and flashed apart from the code; rattle_calib_verify() checks it at boot. */\n"
        "__attribute__((section(\".rattle_calib\"), used))\n"
        "const rattle_calib_t %s = {\n"
        "    .magic = 0x%08" PRIx32 "u, .version = %uu, .n_pairs = %uu, .reserved = %uu,\n"
        "    .est = {.sample_rate_hz = %uu, .cylinders = %uu, .strokes = %uu,\n"
        "            .speed_min = %" PRId32 ", .speed_max = %" PRId32 ", .step_max = %" PRId32
        ",\n            .avg_periods = %uu, .settle_periods = %uu},\n"
        "    .oil = {.nu40 = %" PRIu32 "u, .nu100 = %" PRIu32 "u},\n"
        "    .pair = {\n",
        name, c->magic, (unsigned)c->version, (unsigned)c->n_pairs, (unsigned)c->reserved,
        (unsigned)e->sample_rate_hz, (unsigned)e->cylinders, (unsigned)e->strokes, e->speed_min,
        e->speed_max, e->step_max, (unsigned)e->avg_periods, (unsigned)e->settle_periods,
        c->oil.nu40, c->oil.nu100);
    for (unsigned p = 0; p < c->n_pairs; p++) {
        emit_coef(f, &c->pair[p]);
    }
    fprintf(f, "    },\n    .crc = 0x%08" PRIx32 "u,\n};\n", c->crc);
}
