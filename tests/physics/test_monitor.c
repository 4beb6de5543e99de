/* The monitor end to end: configuration errors (field, reason, pair index), calls on an unusable
 * monitor, reports before settling, with a synthetic idle speed signal through the real
 * estimator, state changes, and the calibration path giving the same reports as the params path. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "rattle/monitor.h"
#include "rattle_ref/ref_report.h"
#include "table1.h"

#define PI 3.14159265358979323846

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

static rattle_gear_params_t g_params[2];
static rattle_est_config_t g_est;
static rattle_oil_params_t g_oil;
static rattle_calib_t g_calib;

/* Two pairs (Table 1, and a second with more backlash, the kinematic model, rms model 1 and a
 * 1.5 ratio) in g_params, their estimator and oil in g_est / g_oil; cfg->calib still NULL. */
static void cfg_two(rattle_monitor_config_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    est_cfg(&g_est);
    memset(&g_oil, 0, sizeof(g_oil));
    g_oil.nu40 = 100000u;
    g_oil.nu100 = 14000u;
    table1_params(&g_params[0]);
    table1_params(&g_params[1]);
    g_params[1].half_backlash = 120000u;
    g_params[1].impact_model = 0u;
    g_params[1].rms_model = 1u;
    g_params[1].pinion_ratio = 98304u; /* 1.5 */
}

/* The calibration image of g_params / g_est / g_oil (rattle_calib_build), into cfg. */
static void build_two(rattle_monitor_config_t *cfg)
{
    rattle_diag_t d;
    assert_int_equal(rattle_calib_build(&g_est, &g_oil, g_params, 2u, &g_calib, &d), RATTLE_OK);
    cfg->calib = &g_calib;
}

/* omega = wm + dw cos(3 theta), theta the integrated mean speed; n samples from sample k0 */
static void push_idle(rattle_monitor_t *mon, unsigned n)
{
    static double theta = 0.0;
    const double wm = 83.78;
    const double dw = 12.57;
    for (unsigned i = 0; i < n; i++) {
        rattle_q16_t s = (rattle_q16_t)lround((wm + dw * cos(3.0 * theta)) * 65536.0);
        assert_int_equal(rattle_monitor_push(mon, &s, 1u), RATTLE_OK);
        theta += wm / 1000.0;
        if (theta > 2.0 * PI) {
            theta -= 2.0 * PI;
        }
    }
}

