/* Estimator unit tests: every configuration field's documented error, the API's NULL/state
 * errors, every bad sample kind's status and counter, gap -> resettle, the quality gate (state
 * UNEXPLAINED), and the private tables and helpers (sine table entries, window sums, the 64-bit
 * helpers, the tracker's guards). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../../lib/src/estimator_internal.h"
#include "est_signal.h"
#include "rattle/advanced/estimator.h"

#define Q16(x) ((rattle_q16_t)((x)*65536.0))

static rattle_est_config_t good_cfg(void)
{
    rattle_est_config_t c = {
        .sample_rate_hz = 1000u,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = Q16(20.0),
        .speed_max = Q16(400.0),
        .step_max = Q16(10.0),
        .avg_periods = 4u,
        .settle_periods = 3u,
    };
    return c;
}

static void expect_field(const rattle_est_config_t *c, rattle_field_t field, rattle_err_t why)
{
    rattle_diag_t d;
    assert_int_equal(rattle_est_check(c, &d), why);
    assert_int_equal(d.field, field);
    assert_int_equal(d.why, why);
    rattle_est_t e;
    assert_int_equal(rattle_est_init(&e, c, &d), why);
    /* an estimator whose init failed refuses every call */
    const rattle_q16_t s = Q16(80.0);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_push(&e, &s, 1u), RATTLE_ERR_STATE);
    /* also a sample equal to the zeroed range and step (the hot path's gate, accept_lim, is 0),
     * several at once, and none */
    const rattle_q16_t zeros[3] = {0, 0, 0};
    assert_int_equal(rattle_est_push(&e, zeros, 3u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_est_push(&e, NULL, 0u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_est_gap(&e, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_est_reset(&e), RATTLE_ERR_STATE);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_STATE);
}

static void test_config_fields(void **state)
{
    (void)state;
    rattle_diag_t d;
    rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_check(&c, &d), RATTLE_OK);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_est_check(NULL, &d), RATTLE_ERR_NULL);

    c = good_cfg();
    c.sample_rate_hz = 499u;
    expect_field(&c, RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_BELOW_MIN);
    c.sample_rate_hz = 5001u;
    expect_field(&c, RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_ABOVE_MAX);
    c = good_cfg();
    c.cylinders = 0u;
    expect_field(&c, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_BELOW_MIN);
    c.cylinders = 17u;
    expect_field(&c, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_ABOVE_MAX);
    c = good_cfg();
    c.strokes = 3u;
    expect_field(&c, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED);
    c.strokes = 0u;
    expect_field(&c, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED);
    c = good_cfg();
    c.speed_min = Q16(1.0) - 1;
    expect_field(&c, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_BELOW_MIN);
    c.speed_min = c.speed_max;
    expect_field(&c, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_ABOVE_MAX);
    c = good_cfg();
    c.speed_max = Q16(1000.0) + 1;
    expect_field(&c, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_ABOVE_MAX);
    /* order 3 at 1 kHz: 4 samples per period down to 2 pi 1000 / 12 = 523.6 rad/s */
    c = good_cfg();
    c.speed_max = Q16(523.0);
    assert_int_equal(rattle_est_check(&c, &d), RATTLE_OK);
    c.speed_max = Q16(524.0);
    expect_field(&c, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT);
    c = good_cfg();
    c.step_max = 0;
    expect_field(&c, RATTLE_FIELD_SPEED_STEP, RATTLE_ERR_BELOW_MIN);
    c.step_max = c.speed_max - c.speed_min + 1;
    expect_field(&c, RATTLE_FIELD_SPEED_STEP, RATTLE_ERR_ABOVE_MAX);
    c = good_cfg();
    c.avg_periods = 0u;
    expect_field(&c, RATTLE_FIELD_AVERAGING, RATTLE_ERR_BELOW_MIN);
    c.avg_periods = 65u;
    expect_field(&c, RATTLE_FIELD_AVERAGING, RATTLE_ERR_ABOVE_MAX);
    c = good_cfg();
    c.settle_periods = 0u;
    expect_field(&c, RATTLE_FIELD_SETTLE, RATTLE_ERR_BELOW_MIN);
    c.settle_periods = 65u;
    expect_field(&c, RATTLE_FIELD_SETTLE, RATTLE_ERR_ABOVE_MAX);
}

