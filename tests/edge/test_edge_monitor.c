/* The monitor and the bus node fed from edge timestamps (rattle_monitor_use_edges,
 * rattle_node_use_edges): the API's error returns, the output equal to the edge input's own
 * (rattle_edge_get) bit for bit, the reports equal to rattle_report_update on that output, gaps
 * and transmission state changes restarting the edge input, and the node's speed input fresh from
 * edges, stale in their silence, with PinionSpeed no longer one of its inputs. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "edge_wheel.h"
#include "rattle/codec.h"
#include "rattle/monitor.h"
#include "rattle/node.h"
#include "table1.h"

#define TEETH 60u
#define CLOCK 8000000u

static rattle_gear_params_t g_params;

static rattle_calib_t g_calib;

/* The monitor's configuration: Table 1's pair in a sealed calibration image. */
static void mon_cfg(rattle_monitor_config_t *cfg)
{
    rattle_est_config_t est;
    memset(&est, 0, sizeof(est));
    est.sample_rate_hz = 1000u;
    est.cylinders = 6u;
    est.strokes = 4u;
    est.speed_min = 20 << 16;
    est.speed_max = 400 << 16;
    est.step_max = 20 << 16;
    est.avg_periods = 8u;
    est.settle_periods = 4u;
    const rattle_oil_params_t oil = {.nu40 = 100000u, .nu100 = 14000u};
    table1_params(&g_params);
    rattle_diag_t d;
    assert_int_equal(rattle_calib_build(&est, &oil, &g_params, 1u, &g_calib, &d), RATTLE_OK);
    memset(cfg, 0, sizeof(*cfg));
    cfg->calib = &g_calib;
}

static rattle_edge_config_t edge_cfg(void)
{
    const rattle_edge_config_t c = {
        .clock_hz = CLOCK,
        .teeth = TEETH,
        .gap = 2u,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = 20 << 16,
        .speed_max = 400 << 16,
        .win_blocks = 2u,
        .settle_blocks = 3u,
        .learn_shift = 0u,
    };
    return c;
}

/* Table 1's idle point on a 60-2 wheel: 83.78 rad/s, delta omega 12.57 rad/s at order 3. */
static void wheel(ew_t *g)
{
    memset(g, 0, sizeof(*g));
    g->rng.s = 0x2468aceu;
    g->order = 3.0;
    g->w0 = 83.78;
    g->dw = 12.57;
    g->phi0 = 0.7;
    g->teeth = TEETH;
    g->gap = 2u;
    g->clock = CLOCK;
    g->count0 = 0xFFFF0000u;
    ew_start(g, 0.3);
}

static uint32_t next_ts(ew_t *g, double *t)
{
    uint32_t c;
    (void)ew_next(g, t, &c);
    return c;
}

static void start_monitor(rattle_monitor_t *mon, rattle_pair_t *pair, rattle_edge_t *edge)
{
    rattle_monitor_config_t cfg;
    mon_cfg(&cfg);
    rattle_diag_t d;
    assert_int_equal(rattle_monitor_init(mon, &cfg, pair, 1u, &d), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_state(mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(rattle_monitor_set_oil(mon, 70 << 16, 1u), RATTLE_OK);
    const rattle_edge_config_t ec = edge_cfg();
    assert_int_equal(rattle_monitor_use_edges(mon, edge, &ec, &d), RATTLE_OK);
}

static void test_api(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pair;
    rattle_edge_t edge;
    rattle_monitor_config_t cfg;
    rattle_diag_t d;
    rattle_edge_config_t ec = edge_cfg();
    const uint32_t ts = 1000u;
    const rattle_q16_t s = 80 << 16;
    memset(&mon, 0, sizeof(mon));
    assert_int_equal(rattle_monitor_use_edges(NULL, &edge, &ec, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, &ec, &d), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_push_edges(&mon, &ts, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_edge_idle(NULL, 0u), RATTLE_ERR_NULL);
    mon_cfg(&cfg);
    assert_int_equal(rattle_monitor_init(&mon, &cfg, &pair, 1u, &d), RATTLE_OK);
    /* speed-sample monitor: the edge calls are refused */
    assert_int_equal(rattle_monitor_push_edges(&mon, &ts, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_edge_idle(&mon, 0u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_use_edges(&mon, NULL, &ec, &d), RATTLE_ERR_NULL);
    assert_int_equal(d.why, RATTLE_ERR_NULL);
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, NULL, NULL), RATTLE_ERR_NULL);
    ec.teeth = 7u;
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, &ec, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_EDGE_TEETH);
    ec = edge_cfg();
    ec.cylinders = 4u; /* the monitor's engine has 6 */
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, &ec, &d), RATTLE_ERR_INCONSISTENT);
    assert_int_equal(d.field, RATTLE_FIELD_CYLINDERS);
    assert_ptr_equal(mon.edge, NULL); /* still on speed samples */
    assert_int_equal(rattle_monitor_push(&mon, &s, 1u), RATTLE_OK);
    ec = edge_cfg();
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, &ec, &d), RATTLE_OK);
    assert_int_equal(rattle_monitor_use_edges(&mon, &edge, &ec, &d), RATTLE_ERR_STATE);
    /* edge monitor: speed samples are refused, edges and the idle check go to the edge input */
    assert_int_equal(rattle_monitor_push(&mon, &s, 1u), RATTLE_ERR_STATE);
    assert_int_equal(rattle_monitor_push_edges(&mon, &ts, 1u), RATTLE_OK);
    assert_int_equal(rattle_monitor_push_edges(&mon, NULL, 1u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_monitor_edge_idle(&mon, ts + CLOCK), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&edge, &k), RATTLE_OK);
    assert_int_equal(k.edges, 1u);
    assert_int_equal(k.timeout, 1u);
    assert_int_equal(rattle_monitor_gap(&mon, 0u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&edge, &k), RATTLE_OK);
    assert_int_equal(k.resets, 0u); /* a gap of nothing: no restart */
}

