/* rattlemon application logic (see rmon_app.h): the lib bus node with the daemon's 64-bit
 * counters, its nanosecond clock and the published update. */
#include "rmon_app.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <linux/can/error.h>

void rmon_app_default_options(rmon_app_options_t *opt)
{
    opt->speed_timeout_ns = 50000000u;  /* 50 ms: ~16 PinionSpeed cycles */
    opt->state_timeout_ns = 500000000u; /* 500 ms: 5 GearboxState cycles */
}

/* The node's clock: microseconds modulo 2^32 of the daemon's nanoseconds (rattle/node.h). */
static uint32_t node_us(uint64_t t_ns)
{
    return (uint32_t)((t_ns / 1000u) & 0xFFFFFFFFu);
}

/* Timeout option (ns) -> the node's us; 0 if outside the node's range 1 us .. 2^30 us. */
static uint32_t timeout_us(uint64_t ns)
{
    const uint64_t us = ns / 1000u;
    return (us == 0u || us > ((uint64_t)1u << 30)) ? 0u : (uint32_t)us;
}

/* Node send callback: the frame joins the running task's output (rmon_app_tick / _diag). */
static rattle_err_t collect(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    (void)t_us;
    rmon_app_t *app = ctx;
    if (app->tx == NULL || app->tx_n >= RMON_TX_MAX) {
        return RATTLE_ERR_CAPACITY;
    }
    app->tx[app->tx_n++] = *frame;
    return RATTLE_OK;
}

int rmon_app_init(rmon_app_t *app, const rattle_conf_gearbox_t *conf, const rmon_app_options_t *opt,
                  char *err, size_t errlen)
{
    memset(app, 0, sizeof(*app));
    app->opt = *opt;
    if (conf->n_pairs == 0u || conf->n_pairs > RATTLE_CODEC_PAIRS) {
        snprintf(err, errlen, "%s: %u gear pairs (1 .. %u supported)", conf->path, conf->n_pairs,
                 RATTLE_CODEC_PAIRS);
        return -1;
    }
    rattle_node_config_t nc;
    rattle_node_default_config(&nc);
    nc.send = collect;
    nc.send_ctx = app;
    nc.speed_timeout_us = timeout_us(opt->speed_timeout_ns);
    nc.state_timeout_us = timeout_us(opt->state_timeout_ns);
    if (nc.speed_timeout_us == 0u || nc.state_timeout_us == 0u) {
        snprintf(err, errlen, "input timeouts must be 1 us .. %.1f s", (double)(1u << 30) * 1e-6);
        return -1;
    }
    app->n_pairs = (uint8_t)conf->n_pairs;
    for (uint8_t i = 0; i < app->n_pairs; i++) {
        snprintf(app->pair_name[i], sizeof(app->pair_name[i]), "%s", conf->pairs[i].name);
    }
    /* the ECU's path: the sealed calibration image, then the monitor from it */
    rattle_calib_t calib; /* read by rattle_monitor_init only */
    rattle_monitor_config_t mc;
    memset(&mc, 0, sizeof(mc));
    rattle_diag_t diag;
    memset(&diag, 0, sizeof(diag));
    rattle_err_t e = rattle_conf_to_calib(conf, &calib, &diag);
    if (e == RATTLE_OK) {
        mc.calib = &calib;
        e = rattle_node_init(&app->node, &nc, &mc, app->n_pairs, &diag);
    }
    if (e != RATTLE_OK) {
        char buf[256];
        snprintf(err, errlen, "%s", rattle_conf_diag_str(conf, &diag, buf, sizeof(buf)));
        return -1;
    }
    return 0;
}

/* Node counter -> daemon counter. */
typedef struct counter_map {
    size_t node; /* offsetof(rattle_node_counters_t, ...) */
    size_t app;  /* offsetof(rmon_counters_t, ...) */
} counter_map_t;

#define MAP(n, a)                                                                                  \
    {                                                                                              \
        offsetof(rattle_node_counters_t, n), offsetof(rmon_counters_t, a)                          \
    }
static const counter_map_t k_map[] = {
    MAP(rx_foreign, rx_foreign),
    MAP(rx_frames, rx_frames),
    MAP(rx_used, rx_used),
    MAP(rej_length, rej_length),
    MAP(rej_unknown_id, rej_unknown_id),
    MAP(rej_crc, rej_crc),
    MAP(rej_sequence, rej_sequence),
    MAP(rej_range, rej_range),
    MAP(lost_frames, lost_frames),
    MAP(seq_resyncs, seq_resyncs),
    MAP(gaps, gaps),
    MAP(missing_samples, missing_samples),
    MAP(stale_speed, stale_speed),
    MAP(stale_state, stale_state),
    MAP(tx_errors, tx_errors),
    MAP(status_runs, ticks),
};
#undef MAP

/* Sum what the node counted since the last call into the 64-bit totals (its counters wrap at
 * 2^32: the difference modulo 2^32 is exact as long as fewer than 2^32 events lie between two
 * calls). Frames sent are the daemon's to count (tx_frames: what reached the socket). */
static void sum_counters(rmon_app_t *app)
{
    const unsigned char *now = (const unsigned char *)&app->node.c;
    unsigned char *seen = (unsigned char *)&app->seen;
    unsigned char *tot = (unsigned char *)&app->c;
    for (size_t i = 0; i < sizeof(k_map) / sizeof(k_map[0]); i++) {
        uint32_t n, s;
        uint64_t t;
        memcpy(&n, now + k_map[i].node, sizeof(n));
        memcpy(&s, seen + k_map[i].node, sizeof(s));
        memcpy(&t, tot + k_map[i].app, sizeof(t));
        t += (uint32_t)(n - s);
        memcpy(tot + k_map[i].app, &t, sizeof(t));
    }
    app->seen = app->node.c;
}