static void test_half_order(void **state)
{
    (void)state;
    rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_half_order(&c), 6u); /* 6 cyl 4-stroke: n_o = 3 */
    c.cylinders = 3u;
    assert_int_equal(rattle_est_half_order(&c), 3u); /* n_o = 1.5 */
    c.strokes = 2u;
    assert_int_equal(rattle_est_half_order(&c), 6u);
    c.strokes = 5u;
    assert_int_equal(rattle_est_half_order(&c), 0u);
    assert_int_equal(rattle_est_half_order(NULL), 0u);
}

static void test_null_args(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_out_t o;
    rattle_diag_t d;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(NULL, &c, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_init(&e, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    assert_int_equal(rattle_est_push(NULL, NULL, 0u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_push(&e, NULL, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_push(&e, NULL, 0u), RATTLE_OK);
    assert_int_equal(rattle_est_gap(NULL, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_reset(NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_get(NULL, &o), RATTLE_ERR_NULL);
    assert_int_equal(rattle_est_get(&e, NULL), RATTLE_ERR_NULL);
}

/* feed `count` samples of 83.78 rad/s + 12.57 cos(3 theta) */
static void feed(rattle_est_t *e, est_signal_t *g, uint32_t count)
{
    for (uint32_t i = 0u; i < count; i++) {
        const rattle_q16_t s = est_to_q16(est_signal_next(g));
        assert_int_equal(rattle_est_push(e, &s, 1u), RATTLE_OK);
    }
}

static est_signal_t paper_signal(void)
{
    est_signal_t g;
    memset(&g, 0, sizeof g);
    g.fs = 1000.0;
    g.order = 3.0;
    g.w0 = 83.78;
    g.dw = 12.57;
    g.quant = 0.01;
    g.rng.s = 12345u;
    return g;
}

/* samples until the estimator reports VALID, at most `limit` */
static uint32_t feed_until_valid(rattle_est_t *e, est_signal_t *g, uint32_t limit)
{
    rattle_est_out_t o;
    for (uint32_t i = 1u; i <= limit; i++) {
        feed(e, g, 1u);
        if (rattle_est_get(e, &o) == RATTLE_OK) {
            return i;
        }
        assert_int_not_equal(o.state, RATTLE_EST_VALID);
        assert_int_equal(o.omega_m, 0);
        assert_int_equal(o.delta_omega, 0);
        assert_int_equal(o.quality, 0);
    }
    return 0u;
}

static void expect_valid_near(const rattle_est_t *e, double dw)
{
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(e, &o), RATTLE_OK);
    assert_int_equal(o.state, RATTLE_EST_VALID);
    assert_true(fabs(o.delta_omega / 65536.0 - dw) < 0.01 * dw);
    assert_true(fabs(o.omega_m / 65536.0 - 83.78) < 0.05);
    assert_true(o.quality > 60000u);
}

static void test_settle_then_valid(void **state)
{
    (void)state;
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_SETTLING);
    est_signal_t g = paper_signal();
    /* period 2 pi / (3 * 83.78) = 25 ms = 25 samples; settling 3 engine cycles (the minimum),
     * then one period as the window's rising edge and the 2-cycle window (avg_periods 4 rounded
     * up to whole cycles, at least 2): valid with the first sample after period 31 */
    assert_int_equal(rattle_est_settle_cycles(&c), 3u);
    assert_int_equal(rattle_est_window_cycles(&c), 2u);
    const uint32_t n = feed_until_valid(&e, &g, 2000u);
    assert_true(n > 30u * 25u && n < 32u * 25u);
    expect_valid_near(&e, g.dw);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_int_equal(o.counters.outputs, 1u);
    assert_int_equal(o.counters.samples, n);
    assert_int_equal(o.counters.resets, 0u);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_NONE);
    assert_int_equal(o.periods, 31u);
    assert_int_equal(o.counters.unexplained, 0u);
}

/* Window and settling lengths in engine cycles for other configurations. */
static void test_cycles(void **state)
{
    (void)state;
    rattle_est_config_t c = good_cfg();
    c.avg_periods = 13u; /* 13 periods of a 6-cylinder: 3 cycles */
    c.settle_periods = 40u;
    assert_int_equal(rattle_est_window_cycles(&c), 3u);
    assert_int_equal(rattle_est_settle_cycles(&c), 7u);
    c.cylinders = 1u;
    c.avg_periods = 64u;
    assert_int_equal(rattle_est_window_cycles(&c), 64u);
    c.cylinders = 16u;
    c.avg_periods = 1u;
    c.settle_periods = 1u;
    assert_int_equal(rattle_est_window_cycles(&c), RATTLE_EST_WINDOW_CYCLES_MIN);
    assert_int_equal(rattle_est_settle_cycles(&c), RATTLE_EST_SETTLE_CYCLES_MIN);
    c.cylinders = 17u;
    assert_int_equal(rattle_est_window_cycles(&c), 0u);
    assert_int_equal(rattle_est_settle_cycles(&c), 0u);
    c.cylinders = 0u;
    assert_int_equal(rattle_est_window_cycles(&c), 0u);
    assert_int_equal(rattle_est_settle_cycles(&c), 0u);
    assert_int_equal(rattle_est_window_cycles(NULL), 0u);
    assert_int_equal(rattle_est_settle_cycles(NULL), 0u);
}

/* after a fault the estimator reports `st`, counts it, and becomes valid again by itself */
static void expect_fault_then_resettle(rattle_est_t *e, est_signal_t *g, rattle_est_state_t st,
                                       rattle_est_fault_t why)
{
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, st);
    assert_int_equal(o.last_fault, why);
    assert_int_equal(o.periods, 0u);
    assert_int_equal(o.omega_m, 0);
    assert_int_equal(o.delta_omega, 0);
    const uint32_t n = feed_until_valid(e, g, 2000u);
    assert_true(n > 30u * 25u && n < 32u * 25u);
    expect_valid_near(e, g->dw);
}

static void valid_estimator(rattle_est_t *e, est_signal_t *g)
{
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(e, &c, NULL), RATTLE_OK);
    *g = paper_signal();
    assert_true(feed_until_valid(e, g, 2000u) > 0u);
}

static void test_missing_sample(void **state)
{
    (void)state;
    rattle_est_t e;
    est_signal_t g;
    valid_estimator(&e, &g);
    const rattle_q16_t miss[3] = {RATTLE_SAMPLE_MISSING, RATTLE_SAMPLE_MISSING,
                                  RATTLE_SAMPLE_MISSING};
    assert_int_equal(rattle_est_push(&e, miss, 3u), RATTLE_OK);
    rattle_est_out_t o;
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.missing, 3u);
    assert_int_equal(o.counters.gap_events, 1u); /* one run */
    assert_int_equal(o.counters.resets, 1u);
    expect_fault_then_resettle(&e, &g, RATTLE_EST_GAP, RATTLE_EST_FAULT_MISSING);
    /* a second, separate run is a second event */
    assert_int_equal(rattle_est_push(&e, miss, 1u), RATTLE_OK);
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.gap_events, 2u);
    assert_int_equal(o.counters.missing, 4u);
}

