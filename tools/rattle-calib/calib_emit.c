/* The calibration image: coefficients in double, rounded to the library's formats; its CRC over
 * the serialization of rattle/calib.h; and its C source. */
#include <math.h>
#include <string.h>

#include "calib_tool.h"

static uint64_t uq(double v, int frac)
{
    double x = nearbyint(ldexp(v, frac));
    if (!(x >= 0.0)) {
        return 0u;
    }
    if (x >= 18446744073709551615.0) {
        return UINT64_MAX;
    }
    return (uint64_t)x;
}

static int32_t log2_q24(double v)
{
    return (int32_t)nearbyint(log2(v) * 16777216.0);
}

void calib_build(const calib_job_t *job, rattle_calib_t *out)
{
    memset(out, 0, sizeof(*out));
    out->magic = RATTLE_CALIB_MAGIC;
    out->version = (uint16_t)RATTLE_CALIB_VERSION;
    out->n_pairs = (uint8_t)job->conf->n_pairs;
    out->est = job->est;
    out->oil = job->oil;
    for (unsigned i = 0u; i < job->conf->n_pairs; i++) {
        const rattle_gear_params_t *p = &job->params[i];
        const calib_pair_si_t *s = &job->si[i];
        rattle_gear_coef_t *c = &out->pair[i];
        calib_coef_t k;
        calib_coef(s, &k);
        c->rb_pinion = p->rb_pinion;
        c->rb_wheel = p->rb_wheel;
        c->half_backlash = p->half_backlash;
        c->pinion_ratio = p->pinion_ratio;
        c->rms_ref = p->rms_ref;
        c->impact_model = p->impact_model;
        c->rms_model = p->rms_model;
        c->drag = p->drag;
        c->omega_n = uq(k.omega_n, 32);
        c->omega_d = uq(k.omega_d, 32);
        c->c_g = uq(k.c_g, 32);
        c->g_approx = (uint32_t)uq(k.g_approx, 30);
        c->g_exact = (uint32_t)uq(k.g_exact, 30);
        c->c19 = uq(k.c19, 32);
        c->aw_per_torque = uq(s->rb_wheel / s->inertia_w, 32);
        c->crit_per_torque = uq(s->rb_wheel / (s->rb_pinion * s->inertia_w), 32);
        c->rb_pinion_m = uq(s->rb_pinion, 32);
        c->backlash_q64 = uq(s->half_backlash, 64);
        c->wheel_per_pinion = (uint32_t)uq(s->rb_pinion / s->rb_wheel, 24);
        c->log2_omega_n_g = log2_q24(k.omega_n * k.g);
        c->log2_rms_ref = log2_q24(s->rms_ref);
        c->log2_4b = log2_q24(4.0 * s->half_backlash);
    }
    out->crc = calib_crc(out);
}

/* Serialization: every field in declaration order, little-endian in its declared width,
 * reserved fields and unused pairs left out. */
typedef struct ser {
    uint32_t crc;
} ser_t;

static void ser_bytes(ser_t *s, uint64_t v, unsigned n)
{
    for (unsigned i = 0u; i < n; i++) {
        uint8_t b = (uint8_t)(v >> (8u * i));
        s->crc ^= b;
        for (int k = 0; k < 8; k++) {
            s->crc = (s->crc >> 1) ^ (0xEDB88320u & (0u - (s->crc & 1u)));
        }
    }
}