/* The edge monitor's output and reports against the edge input alone, edge by edge. */
static void test_same_as_edge_input(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pair;
    rattle_edge_t edge, alone;
    start_monitor(&mon, &pair, &edge);
    const rattle_edge_config_t ec = edge_cfg();
    assert_int_equal(rattle_edge_init(&alone, &ec, NULL), RATTLE_OK);
    ew_t g;
    wheel(&g);
    unsigned valid = 0u, compared = 0u;
    double t = 0.0;
    while (t < 3.0) {
        const uint32_t c = next_ts(&g, &t);
        assert_int_equal(rattle_monitor_push_edges(&mon, &c, 1u), RATTLE_OK);
        assert_int_equal(rattle_edge_push(&alone, &c, 1u), RATTLE_OK);
        if ((g.wheel.pos % 37u) != 0u) {
            continue;
        }
        rattle_est_out_t a, b;
        const rattle_err_t ea = rattle_monitor_est(&mon, &a);
        assert_int_equal(ea, rattle_edge_get(&alone, &b));
        assert_memory_equal(&a, &b, sizeof(a));
        rattle_report_t rep, want;
        const rattle_err_t er = rattle_monitor_update(&mon, &rep, 1u);
        const rattle_report_in_t in = {a.omega_m, a.delta_omega, mon.half_order, 70 << 16,
                                       (uint8_t)(ea == RATTLE_OK ? 1u : 0u), 1u, 1u,
                                       /* the edge input's h (measured on 60 teeth) */
                                       rattle_report_harmonics_high(a.harmonics),
                                       0u}; /* zeta 0: computed from the coefficients */
        rattle_drag_cache_t cache;
        assert_int_equal(rattle_drag_cache_init(&cache, RATTLE_DRAG_CACHE_SPEED_STEP,
                                                RATTLE_DRAG_CACHE_TEMP_STEP),
                         RATTLE_OK);
        (void)rattle_report_update(&pair.coef, &mon.oil, &cache, &in, &want);
        assert_int_equal(rep.valid, want.valid);
        assert_true(rep.rms == want.rms);
        assert_int_equal(rep.rattle, want.rattle);
        assert_int_equal(rep.impact_class, want.impact_class);
        compared++;
        if (ea == RATTLE_OK) {
            valid++;
            assert_int_equal(er, RATTLE_OK);
            assert_true((rep.valid & RATTLE_REPORT_V_SPEED) != 0u);
            const double dw = (double)a.delta_omega / 65536.0;
            const double wm = (double)a.omega_m / 65536.0;
            assert_true(fabs(dw / 12.57 - 1.0) < 0.01);
            assert_true(fabs(wm / 83.78 - 1.0) < 0.0005);
        } else {
            assert_int_equal(er, RATTLE_ERR_NOT_READY);
        }
    }
    print_message("edge monitor: %u outputs compared with the edge input alone, %u valid\n",
                  compared, valid);
    assert_true(valid > 20u);
}

/* A gap and a change into SHIFTING restart the edge input: no valid output until it settled. */
static void test_restarts(void **state)
{
    (void)state;
    rattle_monitor_t mon;
    rattle_pair_t pair;
    rattle_edge_t edge;
    start_monitor(&mon, &pair, &edge);
    ew_t g;
    wheel(&g);
    double t = 0.0;
    while (t < 2.0) {
        const uint32_t c = next_ts(&g, &t);
        assert_int_equal(rattle_monitor_push_edges(&mon, &c, 1u), RATTLE_OK);
    }
    rattle_est_out_t o;
    assert_int_equal(rattle_monitor_est(&mon, &o), RATTLE_OK);
    const uint32_t resets = edge.counters.resets;
    assert_int_equal(rattle_monitor_gap(&mon, 3u), RATTLE_OK);
    assert_int_equal(edge.counters.resets, resets + 1u);
    assert_int_equal(rattle_monitor_est(&mon, &o), RATTLE_ERR_NOT_READY);
    const uint32_t c1 = next_ts(&g, &t);
    assert_int_equal(rattle_monitor_push_edges(&mon, &c1, 1u), RATTLE_OK);
    assert_int_equal(rattle_monitor_est(&mon, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_SHIFTING), RATTLE_OK);
    assert_int_equal(edge.counters.resets, resets + 2u);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_IN_GEAR), RATTLE_OK);
    assert_int_equal(edge.counters.resets, resets + 3u);
    assert_int_equal(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL), RATTLE_OK);
    assert_int_equal(edge.counters.resets, resets + 3u); /* both allow an estimate */
}