static void test_gap_call(void **state)
{
    (void)state;
    rattle_est_t e;
    est_signal_t g;
    valid_estimator(&e, &g);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_gap(&e, 0u), RATTLE_OK); /* nothing lost: no effect */
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_int_equal(rattle_est_gap(&e, 6u), RATTLE_OK);
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.missing, 6u);
    assert_int_equal(o.counters.gap_events, 1u);
    assert_int_equal(o.counters.resets, 1u);
    g.t += 6.0 / g.fs; /* the samples really were lost */
    expect_fault_then_resettle(&e, &g, RATTLE_EST_GAP, RATTLE_EST_FAULT_GAP);
}

static void test_implausible(void **state)
{
    (void)state;
    const struct {
        double value; /* rad/s, or < -1 for "step from the previous sample by +14 rad/s" */
        rattle_est_fault_t why;
    } cases[] = {
        {19.99, RATTLE_EST_FAULT_LOW},
        {400.01, RATTLE_EST_FAULT_HIGH},
        {-2.0, RATTLE_EST_FAULT_STEP},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        rattle_est_t e;
        est_signal_t g;
        valid_estimator(&e, &g);
        rattle_q16_t s = Q16(cases[k].value);
        if (cases[k].value < -1.0) {
            s = est_to_q16(est_signal_next(&g) + 14.0);
        }
        assert_int_equal(rattle_est_push(&e, &s, 1u), RATTLE_OK);
        rattle_est_out_t o;
        (void)rattle_est_get(&e, &o);
        assert_int_equal(o.counters.low, cases[k].why == RATTLE_EST_FAULT_LOW ? 1u : 0u);
        assert_int_equal(o.counters.high, cases[k].why == RATTLE_EST_FAULT_HIGH ? 1u : 0u);
        assert_int_equal(o.counters.step, cases[k].why == RATTLE_EST_FAULT_STEP ? 1u : 0u);
        assert_int_equal(o.counters.resets, 1u);
        assert_int_equal(o.counters.missing, 0u);
        expect_fault_then_resettle(&e, &g, RATTLE_EST_IMPLAUSIBLE, cases[k].why);
    }
}