static void test_init_errors(void **state)
{
    (void)state;
    print_message("sizes: rattle_gear_coef_t %zu, rattle_pair_t %zu, rattle_report_t %zu, "
                  "rattle_calib_t %zu, rattle_monitor_t %zu bytes\n",
                  sizeof(rattle_gear_coef_t), sizeof(rattle_pair_t), sizeof(rattle_report_t),
                  sizeof(rattle_calib_t), sizeof(rattle_monitor_t));
    rattle_monitor_t mon;
    rattle_pair_t pairs[2];
    rattle_monitor_config_t cfg;
    rattle_diag_t d;
    cfg_two(&cfg);
    build_two(&cfg);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 0u, &d), RATTLE_ERR_CAPACITY);
    assert_int_equal(d.field, RATTLE_FIELD_PAIR_COUNT);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 9u, &d), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 1u, &d), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_monitor_init(&mon, NULL, pairs, 2u, &d), RATTLE_ERR_NULL);
    cfg.calib = NULL;
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, &d), RATTLE_ERR_NULL);
    assert_int_equal(d.field, RATTLE_FIELD_CALIBRATION);
    /* the parameter checks are the calibration build's, with the failing pair in diag */
    cfg_two(&cfg);
    g_params[1].zeta = 5u;
    assert_int_equal(rattle_calib_build(&g_est, &g_oil, g_params, 2u, &g_calib, &d),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_ZETA);
    assert_int_equal(d.index, 1);
    cfg.calib = &g_calib; /* the zeroed image of the failed build never verifies */
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, &d), RATTLE_ERR_VERSION);
    cfg_two(&cfg);
    g_est.sample_rate_hz = 6000u;
    assert_int_equal(rattle_calib_build(&g_est, &g_oil, g_params, 2u, &g_calib, &d),
                     RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_SAMPLE_RATE);
    /* a model-drag pair makes the oil mandatory */
    cfg_two(&cfg);
    g_params[0].drag.mode = 1u;
    g_params[0].drag.f0 = 2000u;
    g_params[0].drag.dm = 40000u;
    g_params[0].drag.density = 870000u;
    g_params[0].drag.area = 3000u;
    g_params[0].drag.depth = 30000u;
    g_params[0].drag.diameter = 100000u;
    g_params[0].drag.volume = 1000000000u;
    g_params[0].drag.radius = 50000u;
    g_oil.nu40 = 1u;
    assert_int_equal(rattle_calib_build(&g_est, &g_oil, g_params, 2u, &g_calib, &d),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_OIL_NU40);
    cfg.calib = &g_calib;
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, &d), RATTLE_ERR_VERSION);
    /* the failed monitor refuses every call */
    rattle_report_t rep[2];
    rattle_q16_t s = 80 << 16;
    assert_int_equal(rattle_monitor_push(&mon, &s, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_set_oil(&mon, 0, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_set_state(&mon, 0u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_gap(&mon, 3u), RATTLE_ERR_STATE);
    rattle_est_out_t eo;
    assert_int_equal(rattle_monitor_est(&mon, &eo), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_push(NULL, &s, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, NULL, 2u, &d), RATTLE_ERR_NULL);
}

static void check_against_ref(const rattle_monitor_t *mon, const rattle_report_t *rep, unsigned i)
{
    rattle_est_out_t eo;
    assert_int_equal(rattle_monitor_est(mon, &eo), RATTLE_OK);
    rattle_ref_gear_t g;
    rattle_ref_gear_from_params(&g_params[i], &g);
    rattle_ref_report_in_t ri = {(double)eo.omega_m / 65536.0, (double)eo.delta_omega / 65536.0,
                                 3.0, 70.0};
    rattle_ref_report_t rr;
    rattle_ref_report_update(&g, NULL, &ri, &rr);
    assert_int_equal(rep->rattle, rr.rattle);
    assert_int_equal(rep->impact_class, rr.klass);
    assert_true(fabs(ldexp((double)rep->v_d, -32) / rr.v_d - 1.0) < 1e-4);
    assert_true(fabs(ldexp((double)rep->rms, -32) / rr.rms - 1.0) < 1e-4);
}

static void test_end_to_end(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pairs[2];
    rattle_monitor_config_t cfg;
    rattle_diag_t d;
    rattle_report_t rep[2];
    cfg_two(&cfg);
    build_two(&cfg);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, &d), RATTLE_OK);
    /* nothing pushed since init: stale */
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_STALE);
    assert_int_equal(rep[0].valid, 0u);
    assert_true(rep[0].status & RATTLE_REPORT_S_STALE);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_oil(&mon, 70 << 16, 1u), RATTLE_OK);
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_NOT_READY);
    assert_int_equal(rep[1].valid, 0u);
    assert_true(rep[1].status & RATTLE_REPORT_S_EST_NOT_VALID);
    push_idle(&mon, 2000u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_OK);
    for (unsigned i = 0; i < 2; i++) {
        assert_int_equal(rep[i].pair, i);
        assert_int_equal(rep[i].valid, RATTLE_REPORT_V_ALL);
        check_against_ref(&mon, &rep[i], i);
    }
    /* pair 1 runs 1.5 times faster than the measured shaft */
    assert_true(fabs((double)rep[1].omega_pinion / (double)rep[0].omega_pinion - 1.5) < 1e-4);
    rattle_est_out_t eo;
    assert_int_equal(rattle_monitor_est(&mon, &eo), RATTLE_OK);
    assert_true(fabs((double)eo.delta_omega / 65536.0 / 12.57 - 1.0) < 0.02);
    assert_int_equal(rattle_monitor_update(&mon, rep, 3u), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_monitor_update(&mon, NULL, 1u), RATTLE_ERR_NULL);
    /* shifting (samples still arriving): nothing valid, and the estimator settles again
     * afterwards */
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_SHIFTING), RATTLE_OK);
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_NOT_READY);
    assert_int_equal(rep[0].valid, 0u);
    assert_true(rep[0].status & RATTLE_REPORT_S_STATE);
    assert_false(rep[0].status & RATTLE_REPORT_S_STALE);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_IN_GEAR), RATTLE_OK);
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_NOT_READY);
    assert_true(rep[0].status & RATTLE_REPORT_S_EST_NOT_VALID);
    push_idle(&mon, 2000u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_OK);
    /* a gap resets the estimator */
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_gap(&mon, 3u), RATTLE_OK);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_NOT_READY);
    assert_int_equal(rep[0].valid, 0u);
    /* an out-of-range state is stored as invalid */
    assert_int_equal(rattle_monitor_set_state(&mon, 7u), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(mon.trans_state, RATTLE_TRANS_INVALID);
    assert_true(pairs[0].updates >= 5u && pairs[0].invalid >= 4u);
}