static unsigned g_sent;
static rattle_err_t count_send(void *ctx, const rattle_can_frame_t *f, uint32_t t_us)
{
    (void)ctx;
    (void)f;
    (void)t_us;
    g_sent++;
    return RATTLE_OK;
}

static void test_node(void **state)
{
    (void)state;
    static rattle_node_t node;
    static rattle_edge_t edge;
    rattle_node_config_t nc;
    rattle_node_default_config(&nc);
    nc.send = count_send;
    rattle_monitor_config_t mc;
    mon_cfg(&mc);
    rattle_diag_t d;
    assert_int_equal(rattle_node_init(&node, &nc, &mc, 1u, &d), RATTLE_OK);
    const uint32_t ts = 5u;
    assert_int_equal(rattle_node_on_edges(NULL, &ts, 1u, 0u), RATTLE_ERR_NULL);
    assert_int_equal(rattle_node_on_edges(&node, &ts, 1u, 0u), RATTLE_ERR_STATE);
    assert_false(node.have_speed);
    const rattle_edge_config_t ec = edge_cfg();
    assert_int_equal(rattle_node_use_edges(NULL, &edge, &ec, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_node_use_edges(&node, &edge, &ec, &d), RATTLE_OK);
    /* a PinionSpeed frame is not an input of an edge node */
    rattle_msg_pinion_speed_t m = {0u, {80 << 16, 80 << 16, 80 << 16}};
    rattle_can_frame_t f;
    assert_int_equal(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    rattle_node_on_frame(&node, &f, 100u);
    assert_int_equal(node.c.rej_unknown_id, 1u);
    assert_false(node.have_speed);
    /* GearboxState every 100 ms, edges in batches of 10 ms, status tasks on the node's schedule */
    ew_t g;
    wheel(&g);
    double t = 0.0;
    uint32_t batch[64];
    unsigned nb = 0u, valid = 0u;
    uint8_t ctr = 0u;
    uint32_t next_state = 0u, next_batch = 10000u;
    while (t < 3.0) {
        batch[nb++] = next_ts(&g, &t);
        const uint32_t t_us = (uint32_t)(t * 1e6);
        if (t_us < next_batch && nb < 64u) {
            continue;
        }
        while (next_state <= t_us) {
            rattle_msg_gearbox_state_t gs;
            memset(&gs, 0, sizeof(gs));
            gs.oil_temp = 70 << 16;
            gs.oil_temp_valid = true;
            gs.trans_state = RATTLE_CODEC_TRANS_NEUTRAL;
            assert_int_equal(rattle_codec_encode_gearbox_state(&gs, ctr, &f, NULL), RATTLE_OK);
            ctr = (uint8_t)((ctr + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
            rattle_node_run(&node, next_state);
            rattle_node_on_frame(&node, &f, next_state);
            next_state += 100000u;
        }
        rattle_node_run(&node, t_us);
        assert_int_equal(rattle_node_on_edges(&node, batch, nb, t_us), RATTLE_OK);
        assert_true(node.have_speed && !node.speed_stale);
        nb = 0u;
        next_batch = t_us + 10000u;
        valid += node.est.state == RATTLE_EST_VALID ? 1u : 0u;
    }
    assert_true(valid > 50u);
    const double dw = (double)node.est.delta_omega / 65536.0;
    print_message("edge node: %u batches with a valid EstimatorStatus, delta_omega %.3f rad/s, "
                  "%u frames sent\n",
                  valid, dw, g_sent);
    assert_true(fabs(dw / 12.57 - 1.0) < 0.01);
    assert_true(g_sent > 0u);
    /* silence: the speed input goes stale (the edge input restarts), edges revive it */
    const uint32_t t_us = (uint32_t)(t * 1e6);
    const uint32_t stale = node.c.stale_speed;
    rattle_node_run(&node, t_us + 200000u);
    assert_true(node.speed_stale);
    assert_int_equal(node.c.stale_speed, stale + 1u);
    assert_int_equal(node.est.state == RATTLE_EST_VALID, false);
    const uint32_t c = next_ts(&g, &t);
    assert_int_equal(rattle_node_on_edges(&node, &c, 1u, t_us + 200000u), RATTLE_OK);
    assert_false(node.speed_stale);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_api),
        cmocka_unit_test(test_same_as_edge_input),
        cmocka_unit_test(test_restarts),
        cmocka_unit_test(test_node),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