static void test_step_limit_exact(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    const rattle_q16_t ok[3] = {Q16(100.0), Q16(100.0) + c.step_max, Q16(100.0)};
    assert_int_equal(rattle_est_push(&e, ok, 3u), RATTLE_OK);
    rattle_est_out_t o;
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.step, 0u);
    assert_int_equal(o.counters.samples, 3u);
    const rattle_q16_t bad[2] = {Q16(100.0) - c.step_max - 1, Q16(100.0)};
    assert_int_equal(rattle_est_push(&e, bad, 2u), RATTLE_OK);
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.step, 1u);
    assert_int_equal(o.state, RATTLE_EST_IMPLAUSIBLE);
    assert_int_equal(o.counters.samples, 4u); /* the sample after the fault restarts tracking */
}

static void test_faults_while_reset(void **state)
{
    (void)state;
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    /* bad samples before any good one: counted, but no running tracker to reset */
    const rattle_q16_t s[4] = {RATTLE_SAMPLE_MISSING, Q16(5.0), Q16(500.0), RATTLE_SAMPLE_MISSING};
    assert_int_equal(rattle_est_push(&e, s, 4u), RATTLE_OK);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.counters.missing, 2u);
    assert_int_equal(o.counters.gap_events, 2u); /* interrupted by other faults */
    assert_int_equal(o.counters.low, 1u);
    assert_int_equal(o.counters.high, 1u);
    assert_int_equal(o.counters.resets, 0u);
    assert_int_equal(o.counters.samples, 0u);
    assert_int_equal(o.state, RATTLE_EST_GAP);
}

static void test_reset(void **state)
{
    (void)state;
    rattle_est_t e;
    est_signal_t g;
    valid_estimator(&e, &g);
    assert_int_equal(rattle_est_reset(&e), RATTLE_OK);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_SETTLING);
    assert_int_equal(o.counters.resets, 1u);
    const uint32_t n = feed_until_valid(&e, &g, 2000u);
    assert_true(n > 30u * 25u && n < 32u * 25u);
    expect_valid_near(&e, g.dw);
}

/* Inputs the engine-order model cannot explain are judged, not published: white noise alone
 * (no order component) and a chirp give windows of quality below RATTLE_EST_QUALITY_MIN, state
 * UNEXPLAINED (RATTLE_ERR_NOT_READY, values 0 but the quality), counted; the paper's signal
 * gives quality near 1. */
static void expect_unexplained(est_signal_t *g)
{
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    uint32_t seen = 0u;
    uint32_t judged = 0u;
    for (uint32_t k = 0u; k < 3000u; k++) {
        feed(&e, g, 1u);
        rattle_est_out_t o;
        const rattle_err_t err = rattle_est_get(&e, &o);
        assert_int_not_equal(err, RATTLE_OK);
        if (o.counters.outputs != seen) {
            seen = o.counters.outputs;
            judged++;
            assert_int_equal(err, RATTLE_ERR_NOT_READY);
            assert_int_equal(o.state, RATTLE_EST_UNEXPLAINED);
            assert_int_equal(o.omega_m, 0);
            assert_int_equal(o.delta_omega, 0);
            assert_true(o.quality < RATTLE_EST_QUALITY_MIN);
            assert_int_equal(o.counters.unexplained, o.counters.outputs);
            print_message("  window %u: quality %.4f\n", seen, o.quality / 65536.0);
        }
    }
    assert_true(judged >= 5u);
}

static void test_quality_gate(void **state)
{
    (void)state;
    est_signal_t g = paper_signal();
    g.dw = 0.0;
    g.noise = 0.5;
    print_message("white noise 0.5 rad/s, no order component:\n");
    expect_unexplained(&g);
    g = paper_signal();
    g.dw = 0.0;
    g.chirp_amp = 12.57;
    g.chirp_f0 = 30.0;
    g.chirp_rate = 10.0;
    print_message("chirp 30 Hz + 10 Hz/s (the firing order at 40 Hz):\n");
    expect_unexplained(&g);
    /* and the paper's signal is near 1 */
    rattle_est_t e2;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e2, &c, NULL), RATTLE_OK);
    est_signal_t g2 = paper_signal();
    assert_true(feed_until_valid(&e2, &g2, 2000u) > 0u);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e2, &o), RATTLE_OK);
    print_message("paper's signal (12.57 rad/s at order 3, 0.01 rad/s quantization): quality "
                  "%.4f\n",
                  o.quality / 65536.0);
    assert_true(o.quality > 65000u);
}

/* Garbage that passes the plausibility checks (uniform over the whole speed range, step_max =
 * the whole span): no undefined behaviour (the sanitize preset runs this), outputs stay in range.
 */
