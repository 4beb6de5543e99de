/* Bus node, receive side (see rattle/node.h): init, frame routing, E2E and sequence, staleness,
 * input breaks. */
#include <stddef.h>

#include "node_internal.h"

void rattle_node_default_config(rattle_node_config_t *cfg)
{
    if (cfg != NULL) {
        cfg->send = NULL;
        cfg->send_ctx = NULL;
        cfg->status_period_us = RATTLE_NODE_STATUS_PERIOD_US;
        cfg->diag_period_us = RATTLE_NODE_DIAG_PERIOD_US;
        cfg->speed_timeout_us = RATTLE_NODE_SPEED_TIMEOUT_US;
        cfg->state_timeout_us = RATTLE_NODE_STATE_TIMEOUT_US;
        cfg->publish = true;
    }
}

/* A period or timeout: 1 .. 2^30 us (wrap-safe differences). */
static rattle_err_t check_us(uint32_t us, rattle_err_t e)
{
    if (e != RATTLE_OK) {
        return e;
    }
    if (us == 0u) {
        return RATTLE_ERR_BELOW_MIN;
    }
    return (us > ((uint32_t)1u << 30)) ? RATTLE_ERR_ABOVE_MAX : RATTLE_OK;
}

/* Every period and timeout in range, the diagnostics period not below the status period. */
static rattle_err_t check_config(const rattle_node_config_t *cfg)
{
    rattle_err_t e = check_us(cfg->status_period_us, RATTLE_OK);
    e = check_us(cfg->diag_period_us, e);
    e = check_us(cfg->speed_timeout_us, e);
    e = check_us(cfg->state_timeout_us, e);
    if ((e == RATTLE_OK) && (cfg->diag_period_us < cfg->status_period_us)) {
        e = RATTLE_ERR_INCONSISTENT;
    }
    return e;
}

