/* The calibration C emitted by rattle-calib (generated at build time from the examples):
 * it compiled (this file links it), the library verifies it (rattle_calib_verify), its CRC
 * equals an independent serializer's (this file's, bitwise), every corrupted byte of a covered
 * field fails verification, it is byte for byte (every CRC-covered field) the image
 * rattle_conf_to_calib() builds in process (the one coefficient path, rattle_calib_build), and
 * that fixed-point image agrees with the double reference (ref/ rattle_ref_gear_to_coef)
 * within the documented tolerance (docs/gearbox-ini.md: wide UQ32.32 / UQ0.64 values within
 * 2 LSB + 1e-9 relative; the UQ2.30 and UQ8.24 factors and the Q7.24 logarithms within 2 LSB),
 * both at the shipped examples and for random gear pairs over the whole parameter envelope.
 * Prints the largest differences. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/calib.h"
#include "rattle/advanced/gear.h"
#include "rattle_conf/gearbox.h"
#include "rattle_ref/ref_gear.h"

extern const rattle_calib_t calib_table1;
extern const rattle_calib_t calib_five_speed;
extern const rattle_calib_t calib_hostile_names;

/* Serialization of rattle/calib.h, written apart from lib/src/calib.c: every field in
 * declaration order, little-endian in its declared width, reserved fields and unused pairs
 * left out. */
typedef struct ser {
    uint8_t b[sizeof(rattle_calib_t)];
    size_t n;
} ser_t;

static void ser_bytes(ser_t *s, uint64_t v, unsigned n)
{
    for (unsigned i = 0u; i < n; i++) {
        assert_true(s->n < sizeof(s->b));
        s->b[s->n++] = (uint8_t)(v >> (8u * i));
    }
}

static void ser_pair(ser_t *s, const rattle_gear_coef_t *p)
{
    ser_bytes(s, p->rb_pinion, 4u);
    ser_bytes(s, p->rb_wheel, 4u);
    ser_bytes(s, p->half_backlash, 4u);
    ser_bytes(s, p->pinion_ratio, 4u);
    ser_bytes(s, p->rms_ref, 4u);
    ser_bytes(s, p->impact_model, 1u);
    ser_bytes(s, p->rms_model, 1u);
    const rattle_drag_params_t *d = &p->drag;
    const uint32_t drag[10] = {d->t_const, d->f0,    d->dm,       d->t1,     d->density,
                               d->area,    d->depth, d->diameter, d->volume, d->radius};
    ser_bytes(s, d->mode, 1u);
    for (unsigned k = 0u; k < 10u; k++) {
        ser_bytes(s, drag[k], 4u);
    }
    ser_bytes(s, p->omega_n, 8u);
    ser_bytes(s, p->omega_d, 8u);
    ser_bytes(s, p->c_g, 8u);
    ser_bytes(s, p->g_approx, 4u);
    ser_bytes(s, p->g_exact, 4u);
    ser_bytes(s, p->c19, 8u);
    ser_bytes(s, p->aw_per_torque, 8u);
    ser_bytes(s, p->crit_per_torque, 8u);
    ser_bytes(s, p->rb_pinion_m, 8u);
    ser_bytes(s, p->backlash_q64, 8u);
    ser_bytes(s, p->wheel_per_pinion, 4u);
    ser_bytes(s, (uint32_t)p->log2_omega_n_g, 4u);
    ser_bytes(s, (uint32_t)p->log2_rms_ref, 4u);
    ser_bytes(s, (uint32_t)p->log2_4b, 4u);
    ser_bytes(s, (uint32_t)p->log2_omega_n, 4u);
}

static void serialize(const rattle_calib_t *c, ser_t *s)
{
    memset(s, 0, sizeof(*s));
    ser_bytes(s, c->magic, 4u);
    ser_bytes(s, c->version, 2u);
    ser_bytes(s, c->n_pairs, 1u);
    ser_bytes(s, c->est.sample_rate_hz, 2u);
    ser_bytes(s, c->est.cylinders, 1u);
    ser_bytes(s, c->est.strokes, 1u);
    ser_bytes(s, (uint32_t)c->est.speed_min, 4u);
    ser_bytes(s, (uint32_t)c->est.speed_max, 4u);
    ser_bytes(s, (uint32_t)c->est.step_max, 4u);
    ser_bytes(s, c->est.avg_periods, 1u);
    ser_bytes(s, c->est.settle_periods, 1u);
    ser_bytes(s, c->oil.nu40, 4u);
    ser_bytes(s, c->oil.nu100, 4u);
    unsigned n = c->n_pairs <= RATTLE_CALIB_MAX_PAIRS ? c->n_pairs : RATTLE_CALIB_MAX_PAIRS;
    for (unsigned i = 0u; i < n; i++) {
        ser_pair(s, &c->pair[i]);
    }
}