static void test_random_in_range(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_config_t c = good_cfg();
    c.sample_rate_hz = 5000u;
    c.cylinders = 1u;
    c.strokes = 4u; /* half order: the longest periods */
    c.speed_min = Q16(1.0);
    c.speed_max = Q16(1000.0);
    c.step_max = c.speed_max - c.speed_min;
    c.avg_periods = 1u;
    c.settle_periods = 1u;
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    est_rng_t r = {7u};
    uint32_t valid = 0u;
    for (uint32_t k = 0u; k < 400000u; k++) {
        const double u = est_urand(&r);
        /* mostly slow samples (long periods), sometimes anywhere in the range */
        const double w = (k % 1000u < 900u) ? 1.0 + 20.0 * u : 1.0 + 999.0 * u;
        const rattle_q16_t s = est_to_q16(w);
        assert_int_equal(rattle_est_push(&e, &s, 1u), RATTLE_OK);
        rattle_est_out_t o;
        if (rattle_est_get(&e, &o) == RATTLE_OK) {
            valid++;
            assert_true(o.omega_m >= c.speed_min && o.omega_m <= c.speed_max);
            assert_true(o.delta_omega >= 0 && o.delta_omega <= Q16(1024.0));
        }
    }
    rattle_est_out_t o;
    (void)rattle_est_get(&e, &o);
    print_message("random in-range input: %u valid polls, %u outputs, %u resets\n", valid,
                  o.counters.outputs, o.counters.resets);
    assert_int_equal(o.counters.samples, 400000u);
    assert_true(o.counters.outputs > 0u);
}

/* The window helpers: the window mean rounds, refuses an empty weight and saturates; the
 * 64-bit multiply-shift is exact against a 128-bit product; a window's weights add up to the
 * exact number of samples of its periods (linear edges, partition of unity between windows). */
static void test_window_helpers(void **state)
{
    (void)state;
    assert_int_equal(rattle_est_win_mean(12345, 0), 0);
    assert_int_equal(rattle_est_win_mean(12345, -65536), 0);
    assert_int_equal(rattle_est_win_mean(Q16(83.78) * 100, 100 * 65536), Q16(83.78));
    assert_int_equal(rattle_est_win_mean(-Q16(2.5) * 7, 7 * 65536), -Q16(2.5));
    assert_int_equal(rattle_est_win_mean((int64_t)1 << 49, 65536), INT32_MAX);
    assert_int_equal(rattle_est_win_mean(-((int64_t)1 << 49), 65536), -INT32_MAX);
    est_rng_t r = {0x12345u};
    for (uint32_t k = 0u; k < 100000u; k++) {
        (void)est_urand(&r);
        const int64_t b = (int64_t)(r.s >> 2) * (((k & 1u) != 0u) ? 1 : -1);
        (void)est_urand(&r);
        const uint32_t a = (uint32_t)(r.s >> 32);
        const __int128 exact = ((__int128)b * a) >> 32;
        assert_true(rattle_est_mulshr32(b, a) == (int64_t)exact);
    }
    /* two periods of 25 and 24 samples through a 1-period window: the window's weight is the
     * exact sample count between the phase wraps of its two edges */
    rattle_est_win_t w = {0};
    rattle_est_sums_t plain = {25 * 65536, 0, 0, 0};
    rattle_est_sums_t edge = {12 * 65536, 0, 0, 0};
    rattle_est_sums_t out = {0, 0, 0, 0};
    assert_false(rattle_est_win_add(&w, &plain, &edge, 1u, &out));
    assert_int_equal(w.blocks, 1u);
    plain.cnt = 24 * 65536;
    edge.cnt = 11 * 65536;
    assert_true(rattle_est_win_add(&w, &plain, &edge, 1u, &out));
    assert_int_equal(out.cnt, (12 + 24 - 11) * 65536);
    assert_int_equal(w.blocks, 1u);
    assert_int_equal(w.cnt, 11 * 65536);
}

/* The per-period path's inline divisions against C's: rattle_est_udiv16() for every 16-bit
 * divisor class, rattle_est_sdiv32() on both sides of its 16-bit path (truncation toward zero
 * for either sign), rattle_est_dphi_of() = rattle_est_dphi(); and an inner period of a window
 * of two (rattle_est_win_add()'s inline path) between its two edges. */
