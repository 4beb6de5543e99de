/* Coverage of rattle/advanced/drag.h paths the drag tests do not reach: the stand-alone bearing and
 * churn functions (checked against rattle_drag_torque and the double reference), their argument
 * errors, zero parameters (not re-checked by contract), the churn underflow to 0, the Walther
 * line beyond its representable range, and NULL handling of the prepared and cached paths. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rattle/advanced/drag.h"
#include "rattle_ref/ref_drag.h"

#include "../drag/drag_fixture.h"

static double rel_err(double got, double want)
{
    return fabs(got - want) / fabs(want);
}

/* Reference drag of table1 at (w rad/s, temp degC). */
static void ref_at(const rattle_drag_params_t *p, double w, double temp, rattle_ref_drag_out_t *r)
{
    rattle_ref_drag_t rp;
    rattle_ref_oil_t ro;
    rattle_ref_drag_from_params(p, &rp);
    rattle_ref_oil_from_params(&table1_oil, &ro);
    rattle_ref_drag_torque(&rp, &ro, w, temp, r);
}

/* Bearing and churn evaluated alone equal the components of rattle_drag_torque bit for bit (same
 * prepared terms) and the reference within the documented 4.7e-5, in both Palmgren regimes
 * (speed 0: nu n < 2000; 150 rad/s at 40 degC: nu n >= 2000). */
static void test_components_match_torque_and_ref(void **state)
{
    (void)state;
    const rattle_drag_params_t p = table1_drag();
    const double speeds[] = {0.0, 150.0, 1999.5};
    const double temps[] = {40.0, -20.0, 120.0};
    for (size_t i = 0; i < sizeof(speeds) / sizeof(speeds[0]); i++) {
        for (size_t j = 0; j < sizeof(temps) / sizeof(temps[0]); j++) {
            rattle_q16_t w = Q16(speeds[i]);
            rattle_q16_t t = Q16(temps[j]);
            rattle_log2_t lnu;
            assert_int_equal(rattle_oil_log2_viscosity(&table1_oil, t, &lnu), RATTLE_OK);
            rattle_torque_t tb = 1u;
            rattle_torque_t tc = 1u;
            assert_int_equal(rattle_drag_bearing(&p, lnu, w, &tb), RATTLE_OK);
            assert_int_equal(rattle_drag_churn(&p, lnu, w, &tc), RATTLE_OK);
            rattle_drag_out_t out;
            assert_int_equal(rattle_drag_torque(&p, &table1_oil, w, t, &out), RATTLE_OK);
            assert_int_equal(tb, out.bearing);
            assert_int_equal(tc, out.churn);
            rattle_ref_drag_out_t r;
            ref_at(&p, ldexp((double)w, -16), ldexp((double)t, -16), &r);
            assert_true(rel_err(torque_nm(tb), r.bearing) <= 4.7e-5);
            if (speeds[i] == 0.0) {
                assert_int_equal(tc, 0u); /* T_ch ~ w^0.59 */
                assert_true(r.nu_n < 2000.0);
            } else {
                assert_true(rel_err(torque_nm(tc), r.churn) <= 4.7e-5);
            }
        }
    }
}