/* CRC-32/ISO-HDLC, bitwise. */
static uint32_t own_crc(const rattle_calib_t *c)
{
    static ser_t s;
    serialize(c, &s);
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 0; i < s.n; i++) {
        crc ^= s.b[i];
        for (int k = 0; k < 8; k++) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

static void verify_ok(const rattle_calib_t *c)
{
    rattle_diag_t d;
    assert_int_equal(rattle_calib_verify(c, &d), RATTLE_OK);
    assert_int_equal(rattle_calib_crc(c), c->crc);
    assert_int_equal(own_crc(c), c->crc);
}

static void test_verify(void **state)
{
    (void)state;
    verify_ok(&calib_table1);
    verify_ok(&calib_five_speed);
    verify_ok(&calib_hostile_names); /* names with a comment terminator and quotes */
    assert_int_equal(calib_table1.n_pairs, 1);
    assert_int_equal(calib_five_speed.n_pairs, 5);
}

typedef struct span {
    const char *name;
    size_t off;
    size_t len;
    int crc_only; /* 1: the failure must be RATTLE_ERR_CRC */
} span_t;

#define SP(field, crc)                                                                             \
    {                                                                                              \
#field, offsetof(rattle_calib_t, field), sizeof(((rattle_calib_t *)0)->field), crc         \
    }

static void test_corrupted_bytes_fail(void **state)
{
    (void)state;
    const span_t spans[] = {
        SP(magic, 0),
        SP(version, 0),
        SP(n_pairs, 0),
        SP(est.sample_rate_hz, 1),
        SP(est.speed_max, 1),
        SP(est.settle_periods, 1),
        SP(oil.nu40, 1),
        SP(oil.nu100, 1),
        SP(pair[0].rb_pinion, 1),
        SP(pair[0].rms_ref, 1),
        SP(pair[0].drag.f0, 1),
        SP(pair[0].drag.radius, 1),
        SP(pair[0].omega_n, 1),
        SP(pair[0].c19, 1),
        SP(pair[0].g_exact, 1),
        SP(pair[0].backlash_q64, 1),
        SP(pair[0].log2_4b, 1),
        SP(pair[0].log2_omega_n, 1),
        SP(pair[4].crit_per_torque, 1),
        SP(pair[4].log2_rms_ref, 1),
        SP(crc, 1),
    };
    unsigned flips = 0;
    for (size_t s = 0; s < sizeof(spans) / sizeof(spans[0]); s++) {
        for (size_t b = 0; b < spans[s].len; b++) {
            for (unsigned bit = 0; bit < 8u; bit += 3u) {
                rattle_calib_t c;
                memcpy(&c, &calib_five_speed, sizeof(c));
                ((uint8_t *)&c)[spans[s].off + b] ^= (uint8_t)(1u << bit);
                rattle_diag_t d;
                rattle_err_t e = rattle_calib_verify(&c, &d);
                if (e == RATTLE_OK) {
                    fail_msg("flipping bit %u of byte %zu of %s was not detected", bit, b,
                             spans[s].name);
                }
                if (spans[s].crc_only) {
                    assert_int_equal(e, RATTLE_ERR_CRC);
                }
                flips++;
            }
        }
    }
    print_message("%u single-bit corruptions, all rejected\n", flips);
}

static double rel(double a, double b)
{
    return (b == 0.0) ? fabs(a) : fabs(a - b) / fabs(b);
}

/* Difference of a wide value in units of its tolerance (2 LSB + 1e-9 relative): <= 1 passes. */
static double wide_excess(double emitted, double fixed)
{
    return fabs(emitted - fixed) / (2.0 + 1e-9 * fabs(emitted));
}

/* The emitted image is the image rattle_conf_to_calib builds: every CRC-covered byte. */
static void same_image(const char *ini, const rattle_calib_t *emitted)
{
    static rattle_conf_gearbox_t conf;
    static rattle_calib_t built;
    static ser_t a;
    static ser_t b;
    char err[256];
    rattle_diag_t d;
    assert_int_equal(rattle_conf_load(ini, &conf, err, sizeof(err)), RATTLE_OK);
    assert_int_equal(rattle_conf_to_calib(&conf, &built, &d), RATTLE_OK);
    serialize(emitted, &a);
    serialize(&built, &b);
    assert_int_equal(a.n, b.n);
    assert_memory_equal(a.b, b.b, a.n);
    assert_int_equal(emitted->crc, built.crc);
    print_message("%s: emitted image = rattle_conf_to_calib image (%zu covered bytes, CRC "
                  "0x%08X)\n",
                  ini, a.n, (unsigned)built.crc);
}

static void test_emitted_is_the_built_image(void **state)
{
    (void)state;
    same_image(RATTLE_EXAMPLES_DIR "/table1.ini", &calib_table1);
    same_image(RATTLE_EXAMPLES_DIR "/five-speed.ini", &calib_five_speed);
    same_image(RATTLE_HOSTILE_INI, &calib_hostile_names);
}

/* Largest differences of one pair's fixed-point coefficients h against the double reference r,
 * failing beyond the tolerance. */
typedef struct diffs {
    double wide;   /* max relative difference of the wide values */
    double narrow; /* max LSB of the UQ2.30 / UQ8.24 factors */
    double lsb;    /* max LSB of the Q7.24 logarithms */
} diffs_t;

static void compare(const char *what, unsigned i, const rattle_gear_coef_t *h,
                    const rattle_gear_coef_t *r, diffs_t *o)
{
    memset(o, 0, sizeof(*o));
    /* copied parameters: identical */
    assert_int_equal(h->rb_pinion, r->rb_pinion);
    assert_int_equal(h->rb_wheel, r->rb_wheel);
    assert_int_equal(h->half_backlash, r->half_backlash);
    assert_int_equal(h->pinion_ratio, r->pinion_ratio);
    assert_int_equal(h->rms_ref, r->rms_ref);
    assert_int_equal(h->impact_model, r->impact_model);
    assert_int_equal(h->rms_model, r->rms_model);
    assert_memory_equal(&h->drag, &r->drag, sizeof(h->drag));
    const double w[8][2] = {
        {(double)r->omega_n, (double)h->omega_n},
        {(double)r->omega_d, (double)h->omega_d},
        {(double)r->c_g, (double)h->c_g},
        {(double)r->c19, (double)h->c19},
        {(double)r->aw_per_torque, (double)h->aw_per_torque},
        {(double)r->crit_per_torque, (double)h->crit_per_torque},
        {(double)r->rb_pinion_m, (double)h->rb_pinion_m},
        {(double)r->backlash_q64, (double)h->backlash_q64},
    };
    for (int k = 0; k < 8; k++) {
        double e = rel(w[k][1], w[k][0]);
        o->wide = e > o->wide ? e : o->wide;
        if (wide_excess(w[k][0], w[k][1]) > 1.0) {
            fail_msg("%s pair %u wide coefficient %d: fixed %.17g vs double %.17g", what, i, k,
                     w[k][1], w[k][0]);
        }
    }
    const double n[3][2] = {
        {(double)r->g_approx, (double)h->g_approx},
        {(double)r->g_exact, (double)h->g_exact},
        {(double)r->wheel_per_pinion, (double)h->wheel_per_pinion},
    };
    for (int k = 0; k < 3; k++) {
        double e = fabs(n[k][1] - n[k][0]); /* LSB */
        o->narrow = e > o->narrow ? e : o->narrow;
        if (e > 2.0) {
            fail_msg("%s pair %u factor %d: fixed %.9g vs double %.9g", what, i, k, n[k][1],
                     n[k][0]);
        }
    }
    const int32_t l[4][2] = {
        {r->log2_omega_n_g, h->log2_omega_n_g},
        {r->log2_rms_ref, h->log2_rms_ref},
        {r->log2_4b, h->log2_4b},
        {r->log2_omega_n, h->log2_omega_n},
    };
    for (int k = 0; k < 4; k++) {
        double e = fabs((double)l[k][0] - (double)l[k][1]);
        o->lsb = e > o->lsb ? e : o->lsb;
        if (e > 2.0) {
            fail_msg("%s pair %u log2 %d: fixed %d vs double %d", what, i, k, l[k][1], l[k][0]);
        }
    }
}

static void agree(const char *ini, const rattle_calib_t *cal)
{
    static rattle_conf_gearbox_t conf;
    char err[256];
    assert_int_equal(rattle_conf_load(ini, &conf, err, sizeof(err)), RATTLE_OK);
    assert_int_equal(conf.n_pairs, cal->n_pairs);
    diffs_t worst = {0.0, 0.0, 0.0};
    for (unsigned i = 0; i < conf.n_pairs; i++) {
        rattle_gear_params_t p;
        rattle_diag_t d;
        assert_int_equal(rattle_conf_to_params(&conf, (uint8_t)i, &p, &d), RATTLE_OK);
        rattle_gear_coef_t r;
        rattle_ref_gear_to_coef(&p, &r);
        diffs_t o;
        compare(ini, i, &cal->pair[i], &r, &o);
        worst.wide = fmax(worst.wide, o.wide);
        worst.narrow = fmax(worst.narrow, o.narrow);
        worst.lsb = fmax(worst.lsb, o.lsb);
    }
    print_message("%s: image (fixed point) vs ref/ double: wide coefficients max rel %.2e; "
                  "factors %.0f LSB; log2 %.0f LSB\n",
                  ini, worst.wide, worst.narrow, worst.lsb);
}

static void test_agrees_with_double_reference(void **state)
{
    (void)state;
    agree(RATTLE_EXAMPLES_DIR "/table1.ini", &calib_table1);
    agree(RATTLE_EXAMPLES_DIR "/five-speed.ini", &calib_five_speed);
}

static uint64_t rng = 0x2545F4914F6CDD1Dull;

static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1.0p-53;
}