rattle_err_t rattle_node_init(rattle_node_t *node, const rattle_node_config_t *cfg,
                              const rattle_monitor_config_t *mc, uint8_t n_pairs,
                              rattle_diag_t *diag)
{
    if (node == NULL) {
        return RATTLE_ERR_NULL;
    }
    const rattle_node_t zero = {0};
    *node = zero; /* not initialized until the end: every call on a failed node does nothing */
    if ((cfg == NULL) || (mc == NULL) || (cfg->send == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rattle_err_t e = check_config(cfg);
    if (e != RATTLE_OK) {
        return e;
    }
    node->cfg = *cfg;
    e = rattle_monitor_init(&node->mon, mc, node->pairs, n_pairs, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    e = rattle_codec_rx_init(&node->rx);
    if (e != RATTLE_OK) {
        return e;
    }
    /* frame cycle: RATTLE_CODEC_SPEED_SAMPLES samples at the sensor rate (3 ms at 1 kHz); the
     * monitor verified the calibration and its rate (500 .. 5000 Hz) */
    const uint32_t rate = (uint32_t)mc->calib->est.sample_rate_hz;
    e = rattle_speed_seq_init(&node->seq, (RATTLE_CODEC_SPEED_SAMPLES * 1000000u) / rate);
    if (e != RATTLE_OK) {
        return e;
    }
    node->n_pairs = n_pairs;
    node->gearbox.trans_state = (uint8_t)RATTLE_CODEC_TRANS_INVALID;
    node->initialized = true;
    return RATTLE_OK;
}

static void count_reject(rattle_node_t *node, rattle_err_t e)
{
    switch (e) {
    case RATTLE_ERR_LENGTH:
        node->c.rej_length++;
        break;
    case RATTLE_ERR_UNKNOWN_ID:
        node->c.rej_unknown_id++;
        break;
    case RATTLE_ERR_CRC:
        node->c.rej_crc++;
        break;
    case RATTLE_ERR_SEQUENCE:
        node->c.rej_sequence++;
        break;
    default: /* BELOW_MIN / ABOVE_MAX and anything else the decoder finds out of range */
        node->c.rej_range++;
        break;
    }
}

/* Gap of n samples reported to the estimator (a broken stream: it re-settles). */
static void gap(rattle_node_t *node, uint32_t n)
{
    /* cannot fail: the monitor was initialized and n > 0 */
    rattle_err_t e = rattle_monitor_gap(&node->mon, n);
    RATTLE_NODE_IGNORE(e);
}

static void speed_goes_stale(rattle_node_t *node)
{
    node->speed_stale = true;
    node->c.stale_speed++;
    gap(node, 1u);
}

static void state_goes_stale(rattle_node_t *node)
{
    node->state_stale = true;
    node->c.stale_state++;
    node->gearbox.oil_temp_valid = false;
    node->gearbox.oil_temp = 0;
    node->gearbox.trans_state = (uint8_t)RATTLE_CODEC_TRANS_INVALID;
    rattle_err_t e = rattle_monitor_set_oil(&node->mon, 0, 0u);
    RATTLE_NODE_IGNORE(e);
    e = rattle_monitor_set_state(&node->mon, (uint8_t)RATTLE_TRANS_INVALID);
    RATTLE_NODE_IGNORE(e);
}

void rattle_node_check_stale(rattle_node_t *node, uint32_t t_us)
{
    if (!rattle_node_ok(node)) {
        return;
    }
    if (node->have_speed && rattle_node_at_or_after(t_us, node->t_speed)) {
        const uint32_t quiet = t_us - node->t_speed;
        if (!node->speed_stale) {
            if (quiet > node->cfg.speed_timeout_us) {
                speed_goes_stale(node);
            }
        } else if (quiet > RATTLE_NODE_SEQ_SILENCE_US) {
            node->seq_silent = true; /* before the us clock's half range: counted at a frame */
        } else {
            /* stale, still countable */
        }
    }
    if (node->have_state && !node->state_stale && rattle_node_at_or_after(t_us, node->t_state) &&
        ((uint32_t)(t_us - node->t_state) > node->cfg.state_timeout_us)) {
        state_goes_stale(node);
    }
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_node_restart(rattle_node_t *node)
{
    if (!rattle_node_ok(node)) {
        return;
    }
    node->c.gaps++;
    rattle_speed_seq_reset(&node->seq);
    rattle_err_t e = rattle_codec_rx_init(&node->rx); /* GearboxState's counter starts over */
    RATTLE_NODE_IGNORE(e);
    node->prev_missing = false;
    node->seq_silent = false;
    if (node->have_speed && !node->speed_stale) {
        speed_goes_stale(node);
    } else {
        gap(node, 1u);
    }
    if (node->have_state && !node->state_stale) {
        state_goes_stale(node);
    }
}

/* Frames lost (n) -> samples lost, saturating. */
static uint32_t lost_samples(uint32_t n)
{
    return (n > (UINT32_MAX / RATTLE_CODEC_SPEED_SAMPLES)) ? UINT32_MAX
                                                           : (n * RATTLE_CODEC_SPEED_SAMPLES);
}

/* The 8-bit sequence of a CRC-checked PinionSpeed frame; false: do not use it (counted). */
static bool speed_sequence(rattle_node_t *node, uint8_t seq, uint32_t t_us)
{
    if (node->seq_silent) {
        node->seq_silent = false;
        rattle_speed_seq_reset(&node->seq); /* a silence the sequence cannot count */
        node->c.seq_resyncs++;
        node->c.gaps++;
        gap(node, RATTLE_CODEC_SPEED_SAMPLES);
    }
    uint32_t lost = 0u;
    bool use = true;
    switch (rattle_speed_seq_check(&node->seq, seq, t_us, &lost)) {
    case RATTLE_SPEED_SEQ_REPEATED:
    case RATTLE_SPEED_SEQ_WRONG:
        node->c.rej_sequence++;
        use = false;
        break;
    case RATTLE_SPEED_SEQ_LOST:
        node->c.lost_frames += lost;
        node->c.gaps++;
        node->prev_missing = false;
        gap(node, lost_samples(lost));
        break;
    case RATTLE_SPEED_SEQ_RESYNC:
        node->c.seq_resyncs++;
        node->c.gaps++;
        node->prev_missing = false;
        gap(node, RATTLE_CODEC_SPEED_SAMPLES);
        break;
    default: /* FIRST, OK */
        break;
    }
    return use;
}

/* The speed input was refreshed at t_us. */
static void speed_fresh(rattle_node_t *node, uint32_t t_us)
{
    node->have_speed = true;
    node->speed_stale = false;
    node->t_speed = t_us;
}

static void use_speed(rattle_node_t *node, const rattle_msg_pinion_speed_t *m, uint32_t t_us)
{
    for (unsigned i = 0u; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        const bool missing = m->speed[i] == RATTLE_SAMPLE_MISSING;
        if (missing) {
            node->c.missing_samples++;
            if (!node->prev_missing) {
                node->c.gaps++; /* a run of missing samples is one gap event */
            }
        }
        node->prev_missing = missing;
    }
    /* the estimator counts refused samples itself (rattle_est_out_t counters); samples the
     * monitor did not take do not refresh the input */
    if (rattle_monitor_push(&node->mon, m->speed, RATTLE_CODEC_SPEED_SAMPLES) == RATTLE_OK) {
        speed_fresh(node, t_us);
    }
}

static void use_state(rattle_node_t *node, const rattle_msg_gearbox_state_t *m, uint32_t t_us)
{
    node->gearbox = *m;
    /* the decoder checked both ranges: neither call can fail */
    rattle_err_t e = rattle_monitor_set_oil(&node->mon, m->oil_temp, m->oil_temp_valid ? 1u : 0u);
    RATTLE_NODE_IGNORE(e);
    e = rattle_monitor_set_state(&node->mon, m->trans_state);
    RATTLE_NODE_IGNORE(e);
    node->have_state = true;
    node->state_stale = false;
    node->t_state = t_us;
}

/* The task schedule from t_us on. */
static void schedule_from(rattle_node_t *node, uint32_t t_us)
{
    node->next_status = t_us + node->cfg.status_period_us;
    node->next_diag = t_us + node->cfg.diag_period_us;
    node->t_last = t_us;
}

/* The first input anchors the task schedule. */
static void anchor(rattle_node_t *node, uint32_t t_us)
{
    if (!node->started) {
        node->started = true;
        schedule_from(node, t_us);
    }
}

void rattle_node_clock(rattle_node_t *node, uint32_t t_us)
{
    if (rattle_node_at_or_after(t_us, node->t_last)) {
        node->t_last = t_us;
    } else if ((uint32_t)(node->t_last - t_us) > node->cfg.status_period_us) {
        /* rewound or restarted: the inputs' ages and the schedule mean nothing any more */
        node->c.clock_back++;
        rattle_node_restart(node);
        schedule_from(node, t_us);
    } else {
        /* jitter: stamped before the last rattle_node_run(now) */
    }
}

rattle_err_t rattle_node_use_edges(rattle_node_t *node, rattle_edge_t *edge,
                                   const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    return (node == NULL) ? RATTLE_ERR_NULL : rattle_monitor_use_edges(&node->mon, edge, cfg, diag);
}

rattle_err_t rattle_node_on_edges(rattle_node_t *node, const uint32_t *counts, uint32_t n,
                                  uint32_t t_us)
{
    if (node == NULL) {
        return RATTLE_ERR_NULL;
    }
    rattle_err_t e = rattle_monitor_push_edges(&node->mon, counts, n);
    if (e == RATTLE_OK) {
        anchor(node, t_us);
        rattle_node_clock(node, t_us);
        rattle_node_check_stale(node, t_us); /* edges that revive a stale input count the gap */
        speed_fresh(node, t_us);
    }
    return e;
}

void rattle_node_on_frame(rattle_node_t *node, const rattle_can_frame_t *frame, uint32_t t_us)
{
    if (!rattle_node_ok(node) || (frame == NULL)) {
        return;
    }
    if (((frame->id & RATTLE_NODE_INPUT_MASK) != RATTLE_NODE_INPUT_BLOCK) || (frame->id > 0x7FFu)) {
        node->c.rx_foreign++; /* another node's traffic: a hardware filter drops it */
        return;
    }
    anchor(node, t_us);
    rattle_node_clock(node, t_us);
    node->c.rx_frames++;
    rattle_node_check_stale(node, t_us); /* a frame that revives a stale input counts the gap */
    rattle_codec_msg_t msg;
    /* PinionSpeed: CRC only here; its sequence is checked with all 8 bits and the receive time
     * (the 4-bit E2E counter cannot see 16 lost frames). */
    const bool speed = frame->id == RATTLE_CAN_ID_PINION_SPEED;
    rattle_err_t e = rattle_codec_decode(speed ? NULL : &node->rx, frame, &msg);
    if ((e == RATTLE_OK) && (((msg.slot != RATTLE_CODEC_SLOT_PINION_SPEED) &&
                              (msg.slot != RATTLE_CODEC_SLOT_GEARBOX_STATE)) ||
                             (speed && (node->mon.edge != NULL)))) {
        e = RATTLE_ERR_UNKNOWN_ID; /* a frame of the contract, but not one of our inputs (the
                                      speed comes from edges: rattle_node_use_edges) */
    }
    if (e != RATTLE_OK) {
        count_reject(node, e);
    } else if (speed) {
        if (speed_sequence(node, msg.u.pinion_speed.seq, t_us)) {
            node->c.rx_used++;
            use_speed(node, &msg.u.pinion_speed, t_us);
        }
    } else {
        node->c.rx_used++;
        use_state(node, &msg.u.gearbox_state, t_us);
    }
}