static void test_calib_path_same_reports(void **state)
{
    (void)state;
    static rattle_calib_t k;
    rattle_monitor_config_t cfg;
    cfg_two(&cfg);
    memset(&k, 0, sizeof(k));
    k.n_pairs = 2u;
    k.est = g_est;
    k.oil = g_oil;
    rattle_diag_t d;
    for (unsigned i = 0; i < 2; i++) {
        assert_int_equal(rattle_gear_coef_init(&g_params[i], &k.pair[i], &d), RATTLE_OK);
    }
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    rattle_monitor_t ma;
    rattle_monitor_t mb;
    rattle_pair_t pa[2];
    rattle_pair_t pb[2];
    build_two(&cfg); /* rattle_calib_build: the same image as the coefficients sealed by hand */
    assert_int_equal(g_calib.crc, k.crc); /* the CRC covers every serialized field */
    assert_int_equal(rattle_monitor_init(&ma, &cfg, pa, 2u, &d), RATTLE_OK);
    rattle_monitor_config_t cc;
    memset(&cc, 0, sizeof(cc));
    cc.calib = &k;
    assert_int_equal(rattle_monitor_init(&mb, &cc, pb, 1u, &d), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_monitor_init(&mb, &cc, pb, 2u, &d), RATTLE_OK);
    rattle_monitor_t *m[2] = {&ma, &mb};
    for (int j = 0; j < 2; j++) {
        assert_int_equal(rattle_monitor_set_state(m[j], RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    }
    for (unsigned i = 0; i < 2500u; i++) {
        double t = (double)i / 1000.0;
        rattle_q16_t s = (rattle_q16_t)lround((90.0 + 8.0 * cos(3.0 * 90.0 * t)) * 65536.0);
        assert_int_equal(rattle_monitor_push(&ma, &s, 1u), RATTLE_OK);
        assert_int_equal(rattle_monitor_push(&mb, &s, 1u), RATTLE_OK);
    }
    rattle_report_t ra[2];
    rattle_report_t rb[2];
    assert_int_equal(rattle_monitor_update(&ma, ra, 2u), RATTLE_OK);
    assert_int_equal(rattle_monitor_update(&mb, rb, 2u), RATTLE_OK);
    for (unsigned i = 0; i < 2; i++) {
        assert_int_equal(ra[i].valid, rb[i].valid);
        assert_true(ra[i].rms == rb[i].rms && ra[i].v_d == rb[i].v_d);
    }
    /* a corrupted image is refused */
    k.pair[0].omega_n ^= 1u;
    assert_int_equal(rattle_monitor_init(&mb, &cc, pb, 2u, &d), RATTLE_ERR_CRC);
}

/* every error reported without a diag pointer, and the remaining argument combinations */
static void test_errors_without_diag(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pairs[2];
    rattle_monitor_config_t cfg;
    cfg_two(&cfg);
    build_two(&cfg);
    assert_int_equal(rattle_monitor_init(NULL, &cfg, pairs, 2u, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 0u, NULL), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 1u, NULL), RATTLE_ERR_CAPACITY);
    g_params[0].stiffness = 1u;
    assert_int_equal(rattle_calib_build(&g_est, &g_oil, g_params, 2u, &g_calib, NULL),
                     RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, NULL), RATTLE_ERR_VERSION);
    cfg.calib = NULL;
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, NULL), RATTLE_ERR_NULL);
    cfg_two(&cfg);
    build_two(&cfg);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, NULL), RATTLE_OK);
    /* oil: invalid, then valid; state: same state twice, then ok -> ok (no reset) */
    assert_int_equal(rattle_monitor_set_oil(&mon, 80 << 16, 0u), RATTLE_OK);
    assert_int_equal(mon.oil_valid, 0);
    assert_int_equal(mon.oil_temp, 0);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(mon.state_changes, 1u);
    push_idle(&mon, 2000u);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_IN_GEAR), RATTLE_OK);
    rattle_report_t rep[2];
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_OK); /* no reset: still valid */
    mon.state_changes = UINT32_MAX;
    pairs[0].updates = UINT32_MAX;
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(mon.state_changes, UINT32_MAX);
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 1u), RATTLE_OK);
    assert_int_equal(pairs[0].updates, UINT32_MAX);
    /* the calibration path without diag, and with a corrupted image */
    static rattle_calib_t k;
    memset(&k, 0, sizeof(k));
    k.n_pairs = 1u;
    k.est = g_est;
    assert_int_equal(rattle_gear_coef_init(&g_params[0], &k.pair[0], NULL), RATTLE_OK);
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    rattle_monitor_config_t cc;
    memset(&cc, 0, sizeof(cc));
    cc.calib = &k;
    assert_int_equal(rattle_monitor_init(&mon, &cc, pairs, 1u, NULL), RATTLE_OK);
    k.crc ^= 1u;
    assert_int_equal(rattle_monitor_init(&mon, &cc, pairs, 1u, NULL), RATTLE_ERR_CRC);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_CRC);
    k.crc ^= 1u;
    k.pair[0].omega_n = 0u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_INCONSISTENT);
    k.pair[0].omega_n = 1u;
    k.pair[0].backlash_q64 = 0u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_OK);
    assert_int_equal(rattle_calib_verify(&k, NULL), RATTLE_ERR_INCONSISTENT);
    k.n_pairs = 0u;
    assert_int_equal(rattle_calib_seal(&k), RATTLE_ERR_CAPACITY);
    /* gear checks without diag */
    rattle_gear_params_t p;
    table1_params(&p);
    p.zeta = 1u;
    assert_int_equal(rattle_gear_check(&p, NULL), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_gear_check(NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_gear_coef_init(&p, NULL, NULL), RATTLE_ERR_NULL);
    table1_params(&p);
    p.drag.mode = 5u;
    assert_int_equal(rattle_gear_check(&p, NULL), RATTLE_ERR_ABOVE_MAX);
    uint32_t rb;
    assert_int_equal(rattle_gear_base_radius(1u, 4000u, 349066u, &rb, NULL), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_gear_base_radius(25u, 4000u, 349066u, &rb, NULL), RATTLE_OK);
    /* report: in NULL, negative mean speed */
    rattle_report_t r;
    assert_int_equal(rattle_report_update(&pairs[0].coef, NULL, NULL, NULL, &r), RATTLE_ERR_NULL);
    rattle_report_in_t in;
    memset(&in, 0, sizeof(in));
    in.omega_m = -1;
    in.speed_valid = 1u;
    in.state_ok = 1u;
    assert_int_equal(rattle_report_update(&pairs[0].coef, NULL, NULL, &in, &r),
                     RATTLE_ERR_NOT_READY);
}

