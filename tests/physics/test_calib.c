/* CRC-32 and the calibration image: check value, serialization independent of padding,
 * every single-bit flip of a covered field rejected, header errors; rattle_calib_build (the one
 * coefficient path) builds what coef_init + seal build and rejects every bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "rattle/calib.h"
#include "table1.h"

static void test_crc_check_value(void **state)
{
    (void)state;
    const uint8_t msg[] = "123456789";
    assert_int_equal(rattle_crc32(0u, msg, 9u), 0xCBF43926u);
    /* continuation */
    uint32_t c = rattle_crc32(0u, msg, 4u);
    assert_int_equal(rattle_crc32(c, msg + 4, 5u), 0xCBF43926u);
    assert_int_equal(rattle_crc32(0u, NULL, 0u), 0u);
}

static void est_cfg(rattle_est_config_t *e)
{
    memset(e, 0, sizeof(*e));
    e->sample_rate_hz = 1000u;
    e->cylinders = 6u;
    e->strokes = 4u;
    e->speed_min = 20 << 16;
    e->speed_max = 400 << 16;
    e->step_max = 20 << 16;
    e->avg_periods = 8u;
    e->settle_periods = 4u;
}

static void build(rattle_calib_t *k, unsigned char fill)
{
    memset(k, fill, sizeof(*k)); /* padding and unused pairs hold garbage */
    k->reserved = 0u;
    k->n_pairs = 2u;
    est_cfg(&k->est);
    k->oil.nu40 = 100000u;
    k->oil.nu100 = 14000u;
    rattle_gear_params_t p;
    rattle_diag_t d;
    table1_params(&p);
    assert_int_equal(rattle_gear_coef_init(&p, &k->pair[0], &d), RATTLE_OK);
    p.half_backlash = 80000u;
    p.rms_model = 1u;
    assert_int_equal(rattle_gear_coef_init(&p, &k->pair[1], &d), RATTLE_OK);
    assert_int_equal(rattle_calib_seal(k), RATTLE_OK);
}

static void test_seal_verify_and_padding(void **state)
{
    (void)state;
    rattle_calib_t a;
    rattle_calib_t b;
    build(&a, 0x00);
    build(&b, 0xFF);
    rattle_diag_t d;
    assert_int_equal(rattle_calib_verify(&a, &d), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&b, &d), RATTLE_OK);
    assert_int_equal(a.crc, b.crc); /* padding and unused pairs are not serialized */
    /* the reserved byte is not covered */
    a.reserved = 7u;
    assert_int_equal(rattle_calib_verify(&a, &d), RATTLE_OK);
}

/* Flip every bit of every covered field of pair 1 and of the header: each is rejected */
static void flip_and_expect(rattle_calib_t *k, void *field, size_t size)
{
    unsigned char *f = (unsigned char *)field;
    rattle_diag_t d;
    for (size_t byte = 0; byte < size; byte++) {
        for (unsigned bit = 0; bit < 8u; bit++) {
            f[byte] ^= (unsigned char)(1u << bit);
            rattle_err_t e = rattle_calib_verify(k, &d);
            assert_true(e == RATTLE_ERR_CRC || e == RATTLE_ERR_VERSION || e == RATTLE_ERR_CAPACITY);
            if (e == RATTLE_ERR_CRC) {
                assert_int_equal(d.field, RATTLE_FIELD_CALIBRATION);
            }
            f[byte] ^= (unsigned char)(1u << bit);
        }
    }
    assert_int_equal(rattle_calib_verify(k, &d), RATTLE_OK);
}

static void test_every_flipped_bit_rejected(void **state)
{
    (void)state;
    rattle_calib_t k;
    build(&k, 0x00);
    rattle_gear_coef_t *c = &k.pair[1];
    flip_and_expect(&k, &c->rb_pinion, sizeof(c->rb_pinion));
    flip_and_expect(&k, &c->half_backlash, sizeof(c->half_backlash));
    flip_and_expect(&k, &c->impact_model, sizeof(c->impact_model));
    flip_and_expect(&k, &c->drag.t_const, sizeof(c->drag.t_const));
    flip_and_expect(&k, &c->drag.radius, sizeof(c->drag.radius));
    flip_and_expect(&k, &c->omega_n, sizeof(c->omega_n));
    flip_and_expect(&k, &c->c19, sizeof(c->c19));
    flip_and_expect(&k, &c->backlash_q64, sizeof(c->backlash_q64));
    flip_and_expect(&k, &c->log2_4b, sizeof(c->log2_4b));
    flip_and_expect(&k, &c->log2_omega_n, sizeof(c->log2_omega_n));
    flip_and_expect(&k, &k.est.sample_rate_hz, sizeof(k.est.sample_rate_hz));
    flip_and_expect(&k, &k.est.speed_max, sizeof(k.est.speed_max));
    flip_and_expect(&k, &k.oil.nu100, sizeof(k.oil.nu100));
    flip_and_expect(&k, &k.crc, sizeof(k.crc));
    flip_and_expect(&k, &k.n_pairs, sizeof(k.n_pairs));
    flip_and_expect(&k, &k.magic, sizeof(k.magic));
}

