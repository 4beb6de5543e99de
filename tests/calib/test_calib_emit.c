/* The calibration C emitted by rattle-calib (generated at build time from the examples):
 * it compiled (this file links it), the library verifies it (rattle_calib_verify), the
 * library's CRC equals the tool's independent serializer, every corrupted byte of a covered
 * field fails verification, and each pair's coefficients agree with the fixed-point init
 * (rattle_gear_coef_init) of the same INI parameters within the documented tolerance
 * (docs/gearbox-ini.md: wide UQ32.32 / UQ0.64 values within 2 LSB + 1e-9 relative; the UQ2.30
 * and UQ8.24 factors and the Q7.24 logarithms within 2 LSB), both at the shipped examples and for
 * random gear pairs over the whole parameter envelope (the tool's calib_build() against
 * rattle_gear_coef_init()). Prints the largest differences. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "calib_tool.h"
#include "rattle/calib.h"
#include "rattle/gear.h"
#include "rattle_conf/gearbox.h"

extern const rattle_calib_t calib_table1;
extern const rattle_calib_t calib_five_speed;
extern const rattle_calib_t calib_hostile_names;

static void verify_ok(const rattle_calib_t *c)
{
    rattle_diag_t d;
    assert_int_equal(rattle_calib_verify(c, &d), RATTLE_OK);
    assert_int_equal(rattle_calib_crc(c), c->crc);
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

static void agree(const char *ini, const rattle_calib_t *cal)
{
    static rattle_conf_gearbox_t conf;
    char err[256];
    assert_int_equal(rattle_conf_load(ini, &conf, err, sizeof(err)), RATTLE_OK);
    assert_int_equal(conf.n_pairs, cal->n_pairs);
    double wide = 0.0;
    double narrow = 0.0;
    double lsb = 0.0;
    for (unsigned i = 0; i < conf.n_pairs; i++) {
        rattle_gear_params_t p;
        rattle_diag_t d;
        assert_int_equal(rattle_conf_to_params(&conf, (uint8_t)i, &p, &d), RATTLE_OK);
        rattle_gear_coef_t fx;
        assert_int_equal(rattle_gear_coef_init(&p, &fx, &d), RATTLE_OK);
        const rattle_gear_coef_t *h = &cal->pair[i];
        /* copied parameters: identical */
        assert_int_equal(h->rb_pinion, fx.rb_pinion);
        assert_int_equal(h->rb_wheel, fx.rb_wheel);
        assert_int_equal(h->half_backlash, fx.half_backlash);
        assert_int_equal(h->pinion_ratio, fx.pinion_ratio);
        assert_int_equal(h->rms_ref, fx.rms_ref);
        assert_int_equal(h->impact_model, fx.impact_model);
        assert_int_equal(h->rms_model, fx.rms_model);
        assert_memory_equal(&h->drag, &fx.drag, sizeof(h->drag));
        const double w[8][2] = {
            {(double)h->omega_n, (double)fx.omega_n},
            {(double)h->omega_d, (double)fx.omega_d},
            {(double)h->c_g, (double)fx.c_g},
            {(double)h->c19, (double)fx.c19},
            {(double)h->aw_per_torque, (double)fx.aw_per_torque},
            {(double)h->crit_per_torque, (double)fx.crit_per_torque},
            {(double)h->rb_pinion_m, (double)fx.rb_pinion_m},
            {(double)h->backlash_q64, (double)fx.backlash_q64},
        };
        for (int k = 0; k < 8; k++) {
            double r = rel(w[k][1], w[k][0]);
            wide = r > wide ? r : wide;
            if (wide_excess(w[k][0], w[k][1]) > 1.0) {
                fail_msg("%s pair %u wide coefficient %d: fixed %.9g vs double %.9g", ini, i, k,
                         w[k][1], w[k][0]);
            }
        }
        const double n[3][2] = {
            {(double)h->g_approx, (double)fx.g_approx},
            {(double)h->g_exact, (double)fx.g_exact},
            {(double)h->wheel_per_pinion, (double)fx.wheel_per_pinion},
        };
        for (int k = 0; k < 3; k++) {
            double r = fabs(n[k][1] - n[k][0]); /* LSB */
            narrow = r > narrow ? r : narrow;
            if (r > 2.0) {
                fail_msg("%s pair %u factor %d: fixed %.9g vs double %.9g", ini, i, k, n[k][1],
                         n[k][0]);
            }
        }
        const int32_t l[3][2] = {
            {h->log2_omega_n_g, fx.log2_omega_n_g},
            {h->log2_rms_ref, fx.log2_rms_ref},
            {h->log2_4b, fx.log2_4b},
        };
        for (int k = 0; k < 3; k++) {
            double dl = fabs((double)l[k][0] - (double)l[k][1]);
            lsb = dl > lsb ? dl : lsb;
            if (dl > 2.0) {
                fail_msg("%s pair %u log2 %d: fixed %d vs double %d", ini, i, k, l[k][1], l[k][0]);
            }
        }
    }
    print_message("%s: emitted vs fixed-point init: wide coefficients max rel %.2e; "
                  "factors %.0f LSB; log2 %.0f LSB\n",
                  ini, wide, narrow, lsb);
}

