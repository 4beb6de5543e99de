/* Edge input guards: saturations and clamps that no physical edge stream reaches (absurd states
 * set through the private header), so that each is known to hold; and the HIGH / LOW checks of
 * an interval that passed the pitch comparison. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "edge_internal.h"

static rattle_edge_config_t cfg(unsigned gap)
{
    const rattle_edge_config_t c = {
        .clock_hz = 8000000u,
        .teeth = 60u,
        .gap = (uint8_t)gap,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = 20 << 16,
        .speed_max = 400 << 16,
        .win_blocks = 1u,
        .settle_blocks = 3u,
        .learn_shift = 3u,
    };
    return c;
}

static void test_high_low_after_pitch(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* a confirmed pitch just above the fastest, then one below it: about one pitch, too fast */
    const uint32_t p = e.dt_min + (e.dt_min / 10u);
    const uint32_t ts[4] = {1000u, 1000u + p, 1000u + (2u * p), 1000u + (3u * p)};
    assert_int_equal(rattle_edge_push(&e, ts, 4u), RATTLE_OK);
    const uint32_t fast = ts[3] + e.dt_min - (e.dt_min / 10u);
    assert_int_equal(rattle_edge_push(&e, &fast, 1u), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.high, 1u);
    /* with a gap, an interval up to 3 slowest pitches passes the first check: a pitch just below
     * the slowest, then one above it */
    c = cfg(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    const uint32_t q = e.dt_max - (e.dt_max / 20u);
    const uint32_t us[4] = {5u, 5u + q, 5u + (2u * q), 5u + (3u * q)};
    assert_int_equal(rattle_edge_push(&e, us, 4u), RATTLE_OK);
    const uint32_t slow = us[3] + e.dt_max + (e.dt_max / 20u);
    assert_int_equal(rattle_edge_push(&e, &slow, 1u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.low, 1u);
}

static void test_saturations(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* counters and periods saturate in the mapping */
    e.counters.lost = UINT32_MAX;
    e.counters.stopped = UINT32_MAX;
    e.counters.duplicate = UINT32_MAX;
    e.counters.extra = UINT32_MAX;
    e.hist_n = UINT32_MAX;
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.counters.missing, UINT32_MAX);
    assert_int_equal(o.counters.gap_events, UINT32_MAX);
    assert_int_equal(o.counters.step, UINT32_MAX);
    assert_int_equal(o.periods, UINT32_MAX);
    /* tooth speed saturates for a pitch of one count */
    e.has_dt = 2u;
    e.prev_dt = 1u;
    assert_int_equal(rattle_edge_tooth_speed(&e), INT32_MAX);
}

static void test_block_guards(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* a history at the counters' limits, a window of one block whose length gives a mean above
     * INT32_MAX, and a phasor far beyond any speed: clamps and saturations, no overflow */
    e.hist_n = UINT32_MAX - 1u;
    e.fin_n = UINT32_MAX - 1u;
    for (uint32_t i = 0u; i <= RATTLE_EDGE_HIST; i++) {
        e.zm[i] = INT32_MAX;
        e.za[i] = INT32_MAX;
        e.zb[i] = INT32_MIN;
        e.zt[i] = 1u;
    }
    for (uint32_t p = 0u; p < e.block_len; p++) {
        e.blk_t[p] = p;
    }
    e.win_t = 0u;
    rattle_edge_block_end(&e, 0u); /* no duration: ignored */
    assert_int_equal(e.counters.blocks, 0u);
    rattle_edge_block_end(&e, 1u);
    assert_int_equal(e.hist_n, UINT32_MAX);
    assert_int_equal(e.fin_n, UINT32_MAX);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_OK);
    assert_int_equal(e.counters.outputs, 1u);
    /* the gap model (a gap configured) with absurd phasors keeps the missing tooth inside the
     * gap */
    c = cfg(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_true(e.fill_k > 0u);
    e.zm[0] = 1 << 16;
    for (uint32_t i = 0u; i < e.fill_k; i++) {
        e.ha[i] = INT32_MAX;
        e.hb[i] = INT32_MIN;
    }
    e.zt[0] = 100000u;
    e.zt[1] = 100000000u; /* extrapolated length negative: the last length is used */
    e.hist_n = 2u;
    const uint32_t t = rattle_edge_gap_time(&e, 1000u, 3000u, 1u, 3u);
    assert_true(t > 1000u);
    assert_true(t < 4000u);
    for (uint32_t i = 0u; i < e.fill_k; i++) {
        e.ha[i] = INT32_MIN;
        e.hb[i] = INT32_MAX;
    }
    const uint32_t u = rattle_edge_gap_time(&e, 1000u, 3000u, 2u, 3u);
    assert_true(u > 1000u);
    assert_true(u < 4000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_high_low_after_pitch),
        cmocka_unit_test(test_saturations),
        cmocka_unit_test(test_block_guards),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
