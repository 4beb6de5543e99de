/* Per-pair report: validity bits when inputs are invalid, no-rattle reporting, severity values
 * against the formulas evaluated here (RMS = v_d omega_n g, index, dB). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "rattle/advanced/estimator.h"
#include "rattle/advanced/report.h"
#include "rebound_cell.h"
#include "table1.h"

static void in_table1(rattle_report_in_t *in)
{
    memset(in, 0, sizeof(*in));
    in->omega_m = (rattle_q16_t)lround(83.78 * 65536.0);
    in->delta_omega = (rattle_q16_t)lround(12.57 * 65536.0);
    in->half_order = 6u;
    in->oil_temp = 70 << 16;
    in->speed_valid = 1u;
    in->oil_valid = 1u;
    in->state_ok = 1u;
}

static void coef_table1(rattle_gear_coef_t *c, uint8_t model)
{
    rattle_gear_params_t p;
    table1_params(&p);
    p.impact_model = model;
    rattle_diag_t d;
    assert_int_equal(rattle_gear_coef_init(&p, c, &d), RATTLE_OK);
}

static void test_invalid_inputs_give_nothing_valid(void **state)
{
    (void)state;
    rattle_gear_coef_t c;
    coef_table1(&c, 1u);
    rattle_report_in_t in;
    rattle_report_t r;
    in_table1(&in);
    in.speed_valid = 0u;
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_ERR_NOT_READY);
    assert_int_equal(r.valid, 0u);
    assert_true(r.status & RATTLE_REPORT_S_EST_NOT_VALID);
    assert_true(r.rms == 0u && r.v_d == 0u && r.rattle == 0u);
    in_table1(&in);
    in.state_ok = 0u;
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_ERR_STATE);
    assert_int_equal(r.valid, 0u);
    assert_true(r.status & RATTLE_REPORT_S_STATE);
    in_table1(&in);
    in.delta_omega = -1;
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_ERR_NOT_READY);
    assert_int_equal(r.valid, 0u);
    assert_int_equal(rattle_report_update(NULL, NULL, NULL, &in, &r), RATTLE_ERR_NULL);
    assert_true(r.status & RATTLE_REPORT_S_COEF);
    assert_int_equal(r.valid, 0u);
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, NULL), RATTLE_ERR_NULL);
}

static void test_drag_model_needs_oil(void **state)
{
    (void)state;
    rattle_gear_params_t p;
    table1_params(&p);
    p.drag.mode = 1u;
    p.drag.f0 = 2000u;
    p.drag.dm = 40000u;
    p.drag.t1 = 0u;
    p.drag.density = 870000u;
    p.drag.area = 3000u;
    p.drag.depth = 30000u;
    p.drag.diameter = 100000u;
    p.drag.volume = 1000000000u;
    p.drag.radius = 50000u;
    rattle_gear_coef_t c;
    rattle_diag_t d;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
    rattle_oil_params_t oil = {100000u, 14000u};
    rattle_report_in_t in;
    rattle_report_t r;
    in_table1(&in);
    in.oil_valid = 0u;
    assert_int_equal(rattle_report_update(&c, &oil, NULL, &in, &r), RATTLE_ERR_NOT_READY);
    assert_int_equal(r.valid, RATTLE_REPORT_V_SPEED);
    assert_true(r.status & RATTLE_REPORT_S_OIL);
    assert_true(r.t_drag == 0u && r.rms == 0u);
    /* a valid temperature outside the drag envelope: the oil input's fault (S_OIL, not
     * S_DRAG_ERR), above and below, nothing downstream valid */
    in_table1(&in);
    in.oil_temp = 130 << 16;
    assert_int_equal(rattle_report_update(&c, &oil, NULL, &in, &r), RATTLE_ERR_ABOVE_MAX);
    assert_true(r.status & RATTLE_REPORT_S_OIL);
    assert_false(r.status & RATTLE_REPORT_S_DRAG_ERR);
    assert_int_equal(r.valid & ~RATTLE_REPORT_V_SPEED, 0u);
    in.oil_temp = -30 * 65536;
    assert_int_equal(rattle_report_update(&c, &oil, NULL, &in, &r), RATTLE_ERR_BELOW_MIN);
    assert_true(r.status & RATTLE_REPORT_S_OIL);
    assert_false(r.status & RATTLE_REPORT_S_DRAG_ERR);
    assert_int_equal(r.valid & ~RATTLE_REPORT_V_SPEED, 0u);
    /* valid oil: a full report */
    in_table1(&in);
    assert_int_equal(rattle_report_update(&c, &oil, NULL, &in, &r), RATTLE_OK);
    assert_true(r.valid & RATTLE_REPORT_V_DRAG);
    assert_true(r.t_drag > 0u);
}

