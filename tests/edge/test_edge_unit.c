/* Edge input unit tests: every configuration field, the API's error returns, every bad edge
 * stream with its state and counter (and no valid output computed across it), settling, reset,
 * the counter mapping and the pitch learning (learning, freezing). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "edge_wheel.h"
#include "rattle/edge.h"
#include "rattle/advanced/report.h"

#define TEETH 60u

static rattle_edge_config_t cfg_base(unsigned gap)
{
    const rattle_edge_config_t c = {
        .clock_hz = 8000000u,
        .teeth = TEETH,
        .gap = (uint8_t)gap,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = 20 << 16,
        .speed_max = 400 << 16,
        .win_blocks = 2u,
        .settle_blocks = 3u,
        .learn_shift = 3u,
    };
    return c;
}

static void wheel(ew_t *g, unsigned gap, double dw, double pitch_deg)
{
    memset(g, 0, sizeof(*g));
    g->rng.s = 0x1234567u;
    g->order = 3.0;
    g->w0 = 83.78;
    g->dw = dw;
    g->phi0 = 0.4;
    g->teeth = TEETH;
    g->gap = gap;
    g->clock = 8e6;
    g->count0 = 0xFFF00000u;
    for (unsigned k = 0; k < TEETH; k++) {
        g->pitch[k] = pitch_deg * EW_TWO_PI / 360.0 * (2.0 * ew_urand(&g->rng) - 1.0);
    }
    ew_start(g, 0.0);
}

static uint32_t next_ts(ew_t *g)
{
    double t;
    uint32_t c;
    (void)ew_next(g, &t, &c);
    return c;
}

/* Feed n edges; returns the number of valid outputs seen (output counter changes with VALID). */
static unsigned feed(rattle_edge_t *e, ew_t *g, unsigned n, uint32_t *last)
{
    unsigned valid = 0u;
    rattle_est_out_t o;
    const rattle_err_t e0 = rattle_edge_get(e, &o); /* NOT_READY still writes the output */
    assert_true(e0 == RATTLE_OK || e0 == RATTLE_ERR_NOT_READY);
    uint32_t outs = o.counters.outputs;
    for (unsigned i = 0; i < n; i++) {
        const uint32_t ts = next_ts(g);
        assert_int_equal(rattle_edge_push(e, &ts, 1u), RATTLE_OK);
        *last = ts;
        const rattle_err_t err = rattle_edge_get(e, &o);
        if (o.counters.outputs != outs) {
            outs = o.counters.outputs;
            valid += (err == RATTLE_OK);
        }
    }
    return valid;
}

static void expect_field(const rattle_edge_config_t *c, rattle_field_t f, rattle_err_t why)
{
    rattle_diag_t d;
    assert_int_equal(rattle_edge_check(c, &d), why);
    assert_int_equal(d.field, f);
    assert_int_equal(d.why, why);
}