uint32_t calib_crc(const rattle_calib_t *c)
{
    ser_t s = {0xFFFFFFFFu};
    ser_bytes(&s, c->magic, 4u);
    ser_bytes(&s, c->version, 2u);
    ser_bytes(&s, c->n_pairs, 1u);
    ser_bytes(&s, c->est.sample_rate_hz, 2u);
    ser_bytes(&s, c->est.cylinders, 1u);
    ser_bytes(&s, c->est.strokes, 1u);
    ser_bytes(&s, (uint32_t)c->est.speed_min, 4u);
    ser_bytes(&s, (uint32_t)c->est.speed_max, 4u);
    ser_bytes(&s, (uint32_t)c->est.step_max, 4u);
    ser_bytes(&s, c->est.avg_periods, 1u);
    ser_bytes(&s, c->est.settle_periods, 1u);
    ser_bytes(&s, c->oil.nu40, 4u);
    ser_bytes(&s, c->oil.nu100, 4u);
    unsigned n = c->n_pairs <= RATTLE_CALIB_MAX_PAIRS ? c->n_pairs : RATTLE_CALIB_MAX_PAIRS;
    for (unsigned i = 0u; i < n; i++) {
        const rattle_gear_coef_t *p = &c->pair[i];
        ser_bytes(&s, p->rb_pinion, 4u);
        ser_bytes(&s, p->rb_wheel, 4u);
        ser_bytes(&s, p->half_backlash, 4u);
        ser_bytes(&s, p->pinion_ratio, 4u);
        ser_bytes(&s, p->rms_ref, 4u);
        ser_bytes(&s, p->impact_model, 1u);
        ser_bytes(&s, p->rms_model, 1u);
        const rattle_drag_params_t *d = &p->drag;
        ser_bytes(&s, d->mode, 1u);
        ser_bytes(&s, d->t_const, 4u);
        ser_bytes(&s, d->f0, 4u);
        ser_bytes(&s, d->dm, 4u);
        ser_bytes(&s, d->t1, 4u);
        ser_bytes(&s, d->density, 4u);
        ser_bytes(&s, d->area, 4u);
        ser_bytes(&s, d->depth, 4u);
        ser_bytes(&s, d->diameter, 4u);
        ser_bytes(&s, d->volume, 4u);
        ser_bytes(&s, d->radius, 4u);
        ser_bytes(&s, p->omega_n, 8u);
        ser_bytes(&s, p->omega_d, 8u);
        ser_bytes(&s, p->c_g, 8u);
        ser_bytes(&s, p->g_approx, 4u);
        ser_bytes(&s, p->g_exact, 4u);
        ser_bytes(&s, p->c19, 8u);
        ser_bytes(&s, p->aw_per_torque, 8u);
        ser_bytes(&s, p->crit_per_torque, 8u);
        ser_bytes(&s, p->rb_pinion_m, 8u);
        ser_bytes(&s, p->backlash_q64, 8u);
        ser_bytes(&s, p->wheel_per_pinion, 4u);
        ser_bytes(&s, (uint32_t)p->log2_omega_n_g, 4u);
        ser_bytes(&s, (uint32_t)p->log2_rms_ref, 4u);
        ser_bytes(&s, (uint32_t)p->log2_4b, 4u);
    }
    return s.crc ^ 0xFFFFFFFFu;
}

/* Text inside a C comment: printable ASCII only, and never the sequence that ends the comment. */
static void comment_text(FILE *f, const char *s)
{
    char prev = '\0';
    for (; *s != '\0'; s++) {
        char ch = (*s >= ' ' && *s <= '~') ? *s : '?';
        if (prev == '*' && ch == '/') {
            ch = '|';
        }
        fputc(ch, f);
        prev = ch;
    }
}