static void test_header_and_content_errors(void **state)
{
    (void)state;
    rattle_calib_t k;
    rattle_diag_t d;
    build(&k, 0x00);
    k.version = (uint16_t)(RATTLE_CALIB_VERSION + 1u);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_VERSION);
    build(&k, 0x00);
    k.n_pairs = 9u;
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_CAPACITY);
    assert_int_equal(d.field, RATTLE_FIELD_PAIR_COUNT);
    assert_int_equal(rattle_calib_seal(&k), RATTLE_ERR_CAPACITY);
    /* a sealed but inconsistent pair (bad model) is still refused, naming the pair */
    build(&k, 0x00);
    k.pair[1].rms_model = 3u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_RMS_MODEL);
    assert_int_equal(d.index, 1);
    /* a sealed image with a bad estimator config */
    build(&k, 0x00);
    k.est.sample_rate_hz = 100u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_SAMPLE_RATE);
    assert_int_equal(rattle_calib_verify(NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_calib_seal(NULL), RATTLE_ERR_NULL);
    /* at an address not a multiple of its alignment: refused before any read (the Cortex-M4
     * faults on it: tests/target/test_calib_target.c) */
    _Static_assert(_Alignof(rattle_calib_t) <= RATTLE_CALIB_ALIGN, "RATTLE_CALIB_ALIGN");
    static uint8_t shifted[sizeof(rattle_calib_t) + 8u] __attribute__((aligned(8)));
    build(&k, 0x00);
    for (size_t off = 0u; off < 8u; off++) {
        memcpy(&shifted[off], &k, sizeof k);
        const rattle_calib_t *p = (const rattle_calib_t *)(const void *)&shifted[off];
        assert_int_equal(rattle_calib_verify(p, &d), (off == 0u) ? RATTLE_OK : RATTLE_ERR_ALIGN);
    }
    assert_int_equal(d.field, RATTLE_FIELD_CALIBRATION);
}

/* every content check of a sealed image names its field and pair */
static void model_drag(rattle_drag_params_t *dp)
{
    dp->mode = 1u;
    dp->f0 = 2000u;
    dp->dm = 40000u;
    dp->density = 870000u;
    dp->area = 3000u;
    dp->depth = 30000u;
    dp->diameter = 100000u;
    dp->volume = 1000000000u;
    dp->radius = 50000u;
}

static void test_content_checks(void **state)
{
    (void)state;
    static const struct {
        size_t off;
        int width;
        uint64_t value;
        rattle_field_t field;
        rattle_err_t why;
    } cases[] = {
        {offsetof(rattle_gear_coef_t, impact_model), 1, 3u, RATTLE_FIELD_IMPACT_MODEL,
         RATTLE_ERR_ABOVE_MAX},
        {offsetof(rattle_gear_coef_t, rms_ref), 4, 0u, RATTLE_FIELD_RMS_REF, RATTLE_ERR_BELOW_MIN},
        {offsetof(rattle_gear_coef_t, rb_pinion), 4, 9999u, RATTLE_FIELD_RB_PINION,
         RATTLE_ERR_BELOW_MIN},
        {offsetof(rattle_gear_coef_t, rb_pinion), 4, 150001u, RATTLE_FIELD_RB_PINION,
         RATTLE_ERR_ABOVE_MAX},
        {offsetof(rattle_gear_coef_t, rb_wheel), 4, 9999u, RATTLE_FIELD_RB_WHEEL,
         RATTLE_ERR_BELOW_MIN},
        {offsetof(rattle_gear_coef_t, rb_wheel), 4, 150001u, RATTLE_FIELD_RB_WHEEL,
         RATTLE_ERR_ABOVE_MAX},
        {offsetof(rattle_gear_coef_t, pinion_ratio), 4, 6552u, RATTLE_FIELD_PINION_RATIO,
         RATTLE_ERR_BELOW_MIN},
        {offsetof(rattle_gear_coef_t, pinion_ratio), 4, 655361u, RATTLE_FIELD_PINION_RATIO,
         RATTLE_ERR_ABOVE_MAX},
        {offsetof(rattle_gear_coef_t, omega_n), 8, 0u, RATTLE_FIELD_CALIBRATION,
         RATTLE_ERR_INCONSISTENT},
        {offsetof(rattle_gear_coef_t, wheel_per_pinion), 4, 0u, RATTLE_FIELD_CALIBRATION,
         RATTLE_ERR_INCONSISTENT},
        {offsetof(rattle_gear_coef_t, drag) + offsetof(rattle_drag_params_t, t_const), 4, 10u,
         RATTLE_FIELD_DRAG_CONST, RATTLE_ERR_BELOW_MIN},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        rattle_calib_t k;
        build(&k, 0x00);
        unsigned char *base = (unsigned char *)&k.pair[1];
        if (cases[i].width == 1) {
            uint8_t v = (uint8_t)cases[i].value;
            memcpy(base + cases[i].off, &v, 1);
        } else if (cases[i].width == 4) {
            uint32_t v = (uint32_t)cases[i].value;
            memcpy(base + cases[i].off, &v, 4);
        } else {
            memcpy(base + cases[i].off, &cases[i].value, 8);
        }
        assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
        rattle_diag_t d;
        assert_int_equal(rattle_calib_verify(&k, &d), cases[i].why);
        assert_int_equal(d.field, cases[i].field);
        assert_int_equal(d.index, 1);
    }
    /* a model-drag pair makes the oil part of the check */
    rattle_calib_t k;
    build(&k, 0x00);
    model_drag(&k.pair[0].drag);
    k.oil.nu40 = 1u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    rattle_diag_t d;
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    k.oil.nu40 = 100000u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_OK);
}

