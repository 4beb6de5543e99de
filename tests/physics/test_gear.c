/* Gear parameter checking (every field, both reasons), coefficient init, base radius, g(zeta). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "rattle/advanced/gear.h"
#include "table1.h"

typedef struct field_case {
    size_t offset;  /* offset of a uint32_t or uint8_t field */
    int width;      /* 4 or 1 */
    uint32_t below; /* value below min (ignored if no_below) */
    uint32_t above;
    int no_below;
    rattle_field_t field;
} field_case_t;

#define F32(m) offsetof(rattle_gear_params_t, m), 4
#define F8(m)  offsetof(rattle_gear_params_t, m), 1

static const field_case_t cases[] = {
    {F32(inertia_w), RATTLE_GEAR_INERTIA_MIN - 1u, RATTLE_GEAR_INERTIA_MAX + 1u, 0,
     RATTLE_FIELD_INERTIA_W},
    {F32(stiffness), RATTLE_GEAR_STIFFNESS_MIN - 1u, RATTLE_GEAR_STIFFNESS_MAX + 1u, 0,
     RATTLE_FIELD_STIFFNESS},
    {F32(zeta), RATTLE_GEAR_ZETA_MIN - 1u, RATTLE_GEAR_ZETA_MAX + 1u, 0, RATTLE_FIELD_ZETA},
    {F32(half_backlash), RATTLE_GEAR_BACKLASH_MIN - 1u, RATTLE_GEAR_BACKLASH_MAX + 1u, 0,
     RATTLE_FIELD_HALF_BACKLASH},
    {F32(rb_pinion), RATTLE_GEAR_RB_MIN - 1u, RATTLE_GEAR_RB_MAX + 1u, 0, RATTLE_FIELD_RB_PINION},
    {F32(rb_wheel), RATTLE_GEAR_RB_MIN - 1u, RATTLE_GEAR_RB_MAX + 1u, 0, RATTLE_FIELD_RB_WHEEL},
    {F32(pinion_ratio), RATTLE_GEAR_RATIO_MIN - 1u, RATTLE_GEAR_RATIO_MAX + 1u, 0,
     RATTLE_FIELD_PINION_RATIO},
    {F32(rms_ref), 0u, RATTLE_GEAR_RMS_REF_MAX + 1u, 0, RATTLE_FIELD_RMS_REF},
    {F8(impact_model), 0u, 3u, 1, RATTLE_FIELD_IMPACT_MODEL},
    {F8(rms_model), 0u, 2u, 1, RATTLE_FIELD_RMS_MODEL},
};

static void set_field(rattle_gear_params_t *p, const field_case_t *c, uint32_t v)
{
    unsigned char *base = (unsigned char *)p;
    if (c->width == 4) {
        memcpy(base + c->offset, &v, sizeof(v));
    } else {
        uint8_t b = (uint8_t)v;
        memcpy(base + c->offset, &b, 1);
    }
}

static void test_every_field_error(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        for (int side = 0; side < 2; side++) {
            if (side == 0 && cases[i].no_below) {
                continue;
            }
            rattle_gear_params_t p;
            table1_params(&p);
            set_field(&p, &cases[i], side ? cases[i].above : cases[i].below);
            rattle_diag_t d;
            rattle_err_t want = side ? RATTLE_ERR_ABOVE_MAX : RATTLE_ERR_BELOW_MIN;
            assert_int_equal(rattle_gear_check(&p, &d), want);
            assert_int_equal(d.field, cases[i].field);
            assert_int_equal(d.why, want);
            /* init refuses the same way and leaves a zeroed coefficient set */
            rattle_gear_coef_t c;
            memset(&c, 0xA5, sizeof(c));
            assert_int_equal(rattle_gear_coef_init(&p, &c, &d), want);
            assert_int_equal(d.field, cases[i].field);
            assert_true(c.omega_n == 0u && c.c19 == 0u && c.rb_pinion == 0u);
        }
    }
}