static void test_inline_divisions(void **state)
{
    (void)state;
    est_rng_t r = {0x9E3779B9u};
    const uint32_t dens[] = {1u,     2u,     3u,      80u,         255u,       4096u,
                             65535u, 65536u, 100000u, 0x7FFFFFFFu, 0xFFFFFFFFu};
    for (uint32_t k = 0u; k < 20000u; k++) {
        (void)est_urand(&r);
        const uint64_t num = r.s >> (k % 40u);
        const uint32_t d = dens[k % (sizeof dens / sizeof dens[0])];
        if (d <= 0xFFFFu) {
            assert_true(rattle_est_udiv16(num, d) == num / d);
        }
        const int64_t a = (int64_t)(num >> 1) * (((k & 1u) != 0u) ? -1 : 1);
        assert_true(rattle_est_sdiv32(a, d) == a / (int64_t)d);
    }
    assert_true(rattle_est_udiv16(UINT64_MAX, 65535u) == UINT64_MAX / 65535u);
    assert_true(rattle_est_sdiv32(INT64_MAX, 7u) == INT64_MAX / 7);
    assert_true(rattle_est_sdiv32(-INT64_MAX, 100000u) == -INT64_MAX / 100000);
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    for (rattle_q16_t w = RATTLE_EST_SPEED_MIN_LOW; w <= c.speed_max; w += 65537) {
        assert_int_equal(rattle_est_dphi_of(e.k_phase, w), rattle_est_dphi(&e, w));
    }
    rattle_est_win_t win = {0};
    const rattle_est_sums_t plain = {25 * 65536, 25, 2, 3};
    const rattle_est_sums_t edge = {12 * 65536, 12, 1, 1};
    rattle_est_sums_t out = {0, 0, 0, 0};
    assert_false(rattle_est_win_add(&win, &plain, &edge, 2u, &out)); /* rising edge */
    assert_false(rattle_est_win_add(&win, &plain, &edge, 2u, &out)); /* inner */
    assert_int_equal(win.blocks, 2u);
    assert_int_equal(win.cnt, (12 + 25) * 65536);
    assert_true(rattle_est_win_add(&win, &plain, &edge, 2u, &out)); /* falling edge */
    assert_int_equal(out.cnt, (12 + 25 + 25 - 12) * 65536);
    assert_int_equal(out.sw, 12 + 25 + 25 - 12);
    assert_int_equal(out.sc, 1 + 2 + 2 - 1);
    assert_int_equal(out.ss, 1 + 3 + 3 - 1);
    assert_int_equal(win.blocks, 1u);
}

static void test_counters_saturate(void **state)
{
    (void)state;
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    e.counters.missing = UINT32_MAX - 2u; /* white-box: as after a very long run */
    assert_int_equal(rattle_est_gap(&e, 5u), RATTLE_OK);
    rattle_est_out_t o;
    (void)rattle_est_get(&e, &o);
    assert_int_equal(o.counters.missing, UINT32_MAX);
    assert_int_equal(o.counters.gap_events, 1u);
    /* a bad configuration with no diag still returns its error */
    rattle_est_config_t bad = good_cfg();
    bad.avg_periods = 0u;
    assert_int_equal(rattle_est_check(&bad, NULL), RATTLE_ERR_BELOW_MIN);
    bad = good_cfg();
    bad.cylinders = 17u;
    assert_int_equal(rattle_est_half_order(&bad), 0u);
    bad.cylinders = 0u;
    assert_int_equal(rattle_est_half_order(&bad), 0u);
}

/* A long run: outputs keep coming and stay accurate. */
static void test_long_run(void **state)
{
    (void)state;
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    est_signal_t g = paper_signal();
    feed(&e, &g, 20000u); /* 20 s, ~800 periods */
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_true(o.periods > 700u);
    assert_true(o.counters.outputs > 60u); /* one per 12 periods after 31 */
    assert_int_equal(o.counters.unexplained, 0u);
    expect_valid_near(&e, g.dw);
}

/* Mean speed just above speed_min and falling: the prediction is held at speed_min, samples
 * below it are rejected as LOW. */
static void test_near_speed_min(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_config_t c = good_cfg();
    c.speed_min = Q16(80.0);
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    est_signal_t g = paper_signal();
    g.w0 = 83.0;
    g.dw = 0.5;
    g.drift = -5.0;
    feed(&e, &g, 2000u);
    rattle_est_out_t o;
    (void)rattle_est_get(&e, &o);
    assert_true(o.counters.low > 0u);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_LOW);
}

/* White-box: whatever the ring holds (absurd cycle means from a tracker gone wrong), the
 * per-period update keeps the phase increment below a quarter turn, the baseline in
 * [0, speed_max] and its slope bounded by the speed span. */