/* A sensor that goes silent: the update after the last sample is valid, every update after it
 * is stale (RATTLE_ERR_STALE, S_STALE, no valid value) until a sample arrives again; an empty
 * push or a refused one (NULL) is no input. */
static void test_silent_sensor(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pairs[2];
    rattle_monitor_config_t cfg;
    rattle_report_t rep[2];
    cfg_two(&cfg);
    build_two(&cfg);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, pairs, 2u, NULL), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_oil(&mon, 70 << 16, 1u), RATTLE_OK);
    push_idle(&mon, 3000u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_OK);
    assert_int_equal(rep[1].valid, RATTLE_REPORT_V_ALL);
    assert_false(rep[1].status & RATTLE_REPORT_S_STALE);
    /* 5 s without a sample at 10 Hz: 50 updates, none valid */
    unsigned stale = 0u;
    for (unsigned k = 0u; k < 50u; k++) {
        assert_int_equal(rattle_monitor_push(&mon, NULL, 0u), RATTLE_OK);
        assert_int_equal(rattle_monitor_push(&mon, NULL, 3u), RATTLE_ERR_NULL);
        const rattle_err_t e = rattle_monitor_update(&mon, rep, 2u);
        for (unsigned i = 0u; i < 2u; i++) {
            assert_int_equal(rep[i].valid, 0u);
            assert_true(rep[i].status & RATTLE_REPORT_S_STALE);
            assert_true(rep[i].status & RATTLE_REPORT_S_EST_NOT_VALID);
        }
        stale += (e == RATTLE_ERR_STALE) ? 1u : 0u;
    }
    print_message("silent sensor: %u of 50 updates stale\n", stale);
    assert_int_equal(stale, 50u);
    assert_true(pairs[0].invalid >= 50u);
    /* samples again: the estimate comes back (the estimator kept its state) */
    push_idle(&mon, 100u);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_OK);
    assert_false(rep[0].status & RATTLE_REPORT_S_STALE);
    /* a gap and a state change are no input either */
    assert_int_equal(rattle_monitor_gap(&mon, 0u), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_IN_GEAR), RATTLE_OK);
    assert_int_equal(rattle_monitor_update(&mon, rep, 2u), RATTLE_ERR_STALE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_end_to_end),
        cmocka_unit_test(test_calib_path_same_reports),
        cmocka_unit_test(test_errors_without_diag),
        cmocka_unit_test(test_silent_sensor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
