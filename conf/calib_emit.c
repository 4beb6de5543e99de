/* The calibration image as C source (see rattle_conf/gearbox.h): every field of the sealed
 * rattle_calib_t in declaration order, for rattle-calib --emit-c and the target tests' replay
 * generator (one emitter). */
#include <math.h>
#include <stdio.h>

#include "rattle_conf/gearbox.h"

/* Text inside a C comment: printable ASCII only, and never the sequence that ends the comment. */
static void comment_text(FILE *f, const char *s)
{
    char prev = '\0';
    for (; *s != '\0'; s++) {
        char ch = '?';
        if (*s >= ' ' && *s <= '~') {
            ch = *s;
        }
        if (prev == '*' && ch == '/') {
            ch = '|';
        }
        (void)fputc(ch, f);
        prev = ch;
    }
}

int rattle_conf_emit_calib(FILE *f, const rattle_conf_gearbox_t *conf, const rattle_calib_t *c,
                           const char *symbol)
{
    /* each write's result is the stream's error flag, tested once at the end */
    const rattle_conf_gearbox_t *g = conf;
    (void)fprintf(f, "/* The calibration image of gearbox \"");
    comment_text(f, g->name);
    (void)fprintf(f, "\" (");
    comment_text(f, g->path);
    (void)fprintf(
        f, "), sealed by rattle_calib_build() (fixed point, the path of rattlemon and the ECU).\n"
           " * In its own section .rattle_calib, which the linker script places in the CALIB\n"
           " * flash region (docs/porting.md 2); define RATTLE_CALIB_SECTION to place it\n"
           " * otherwise. Verify with rattle_calib_verify() before use. */\n"
           "#ifndef RATTLE_CALIB_SECTION\n"
           "#if defined(__GNUC__)\n"
           "#define RATTLE_CALIB_SECTION __attribute__((section(\".rattle_calib\"), used))\n"
           "#else\n"
           "#define RATTLE_CALIB_SECTION\n"
           "#endif\n"
           "#endif\n");
    (void)fprintf(f, "extern const rattle_calib_t %s;\n\n", symbol);
    (void)fprintf(f, "RATTLE_CALIB_SECTION const rattle_calib_t %s = {\n", symbol);
    (void)fprintf(f, "    .magic = 0x%08Xu,\n    .version = %uu,\n    .n_pairs = %uu,\n",
                  (unsigned)c->magic, (unsigned)c->version, (unsigned)c->n_pairs);
    (void)fprintf(f, "    .reserved = 0u,\n");
    const rattle_est_config_t *e = &c->est;
    (void)fprintf(f,
                  "    .est = {.sample_rate_hz = %uu, .cylinders = %uu, .strokes = %uu,\n"
                  "            .speed_min = %ld, .speed_max = %ld, .step_max = %ld,\n"
                  "            .avg_periods = %uu, .settle_periods = %uu},\n",
                  (unsigned)e->sample_rate_hz, (unsigned)e->cylinders, (unsigned)e->strokes,
                  (long)e->speed_min, (long)e->speed_max, (long)e->step_max,
                  (unsigned)e->avg_periods, (unsigned)e->settle_periods);
    (void)fprintf(f, "    .oil = {.nu40 = %luu, .nu100 = %luu},\n", (unsigned long)c->oil.nu40,
                  (unsigned long)c->oil.nu100);
    (void)fprintf(f, "    .pair = {\n");
    for (unsigned i = 0u; i < c->n_pairs; i++) {
        const rattle_gear_coef_t *p = &c->pair[i];
        const rattle_drag_params_t *d = &p->drag;
        (void)fprintf(f, "        /* [pair ");
        comment_text(f, g->pairs[i].name);
        (void)fprintf(f, "] */\n        {\n");
        (void)fprintf(f,
                      "            .rb_pinion = %luu, .rb_wheel = %luu, .half_backlash = %luu,\n"
                      "            .pinion_ratio = %luu, .rms_ref = %luu,\n"
                      "            .impact_model = %uu, .rms_model = %uu, .reserved0 = 0u, "
                      ".reserved1 = 0u,\n",
                      (unsigned long)p->rb_pinion, (unsigned long)p->rb_wheel,
                      (unsigned long)p->half_backlash, (unsigned long)p->pinion_ratio,
                      (unsigned long)p->rms_ref, (unsigned)p->impact_model, (unsigned)p->rms_model);
        (void)fprintf(f,
                      "            .drag = {.mode = %uu, .t_const = %luu, .f0 = %luu, .dm = %luu, "
                      ".t1 = %luu,\n"
                      "                     .density = %luu, .area = %luu, .depth = %luu, "
                      ".diameter = %luu,\n"
                      "                     .volume = %luu, .radius = %luu},\n",
                      (unsigned)d->mode, (unsigned long)d->t_const, (unsigned long)d->f0,
                      (unsigned long)d->dm, (unsigned long)d->t1, (unsigned long)d->density,
                      (unsigned long)d->area, (unsigned long)d->depth, (unsigned long)d->diameter,
                      (unsigned long)d->volume, (unsigned long)d->radius);
        (void)fprintf(f,
                      "            .omega_n = 0x%016llXull, /* %.9g rad/s */\n"
                      "            .omega_d = 0x%016llXull, /* %.9g rad/s */\n"
                      "            .c_g = 0x%016llXull, /* %.9g N s/m */\n"
                      "            .g_approx = 0x%08lXu, /* %.9g */\n"
                      "            .g_exact = 0x%08lXu, /* %.9g */\n"
                      "            .c19 = 0x%016llXull, /* %.9g 1/s */\n"
                      "            .aw_per_torque = 0x%016llXull,\n"
                      "            .crit_per_torque = 0x%016llXull,\n"
                      "            .rb_pinion_m = 0x%016llXull,\n"
                      "            .backlash_q64 = 0x%016llXull,\n"
                      "            .wheel_per_pinion = 0x%08lXu,\n"
                      "            .log2_omega_n_g = %ld,\n"
                      "            .log2_rms_ref = %ld,\n"
                      "            .log2_4b = %ld,\n"
                      "            .log2_omega_n = %ld,\n",
                      (unsigned long long)p->omega_n, ldexp((double)p->omega_n, -32),
                      (unsigned long long)p->omega_d, ldexp((double)p->omega_d, -32),
                      (unsigned long long)p->c_g, ldexp((double)p->c_g, -32),
                      (unsigned long)p->g_approx, ldexp((double)p->g_approx, -30),
                      (unsigned long)p->g_exact, ldexp((double)p->g_exact, -30),
                      (unsigned long long)p->c19, ldexp((double)p->c19, -32),
                      (unsigned long long)p->aw_per_torque, (unsigned long long)p->crit_per_torque,
                      (unsigned long long)p->rb_pinion_m, (unsigned long long)p->backlash_q64,
                      (unsigned long)p->wheel_per_pinion, (long)p->log2_omega_n_g,
                      (long)p->log2_rms_ref, (long)p->log2_4b, (long)p->log2_omega_n);
        (void)fprintf(f, "        },\n");
    }
    (void)fprintf(f, "    },\n    .crc = 0x%08Xu,\n};\n", (unsigned)c->crc);
    return (ferror(f) != 0) ? -1 : 0;
}
