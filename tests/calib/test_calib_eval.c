/* rattle-calib's design figures (tools/rattle-calib/calib_eval.c, on ref/): the reference's
 * closed-form RMS factor against direct numerical integration of its definition, the
 * coefficients (rattle_ref_gear_derive) and C19 against their formulas, and the finite-difference
 * sensitivities of the paper model against their analytic values (constant drag:
 * v_d = sqrt(4 b (A - a_w)), A = r_bp dw Omega, a_w = r_bw T / I_w). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "calib_eval.h"

#define PI 3.14159265358979323846

/* (1/pi) int_0^pi of the squared normalized impact acceleration, composite Simpson. */
static double g_numeric(double zeta)
{
    const int n = 20000;
    double s = sqrt(1.0 - zeta * zeta);
    double lam = zeta / s;
    double a = (1.0 - 2.0 * zeta * zeta) / s;
    double h = PI / n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        double x = i * h;
        double f = exp(-2.0 * lam * x) * pow(a * sin(x) + 2.0 * zeta * cos(x), 2.0);
        sum += f * ((i == 0 || i == n) ? 1.0 : ((i % 2) ? 4.0 : 2.0));
    }
    return sqrt(sum * h / 3.0 / PI);
}

static void test_g_exact_closed_form(void **state)
{
    (void)state;
    double worst = 0.0;
    for (double z = 0.01; z <= 0.2 + 1e-12; z += 0.01) {
        double e = fabs(rattle_ref_g_exact(z) / g_numeric(z) - 1.0);
        worst = e > worst ? e : worst;
        /* the paper's approximation is close to, but not equal to, the integral */
        assert_true(fabs(rattle_ref_g_approx(z) / rattle_ref_g_exact(z) - 1.0) < 0.07);
    }
    print_message("g_exact closed form vs Simpson over zeta 0.01 .. 0.2: max rel %.2e\n", worst);
    assert_true(worst < 1e-10);
}

static rattle_ref_gear_t table1_const(void)
{
    rattle_ref_gear_t p = {0};
    p.inertia_w = 1.16e-3;
    p.stiffness = 2.4e8;
    p.zeta = 0.06;
    p.b = 50e-6;
    p.rb_p = 0.046985;
    p.rb_w = 0.046985;
    p.ratio = 1.0;
    p.rms_ref = 1000.0;
    p.impact_model = RATTLE_IMPACT_PAPER;
    p.rms_model = RATTLE_RMS_APPROX;
    p.drag.mode = RATTLE_DRAG_CONSTANT;
    p.drag.t_const = 0.5; /* large, so that the drag terms of the sensitivities are visible */
    rattle_ref_gear_derive(&p);
    return p;
}

static void test_coefficients(void **state)
{
    (void)state;
    rattle_ref_gear_t c = table1_const();
    double wn = c.rb_w * sqrt(c.stiffness / c.inertia_w);
    assert_true(fabs(c.omega_n / wn - 1.0) < 1e-15);
    assert_true(fabs(c.omega_d / (wn * sqrt(1.0 - 0.0036)) - 1.0) < 1e-15);
    assert_true(fabs(c.c19 / (wn * c.g_approx * sqrt(2.0)) - 1.0) < 1e-15);
    /* c_g from zeta = c_g r_bw / (2 sqrt(k_g I_w)) */
    assert_true(fabs(c.c_g * c.rb_w / (2.0 * sqrt(c.stiffness * c.inertia_w)) / 0.06 - 1.0) <
                1e-14);
    /* derive follows a changed parameter */
    c.stiffness *= 4.0;
    rattle_ref_gear_derive(&c);
    assert_true(fabs(c.omega_n / (2.0 * wn) - 1.0) < 1e-15);
}

static void test_paper_sensitivities(void **state)
{
    (void)state;
    rattle_ref_gear_t p = table1_const();
    calib_op_t op = {
        .shaft_speed = 83.78, .delta = 12.57, .order = 3.0, .oil_temp = 70.0, .oil = {100.0, 15.0}};
    calib_eval_t e;
    calib_evaluate(&p, &op, &e);
    assert_true(e.rattle);
    double a = p.rb_p * op.delta * op.order * op.shaft_speed;
    double aw = p.rb_w * 0.5 / p.inertia_w;
    assert_true(fabs(e.a_pinion / a - 1.0) < 1e-12);
    assert_true(fabs(e.a_w / aw - 1.0) < 1e-12);
    assert_true(fabs(e.v_d_paper / sqrt(4.0 * p.b * (a - aw)) - 1.0) < 1e-12);
    calib_sens_t s[CALIB_S_COUNT];
    calib_sensitivities(&p, &op, 1e-4, s);
    double q = aw / (a - aw);
    const double expect[CALIB_S_COUNT] = {
        0.5,                  /* b */
        0.5,                  /* k_g */
        -0.5 + 0.5 * q,       /* I_w: omega_n and a_w */
        s[CALIB_S_ZETA].eq19, /* zeta: g only (checked against Eq. 19 below) */
        1.0 - 0.5 * q,        /* r_bw: omega_n and a_w */
        0.5 * a / (a - aw),   /* r_bp: A */
        0.5 * a / (a - aw),   /* dw: A */
    };
    for (int i = 0; i < (int)CALIB_S_COUNT; i++) {
        print_message("%-5s paper %+.6f analytic %+.6f\n", s[i].name, s[i].paper, expect[i]);
        assert_true(fabs(s[i].paper - expect[i]) < 1e-6);
    }
    /* Eq. 19 zeta term: d ln g / d ln zeta, negative over the paper's range */
    assert_true(s[CALIB_S_ZETA].eq19 < 0.0);
    double z = p.zeta;
    double d = (log(rattle_ref_g_approx(z * 1.001)) - log(rattle_ref_g_approx(z / 1.001))) /
               (2.0 * log(1.001));
    assert_true(fabs(s[CALIB_S_ZETA].eq19 - d) < 1e-5);
}

static void test_no_rattle_below_threshold(void **state)
{
    (void)state;
    rattle_ref_gear_t p = table1_const();
    p.drag.t_const = 5.0;
    calib_op_t op = {
        .shaft_speed = 83.78, .delta = 0.5, .order = 3.0, .oil_temp = 70.0, .oil = {100.0, 15.0}};
    calib_eval_t e;
    calib_evaluate(&p, &op, &e);
    /* theta_ddot_crit = r_bw T / (r_bp I_w) = 4310 rad/s^2 > 0.5 * 251 */
    assert_true(e.crit > e.pinion_decel);
    assert_false(e.rattle);
    assert_true(e.rms == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_g_exact_closed_form),
        cmocka_unit_test(test_coefficients),
        cmocka_unit_test(test_paper_sensitivities),
        cmocka_unit_test(test_no_rattle_below_threshold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