static void test_build(void **state)
{
    (void)state;
    rattle_calib_t want;
    build(&want, 0x00);
    rattle_gear_params_t p[2];
    table1_params(&p[0]);
    table1_params(&p[1]);
    p[1].half_backlash = 80000u;
    p[1].rms_model = 1u;
    rattle_calib_t k;
    rattle_diag_t d;
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, 2u, &k, &d), RATTLE_OK);
    assert_int_equal(d.why, RATTLE_OK);
    assert_int_equal(k.magic, RATTLE_CALIB_MAGIC);
    assert_int_equal(k.n_pairs, 2u);
    assert_int_equal(k.crc, want.crc); /* every covered field as coef_init + seal give it */
    assert_int_equal(rattle_calib_crc(&k), k.crc);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_OK);
    assert_int_equal(k.pair[1].omega_n, want.pair[1].omega_n);
    assert_int_equal(k.pair[1].c19, want.pair[1].c19);

    /* bad arguments: an error, and never an image that verifies */
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, 2u, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, NULL, 2u, &k, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_VERSION);
    assert_int_equal(rattle_calib_build(NULL, &want.oil, p, 2u, &k, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_calib_build(&want.est, NULL, p, 2u, &k, NULL), RATTLE_ERR_NULL);
    const uint8_t counts[2] = {0u, (uint8_t)(RATTLE_CALIB_MAX_PAIRS + 1u)};
    for (unsigned i = 0u; i < 2u; i++) {
        assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, counts[i], &k, &d),
                         RATTLE_ERR_CAPACITY);
        assert_int_equal(d.field, RATTLE_FIELD_PAIR_COUNT);
        assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_VERSION);
    }
    /* a bad pair: its field and index */
    p[1].zeta = 1u;
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, 2u, &k, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_ZETA);
    assert_int_equal(d.index, 1u);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_VERSION);
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, 2u, &k, NULL),
                     RATTLE_ERR_BELOW_MIN);
    table1_params(&p[1]);
    /* the estimator and (for a model-drag pair) the oil are checked as on the target */
    rattle_est_config_t est = want.est;
    est.cylinders = 0u;
    assert_int_not_equal(rattle_calib_build(&est, &want.oil, p, 2u, &k, &d), RATTLE_OK);
    assert_int_equal(d.field, RATTLE_FIELD_CYLINDERS);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_VERSION);
    model_drag(&p[0].drag);
    rattle_oil_params_t oil = want.oil;
    oil.nu40 = 1u;
    assert_int_equal(rattle_calib_build(&want.est, &oil, p, 2u, &k, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_VERSION);
    assert_int_equal(rattle_calib_build(&want.est, &want.oil, p, 2u, &k, &d), RATTLE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),
        cmocka_unit_test(test_seal_verify_and_padding),
        cmocka_unit_test(test_every_flipped_bit_rejected),
        cmocka_unit_test(test_header_and_content_errors),
        cmocka_unit_test(test_content_checks),
        cmocka_unit_test(test_build),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