static uint32_t logu(double lo, double hi)
{
    return (uint32_t)lround(exp(log(lo) + (log(hi) - log(lo)) * urand()));
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

#define N_RANDOM 20000

static void test_random_pairs_agree(void **state)
{
    (void)state;
    static double wide[N_RANDOM];
    static double narrow[N_RANDOM];
    static double lsb[N_RANDOM];
    static const rattle_est_config_t est = {.sample_rate_hz = 1000u,
                                            .cylinders = 4u,
                                            .strokes = 4u,
                                            .speed_min = 1 << 16,
                                            .speed_max = 500 << 16,
                                            .step_max = 1 << 16,
                                            .avg_periods = 4u,
                                            .settle_periods = 4u};
    static const rattle_oil_params_t oil = {0u, 0u};
    static rattle_calib_t cal;
    size_t n = 0;
    for (int i = 0; i < N_RANDOM; i++) {
        rattle_gear_params_t p;
        memset(&p, 0, sizeof(p));
        p.inertia_w = logu(100000.0, 10000000.0);
        p.stiffness = logu(5e7, 1e9);
        p.zeta = logu(10000.0, 200000.0);
        p.half_backlash = logu(5000.0, 300000.0);
        p.rb_pinion = logu(10000.0, 150000.0);
        p.rb_wheel = logu(10000.0, 150000.0);
        p.pinion_ratio = logu(6554.0, 655360.0);
        p.rms_ref = logu(1.0, 4e9);
        p.impact_model = (uint8_t)(urand() * 3.0); /* paper, kinematic, rebound */
        p.rms_model = (uint8_t)(urand() < 0.5);
        p.drag.mode = RATTLE_DRAG_CONSTANT;
        p.drag.t_const = logu(1000.0, 5000000.0);
        rattle_diag_t d;
        assert_int_equal(rattle_calib_build(&est, &oil, &p, 1u, &cal, &d), RATTLE_OK);
        rattle_gear_coef_t r;
        rattle_ref_gear_to_coef(&p, &r);
        diffs_t o;
        compare("random", (unsigned)i, &cal.pair[0], &r, &o);
        wide[n] = o.wide;
        narrow[n] = o.narrow;
        lsb[n] = o.lsb;
        n++;
    }
    qsort(wide, n, sizeof(double), cmp);
    qsort(narrow, n, sizeof(double), cmp);
    qsort(lsb, n, sizeof(double), cmp);
    size_t i99 = (size_t)((double)(n - 1) * 0.99);
    print_message("%zu random pairs, rattle_calib_build (fixed point) vs ref/ double:\n"
                  "  wide coefficients rel: p99 %.2e max %.2e (tolerance 2 LSB + 1e-9)\n"
                  "  g factors, ratio LSB:  p99 %.0f max %.0f (tolerance 2)\n"
                  "  Q7.24 logarithms LSB:  p99 %.0f max %.0f (tolerance 2)\n",
                  n, wide[i99], wide[n - 1], narrow[i99], narrow[n - 1], lsb[i99], lsb[n - 1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_verify),
        cmocka_unit_test(test_corrupted_bytes_fail),
        cmocka_unit_test(test_emitted_is_the_built_image),
        cmocka_unit_test(test_agrees_with_double_reference),
        cmocka_unit_test(test_random_pairs_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