static void test_no_rattle(void **state)
{
    (void)state;
    rattle_gear_coef_t c;
    coef_table1(&c, 1u);
    rattle_report_in_t in;
    rattle_report_t r;
    in_table1(&in);
    in.delta_omega = (rattle_q16_t)lround(0.01 * 65536.0); /* A = 0.12 m/s^2 < a_w = 2.03 */
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
    assert_int_equal(r.rattle, 0);
    assert_int_equal(r.impact_class, RATTLE_IMPACT_NONE);
    assert_true(r.status & RATTLE_REPORT_S_NO_RATTLE);
    assert_true(r.valid & RATTLE_REPORT_V_FLAG);
    assert_true(r.valid & RATTLE_REPORT_V_RMS);
    assert_false(r.valid & RATTLE_REPORT_V_DB); /* no level of a zero RMS */
    assert_true(r.rms == 0u && r.v_d == 0u && r.index == 0u);
}

static void test_severity_values(void **state)
{
    (void)state;
    for (uint8_t model = 0u; model <= 1u; model++) {
        rattle_gear_coef_t c;
        coef_table1(&c, model);
        rattle_report_in_t in;
        rattle_report_t r;
        in_table1(&in);
        assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
        assert_int_equal(r.valid, RATTLE_REPORT_V_ALL);
        assert_int_equal(r.rattle, 1);
        /* Table 1 with 0.05 N m: the wheel crosses the backlash (double-sided) */
        assert_int_equal(r.impact_class, RATTLE_IMPACT_DOUBLE);
        double wm = (double)in.omega_m / 65536.0;
        double dw = (double)in.delta_omega / 65536.0;
        double a = 0.046985 * dw * 3.0 * wm;
        double aw = 0.046985 * 0.05 / 1.16e-3;
        assert_true(fabs(ldexp((double)r.a_pinion, -32) / a - 1.0) < 1e-6);
        assert_true(fabs(ldexp((double)r.a_w, -32) / aw - 1.0) < 1e-6);
        double vd = ldexp((double)r.v_d, -32);
        if (model == 0u) {
            assert_true(fabs(vd / sqrt(4.0 * 50e-6 * (a - aw)) - 1.0) < 1e-5);
        }
        double wn = ldexp((double)c.omega_n, -32);
        double g = ldexp((double)c.g_approx, -30);
        double rms = ldexp((double)r.rms, -32);
        assert_true(fabs(rms / (vd * wn * g) - 1.0) < 1e-5);
        assert_true(fabs((double)r.index / 65536.0 - rms / 1000.0) < 2e-4 * rms / 1000.0 + 1e-4);
        assert_true(fabs((double)r.level_db / 65536.0 - 20.0 * log10(rms / 1000.0)) < 1e-3);
        print_message("Table 1, T_drag 0.05 N m, %s model: A %.4f m/s^2, a_w %.4f m/s^2, class %u, "
                      "v_d %.6f m/s, RMS %.2f m/s^2, index %.4f, %.3f dB re 1000 m/s^2\n",
                      model ? "kinematic" : "paper", ldexp((double)r.a_pinion, -32),
                      ldexp((double)r.a_w, -32), r.impact_class, vd, rms, (double)r.index / 65536.0,
                      (double)r.level_db / 65536.0);
    }
}

