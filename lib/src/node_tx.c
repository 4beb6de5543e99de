/* Bus node, transmit side (see rattle/node.h): the status and diagnostics tasks, report ->
 * message, the schedule. The wire rules (saturation, a non-rattling pair) are the codec's. */
#include <stddef.h>

#include "inline_hint.h"
#include "node_internal.h"

/* UQ32.32 -> Q15.16, rounded, saturating at RATTLE_Q16_MAX (the codec then sends it as not
 * available: outside every status field's range). */
static rattle_q16_t uq32_to_q16(rattle_uq32_t v)
{
    const uint64_t q16 = (v + ((uint64_t)1u << 15)) >> 16;
    return (q16 > (uint64_t)INT32_MAX) ? RATTLE_Q16_MAX : (rattle_q16_t)q16;
}

/* RattleStatus_<pair> from one report; fresh = false: every value not available. */
static void rattle_msg(const rattle_report_t *rep, uint8_t pair, bool fresh,
                       rattle_msg_rattle_status_t *m)
{
    const rattle_msg_rattle_status_t zero = {0};
    *m = zero;
    m->pair = pair;
    if (!fresh) {
        return;
    }
    const uint32_t v = rep->valid;
    if (((v & RATTLE_REPORT_V_FLAG) != 0u) && ((v & RATTLE_REPORT_V_CLASS) != 0u) &&
        (rep->impact_class <= (uint8_t)RATTLE_CODEC_IMPACT_DOUBLE)) {
        m->valid |= RATTLE_CODEC_RS_VALID_STATUS;
        m->rattle = rep->rattle != 0u;
        m->impact_class = rep->impact_class;
    }
    if ((v & RATTLE_REPORT_V_RMS) != 0u) {
        /* RMS UQ32.32 -> dB re 1 um/s^2; rms = 0 gives DOMAIN with level 0, the wire's
         * "RMS <= 1 um/s^2" */
        rattle_q16_t level = 0;
        const rattle_err_t e = rattle_codec_rms_level(rep->rms, RATTLE_UQ32_FRAC, &level);
        if ((e == RATTLE_OK) || (e == RATTLE_ERR_DOMAIN)) {
            m->valid |= RATTLE_CODEC_RS_VALID_RMS;
            m->rms_level = level;
        }
    }
    if ((v & RATTLE_REPORT_V_INDEX) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_INDEX;
        m->index = (rep->index > (uint32_t)INT32_MAX) ? RATTLE_Q16_MAX : (rattle_q16_t)rep->index;
    }
    if ((v & RATTLE_REPORT_V_DB) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_DB;
        m->level_db = rep->level_db;
    }
    if ((v & RATTLE_REPORT_V_VD) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_VD;
        m->v_d = uq32_to_q16(rep->v_d);
    }
    /* the codec sends it only with the severity it qualifies (valid status, rattle, RMS) */
    m->uncertain = (rep->status & RATTLE_REPORT_S_UNCERTAIN) != 0u;
    m->uncertain_why = 0u; /* host readouts only (not on the wire) */
    if ((rep->status & RATTLE_REPORT_S_IRREGULAR) != 0u) {
        m->uncertain_why |= RATTLE_CODEC_WHY_IRREGULAR;
    }
    if ((rep->status & RATTLE_REPORT_S_HARMONICS) != 0u) {
        m->uncertain_why |= RATTLE_CODEC_WHY_HARMONICS;
    }
}

/* EstimatorStatus from the estimator output; speed_fresh = false: every value not available. */
static void est_msg(const rattle_est_out_t *out, bool speed_fresh, rattle_msg_estimator_status_t *m)
{
    const rattle_msg_estimator_status_t zero = {0};
    *m = zero;
    m->state = (out->state <= (uint8_t)RATTLE_EST_UNEXPLAINED) ? out->state
                                                               : (uint8_t)RATTLE_EST_UNEXPLAINED;
    m->periods = (out->periods > 255u) ? 255u : (uint8_t)out->periods;
    if (speed_fresh && (out->state == (uint8_t)RATTLE_EST_VALID)) {
        m->valid = RATTLE_CODEC_ES_VALID_ALL;
        m->omega_m = out->omega_m;
        m->delta_omega = out->delta_omega;
        m->quality = (rattle_q16_t)out->quality; /* Q0.16 in [0, 1) is Q15.16 in [0, 1) */
    } else if (speed_fresh && (out->state == (uint8_t)RATTLE_EST_UNEXPLAINED)) {
        m->valid = RATTLE_CODEC_ES_VALID_QUALITY; /* the quality says why */
        m->quality = (rattle_q16_t)out->quality;
    } else {
        /* not valid: state and periods only */
    }
}