/* NULL, out-of-envelope speed: the error, and the output (when there is one) zeroed. */
static void test_component_argument_errors(void **state)
{
    (void)state;
    const rattle_drag_params_t p = table1_drag();
    rattle_log2_t lnu;
    assert_int_equal(rattle_oil_log2_viscosity(&table1_oil, Q16(40.0), &lnu), RATTLE_OK);
    assert_int_equal(rattle_drag_bearing(&p, lnu, Q16(10.0), NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_drag_churn(&p, lnu, Q16(10.0), NULL), RATTLE_ERR_NULL);
    const struct {
        const rattle_drag_params_t *p;
        rattle_q16_t w;
        rattle_err_t want;
    } cases[] = {
        {NULL, Q16(10.0), RATTLE_ERR_NULL},
        {&p, -1, RATTLE_ERR_BELOW_MIN},
        {&p, RATTLE_DRAG_SPEED_MAX + 1, RATTLE_ERR_ABOVE_MAX},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        rattle_torque_t t = 12345u;
        assert_int_equal(rattle_drag_bearing(cases[i].p, lnu, cases[i].w, &t), cases[i].want);
        assert_int_equal(t, 0u);
        t = 12345u;
        assert_int_equal(rattle_drag_churn(cases[i].p, lnu, cases[i].w, &t), cases[i].want);
        assert_int_equal(t, 0u);
    }
    /* the envelope edge itself is accepted */
    rattle_torque_t t = 0u;
    assert_int_equal(rattle_drag_bearing(&p, lnu, RATTLE_DRAG_SPEED_MAX, &t), RATTLE_OK);
    assert_true(t > 0u);
    assert_int_equal(rattle_drag_churn(&p, lnu, RATTLE_DRAG_SPEED_MAX, &t), RATTLE_OK);
    assert_true(t > 0u);
}

/* Parameters are not re-checked by the component functions; a zero parameter (whose logarithm
 * does not exist) must still give an error and a zero output, never a value. */
static void test_component_zero_parameter(void **state)
{
    (void)state;
    rattle_log2_t lnu;
    assert_int_equal(rattle_oil_log2_viscosity(&table1_oil, Q16(40.0), &lnu), RATTLE_OK);
    const size_t bearing_fields[] = {offsetof(rattle_drag_params_t, f0),
                                     offsetof(rattle_drag_params_t, dm)};
    for (size_t i = 0; i < 2u; i++) {
        rattle_drag_params_t p = table1_drag();
        *(uint32_t *)(void *)((char *)&p + bearing_fields[i]) = 0u;
        rattle_torque_t t = 12345u;
        assert_int_equal(rattle_drag_bearing(&p, lnu, Q16(100.0), &t), RATTLE_ERR_DOMAIN);
        assert_int_equal(t, 0u);
    }
    const size_t churn_fields[] = {
        offsetof(rattle_drag_params_t, density), offsetof(rattle_drag_params_t, area),
        offsetof(rattle_drag_params_t, diameter), offsetof(rattle_drag_params_t, volume),
        offsetof(rattle_drag_params_t, radius)};
    for (size_t i = 0; i < sizeof(churn_fields) / sizeof(churn_fields[0]); i++) {
        rattle_drag_params_t p = table1_drag();
        *(uint32_t *)(void *)((char *)&p + churn_fields[i]) = 0u;
        rattle_torque_t t = 12345u;
        assert_int_equal(rattle_drag_churn(&p, lnu, Q16(100.0), &t), RATTLE_ERR_DOMAIN);
        assert_int_equal(t, 0u);
        /* the check names that field */
        rattle_diag_t d;
        assert_int_equal(rattle_drag_check(&p, &d), RATTLE_ERR_BELOW_MIN);
    }
    /* no immersion: no churning at any speed, whatever the other churn fields hold */
    rattle_drag_params_t p = table1_drag();
    p.depth = 0u;
    p.density = 0u;
    rattle_torque_t t = 12345u;
    assert_int_equal(rattle_drag_churn(&p, lnu, Q16(100.0), &t), RATTLE_OK);
    assert_int_equal(t, 0u);
}

/* A churning torque below 2^-128 N m (unchecked tiny parameters, 1 LSB of speed, nu = 2^-128):
 * the textbook formula in double gives far below half an LSB of UQ4.28, so 0 and OK. */
static void test_churn_underflow_is_zero(void **state)
{
    (void)state;
    rattle_drag_params_t p = table1_drag();
    p.density = 1u;
    p.area = 1u;
    p.radius = 1u;
    p.depth = 1u;
    p.volume = 1u;
    p.diameter = UINT32_MAX;
    const rattle_q16_t w_q = 1;
    const rattle_log2_t lnu = INT32_MIN;
    /* SI: T_ch = 0.5 rho w^2 r^3 S_m C_m, C_m = 1.36 (h/d)^0.45 (V0/d^3)^0.1 Re^-0.21 Fr^-0.6 */
    const double rho = 1e-3, s_m = 1e-6, r = 1e-6, h = 1e-6, d = (double)UINT32_MAX * 1e-6;
    const double v0 = 1e-9, w = ldexp(1.0, -16), nu = ldexp(1.0, -128) * 1e-6;
    const double re = w * r * r / nu;
    const double fr = w * w * r / RATTLE_REF_G;
    const double cm =
        1.36 * pow(h / d, 0.45) * pow(v0 / (d * d * d), 0.1) * pow(re, -0.21) * pow(fr, -0.6);
    const double t_ref = 0.5 * rho * w * w * r * r * r * s_m * cm;
    assert_true(t_ref < ldexp(1.0, -(int)RATTLE_TORQUE_FRAC - 1));
    assert_true(t_ref > 0.0);
    rattle_torque_t t = 12345u;
    assert_int_equal(rattle_drag_churn(&p, lnu, w_q, &t), RATTLE_OK);
    assert_int_equal(t, 0u);
}

/* Thin-at-100 oils extrapolated to cold: log2 of Z = nu + 0.7 beyond the representable range.
 * The reference says nu > 2^120 mm^2/s there; the library refuses with RATTLE_ERR_OVERFLOW, the
 * log2 output INT32_MIN, and the drag torque reports the error with all outputs 0. */
static void test_walther_beyond_range(void **state)
{
    (void)state;
    const rattle_oil_params_t oil = {.nu40 = 2000000u, .nu100 = 1000u};
    rattle_ref_oil_t ro;
    rattle_ref_oil_from_params(&oil, &ro);
    /* -6 degC: log2 log2 Z just below 7 but log2 Z > 120; -20 degC: log2 log2 Z > 7 */
    const double temps[] = {-6.0, -20.0};
    for (size_t i = 0; i < 2u; i++) {
        double nu_ref = rattle_ref_oil_viscosity(&ro, temps[i]);
        assert_true(log2(nu_ref) > 120.0);
        rattle_log2_t lnu = 0;
        assert_int_equal(rattle_oil_log2_viscosity(&oil, Q16(temps[i]), &lnu), RATTLE_ERR_OVERFLOW);
        assert_int_equal(lnu, INT32_MIN);
        rattle_visc_t nu = 7u;
        assert_int_equal(rattle_oil_viscosity(&oil, Q16(temps[i]), &nu), RATTLE_ERR_OVERFLOW);
        rattle_drag_out_t out = {1u, 1u, 1u};
        const rattle_drag_params_t p = table1_drag();
        assert_int_equal(rattle_drag_torque(&p, &oil, Q16(100.0), Q16(temps[i]), &out),
                         RATTLE_ERR_OVERFLOW);
        assert_int_equal(out.total, 0u);
        assert_int_equal(out.bearing, 0u);
        assert_int_equal(out.churn, 0u);
    }
    /* the same oil where it is representable: the documented 2e-5 against the reference */
    rattle_log2_t lnu;
    assert_int_equal(rattle_oil_log2_viscosity(&oil, Q16(40.0), &lnu), RATTLE_OK);
    double got = exp2(ldexp((double)lnu, -24));
    assert_true(rel_err(got, rattle_ref_oil_viscosity(&ro, 40.0)) <= 2e-5);
}

static void test_null_outputs(void **state)
{
    (void)state;
    assert_int_equal(rattle_oil_log2_viscosity(&table1_oil, Q16(40.0), NULL), RATTLE_ERR_NULL);
    rattle_drag_prep_t prep;
    const rattle_drag_params_t p = table1_drag();
    assert_int_equal(rattle_drag_prepare(&p, &table1_oil, &prep, NULL), RATTLE_OK);
    assert_int_equal(rattle_drag_torque_prep(&prep, Q16(10.0), Q16(40.0), NULL), RATTLE_ERR_NULL);
    /* cached: a NULL cache zeroes a given out; a NULL out with a cache is refused too */
    rattle_drag_out_t out = {1u, 1u, 1u};
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, NULL, Q16(10.0), Q16(40.0), &out),
                     RATTLE_ERR_NULL);
    assert_int_equal(out.total, 0u);
    assert_int_equal(out.bearing, 0u);
    assert_int_equal(out.churn, 0u);
    rattle_drag_cache_t cache;
    assert_int_equal(
        rattle_drag_cache_init(&cache, RATTLE_DRAG_CACHE_SPEED_STEP, RATTLE_DRAG_CACHE_TEMP_STEP),
        RATTLE_OK);
    assert_int_equal(rattle_drag_torque_cached(&p, &table1_oil, &cache, Q16(10.0), Q16(40.0), NULL),
                     RATTLE_ERR_NULL);
    assert_int_equal(cache.evaluations, 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_components_match_torque_and_ref),
        cmocka_unit_test(test_component_argument_errors),
        cmocka_unit_test(test_component_zero_parameter),
        cmocka_unit_test(test_churn_underflow_is_zero),
        cmocka_unit_test(test_walther_beyond_range),
        cmocka_unit_test(test_null_outputs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