int calib_emit_c(FILE *f, const calib_job_t *job, const rattle_calib_t *c, const char *symbol)
{
    const rattle_conf_gearbox_t *g = job->conf;
    fprintf(f, "/* Generated by rattle-calib from ");
    comment_text(f, g->path);
    fprintf(f, " (gearbox \"");
    comment_text(f, g->name);
    fprintf(f, "\").\n * Do not edit: regenerate.\n");
    fprintf(f, " * Coefficients computed in double and rounded to the formats of rattle/gear.h;\n"
               " * CRC-32/ISO-HDLC of the serialization in rattle/calib.h. Verify with\n"
               " * rattle_calib_verify() before use. */\n");
    fprintf(f, "#include \"rattle/calib.h\"\n\n");
    fprintf(f, "extern const rattle_calib_t %s;\n\n", symbol);
    fprintf(f, "const rattle_calib_t %s = {\n", symbol);
    fprintf(f, "    .magic = 0x%08Xu,\n    .version = %uu,\n    .n_pairs = %uu,\n",
            (unsigned)c->magic, (unsigned)c->version, (unsigned)c->n_pairs);
    fprintf(f, "    .reserved = 0u,\n");
    const rattle_est_config_t *e = &c->est;
    fprintf(f,
            "    .est = {.sample_rate_hz = %uu, .cylinders = %uu, .strokes = %uu,\n"
            "            .speed_min = %ld, .speed_max = %ld, .step_max = %ld,\n"
            "            .avg_periods = %uu, .settle_periods = %uu},\n",
            (unsigned)e->sample_rate_hz, (unsigned)e->cylinders, (unsigned)e->strokes,
            (long)e->speed_min, (long)e->speed_max, (long)e->step_max, (unsigned)e->avg_periods,
            (unsigned)e->settle_periods);
    fprintf(f, "    .oil = {.nu40 = %luu, .nu100 = %luu},\n", (unsigned long)c->oil.nu40,
            (unsigned long)c->oil.nu100);
    fprintf(f, "    .pair = {\n");
    for (unsigned i = 0u; i < c->n_pairs; i++) {
        const rattle_gear_coef_t *p = &c->pair[i];
        const rattle_drag_params_t *d = &p->drag;
        fprintf(f, "        /* [pair ");
        comment_text(f, g->pairs[i].name);
        fprintf(f, "] */\n        {\n");
        fprintf(f,
                "            .rb_pinion = %luu, .rb_wheel = %luu, .half_backlash = %luu,\n"
                "            .pinion_ratio = %luu, .rms_ref = %luu,\n"
                "            .impact_model = %uu, .rms_model = %uu, .reserved0 = 0u, "
                ".reserved1 = 0u,\n",
                (unsigned long)p->rb_pinion, (unsigned long)p->rb_wheel,
                (unsigned long)p->half_backlash, (unsigned long)p->pinion_ratio,
                (unsigned long)p->rms_ref, (unsigned)p->impact_model, (unsigned)p->rms_model);
        fprintf(f,
                "            .drag = {.mode = %uu, .t_const = %luu, .f0 = %luu, .dm = %luu, "
                ".t1 = %luu,\n"
                "                     .density = %luu, .area = %luu, .depth = %luu, "
                ".diameter = %luu,\n"
                "                     .volume = %luu, .radius = %luu},\n",
                (unsigned)d->mode, (unsigned long)d->t_const, (unsigned long)d->f0,
                (unsigned long)d->dm, (unsigned long)d->t1, (unsigned long)d->density,
                (unsigned long)d->area, (unsigned long)d->depth, (unsigned long)d->diameter,
                (unsigned long)d->volume, (unsigned long)d->radius);
        fprintf(f,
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
                "            .log2_4b = %ld,\n",
                (unsigned long long)p->omega_n, ldexp((double)p->omega_n, -32),
                (unsigned long long)p->omega_d, ldexp((double)p->omega_d, -32),
                (unsigned long long)p->c_g, ldexp((double)p->c_g, -32), (unsigned long)p->g_approx,
                ldexp((double)p->g_approx, -30), (unsigned long)p->g_exact,
                ldexp((double)p->g_exact, -30), (unsigned long long)p->c19,
                ldexp((double)p->c19, -32), (unsigned long long)p->aw_per_torque,
                (unsigned long long)p->crit_per_torque, (unsigned long long)p->rb_pinion_m,
                (unsigned long long)p->backlash_q64, (unsigned long)p->wheel_per_pinion,
                (long)p->log2_omega_n_g, (long)p->log2_rms_ref, (long)p->log2_4b);
        fprintf(f, "        },\n");
    }
    fprintf(f, "    },\n    .crc = 0x%08Xu,\n};\n", (unsigned)c->crc);
    return ferror(f) ? 1 : 0;
}
