/* Unit tests of rattle/advanced/drag.h: each field's range check, the runtime envelope, the limits
 * (w = 0, no immersion), constant mode, saturation and the cache. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rattle/advanced/drag.h"
#include "rattle_ref/ref_drag.h"

#include "drag_fixture.h"

typedef struct field_case {
    size_t offset;
    rattle_field_t field;
    uint32_t below; /* a value below the minimum, or UINT32_MAX if the minimum is 0 */
    uint32_t above;
} field_case_t;

#define FC(member, f, lo, hi)                                                                      \
    {                                                                                              \
        offsetof(rattle_drag_params_t, member), f, lo, hi                                          \
    }

static void test_drag_check_each_field(void **state)
{
    (void)state;
    static const field_case_t cases[] = {
        FC(f0, RATTLE_FIELD_BEARING_F0, 499u, 20001u),
        FC(dm, RATTLE_FIELD_BEARING_DM, 4999u, 200001u),
        FC(t1, RATTLE_FIELD_BEARING_T1, UINT32_MAX, 1000001u),
        FC(density, RATTLE_FIELD_CHURN_DENSITY, 599999u, 1200001u),
        FC(area, RATTLE_FIELD_CHURN_AREA, 9u, 200001u),
        FC(depth, RATTLE_FIELD_CHURN_DEPTH, UINT32_MAX, 300001u),
        FC(diameter, RATTLE_FIELD_CHURN_DIAMETER, 9999u, 400001u),
        FC(volume, RATTLE_FIELD_CHURN_VOLUME, 9999u, 2000000001u),
        FC(radius, RATTLE_FIELD_CHURN_RADIUS, 4999u, 200001u),
    };
    rattle_diag_t d;
    rattle_drag_params_t ok = table1_drag();
    assert_int_equal(rattle_drag_check(&ok, &d), RATTLE_OK);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        rattle_drag_params_t p = table1_drag();
        uint32_t *v = (uint32_t *)(void *)((char *)&p + cases[i].offset);
        if (cases[i].below != UINT32_MAX) {
            *v = cases[i].below;
            assert_int_equal(rattle_drag_check(&p, &d), RATTLE_ERR_BELOW_MIN);
            assert_int_equal(d.field, cases[i].field);
            assert_int_equal(d.why, RATTLE_ERR_BELOW_MIN);
        }
        p = table1_drag();
        p.depth = 0u; /* so that a large diameter/depth test isolates the field */
        *v = cases[i].above;
        if (cases[i].field == RATTLE_FIELD_CHURN_DEPTH) {
            p.diameter = 400000u;
        }
        assert_int_equal(rattle_drag_check(&p, &d), RATTLE_ERR_ABOVE_MAX);
        assert_int_equal(d.field, cases[i].field);
        /* the torque refuses the same parameters, with the same code */
        rattle_drag_out_t o;
        assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(80), Q16(70), &o),
                         RATTLE_ERR_ABOVE_MAX);
        assert_int_equal(o.total, 0u);
    }
}