static void test_severity_edges(void **state)
{
    (void)state;
    rattle_gear_coef_t c;
    coef_table1(&c, 1u);
    rattle_report_t r;
    memset(&r, 0, sizeof(r));
    assert_int_equal(rattle_report_severity(NULL, 0, &r), RATTLE_ERR_NULL);
    assert_int_equal(rattle_report_severity(&c, 0, NULL), RATTLE_ERR_NULL);
    /* v_d = 2^30 m/s: RMS beyond UQ32.32 */
    assert_int_equal(rattle_report_severity(&c, 30 << 24, &r), RATTLE_ERR_OVERFLOW);
    assert_false(r.valid & RATTLE_REPORT_V_RMS);
    assert_true(r.status & RATTLE_REPORT_S_SATURATED);
    /* v_d = 2^-100 m/s: RMS 0 in UQ32.32, log2 clamped at -64 */
    memset(&r, 0, sizeof(r));
    assert_int_equal(rattle_report_severity(&c, -(100 << 24), &r), RATTLE_OK);
    assert_true(r.rms == 0u);
    assert_int_equal(r.log2_rms, -(64 << 24));
    assert_true(r.valid & RATTLE_REPORT_V_RMS);
}

static void test_index_saturates_invalid(void **state)
{
    (void)state;
    rattle_gear_params_t p;
    table1_params(&p);
    p.rms_ref = 1u; /* 1e-3 m/s^2: index 1.6e6 does not fit UQ16.16 */
    rattle_gear_coef_t c;
    rattle_diag_t d;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
    rattle_report_in_t in;
    rattle_report_t r;
    in_table1(&in);
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
    assert_true(r.valid & RATTLE_REPORT_V_RMS);
    assert_false(r.valid & RATTLE_REPORT_V_INDEX);
    assert_true(r.status & RATTLE_REPORT_S_SATURATED);
    assert_true(r.valid & RATTLE_REPORT_V_DB); /* the level itself is exact: 124 dB */
    assert_true(fabs((double)r.level_db / 65536.0 - 124.1) < 0.1);
}

static void test_speed_range_and_solver_domain(void **state)
{
    (void)state;
    rattle_gear_params_t p;
    table1_params(&p);
    p.drag.mode = 1u;
    p.drag.f0 = 2000u;
    p.drag.dm = 40000u;
    p.drag.density = 870000u;
    p.drag.area = 3000u;
    p.drag.depth = 30000u;
    p.drag.diameter = 100000u;
    p.drag.volume = 1000000000u;
    p.drag.radius = 50000u;
    p.pinion_ratio = 655360u; /* 10: wheel at 2500 rad/s, beyond the drag model's envelope */
    rattle_gear_coef_t c;
    rattle_diag_t d;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
    rattle_oil_params_t oil = {100000u, 14000u};
    rattle_report_in_t in;
    rattle_report_t r;
    in_table1(&in);
    in.omega_m = 250 << 16;
    assert_int_equal(rattle_report_update(&c, &oil, NULL, &in, &r), RATTLE_ERR_ABOVE_MAX);
    assert_true(r.status & RATTLE_REPORT_S_SPEED_RANGE);
    assert_int_equal(r.valid, RATTLE_REPORT_V_SPEED);
    /* constant drag, a huge fluctuation: rho = a_w / A below 2^-26, the solver refuses; the
     * flag stays valid, nothing after it */
    table1_params(&p);
    p.rb_wheel = 10000u;
    p.inertia_w = 10000000u;
    p.drag.t_const = 1000u;
    p.rb_pinion = 150000u;
    assert_int_equal(rattle_gear_coef_init(&p, &c, &d), RATTLE_OK);
    in_table1(&in);
    in.omega_m = 1000 << 16;
    in.delta_omega = 900 << 16;
    in.half_order = 32u;
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_ERR_DOMAIN);
    assert_true(r.status & RATTLE_REPORT_S_IMPACT_ERR);
    assert_true(r.valid & RATTLE_REPORT_V_FLAG);
    assert_int_equal(r.rattle, 1);
    assert_false(r.valid & (RATTLE_REPORT_V_CLASS | RATTLE_REPORT_V_VD | RATTLE_REPORT_V_RMS));
}