static void test_config(void **state)
{
    (void)state;
    rattle_edge_config_t c = cfg_base(2u);
    rattle_diag_t d;
    assert_int_equal(rattle_edge_check(&c, &d), RATTLE_OK);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_edge_check(NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_check(&c, NULL), RATTLE_OK);
    c.clock_hz = RATTLE_EDGE_CLOCK_MIN - 1u;
    expect_field(&c, RATTLE_FIELD_EDGE_CLOCK, RATTLE_ERR_BELOW_MIN);
    c.clock_hz = RATTLE_EDGE_CLOCK_MAX + 1u;
    expect_field(&c, RATTLE_FIELD_EDGE_CLOCK, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(2u);
    c.teeth = 7u;
    expect_field(&c, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_BELOW_MIN);
    c.teeth = 201u;
    expect_field(&c, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(3u);
    expect_field(&c, RATTLE_FIELD_EDGE_GAP, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(2u);
    c.teeth = 15u;
    c.cylinders = 1u;
    expect_field(&c, RATTLE_FIELD_EDGE_GAP, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.cylinders = 0u;
    expect_field(&c, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_BELOW_MIN);
    c.cylinders = 17u;
    expect_field(&c, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.strokes = 3u;
    expect_field(&c, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED);
    c = cfg_base(0u);
    c.teeth = 8u;
    c.cylinders = 8u; /* n_o 4: needs 16 teeth */
    expect_field(&c, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_INCONSISTENT);
    c = cfg_base(0u);
    c.speed_max = RATTLE_EST_SPEED_MAX_HIGH + 1;
    expect_field(&c, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.speed_min = RATTLE_EST_SPEED_MIN_LOW - 1;
    expect_field(&c, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_BELOW_MIN);
    c.speed_min = c.speed_max;
    expect_field(&c, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.clock_hz = 1000000u;
    c.teeth = 200u;
    c.speed_max = RATTLE_EST_SPEED_MAX_HIGH; /* 31.4 counts per pitch */
    expect_field(&c, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT);
    c = cfg_base(0u);
    c.win_blocks = 0u;
    expect_field(&c, RATTLE_FIELD_AVERAGING, RATTLE_ERR_BELOW_MIN);
    c.win_blocks = 17u;
    expect_field(&c, RATTLE_FIELD_AVERAGING, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.settle_blocks = 2u;
    expect_field(&c, RATTLE_FIELD_SETTLE, RATTLE_ERR_BELOW_MIN);
    c.settle_blocks = 17u;
    expect_field(&c, RATTLE_FIELD_SETTLE, RATTLE_ERR_ABOVE_MAX);
    c = cfg_base(0u);
    c.learn_shift = 11u;
    expect_field(&c, RATTLE_FIELD_EDGE_LEARN, RATTLE_ERR_ABOVE_MAX);
}

static void test_api(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_est_out_t o;
    rattle_edge_counters_t k;
    rattle_edge_config_t c = cfg_base(0u);
    const uint32_t ts = 1u;
    assert_int_equal(rattle_edge_init(NULL, &c, NULL), RATTLE_ERR_NULL);
    c.teeth = 0u;
    rattle_diag_t d;
    assert_int_equal(rattle_edge_init(&e, &c, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(rattle_edge_push(&e, &ts, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_idle(&e, 0u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_reset(&e), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_lost(&e), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_learn(&e, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_tooth_speed(&e), 0);
    assert_int_equal(rattle_edge_pitch_error(&e, 0u), 0);
    c = cfg_base(0u);
    c.learn_shift = 0u;
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_int_equal(rattle_edge_learn(&e, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_edge_push(NULL, &ts, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_push(&e, NULL, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_push(&e, NULL, 0u), RATTLE_OK);
    assert_int_equal(rattle_edge_idle(NULL, 0u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_reset(NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_lost(NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_learn(NULL, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_get(NULL, &o), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_get(&e, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_counters(NULL, &k), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_counters(&e, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_SETTLING);
    assert_int_equal(rattle_edge_tooth_speed(NULL), 0);
    assert_int_equal(rattle_edge_tooth_speed(&e), 0);
    assert_int_equal(rattle_edge_pitch_error(NULL, 0u), 0);
    assert_int_equal(rattle_edge_pitch_error(&e, TEETH), 0);
    /* idle before any edge: nothing to time out */
    assert_int_equal(rattle_edge_idle(&e, 123u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.timeout, 0u);
}

/* Settle a clean stream to VALID; returns the last timestamp. */
static uint32_t settle(rattle_edge_t *e, ew_t *g, unsigned gap)
{
    rattle_edge_config_t c = cfg_base(gap);
    assert_int_equal(rattle_edge_init(e, &c, NULL), RATTLE_OK);
    wheel(g, gap, 12.57, 0.0);
    uint32_t last = 0u;
    assert_true(feed(e, g, 30u * TEETH, &last) > 0u);
    rattle_est_out_t o;
    const rattle_err_t e0 = rattle_edge_get(e, &o); /* NOT_READY still writes the output */
    assert_true(e0 == RATTLE_OK || e0 == RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_VALID);
    assert_true(fabs(o.delta_omega / 65536.0 - 12.57) < 0.13);
    assert_true(fabs(o.omega_m / 65536.0 - 83.78) < 0.05);
    assert_true(o.quality > RATTLE_EST_QUALITY_MIN);
    assert_true(rattle_edge_tooth_speed(e) > (60 << 16));
    return last;
}

/* After a fault: state and counter as documented, and the next valid output needs a complete
 * settling after it (no valid output computed across the fault). */
static void expect_fault(rattle_edge_t *e, ew_t *g, unsigned gap, rattle_est_state_t st,
                         rattle_edge_fault_t f, size_t counter_off, uint32_t count)
{
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, st);
    assert_int_equal(o.omega_m, 0);
    assert_int_equal(o.delta_omega, 0);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(e, &k), RATTLE_OK);
    assert_int_equal(k.last_fault, f);
    uint32_t v;
    memcpy(&v, (const uint8_t *)&k + counter_off, sizeof v);
    assert_int_equal(v, count);
    /* first block after the sync, settle blocks, the window, one block of look-ahead */
    const unsigned per_block = 2u * (TEETH - gap);
    const unsigned quiet = (1u + 3u + 2u) * per_block;
    uint32_t last;
    assert_int_equal(feed(e, g, quiet, &last), 0u);
    assert_true(feed(e, g, 4u * per_block, &last) > 0u);
}

#define OFF(f) offsetof(rattle_edge_counters_t, f)

static void test_duplicate_stopped_backwards(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    uint32_t last = settle(&e, &g, 0u);
    assert_int_equal(rattle_edge_push(&e, &last, 1u), RATTLE_OK);
    expect_fault(&e, &g, 0u, RATTLE_EST_IMPLAUSIBLE, RATTLE_EDGE_FAULT_DUPLICATE, OFF(duplicate),
                 1u);
    last = settle(&e, &g, 0u);
    const uint32_t same[3] = {last, last, last};
    assert_int_equal(rattle_edge_push(&e, same, 3u), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.duplicate, 1u);
    assert_int_equal(k.resets, 1u);
    expect_fault(&e, &g, 0u, RATTLE_EST_GAP, RATTLE_EDGE_FAULT_STOPPED, OFF(stopped), 2u);
    last = settle(&e, &g, 0u);
    const uint32_t back = last - 1000u;
    assert_int_equal(rattle_edge_push(&e, &back, 1u), RATTLE_OK);
    expect_fault(&e, &g, 0u, RATTLE_EST_IMPLAUSIBLE, RATTLE_EDGE_FAULT_BACKWARDS, OFF(backwards),
                 1u);
}

static void test_lost_extra(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    for (unsigned gap = 0u; gap <= 2u; gap += 2u) {
        uint32_t last = settle(&e, &g, gap);
        (void)next_ts(&g); /* lost */
        uint32_t ts = next_ts(&g);
        assert_int_equal(rattle_edge_push(&e, &ts, 1u), RATTLE_OK);
        expect_fault(&e, &g, gap, RATTLE_EST_GAP, RATTLE_EDGE_FAULT_LOST, OFF(lost), 1u);
        last = settle(&e, &g, gap);
        ts = next_ts(&g);
        const uint32_t extra = last + (ts - last) / 3u;
        assert_int_equal(rattle_edge_push(&e, &extra, 1u), RATTLE_OK);
        assert_int_equal(rattle_edge_push(&e, &ts, 1u), RATTLE_OK);
        rattle_edge_counters_t k;
        assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
        assert_int_equal(k.lost, 0u); /* the real edge after the extra one is accepted */
        expect_fault(&e, &g, gap, RATTLE_EST_IMPLAUSIBLE, RATTLE_EDGE_FAULT_EXTRA, OFF(extra), 1u);
    }
}

/* Every other edge missing for two revolutions (a sensor that misses alternate teeth, found by
 * the independent check, docs/independent.md), then the clean stream again, the stretch starting
 * at 8 places of the revolution: each double interval is a fault, and the input must find the
 * wheel again. Before the pitch was confirmed anew after a fault, a third of these runs never
 * did (41 revolutions): a double interval taken as one pitch (every real pitch then an extra
 * edge) or as the gap (the pitch 2/3 or 1/2 of the real one: every real pitch a gap, the next a
 * lost edge), for ever. */
static void test_alternate_edges_missing(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    for (unsigned gap = 0u; gap <= 2u; gap++) {
        const unsigned per_rev = TEETH - gap;
        const unsigned revs = 1u + 2u * 8u; /* the sync, 7 blocks to the first output, one more */
        unsigned least = UINT32_MAX;
        for (unsigned at = 0u; at < 8u; at++) {
            (void)settle(&e, &g, gap);
            uint32_t last;
            (void)feed(&e, &g, at * 7u, &last);
            for (unsigned i = 0; i < 2u * per_rev; i++) {
                const uint32_t ts = next_ts(&g);
                if ((i % 2u) == 1u) {
                    assert_int_equal(rattle_edge_push(&e, &ts, 1u), RATTLE_OK);
                }
            }
            rattle_edge_counters_t k;
            assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
            assert_true(k.lost + k.extra >= 1u);
            const unsigned valid = feed(&e, &g, revs * per_rev, &last);
            least = (valid < least) ? valid : least;
        }
        print_message("alternate edges missing for 2 revolutions, gap %u, 8 starts: at least %u "
                      "valid outputs in the %u revolutions after\n",
                      gap, least, revs);
        assert_true(least > 0u);
    }
}

static void test_gap_missing_misplaced(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    (void)settle(&e, &g, 2u);
    /* the wheel now shows every tooth (a wheel without the gap, or the wrong wheel) */
    g.wheel.gap = 0u;
    uint32_t last;
    (void)feed(&e, &g, 2u * TEETH, &last);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_true(k.gap_missing >= 1u);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_GAP);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_MISSING);
    assert_int_equal(o.counters.gap_events, k.gap_missing + k.lost);
    /* a wheel with a gap where none is configured: every gap is a lost edge pair */
    (void)settle(&e, &g, 0u);
    g.wheel.gap = 2u;
    (void)feed(&e, &g, 2u * TEETH, &last);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_true(k.lost >= 1u);
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
}

static void test_low_high_timeout(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    uint32_t last = settle(&e, &g, 0u);
    /* 5 rad/s: slower than speed_min */
    uint32_t ts = last + (uint32_t)(8e6 * EW_TWO_PI / TEETH / 5.0);
    assert_int_equal(rattle_edge_push(&e, &ts, 1u), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.low, 1u);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_IMPLAUSIBLE);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_LOW);
    /* a pitch at 500 rad/s (above speed_max) while no pitch is known */
    const uint32_t fast = ts + (uint32_t)(8e6 * EW_TWO_PI / TEETH / 500.0);
    assert_int_equal(rattle_edge_push(&e, &fast, 1u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.high, 1u);
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.last_fault, RATTLE_EST_FAULT_HIGH);
    /* timeout: no edge for a second */
    last = settle(&e, &g, 0u);
    assert_int_equal(rattle_edge_idle(&e, last + 1000u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.timeout, 0u);
    assert_int_equal(rattle_edge_idle(&e, last + 8000000u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.timeout, 1u);
    assert_int_equal(rattle_edge_idle(&e, last + 9000000u), RATTLE_OK); /* counted once */
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.timeout, 1u);
    expect_fault(&e, &g, 0u, RATTLE_EST_GAP, RATTLE_EDGE_FAULT_TIMEOUT, OFF(timeout), 1u);
}

/* Edges lost before the next one (a full capture ring): a LOST fault, and no interval across
 * the hole (3 lost edges after a 60-2 gap would otherwise span about a gap's 3 pitches). */
static void test_lost_hole(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    rattle_edge_counters_t k;
    rattle_edge_config_t c = cfg_base(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_int_equal(rattle_edge_lost(&e), RATTLE_OK); /* before any edge: no tracker to reset */
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.lost, 1u);
    assert_int_equal(k.resets, 0u);
    (void)settle(&e, &g, 2u);
    for (unsigned i = 0; i < 2u; i++) {
        (void)next_ts(&g); /* edges that never reach the input */
    }
    assert_int_equal(rattle_edge_lost(&e), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.resets, 1u);
    expect_fault(&e, &g, 2u, RATTLE_EST_GAP, RATTLE_EDGE_FAULT_LOST, OFF(lost), 1u);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.lost, 1u); /* the edge after the hole started anew: no fault across it */
}

static void test_reset_and_counters(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    (void)settle(&e, &g, 2u);
    assert_int_equal(rattle_edge_reset(&e), RATTLE_OK);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_SETTLING);
    assert_int_equal(o.counters.resets, 1u);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(o.counters.samples, k.edges);
    assert_true(k.syncs >= 1u);
    assert_true(k.blocks >= 6u);
    assert_int_equal(o.counters.outputs, k.outputs);
    uint32_t last;
    assert_true(feed(&e, &g, 30u * TEETH, &last) > 0u);
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_OK);
    assert_true(o.periods > 0u);
}

static void test_unexplained(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    rattle_edge_config_t c = cfg_base(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    wheel(&g, 0u, 0.0, 0.0);
    g.chirp_amp = 12.0;
    g.chirp_f0 = 30.0;
    g.chirp_rate = 10.0;
    uint32_t last;
    assert_int_equal(feed(&e, &g, 60u * TEETH, &last), 0u);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_UNEXPLAINED);
    assert_true(o.counters.unexplained > 0u);
    assert_int_equal(o.counters.unexplained, o.counters.outputs);
    assert_true(o.quality < RATTLE_EST_QUALITY_MIN);
}

static void test_learning(void **state)
{
    (void)state;
    static rattle_edge_t e;
    ew_t g;
    for (unsigned gap = 0u; gap <= 2u; gap += 2u) {
        rattle_edge_config_t c = cfg_base(gap);
        assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
        wheel(&g, gap, 0.0, 0.2);
        assert_int_equal(rattle_edge_learn(&e, 1u), RATTLE_OK);
        uint32_t last;
        (void)feed(&e, &g, 80u * TEETH, &last);
        rattle_edge_counters_t k;
        assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
        assert_true(k.learned > 30u);
        /* learned position error of tooth k relative to tooth 0, pitch Q1.15 */
        /* tooth 0 of the learner: the edge after the gap, or (no gap) the edge where the first
         * block started: the best of all offsets */
        const double pitch = EW_TWO_PI / TEETH;
        double worst = 1.0;
        for (unsigned s0 = 0u; s0 < ((gap == 0u) ? TEETH : 1u); s0++) {
            double w = 0.0;
            for (unsigned t = 1u; t < TEETH - gap; t++) {
                const double truth = (g.pitch[(t + s0) % TEETH] - g.pitch[s0]) / pitch;
                w = fmax(w, fabs(rattle_edge_pitch_error(&e, t) / 32768.0 - truth));
            }
            worst = fmin(worst, w);
        }
        print_message("learning, gap %u: worst learned error %.5f pitch\n", gap, worst);
        /* 0.2 deg = 0.033 pitch: learned within 0.002 pitch (6 %) */
        assert_true(worst < 0.002);
        /* firing: learning freezes by itself */
        const uint32_t learned = k.learned;
        g.dw = 12.57;
        g.t_fire = 0.0;
        (void)feed(&e, &g, 20u * TEETH, &last);
        assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
        print_message("learning, gap %u: learned %u -> %u, frozen %u, faults lost %u extra %u\n",
                      gap, learned, k.learned, k.learn_frozen, k.lost, k.extra);
        assert_true(k.learn_frozen > 5u);
        /* at most the block in which the firing began (its amplitude is still below the limit) */
        assert_true(k.learned <= learned + 1u);
        assert_int_equal(rattle_edge_learn(&e, 0u), RATTLE_OK);
        const int32_t kept = rattle_edge_pitch_error(&e, 5u);
        assert_int_equal(rattle_edge_reset(&e), RATTLE_OK);
        /* without a gap the tooth identity is lost on a reset: corrections dropped */
        assert_int_equal(rattle_edge_pitch_error(&e, 5u), (gap == 0u) ? 0 : kept);
    }
}

/* The harmonics ratio of the last valid output over 4 s (UNMEASURED if none measured) of a wheel
 * of `teeth` teeth (gap 2, no position errors) on an engine of `cyl` cylinders (firing order
 * cyl / 2 at 800 rpm) with the firing order dw and its 2nd and 3rd harmonics dw2, dw3, rad/s. */
static uint16_t harm_run(unsigned teeth, unsigned cyl, double dw, double dw2, double dw3)
{
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg_base(2u);
    c.teeth = (uint8_t)teeth;
    c.cylinders = (uint8_t)cyl;
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    ew_t g;
    memset(&g, 0, sizeof(g));
    g.order = cyl / 2.0;
    g.w0 = 83.78;
    g.dw = dw;
    g.phi0 = 0.4;
    g.teeth = teeth;
    g.gap = 2u;
    g.clock = 8e6;
    g.count0 = 0xFFF00000u;
    const double amp[2] = {dw2, dw3};
    for (unsigned h = 0; h < 2u; h++) {
        g.extra[g.n_extra].order = (h + 2.0) * g.order;
        g.extra[g.n_extra].amp = amp[h];
        g.extra[g.n_extra].phase = 1.1 * h;
        g.n_extra++;
    }
    ew_start(&g, 0.0);
    uint32_t last;
    const unsigned edges = (unsigned)(4.0 * 83.78 / EW_TWO_PI * (teeth - 2u));
    assert_true(feed(&e, &g, edges, &last) >= 5u);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_OK);
    return o.harmonics;
}

/* The harmonics ratio h = (2 dw_2 + 3 dw_3) / dw (docs/tooth-wheel.md, harmonics): a new user's
 * signal (firing order 10 rad/s, its 2nd harmonic 2.5 rad/s: h = 0.5) on a 60-2 wheel is
 * measured and flagged by the report's rule as its CSV is; the firing order alone is not
 * flagged; a ratio above RATTLE_EST_HARMONICS_MAX saturates there; below
 * RATTLE_EDGE_HARM_TEETH_MIN teeth, or with 3 n_o at or above the tooth Nyquist order teeth / 2,
 * it is UNMEASURED (never flagged). */
static void test_harmonics(void **state)
{
    (void)state;
    const uint16_t h = harm_run(TEETH, 6u, 10.0, 2.5, 0.0);
    assert_true(h >= 2048u - 205u && h <= 2048u + 205u); /* 0.5 +- 0.05 */
    assert_true(rattle_report_harmonics_high(h) != 0u);
    const uint16_t h0 = harm_run(TEETH, 6u, 10.0, 0.0, 0.0);
    printf("harmonics, 60-2 wheel: h %.4f (true 0.5), firing order alone %.4f\n", h / 4096.0,
           h0 / 4096.0);
    assert_true(h0 < 205u); /* below 0.05 */
    assert_true(rattle_report_harmonics_high(h0) == 0u);
    /* 3 x 30 rad/s against 0.5 rad/s: h = 180, saturated */
    assert_int_equal(harm_run(TEETH, 6u, 0.5, 0.0, 30.0), RATTLE_EST_HARMONICS_MAX);
    /* 20 teeth (below 36), and 12 cylinders on 36 teeth (3 n_o = 18 = teeth / 2) */
    assert_int_equal(harm_run(20u, 4u, 10.0, 2.5, 0.0), RATTLE_EST_HARMONICS_UNMEASURED);
    assert_int_equal(harm_run(36u, 12u, 10.0, 2.5, 0.0), RATTLE_EST_HARMONICS_UNMEASURED);
    assert_true(rattle_report_harmonics_high(RATTLE_EST_HARMONICS_UNMEASURED) == 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_api),
        cmocka_unit_test(test_duplicate_stopped_backwards),
        cmocka_unit_test(test_lost_extra),
        cmocka_unit_test(test_alternate_edges_missing),
        cmocka_unit_test(test_gap_missing_misplaced),
        cmocka_unit_test(test_low_high_timeout),
        cmocka_unit_test(test_lost_hole),
        cmocka_unit_test(test_reset_and_counters),
        cmocka_unit_test(test_unexplained),
        cmocka_unit_test(test_learning),
        cmocka_unit_test(test_harmonics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