static void test_drag_check_mode_const_inconsistent(void **state)
{
    (void)state;
    rattle_diag_t d;
    rattle_drag_params_t p = table1_drag();
    p.mode = 2u;
    assert_int_equal(rattle_drag_check(&p, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_MODE);
    p = table1_drag();
    p.depth = p.diameter + 1u;
    assert_int_equal(rattle_drag_check(&p, &d), RATTLE_ERR_INCONSISTENT);
    assert_int_equal(d.field, RATTLE_FIELD_CHURN_DEPTH);
    rattle_drag_params_t c = {.mode = RATTLE_DRAG_CONSTANT, .t_const = 999u};
    assert_int_equal(rattle_drag_check(&c, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_CONST);
    c.t_const = 5000001u;
    assert_int_equal(rattle_drag_check(&c, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_CONST);
    assert_int_equal(rattle_drag_check(NULL, &d), RATTLE_ERR_NULL);
    c.t_const = 5000000u;
    assert_int_equal(rattle_drag_check(&c, NULL), RATTLE_OK);
}

static void test_oil_check(void **state)
{
    (void)state;
    rattle_diag_t d;
    rattle_oil_params_t o = table1_oil;
    assert_int_equal(rattle_oil_check(&o, &d), RATTLE_OK);
    o.nu40 = 1999u;
    assert_int_equal(rattle_oil_check(&o, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    o.nu40 = 2000001u;
    assert_int_equal(rattle_oil_check(&o, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    o = table1_oil;
    o.nu100 = 999u;
    assert_int_equal(rattle_oil_check(&o, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU100);
    o.nu100 = o.nu40;
    assert_int_equal(rattle_oil_check(&o, &d), RATTLE_ERR_INCONSISTENT);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU100);
    assert_int_equal(rattle_oil_check(NULL, &d), RATTLE_ERR_NULL);
}

static void test_viscosity_points_and_envelope(void **state)
{
    (void)state;
    rattle_visc_t nu;
    /* the two defining points are reproduced */
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(40), &nu), RATTLE_OK);
    assert_true(fabs(ldexp((double)nu, -16) - 100.0) < 100.0 * 2e-5);
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(100), &nu), RATTLE_OK);
    assert_true(fabs(ldexp((double)nu, -16) - 15.0) < 15.0 * 2e-5);
    /* viscosity falls with temperature */
    rattle_visc_t a;
    rattle_visc_t b;
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(-20), &a), RATTLE_OK);
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(120), &b), RATTLE_OK);
    assert_true(a > nu && nu > b);
    /* envelope */
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(-20) - 1, &nu), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(nu, 0u);
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(120) + 1, &nu), RATTLE_ERR_ABOVE_MAX);
    rattle_log2_t l;
    assert_int_equal(rattle_oil_log2_viscosity(&table1_oil, Q16(121), &l), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(l, INT32_MIN);
    rattle_oil_params_t bad = {.nu40 = 10000u, .nu100 = 10000u};
    assert_int_equal(rattle_oil_viscosity(&bad, Q16(40), &nu), RATTLE_ERR_INCONSISTENT);
    assert_int_equal(rattle_oil_viscosity(NULL, Q16(40), &nu), RATTLE_ERR_NULL);
    assert_int_equal(rattle_oil_viscosity(&table1_oil, Q16(40), NULL), RATTLE_ERR_NULL);
    /* a thick oil at -20 degC exceeds UQ16.16: overflow, saturated, not a valid value */
    rattle_oil_params_t thick = {.nu40 = 2000000u, .nu100 = 100000u};
    assert_int_equal(rattle_oil_viscosity(&thick, Q16(-20), &nu), RATTLE_ERR_OVERFLOW);
    assert_int_equal(nu, UINT32_MAX);
    /* ... while its log2 is still available to the drag */
    assert_int_equal(rattle_oil_log2_viscosity(&thick, Q16(-20), &l), RATTLE_OK);
    assert_true(l > (16 << 24));
}

static void test_torque_envelope(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    rattle_drag_out_t o;
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, -1, Q16(70), &o), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(o.total, 0u);
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, RATTLE_DRAG_SPEED_MAX + 1, Q16(70), &o),
                     RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(80), Q16(-21), &o),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(o.total, 0u);
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(80), Q16(121), &o),
                     RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_drag_torque(&p, NULL, Q16(80), Q16(70), &o), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_torque(NULL, &table1_oil, Q16(80), Q16(70), &o), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(80), Q16(70), NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, RATTLE_DRAG_SPEED_MAX, Q16(120), &o),
                     RATTLE_OK);
    rattle_torque_t t;
    assert_int_equal(rattle_drag_bearing(&p, 0, -1, &t), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_drag_churn(&p, 0, RATTLE_DRAG_SPEED_MAX + 1, &t), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_drag_churn(NULL, 0, 0, &t), RATTLE_ERR_NULL);
}

static void test_limits(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    rattle_drag_out_t o;
    /* w = 0: churning is exactly 0 (T_ch ~ w^0.59), bearing at its low-speed constant */
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, 0, Q16(70), &o), RATTLE_OK);
    assert_int_equal(o.churn, 0u);
    double t0 = 160e-7 * 2.0 * 46.0 * 46.0 * 46.0 * 1e-3 + 110e-6;
    assert_true(fabs(torque_nm(o.bearing) - t0) < t0 * 1e-5);
    assert_int_equal(o.total, o.bearing);
    /* the smallest positive speed gives a tiny, positive churning torque: continuous at 0 */
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, 1, Q16(70), &o), RATTLE_OK);
    assert_true(o.churn > 0u && torque_nm(o.churn) < 1e-3);
    /* no immersion: no churning */
    p.depth = 0u;
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(80), Q16(70), &o), RATTLE_OK);
    assert_int_equal(o.churn, 0u);
    assert_true(o.bearing > 0u);
    /* saturation: a 200 mm bearing with f0 = 20 in thick cold oil at 2000 rad/s */
    rattle_drag_params_t big = table1_drag();
    big.f0 = 20000u;
    big.dm = 200000u;
    rattle_oil_params_t thick = {.nu40 = 680000u, .nu100 = 35000u};
    assert_int_equal(rattle_drag_torque(&big, &thick, RATTLE_DRAG_SPEED_MAX, Q16(-20), &o),
                     RATTLE_ERR_OVERFLOW);
    assert_int_equal(o.total, UINT32_MAX);
}