/* RATTLE_REPORT_S_UNCERTAIN: with the rebound model it is the table cell's bit at the pair's
 * dimensionless numbers (double cell selection, away from the cell faces), on a report that stays
 * fully valid; it is never set by the paper model, nor without rattle. Table 1's pair at zeta
 * 0.02 and 0.06 over a grid of shaft speeds and order amplitudes: both outcomes occur. */
static void test_uncertain_status(void **state)
{
    (void)state;
    unsigned seen[2] = {0u, 0u};
    const double zetas[2] = {0.02, 0.06};
    for (int zi = 0; zi < 2; zi++) {
        rattle_gear_params_t p;
        table1_params(&p);
        p.zeta = (uint32_t)lround(zetas[zi] * 1e6);
        rattle_gear_coef_t c[2];
        rattle_diag_t d;
        p.impact_model = RATTLE_IMPACT_REBOUND;
        assert_int_equal(rattle_gear_coef_init(&p, &c[0], &d), RATTLE_OK);
        p.impact_model = RATTLE_IMPACT_PAPER;
        assert_int_equal(rattle_gear_coef_init(&p, &c[1], &d), RATTLE_OK);
        for (int i = 0; i < 24; i++) {
            for (int j = 0; j < 24; j++) {
                rattle_report_in_t in;
                in_table1(&in);
                const double wm = 40.0 + 5.0 * i;
                const double dw = 1.0 + 1.25 * j;
                in.omega_m = (rattle_q16_t)lround(wm * 65536.0);
                in.delta_omega = (rattle_q16_t)lround(dw * 65536.0);
                rattle_report_t r;
                assert_int_equal(rattle_report_update(&c[0], NULL, NULL, &in, &r), RATTLE_OK);
                const unsigned u = (r.status & RATTLE_REPORT_S_UNCERTAIN) ? 1u : 0u;
                const double om = 3.0 * wm;
                const double v = 0.046985 * dw;
                const double aw = 0.046985 * 0.05 / 1.16e-3;
                const double wn = 0.046985 * sqrt(2.4e8 / 1.16e-3);
                if (!r.rattle) {
                    assert_int_equal(u, 0u);
                    continue;
                }
                double edge = 0.0;
                const int want = rebound_cell_bit(aw / (v * om), 2.0 * 50e-6 * om / v, zetas[zi],
                                                  wn / om, &edge);
                if (edge > 1e-3) {
                    assert_int_equal(u, (unsigned)want);
                }
                assert_int_equal(r.valid, RATTLE_REPORT_V_ALL); /* it clears no validity bit */
                seen[u]++;
                assert_int_equal(rattle_report_update(&c[1], NULL, NULL, &in, &r), RATTLE_OK);
                assert_false(r.status & RATTLE_REPORT_S_UNCERTAIN);
            }
        }
    }
    print_message("Table 1 grid, rebound model: %u certain, %u uncertain reports\n", seen[0],
                  seen[1]);
    assert_true(seen[0] > 0u && seen[1] > 0u);
    /* the rebound model without rattle (A = 0.12 m/s^2 < a_w = 2.03): not flagged */
    rattle_gear_coef_t c;
    coef_table1(&c, RATTLE_IMPACT_REBOUND);
    rattle_report_in_t in;
    in_table1(&in);
    in.delta_omega = (rattle_q16_t)lround(0.01 * 65536.0);
    rattle_report_t r;
    assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
    assert_int_equal(r.rattle, 0);
    assert_int_equal(r.status, RATTLE_REPORT_S_NO_RATTLE);
}