/* E2E alive counter for the next frame of a slot (advances on every attempt). */
static uint8_t next_counter(rattle_node_t *node, rattle_codec_slot_t slot)
{
    const uint8_t c = node->tx_counter[slot];
    node->tx_counter[slot] = (uint8_t)((c + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
    return c;
}

/* Send an encoded frame (an encode that saturated a field still made a complete frame). */
static void send_frame(rattle_node_t *node, rattle_err_t enc, const rattle_can_frame_t *f,
                       uint32_t t_us)
{
    const bool made = ((enc == RATTLE_OK) || (enc == RATTLE_ERR_OVERFLOW)) && (f->len != 0u);
    if (made && (node->cfg.send(node->cfg.send_ctx, f, t_us) == RATTLE_OK)) {
        node->c.tx_frames++;
    } else {
        node->c.tx_errors++;
    }
}

/* The status frames of one task run (its frame and message locals live only here, off the
 * stack of the pair updates). */
static RATTLE_NOINLINE void status_send(rattle_node_t *node, uint32_t t_us)
{
    /* zeroed first: SETTLING, nothing valid, whatever the monitor writes (NOT_READY writes the
     * output; an error before it, e.g. STATE, writes nothing) */
    static const rattle_est_out_t none = {0};
    rattle_est_out_t out = none;
    rattle_err_t e = rattle_monitor_est(&node->mon, &out);
    const bool speed_fresh =
        ((e == RATTLE_OK) || (e == RATTLE_ERR_NOT_READY)) && node->have_speed && !node->speed_stale;
    const bool fresh = speed_fresh && node->have_state && !node->state_stale;
    rattle_can_frame_t f;
    rattle_msg_estimator_status_t es;
    est_msg(&out, speed_fresh, &es);
    const bool pub = node->cfg.publish;
    e = rattle_codec_encode_estimator_status_sent(
        &es, next_counter(node, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS), &f, NULL,
        pub ? &node->est : NULL);
    send_frame(node, e, &f, t_us);
    for (uint8_t p = 0u; p < node->n_pairs; p++) {
        rattle_msg_rattle_status_t rs;
        rattle_msg(&node->reports[p], p, fresh, &rs);
        const unsigned slot_n = (unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + p;
        const rattle_codec_slot_t slot = (rattle_codec_slot_t)slot_n;
        e = rattle_codec_encode_rattle_status_sent(&rs, next_counter(node, slot), &f, NULL,
                                                   pub ? &node->status[p] : NULL);
        send_frame(node, e, &f, t_us);
    }
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_node_status_task(rattle_node_t *node, uint32_t t_us)
{
    if (!rattle_node_ok(node)) {
        return;
    }
    rattle_node_check_stale(node, t_us);
    node->c.status_runs++;
    /* an invalid pair shows in its report's validity bits; the update cannot fail otherwise */
    const rattle_err_t e = rattle_monitor_update(&node->mon, node->reports, node->n_pairs);
    RATTLE_NODE_IGNORE(e);
    status_send(node, t_us);
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_node_diag_task(rattle_node_t *node, uint32_t t_us)
{
    if (!rattle_node_ok(node)) {
        return;
    }
    const rattle_msg_diagnostics_t d = {.rej_length = node->c.rej_length,
                                        .rej_unknown_id = node->c.rej_unknown_id,
                                        .rej_crc = node->c.rej_crc,
                                        .rej_sequence = node->c.rej_sequence,
                                        .rej_range = node->c.rej_range,
                                        .gaps = node->c.gaps,
                                        .stale = node->c.stale_speed + node->c.stale_state};
    rattle_can_frame_t f;
    const uint8_t ctr = next_counter(node, RATTLE_CODEC_SLOT_DIAGNOSTICS);
    send_frame(node, rattle_codec_encode_diagnostics(&d, ctr, &f, NULL), &f, t_us);
}

void rattle_node_run(rattle_node_t *node, uint32_t now_us)
{
    if (!rattle_node_ok(node) || !node->started) {
        return;
    }
    rattle_node_clock(node, now_us); /* a clock gone back re-anchors the schedule at now_us */
    /* Bounded: one pass per period boundary passed; a clock jump of more than 1000 periods
     * (100 s without a call) skips the missed runs instead of replaying them. */
    for (unsigned k = 0u; (k < 1000u) && rattle_node_at_or_after(now_us, node->next_status); k++) {
        const uint32_t t = node->next_status;
        rattle_node_status_task(node, t);
        if (rattle_node_at_or_after(t, node->next_diag)) {
            rattle_node_diag_task(node, t);
            node->next_diag += node->cfg.diag_period_us;
        }
        node->next_status = t + node->cfg.status_period_us;
    }
    if (rattle_node_at_or_after(now_us, node->next_status)) {
        node->next_status = now_us + node->cfg.status_period_us;
    }
}