static void test_constant_mode(void **state)
{
    (void)state;
    rattle_drag_params_t c = {.mode = RATTLE_DRAG_CONSTANT, .t_const = 50000u}; /* 50 mN m */
    rattle_drag_out_t o;
    /* oil and temperature are not used */
    assert_int_equal(rattle_drag_torque(&c, NULL, Q16(80), Q16(500), &o), RATTLE_OK);
    assert_true(fabs(torque_nm(o.total) - 0.05) <= ldexp(1.0, -28));
    assert_int_equal(o.bearing, 0u);
    assert_int_equal(o.churn, 0u);
    c.t_const = 5000000u;
    assert_int_equal(rattle_drag_torque(&c, NULL, 0, 0, &o), RATTLE_OK);
    assert_true(fabs(torque_nm(o.total) - 5.0) <= ldexp(1.0, -28));
    /* speed is still checked */
    assert_int_equal(rattle_drag_torque(&c, NULL, -1, 0, &o), RATTLE_ERR_BELOW_MIN);
}

static void test_table1_fig8a_magnitudes(void **state)
{
    (void)state;
    /* Fig. 8a: at idle the bearing and churning torques are comparable. Table 1 idle: wheel at
     * 83.78 rad/s (25/25 teeth), oil at 70 degC. */
    rattle_drag_params_t p = table1_drag();
    rattle_drag_out_t o;
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(83.78), Q16(70), &o), RATTLE_OK);
    double tb = torque_nm(o.bearing);
    double tc = torque_nm(o.churn);
    print_message("Table 1 idle: T_bf %.4f N m, T_ch %.4f N m, ratio %.2f\n", tb, tc, tb / tc);
    assert_true(tb / tc > 0.2 && tb / tc < 5.0);
    assert_true(tb + tc > 0.005 && tb + tc < 0.5); /* "both have a low value" */
}

static void test_cache(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    rattle_drag_cache_t c;
    rattle_drag_out_t o;
    rattle_drag_out_t f;
    assert_int_equal(rattle_drag_cache_init(NULL, 0, 0), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_cache_init(&c, -1, 0), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_drag_cache_init(&c, 0, -1), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(
        rattle_drag_cache_init(&c, RATTLE_DRAG_CACHE_SPEED_STEP, RATTLE_DRAG_CACHE_TEMP_STEP),
        RATTLE_OK);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, Q16(80), Q16(70), &o),
                     RATTLE_OK);
    assert_int_equal(c.evaluations, 1u);
    /* within the steps: the cached result */
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c,
                                               Q16(80) + RATTLE_DRAG_CACHE_SPEED_STEP,
                                               Q16(70) - RATTLE_DRAG_CACHE_TEMP_STEP, &f),
                     RATTLE_OK);
    assert_int_equal(c.evaluations, 1u);
    assert_int_equal(f.total, o.total);
    /* beyond: re-evaluated, equal to a fresh evaluation */
    rattle_q16_t w2 = Q16(80) + RATTLE_DRAG_CACHE_SPEED_STEP + 1;
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, Q16(70), &f), RATTLE_OK);
    assert_int_equal(c.evaluations, 2u);
    rattle_drag_out_t fresh;
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, w2, Q16(70), &fresh), RATTLE_OK);
    assert_int_equal(f.total, fresh.total);
    rattle_q16_t t2 = Q16(70) + RATTLE_DRAG_CACHE_TEMP_STEP + 1;
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, t2, &f), RATTLE_OK);
    assert_int_equal(c.evaluations, 3u);
    /* an error is never cached and invalidates the cache */
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, Q16(130), &f),
                     RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.total, 0u);
    assert_int_equal(c.valid, 0u);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, t2, &f), RATTLE_OK);
    assert_int_equal(c.evaluations, 5u);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, NULL, w2, t2, &f), RATTLE_ERR_NULL);
    /* step 0: every change re-evaluates, no change does not */
    assert_int_equal(rattle_drag_cache_init(&c, 0, 0), RATTLE_OK);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, t2, &f), RATTLE_OK);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2, t2, &f), RATTLE_OK);
    assert_int_equal(c.evaluations, 1u);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, w2 + 1, t2, &f), RATTLE_OK);
    assert_int_equal(c.evaluations, 2u);
}