/* RATTLE_REPORT_S_HARMONICS: the harmonics ratio h above RATTLE_REPORT_HARMONICS_MAX
 * (rattle_report_harmonics_high(), the monitor's rule for rattle_report_in_t.harmonics_high) flags
 * a rattling pair's severity uncertain for that reason, on a report that stays fully valid and with
 * the same values; at the threshold and below, and for RATTLE_EST_HARMONICS_UNMEASURED, it is not
 * flagged; without rattle it is never flagged (the bus carries Uncertain only with a severity).
 * Both impact models. */
static void test_harmonics_status(void **state)
{
    (void)state;
    const uint8_t models[2] = {RATTLE_IMPACT_PAPER, RATTLE_IMPACT_REBOUND};
    for (int mi = 0; mi < 2; mi++) {
        rattle_gear_coef_t c;
        coef_table1(&c, models[mi]);
        rattle_report_in_t in;
        in_table1(&in);
        rattle_report_t r0, r;
        assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r0), RATTLE_OK);
        assert_int_equal(r0.rattle, 1);
        assert_false(r0.status & RATTLE_REPORT_S_HARMONICS);
        const uint32_t irregular =
            r0.status & (RATTLE_REPORT_S_UNCERTAIN | RATTLE_REPORT_S_IRREGULAR);
        const uint16_t hs[5] = {1u, RATTLE_REPORT_HARMONICS_MAX - 1u, RATTLE_REPORT_HARMONICS_MAX,
                                RATTLE_REPORT_HARMONICS_MAX + 1u, RATTLE_EST_HARMONICS_MAX};
        for (int k = 0; k < 5; k++) {
            in.harmonics_high = rattle_report_harmonics_high(hs[k]);
            assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
            const int flag = hs[k] > RATTLE_REPORT_HARMONICS_MAX;
            assert_int_equal((r.status & RATTLE_REPORT_S_HARMONICS) != 0u, flag);
            assert_int_equal((r.status & RATTLE_REPORT_S_UNCERTAIN) != 0u,
                             flag || (irregular != 0u));
            /* the irregular reason is the rebound table's, whatever h */
            assert_int_equal(r.status & RATTLE_REPORT_S_IRREGULAR,
                             irregular & RATTLE_REPORT_S_IRREGULAR);
            assert_int_equal(r.valid, RATTLE_REPORT_V_ALL);
            assert_true(r.rms == r0.rms && r.v_d == r0.v_d);
        }
        in.harmonics_high = rattle_report_harmonics_high(RATTLE_EST_HARMONICS_UNMEASURED);
        assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
        assert_false(r.status & RATTLE_REPORT_S_HARMONICS);
        /* no rattle: not flagged whatever h */
        in.harmonics_high = rattle_report_harmonics_high(RATTLE_EST_HARMONICS_MAX);
        in.delta_omega = (rattle_q16_t)lround(0.01 * 65536.0);
        assert_int_equal(rattle_report_update(&c, NULL, NULL, &in, &r), RATTLE_OK);
        assert_int_equal(r.rattle, 0);
        assert_int_equal(r.status, RATTLE_REPORT_S_NO_RATTLE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_invalid_inputs_give_nothing_valid),
        cmocka_unit_test(test_drag_model_needs_oil),
        cmocka_unit_test(test_no_rattle),
        cmocka_unit_test(test_severity_values),
        cmocka_unit_test(test_severity_edges),
        cmocka_unit_test(test_index_saturates_invalid),
        cmocka_unit_test(test_speed_range_and_solver_domain),
        cmocka_unit_test(test_uncertain_status),
        cmocka_unit_test(test_harmonics_status),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