static void test_period_guards(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_config_t c = good_cfg();
    c.step_max = c.speed_max - c.speed_min;
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    const rattle_q16_t s0 = Q16(100.0);
    assert_int_equal(rattle_est_push(&e, &s0, 1u), RATTLE_OK);
    const uint32_t hi22 = (uint32_t)c.speed_max << 6; /* the baseline's Q10.22 */
    const double means[] = {399.0, 21.0, 200.0, 390.0};
    for (size_t k = 0; k < sizeof means / sizeof means[0]; k++) {
        /* a full ring of periods at the given mean, the previous cycle mean at the other end */
        for (uint32_t i = 0u; i <= c.cylinders; i++) {
            e.ring[i].n = 25u;
            e.ring[i].sw = (int64_t)Q16(means[k]) * 25;
            e.ring[i].swe = (int64_t)Q16(means[k]) * 12;
            e.ring[i].ne = 12 * 65536;
            e.ring[i].cm = Q16(420.0 - means[k]);
            e.ring[i].c_cm = e.t * 2u - 300u;
        }
        e.blocks = 40u;
        /* the last case: a baseline above speed_max (a state gone wrong) is pulled back */
        e.base = (k == 3u) ? (hi22 + 4096u) : 0u;
        /* the tracker's cycle sums as the periods above give them; a closing block of 25 */
        e.cyc_sw = (int64_t)Q16(means[k]) * 25 * (int64_t)(c.cylinders + 1u);
        e.cyc_n = 25u * (c.cylinders + 1u);
        e.phase0 = 0u;
        e.phase = 24u * e.dphi;
        e.periods = (k == 3u) ? UINT32_MAX : 0u; /* the last case: the count saturates */
        rattle_est_period_end(&e, 0u);
        assert_int_equal(e.periods, (k == 3u) ? UINT32_MAX : 1u);
        assert_true(e.dphi > 0u && e.dphi <= 0x40000000u);
        assert_true(e.base <= hi22);
        /* the baseline after the longest next period (round(2^32 / dphi) + 1 samples): inside
         * the speed range but for the slope's truncation (1 LSB per sample) */
        const int64_t n_max = (int64_t)((4294967296.0 + e.dphi / 2u) / e.dphi) + 1;
        const int64_t end = (int64_t)e.base + ((int64_t)e.base_step * n_max);
        assert_true(end >= ((int64_t)c.speed_min << 6) - n_max);
        assert_true(end <= (int64_t)hi22);
        assert_int_equal(e.sum_w, 0);
    }
}

static void test_sine_table(void **state)
{
    (void)state;
    for (uint32_t i = 0u; i < RATTLE_EST_TABLE_LEN; i++) {
        const double want = round(32767.0 * sin(EST_TWO_PI * (i + 0.5) / RATTLE_EST_TABLE_BINS));
        assert_int_equal(rattle_est_sin_q15[i], (int16_t)want);
    }
    /* the quarter-wave symmetry gives exactly the rounded sin and cos of every full-turn bin */
    for (uint32_t b = 0u; b < RATTLE_EST_TABLE_BINS; b++) {
        const double ph = EST_TWO_PI * (b + 0.5) / RATTLE_EST_TABLE_BINS;
        assert_int_equal(rattle_est_table_sin(b), (int32_t)round(32767.0 * sin(ph)));
        assert_int_equal(rattle_est_table_sin(b + RATTLE_EST_TABLE_COS),
                         (int32_t)round(32767.0 * cos(ph)));
        /* the edge input's direct lookups of the full turn (the table's last quarters) */
        assert_int_equal(rattle_est_sin_q15[b], rattle_est_table_sin(b));
        assert_int_equal(rattle_est_sin_q15[b + RATTLE_EST_TABLE_COS],
                         rattle_est_table_sin(b + RATTLE_EST_TABLE_COS));
    }
}

/* Feed until the harmonics' schedule is in state st (1 armed, 2 measuring), at most limit. */
static void feed_until_harm(rattle_est_t *e, est_signal_t *g, uint8_t st, uint32_t limit)
{
    for (uint32_t i = 0u; (i < limit) && (e->harm != st); i++) {
        feed(e, g, 1u);
    }
    assert_int_equal(e->harm, st);
}

/* The harmonics ratio (estimator_harm.c): measured in the last settling cycle, so the first
 * valid output has it; again one cycle every RATTLE_EST_HARM_PERIODS periods (the hot path adds
 * to the harmonic sums in that cycle only, e->slow); 0 while not valid; a fault inside the
 * measured cycle stops it; a ratio beyond the format saturates; frames of several samples through
 * the measured cycle. */