static void test_prepare(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    rattle_drag_prep_t prep;
    rattle_diag_t d;
    rattle_drag_out_t a;
    rattle_drag_out_t b;
    assert_int_equal(rattle_drag_prepare(&p, &table1_oil, &prep, &d), RATTLE_OK);
    /* prepared evaluation equals the one-shot evaluation, bit for bit */
    const double speeds[5] = {0.0, 0.01, 10.0, 83.78, 2000.0};
    for (int i = 0; i < 5; i++) {
        for (int t = -20; t <= 120; t += 35) {
            assert_int_equal(rattle_drag_torque_prep(&prep, Q16(speeds[i]), Q16(t), &a), RATTLE_OK);
            assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(speeds[i]), Q16(t), &b),
                             RATTLE_OK);
            assert_int_equal(a.total, b.total);
            assert_int_equal(a.bearing, b.bearing);
            assert_int_equal(a.churn, b.churn);
        }
    }
    /* envelope errors as the one-shot function */
    assert_int_equal(rattle_drag_torque_prep(&prep, -1, Q16(70), &a), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_drag_torque_prep(&prep, Q16(80), Q16(121), &a), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(a.total, 0u);
    /* a failed preparation names the field and leaves prep unusable */
    p.f0 = 1u;
    assert_int_equal(rattle_drag_prepare(&p, &table1_oil, &prep, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_BEARING_F0);
    assert_int_equal(rattle_drag_torque_prep(&prep, Q16(80), Q16(70), &a), RATTLE_ERR_STATE);
    p = table1_drag();
    rattle_oil_params_t bad = {.nu40 = 1000u, .nu100 = 500u};
    assert_int_equal(rattle_drag_prepare(&p, &bad, &prep, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    assert_int_equal(rattle_drag_prepare(&p, NULL, &prep, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_prepare(&p, &table1_oil, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_torque_prep(NULL, 0, 0, &a), RATTLE_ERR_NULL);
    /* constant mode needs no oil */
    rattle_drag_params_t c = {.mode = RATTLE_DRAG_CONSTANT, .t_const = 20000u};
    assert_int_equal(rattle_drag_prepare(&c, NULL, &prep, &d), RATTLE_OK);
    assert_int_equal(rattle_drag_torque_prep(&prep, Q16(80), Q16(300), &a), RATTLE_OK);
    assert_true(fabs(torque_nm(a.total) - 0.02) <= ldexp(1.0, -28));
}

static void test_cache_prepares_once(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    rattle_drag_cache_t c;
    rattle_drag_out_t o;
    assert_int_equal(rattle_drag_cache_init(&c, 0, 0), RATTLE_OK);
    /* bad parameters at the first call: error, retried (not cached) */
    p.dm = 1u;
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, Q16(80), Q16(70), &o),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(c.prepared, 0u);
    p = table1_drag();
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, Q16(80), Q16(70), &o),
                     RATTLE_OK);
    assert_int_equal(c.prepared, 1u);
    /* documented contract: parameters are read at preparation only */
    rattle_drag_out_t fresh;
    assert_int_equal(rattle_drag_torque(&p, &table1_oil, Q16(81), Q16(70), &fresh), RATTLE_OK);
    p.f0 = 10000u;
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, Q16(81), Q16(70), &o),
                     RATTLE_OK);
    assert_int_equal(o.total, fresh.total);
    /* re-initialising the cache takes the new parameters */
    assert_int_equal(rattle_drag_cache_init(&c, 0, 0), RATTLE_OK);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &c, Q16(81), Q16(70), &o),
                     RATTLE_OK);
    assert_true(o.bearing > fresh.bearing);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drag_check_each_field),
        cmocka_unit_test(test_drag_check_mode_const_inconsistent),
        cmocka_unit_test(test_oil_check),
        cmocka_unit_test(test_viscosity_points_and_envelope),
        cmocka_unit_test(test_torque_envelope),
        cmocka_unit_test(test_limits),
        cmocka_unit_test(test_constant_mode),
        cmocka_unit_test(test_table1_fig8a_magnitudes),
        cmocka_unit_test(test_cache),
        cmocka_unit_test(test_prepare),
        cmocka_unit_test(test_cache_prepares_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