static void test_drag_fields_and_null(void **state)
{
    (void)state;
    rattle_gear_params_t p;
    rattle_diag_t d;
    table1_params(&p);
    p.drag.mode = 2u;
    assert_int_equal(rattle_gear_check(&p, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_MODE);
    table1_params(&p);
    p.drag.t_const = 999u;
    assert_int_equal(rattle_gear_check(&p, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_CONST);
    table1_params(&p);
    p.drag.t_const = 5000001u;
    assert_int_equal(rattle_gear_check(&p, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_DRAG_CONST);
    assert_int_equal(rattle_gear_check(NULL, &d), RATTLE_ERR_NULL);
    rattle_gear_coef_t c;
    table1_params(&p);
    assert_int_equal(rattle_gear_coef_init(&p, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_gear_coef_init(NULL, &c, &d), RATTLE_ERR_NULL);
    /* limits themselves are accepted */
    p.inertia_w = RATTLE_GEAR_INERTIA_MIN;
    p.stiffness = RATTLE_GEAR_STIFFNESS_MAX;
    p.zeta = RATTLE_GEAR_ZETA_MAX;
    p.half_backlash = RATTLE_GEAR_BACKLASH_MIN;
    p.rb_pinion = RATTLE_GEAR_RB_MAX;
    p.rb_wheel = RATTLE_GEAR_RB_MIN;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
}

/* Table 1 coefficients against the formulas evaluated here in double */
static void test_table1_coefficients(void **state)
{
    (void)state;
    rattle_gear_params_t p;
    table1_params(&p);
    rattle_gear_coef_t c;
    rattle_diag_t d;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
    double rb = 0.046985;
    double wn = rb * sqrt(2.4e8 / 1.16e-3);
    double z = 0.06;
    double pi = 3.14159265358979323846;
    double g = sqrt((1.0 - exp(-2.0 * pi * z)) * (1.0 + 4.0 * pow(z, 4)) / (4.0 * pi * z));
    assert_true(fabs(ldexp((double)c.omega_n, -32) / wn - 1.0) < 1e-9);
    assert_true(fabs(ldexp((double)c.omega_d, -32) / (wn * sqrt(1.0 - z * z)) - 1.0) < 1e-9);
    assert_true(fabs(ldexp((double)c.c_g, -32) / (2.0 * z * sqrt(2.4e8 * 1.16e-3) / rb) - 1.0) <
                1e-9);
    assert_true(fabs(ldexp((double)c.g_approx, -30) / g - 1.0) < 1e-8);
    assert_true(fabs(ldexp((double)c.c19, -32) / (wn * g * sqrt(2.0)) - 1.0) < 1e-9);
    assert_true(fabs(ldexp((double)c.aw_per_torque, -32) / (rb / 1.16e-3) - 1.0) < 1e-9);
    assert_true(fabs(ldexp((double)c.crit_per_torque, -32) / (1.0 / 1.16e-3) - 1.0) < 1e-9);
    print_message("Table 1: omega_n %.4f rad/s, omega_d %.4f rad/s, c_g %.4f N s/m, g_approx %.6f, "
                  "g_exact %.6f, C19 %.3f 1/s, r_bw/I_w %.4f 1/(kg m), theta_crit/T %.3f "
                  "1/(kg m^2)\n",
                  ldexp((double)c.omega_n, -32), ldexp((double)c.omega_d, -32),
                  ldexp((double)c.c_g, -32), ldexp((double)c.g_approx, -30),
                  ldexp((double)c.g_exact, -30), ldexp((double)c.c19, -32),
                  ldexp((double)c.aw_per_torque, -32), ldexp((double)c.crit_per_torque, -32));
    /* omega_n about 21 400 rad/s (physics.md) */
    assert_true(wn > 21300.0 && wn < 21450.0);
    /* the exact factor is above the approximation at zeta = 0.06 */
    assert_true(c.g_exact > c.g_approx);
}

static void test_g_range(void **state)
{
    (void)state;
    uint32_t g = 1u;
    assert_int_equal(rattle_gear_g_approx(RATTLE_GEAR_ZETA_MIN - 1u, &g), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(g, 0u);
    assert_int_equal(rattle_gear_g_exact(RATTLE_GEAR_ZETA_MAX + 1u, &g), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_gear_g_exact(RATTLE_GEAR_ZETA_MAX, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_gear_g_approx(RATTLE_GEAR_ZETA_MAX, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_gear_g_approx(RATTLE_GEAR_ZETA_MAX + 1u, &g), RATTLE_ERR_ABOVE_MAX);
    /* zeta -> 0: both tend to sqrt(1/2) */
    assert_int_equal(rattle_gear_g_exact(RATTLE_GEAR_ZETA_MIN, &g), RATTLE_OK);
    assert_true(fabs(ldexp((double)g, -30) - sqrt(0.5)) < 0.02);
}

static void test_base_radius(void **state)
{
    (void)state;
    uint32_t rb = 0u;
    rattle_diag_t d;
    /* Table 1: 25 teeth, m = 4 mm, 20 deg -> 46.985 mm */
    assert_int_equal(rattle_gear_base_radius(25u, 4000u, 349066u, &rb, &d), RATTLE_OK);
    assert_true(rb >= 46984u && rb <= 46985u);
    assert_int_equal(rattle_gear_base_radius(5u, 4000u, 349066u, &rb, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_TEETH);
    assert_int_equal(rattle_gear_base_radius(401u, 4000u, 349066u, &rb, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_TEETH);
    assert_int_equal(rattle_gear_base_radius(25u, 249u, 349066u, &rb, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_MODULE);
    assert_int_equal(rattle_gear_base_radius(25u, 50001u, 349066u, &rb, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_MODULE);
    assert_int_equal(rattle_gear_base_radius(25u, 4000u, 244345u, &rb, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_PRESSURE_ANGLE);
    assert_int_equal(rattle_gear_base_radius(25u, 4000u, 436333u, &rb, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_PRESSURE_ANGLE);
    /* each argument in range but the radius is not: 6 teeth of 1 mm */
    assert_int_equal(rattle_gear_base_radius(6u, 1000u, 349066u, &rb, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_RB_PINION);
    assert_int_equal(rb, 0u);
    assert_int_equal(rattle_gear_base_radius(400u, 50000u, 349066u, &rb, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_gear_base_radius(25u, 4000u, 349066u, NULL, &d), RATTLE_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_field_error),   cmocka_unit_test(test_drag_fields_and_null),
        cmocka_unit_test(test_table1_coefficients), cmocka_unit_test(test_g_range),
        cmocka_unit_test(test_base_radius),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
