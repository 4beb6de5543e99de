/* Estimator unit tests: every configuration field's documented error, the API's NULL/state
 * errors, every bad sample kind's status and counter, gap -> resettle, and the private tables
 * and helpers (sine table entries, per-block sincos). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "../../lib/src/estimator_internal.h"
#include "est_signal.h"
#include "rattle/estimator.h"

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
    expect_field(&c, RATTLE_FIELD_STROKES, RATTLE_ERR_INCONSISTENT);
    c.strokes = 0u;
    expect_field(&c, RATTLE_FIELD_STROKES, RATTLE_ERR_INCONSISTENT);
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
    /* period 2 pi / (3 * 83.78) = 25 ms = 25 samples; valid after 3 + 4 periods */
    const uint32_t n = feed_until_valid(&e, &g, 1000u);
    assert_true(n > 6u * 25u && n < 9u * 25u);
    expect_valid_near(&e, g.dw);
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    assert_int_equal(o.counters.outputs, 1u);
    assert_int_equal(o.counters.samples, n);
    assert_int_equal(o.counters.resets, 0u);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_NONE);
    assert_true(o.periods >= 7u);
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
    const uint32_t n = feed_until_valid(e, g, 1000u);
    assert_true(n > 6u * 25u && n < 9u * 25u);
    expect_valid_near(e, g->dw);
}

static void valid_estimator(rattle_est_t *e, est_signal_t *g)
{
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(e, &c, NULL), RATTLE_OK);
    *g = paper_signal();
    assert_true(feed_until_valid(e, g, 1000u) > 0u);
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
    const uint32_t n = feed_until_valid(&e, &g, 1000u);
    assert_true(n > 6u * 25u && n < 9u * 25u);
    expect_valid_near(&e, g.dw);
}

static void test_quality_noise_only(void **state)
{
    (void)state;
    /* no order component, white noise of 0.5 rad/s: the fit finds only noise, quality low */
    rattle_est_t e;
    const rattle_est_config_t c = good_cfg();
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    est_signal_t g = paper_signal();
    g.dw = 0.0;
    g.noise = 0.5;
    assert_true(feed_until_valid(&e, &g, 1000u) > 0u);
    rattle_est_out_t o;
    assert_int_equal(rattle_est_get(&e, &o), RATTLE_OK);
    print_message("noise only: delta_omega %.4f rad/s, quality %.4f\n", o.delta_omega / 65536.0,
                  o.quality / 65536.0);
    assert_true(o.quality < 65536u / 4u);
    assert_true(o.delta_omega < Q16(0.5));
    /* and the paper's signal is near 1 */
    rattle_est_t e2;
    assert_int_equal(rattle_est_init(&e2, &c, NULL), RATTLE_OK);
    est_signal_t g2 = paper_signal();
    assert_true(feed_until_valid(&e2, &g2, 1000u) > 0u);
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
            assert_true(o.omega_m >= 0 && o.omega_m <= Q16(1100.0));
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

/* rattle_est_fit_block() refuses blocks that are not one excitation period, and saturates
 * instead of overflowing on absurd sums (white-box: the hot path never builds such blocks). */
static void test_fit_guards(void **state)
{
    (void)state;
    rattle_q16_t mean = 123;
    rattle_q16_t amp = 456;
    uint16_t q = 789u;
    rattle_est_block_t b;
    memset(&b, 0, sizeof b);
    b.n = 3u; /* too short */
    b.dphi = 0x50000000u;
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 25u;
    b.dphi = 0u; /* no phase advance */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 4u;
    b.dphi = 0x90000000u; /* more than half a turn per sample */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 25u;
    b.dphi = 1000u; /* 25 samples far shorter than one period */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 4u;
    b.dphi = 1u; /* sin(dphi / 2) rounds to 0 */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 25u;
    b.dphi = 245700000u; /* 1.43 turns: on a negative lobe of sin(n x) / sin(x) */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 4u;
    b.dphi = 66u; /* 4 samples, almost no phase: degenerate */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    b.n = 4u;
    b.dphi = 0x10000000u; /* 4 samples over a quarter period: ill-conditioned */
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
    assert_int_equal(mean, 123);
    assert_int_equal(amp, 456);
    assert_int_equal(q, 789u);
    /* a valid period, all sums zero: amplitude 0, quality 0 */
    b.n = 25u;
    b.dphi = (uint32_t)(4294967296.0 / 24.6);
    b.phase0 = 1000u;
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 1);
    assert_int_equal(amp, 0);
    assert_int_equal(q, 0u);
    assert_int_equal(mean, 0);
    /* absurd sums: inputs held to the hot path's bounds, outputs bounded, no overflow (the
     * sanitize preset runs this) */
    b.sum_xc = (int64_t)1 << 56;
    b.sum_xs = -((int64_t)1 << 56);
    b.sum_x = 25 * ((int64_t)1 << 31);
    b.base0 = (int64_t)1 << 62;
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 1);
    assert_true(mean > Q16(1000.0) && mean < Q16(4096.0));
    assert_true(amp > Q16(1000.0) && amp <= Q16(1449.0)); /* a, b clamped at 1024 rad/s */
    b.sum_xc = -((int64_t)1 << 56);
    b.sum_xs = (int64_t)1 << 56;
    b.sum_x = -25 * ((int64_t)1 << 31);
    b.base0 = -((int64_t)1 << 62);
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 1);
    assert_true(mean < Q16(-1000.0) && mean > Q16(-4096.0));
    assert_true(amp > Q16(1000.0) && amp <= Q16(1449.0));
    /* inconsistent running sums and a huge block count */
    b.sum_px = INT64_MAX;
    b.sum_xx = UINT64_MAX;
    b.base_step = INT64_MIN + 1;
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 1);
    b.n = 70000u;
    assert_int_equal(rattle_est_fit_block(&b, &mean, &amp, &q), 0);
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