static void test_harmonics(void **state)
{
    (void)state;
    const rattle_est_config_t c = good_cfg();
    rattle_est_t e;
    est_signal_t g = paper_signal();
    g.n_extra = 1u; /* 2nd harmonic at 2 rad/s: h = 2 x 2 / 12.57 = 0.318 */
    g.extra[0].order = 6.0;
    g.extra[0].amp = 2.0;
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.harmonics, 0u);
    assert_true(feed_until_valid(&e, &g, 2000u) > 0u);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    const double h_true = 2.0 * 2.0 / 12.57;
    print_message("first valid output: h %.4f (true %.4f)\n", o.harmonics / 4096.0, h_true);
    assert_true(fabs(o.harmonics / 4096.0 - h_true) < 0.01);
    /* the next measurement: armed, measured over a cycle, back on the hot path */
    assert_int_equal(e.harm, 0u);
    assert_true(e.harm_wait > RATTLE_EST_HARM_ARM);
    feed_until_harm(&e, &g, 1u, RATTLE_EST_HARM_PERIODS * 30u);
    assert_int_equal(e.slow & RATTLE_EST_SLOW_HARM, 0u); /* armed: nothing measured yet */
    feed_until_harm(&e, &g, 2u, 100u);
    assert_int_equal(e.slow & RATTLE_EST_SLOW_HARM, RATTLE_EST_SLOW_HARM);
    /* frames of 3 samples until the measured cycle closes */
    for (uint32_t i = 0u; (i < 200u) && (e.harm != 0u); i++) {
        rattle_q16_t f[3];
        for (int k = 0; k < 3; k++) {
            f[k] = est_to_q16(est_signal_next(&g));
        }
        assert_int_equal(rattle_est_push(&e, f, 3u), RATTLE_OK);
    }
    assert_int_equal(e.harm, 0u);
    assert_int_equal(e.slow & RATTLE_EST_SLOW_HARM, 0u); /* the hot path's plain step again */
    assert_int_equal(e.harm_wait, RATTLE_EST_HARM_PERIODS - c.cylinders - 1u);
    feed(&e, &g, 400u);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_true(fabs(o.harmonics / 4096.0 - h_true) < 0.01);
    /* a missing sample inside the measured cycle: a gap, the measurement stopped */
    feed_until_harm(&e, &g, 2u, RATTLE_EST_HARM_PERIODS * 30u);
    const rattle_q16_t miss = RATTLE_SAMPLE_MISSING;
    assert_int_equal(rattle_est_push(&e, &miss, 1u), RATTLE_OK);
    assert_int_equal(e.harm, 0u);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_GAP);
    assert_int_equal(o.harmonics, 0u);
    assert_true(feed_until_valid(&e, &g, 2000u) > 0u);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_true(fabs(o.harmonics / 4096.0 - h_true) < 0.01);
    /* the ratio's format: beyond 16 it saturates; dw = 0 divides by 1 */
    e.harm_amp = Q16(20.0);
    assert_int_equal(rattle_est_harm_ratio(&e, (uint32_t)Q16(1.0)), RATTLE_EST_HARMONICS_MAX);
    assert_int_equal(rattle_est_harm_ratio(&e, (uint32_t)Q16(2.0)), 40960u);
    e.harm_amp = 3;
    assert_int_equal(rattle_est_harm_ratio(&e, 0u), 3u * 4096u); /* 3 LSB over 1 LSB */
    e.harm_amp = 0;
    assert_int_equal(rattle_est_harm_ratio(&e, 0u), 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_fields),      cmocka_unit_test(test_half_order),
        cmocka_unit_test(test_null_args),          cmocka_unit_test(test_settle_then_valid),
        cmocka_unit_test(test_missing_sample),     cmocka_unit_test(test_gap_call),
        cmocka_unit_test(test_implausible),        cmocka_unit_test(test_step_limit_exact),
        cmocka_unit_test(test_faults_while_reset), cmocka_unit_test(test_reset),
        cmocka_unit_test(test_quality_gate),       cmocka_unit_test(test_random_in_range),
        cmocka_unit_test(test_window_helpers),     cmocka_unit_test(test_inline_divisions),
        cmocka_unit_test(test_counters_saturate),  cmocka_unit_test(test_cycles),
        cmocka_unit_test(test_long_run),           cmocka_unit_test(test_near_speed_min),
        cmocka_unit_test(test_period_guards),      cmocka_unit_test(test_sine_table),
        cmocka_unit_test(test_harmonics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