void rmon_app_check_stale(rmon_app_t *app, uint64_t t_ns)
{
    rattle_node_check_stale(&app->node, node_us(t_ns));
    sum_counters(app);
}

void rmon_app_time_jump(rmon_app_t *app)
{
    app->c.time_jumps++;
    rattle_node_restart(&app->node);
    sum_counters(app);
}

void rmon_app_on_frame(rmon_app_t *app, const rattle_can_frame_t *frame, uint64_t t_ns)
{
    const uint32_t used = app->node.c.rx_used;
    rattle_node_on_frame(&app->node, frame, node_us(t_ns));
    if (app->node.c.rx_used != used) { /* the node uses its two inputs only */
        if (frame->id == RATTLE_CAN_ID_PINION_SPEED) {
            app->c.rx_speed++;
        } else {
            app->c.rx_state++;
        }
    }
    sum_counters(app);
}

int rmon_app_use_edges(rmon_app_t *app, const rattle_edge_config_t *cfg, char *err, size_t errlen)
{
    rattle_diag_t diag;
    memset(&diag, 0, sizeof(diag));
    rattle_err_t e = rattle_node_use_edges(&app->node, &app->edge, cfg, &diag);
    if (e != RATTLE_OK) {
        snprintf(err, errlen, "edge input: %s (field %s)", rattle_err_str(e),
                 rattle_field_str(diag.field));
        return -1;
    }
    return 0;
}

void rmon_app_on_edges(rmon_app_t *app, const uint32_t *counts, unsigned n, uint64_t t_ns)
{
    /* cannot fail after rmon_app_use_edges: the edge input counts bad edges itself */
    const rattle_err_t e = rattle_node_on_edges(&app->node, counts, n, node_us(t_ns));
    (void)e;
    app->rx_edges += n;
    sum_counters(app);
}

void rmon_app_edge_idle(rmon_app_t *app, uint32_t count_now)
{
    /* cannot fail after rmon_app_use_edges (RATTLE_ERR_STATE without it: nothing to check) */
    const rattle_err_t e = rattle_monitor_edge_idle(&app->node.mon, count_now);
    (void)e;
    sum_counters(app);
}

void rmon_app_sync_counters(rmon_app_t *app)
{
    sum_counters(app);
    rattle_est_out_t eo;
    if (rattle_monitor_est(&app->node.mon, &eo) == RATTLE_OK) {
        app->c.speed_low = eo.counters.low;
        app->c.speed_high = eo.counters.high;
        app->c.speed_steps = eo.counters.step;
    }
}

void rmon_app_on_error_frame(rmon_app_t *app, uint32_t err_class)
{
    app->c.rx_frames++;
    app->c.err_frames++;
    bool known = false;
    if ((err_class & CAN_ERR_BUSOFF) != 0u) {
        app->c.err_busoff++;
        known = true;
    }
    if ((err_class & CAN_ERR_CRTL) != 0u) {
        app->c.err_ctrl++;
        known = true;
    }
    if ((err_class & CAN_ERR_RESTARTED) != 0u) {
        app->c.err_restarted++;
        known = true;
    }
    if (!known) {
        app->c.err_other++;
    }
}

unsigned rmon_app_tick(rmon_app_t *app, uint64_t t_ns, rattle_can_frame_t *out, rmon_status_t *st)
{
    const rattle_node_t *nd = &app->node;
    app->tx = out;
    app->tx_n = 0;
    rattle_node_status_task(&app->node, node_us(t_ns));
    app->tx = NULL;
    rmon_app_sync_counters(app);
    rattle_est_out_t eo;
    const bool eo_ok = rattle_monitor_est(&nd->mon, &eo) == RATTLE_OK;
    if (eo_ok) {
        app->last_outputs = eo.counters.outputs;
    }
    memset(st, 0, sizeof(*st));
    /* the edge input gives no harmonics ratio (docs/tooth-wheel.md): the report cannot flag them */
    st->harmonics_unmeasured = eo_ok && eo.harmonics == (uint16_t)RATTLE_EST_HARMONICS_UNMEASURED;
    st->seq = app->c.ticks;
    st->t_ns = t_ns;
    st->speed_stale = nd->speed_stale || !nd->have_speed;
    st->state_stale = nd->state_stale || !nd->have_state;
    st->speed_seen = nd->have_speed;
    st->state_seen = nd->have_state;
    st->gearbox = nd->gearbox;
    st->est = nd->est;
    st->est_was_valid = app->est_ever_valid;
    if ((st->est.valid & RATTLE_CODEC_ES_VALID_ALL) == RATTLE_CODEC_ES_VALID_ALL) {
        app->est_ever_valid = true;
    }
    st->n_pairs = app->n_pairs;
    for (uint8_t i = 0; i < app->n_pairs; i++) {
        st->pairs[i] = nd->status[i];
    }
    app->last = *st;
    return app->tx_n;
}

unsigned rmon_app_diag(rmon_app_t *app, rattle_can_frame_t *out)
{
    app->tx = out;
    app->tx_n = 0;
    rattle_node_diag_task(&app->node, node_us(0));
    app->tx = NULL;
    sum_counters(app);
    return app->tx_n;
}

bool rmon_app_has_new_output(const rmon_app_t *app)
{
    rattle_est_out_t eo;
    return rattle_monitor_est(&app->node.mon, &eo) == RATTLE_OK &&
           eo.counters.outputs != app->last_outputs;
}