/* A long run: the block counter saturates (255), outputs keep coming and stay accurate. */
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
    assert_true(o.counters.outputs > 150u);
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

/* White-box: the per-period update bounds the slope by the speed span, keeps the prediction in
 * [speed_min, speed_max] and the baseline in [0, speed_max], whatever the block means were. */
static void test_period_guards(void **state)
{
    (void)state;
    rattle_est_t e;
    rattle_est_config_t c = good_cfg();
    c.step_max = c.speed_max - c.speed_min;
    assert_int_equal(rattle_est_init(&e, &c, NULL), RATTLE_OK);
    const rattle_q16_t s0 = Q16(100.0);
    assert_int_equal(rattle_est_push(&e, &s0, 1u), RATTLE_OK);
    const int64_t hi48 = (int64_t)c.speed_max * ((int64_t)1 << 32);
    const struct {
        double m1, m2;
        uint32_t n1, n2;
        uint32_t periods;
    } cases[] = {
        {399.0, 21.0, 4u, 4u, 7u},              /* jump up: slope clamped, prediction at max */
        {21.0, 399.0, 4u, 4u, 7u},              /* jump down: prediction at min */
        {200.0, 150.0, 0u, 60000u, UINT32_MAX}, /* n1 = 0 guard, periods saturate */
        {390.0, 380.0, 30u, 30u, 7u},           /* baseline would leave [0, speed_max] */
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        e.blocks = 5u;
        e.mean1 = Q16(cases[k].m1);
        e.mean2 = Q16(cases[k].m2);
        e.n1 = cases[k].n1;
        e.n2 = cases[k].n2;
        e.periods = cases[k].periods;
        e.slope = (k == 3u) ? hi48 / 8 : 0; /* steep slope carried over */
        /* one clean period of zero sums at the current increment: the fit succeeds */
        e.phase0 = 0u;
        e.n = (uint32_t)(4294967296.0 / (double)e.dphi);
        rattle_est_period_end(&e);
        assert_true(e.dphi > 0u && e.dphi <= 0x40000000u);
        assert_true(e.base0 >= 0 && e.base0 <= hi48);
        assert_true(e.base0 + e.base_step * 200 >= 0 && e.base0 + e.base_step * 200 <= hi48);
        assert_true(e.slope <= hi48 && e.slope >= -hi48);
        assert_int_equal(e.blocks, 6u);
        assert_int_equal(e.n, 0u);
    }
    assert_int_equal(e.periods, 8u);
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
    }
}

static void test_block_sincos(void **state)
{
    (void)state;
    double worst = 0.0;
    est_rng_t r = {987654321u};
    for (uint32_t k = 0u; k < 200000u; k++) {
        const uint32_t a = (k < 64u) ? k * 0x04000000u : (uint32_t)(r.s >> 32);
        (void)est_urand(&r);
        int64_t s;
        int64_t c;
        rattle_est_sincos_q30(a, &s, &c);
        const double phi = EST_TWO_PI * (double)a / 4294967296.0;
        const double es = fabs((double)s / 1073741824.0 - sin(phi));
        const double ec = fabs((double)c / 1073741824.0 - cos(phi));
        worst = fmax(worst, fmax(es, ec));
    }
    print_message("per-block sincos_q30: max abs error %.3e (bound 4e-9)\n", worst);
    assert_true(worst <= 4e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_fields),      cmocka_unit_test(test_half_order),
        cmocka_unit_test(test_null_args),          cmocka_unit_test(test_settle_then_valid),
        cmocka_unit_test(test_missing_sample),     cmocka_unit_test(test_gap_call),
        cmocka_unit_test(test_implausible),        cmocka_unit_test(test_step_limit_exact),
        cmocka_unit_test(test_faults_while_reset), cmocka_unit_test(test_reset),
        cmocka_unit_test(test_quality_noise_only), cmocka_unit_test(test_random_in_range),
        cmocka_unit_test(test_fit_guards),         cmocka_unit_test(test_counters_saturate),
        cmocka_unit_test(test_long_run),           cmocka_unit_test(test_near_speed_min),
        cmocka_unit_test(test_period_guards),      cmocka_unit_test(test_sine_table),
        cmocka_unit_test(test_block_sincos),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