static void test_agrees_with_fixed_point_init(void **state)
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
    static rattle_conf_gearbox_t conf;
    static calib_job_t job;
    static rattle_calib_t cal;
    memset(&conf, 0, sizeof(conf));
    conf.n_pairs = 1;
    job.conf = &conf;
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
        p.impact_model = (uint8_t)(urand() < 0.5);
        p.rms_model = (uint8_t)(urand() < 0.5);
        p.drag.mode = RATTLE_DRAG_CONSTANT;
        p.drag.t_const = logu(1000.0, 5000000.0);
        rattle_gear_coef_t fx;
        rattle_diag_t d;
        assert_int_equal(rattle_gear_coef_init(&p, &fx, &d), RATTLE_OK);
        job.params[0] = p;
        calib_pair_from_params(&p, &job.si[0]);
        calib_build(&job, &cal);
        const rattle_gear_coef_t *h = &cal.pair[0];
        const double w[8][2] = {
            {(double)h->omega_n, (double)fx.omega_n},
            {(double)h->omega_d, (double)fx.omega_d},
            {(double)h->c_g, (double)fx.c_g},
            {(double)h->c19, (double)fx.c19},
            {(double)h->aw_per_torque, (double)fx.aw_per_torque},
            {(double)h->crit_per_torque, (double)fx.crit_per_torque},
            {(double)h->rb_pinion_m, (double)fx.rb_pinion_m},
            {(double)h->backlash_q64, (double)fx.backlash_q64},
        };
        double mw = 0.0;
        for (int k = 0; k < 8; k++) {
            double r = rel(w[k][1], w[k][0]);
            mw = r > mw ? r : mw;
            if (wide_excess(w[k][0], w[k][1]) > 1.0) {
                fail_msg("random pair %d wide coefficient %d: fixed %.17g vs double %.17g", i, k,
                         w[k][1], w[k][0]);
            }
        }
        const double f[3][2] = {
            {(double)h->g_approx, (double)fx.g_approx},
            {(double)h->g_exact, (double)fx.g_exact},
            {(double)h->wheel_per_pinion, (double)fx.wheel_per_pinion},
        };
        double mf = 0.0;
        for (int k = 0; k < 3; k++) {
            double r = fabs(f[k][1] - f[k][0]); /* LSB */
            mf = r > mf ? r : mf;
        }
        double ml = fabs((double)h->log2_omega_n_g - (double)fx.log2_omega_n_g);
        double l2 = fabs((double)h->log2_rms_ref - (double)fx.log2_rms_ref);
        double l3 = fabs((double)h->log2_4b - (double)fx.log2_4b);
        ml = l2 > ml ? l2 : ml;
        ml = l3 > ml ? l3 : ml;
        wide[n] = mw;
        narrow[n] = mf;
        lsb[n] = ml;
        n++;
        assert_int_equal(h->rb_pinion, fx.rb_pinion);
        assert_memory_equal(&h->drag, &fx.drag, sizeof(h->drag));
    }
    qsort(wide, n, sizeof(double), cmp);
    qsort(narrow, n, sizeof(double), cmp);
    qsort(lsb, n, sizeof(double), cmp);
    size_t i99 = (size_t)((double)(n - 1) * 0.99);
    print_message("%zu random pairs, emitted (double) vs fixed-point init:\n"
                  "  wide coefficients rel: p99 %.2e max %.2e (tolerance 2 LSB + 1e-9)\n"
                  "  g factors, ratio LSB:  p99 %.0f max %.0f (tolerance 2)\n"
                  "  Q7.24 logarithms LSB:  p99 %.0f max %.0f (tolerance 2)\n",
                  n, wide[i99], wide[n - 1], narrow[i99], narrow[n - 1], lsb[i99], lsb[n - 1]);
    assert_true(narrow[n - 1] <= 2.0);
    assert_true(lsb[n - 1] <= 2.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_verify),
        cmocka_unit_test(test_corrupted_bytes_fail),
        cmocka_unit_test(test_agrees_with_fixed_point_init),
        cmocka_unit_test(test_random_pairs_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
