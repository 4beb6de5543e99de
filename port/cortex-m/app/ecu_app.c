/* The rattle ECU application (see ecu_app.h). */
#include "ecu_app.h"

#include <stddef.h>

#include "ecu_status.h"

static void inc(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

static void add(uint32_t *c, uint32_t n)
{
    *c = (UINT32_MAX - *c < n) ? UINT32_MAX : *c + n;
}

/* true if time a is at or after time b on the wrapping 32-bit microsecond clock */
static bool at_or_after(uint32_t a, uint32_t b)
{
    return (uint32_t)(a - b) < 0x80000000u;
}

rattle_err_t rattle_ecu_init(rattle_ecu_t *ecu, const rattle_calib_t *calib,
                             rattle_ecu_send_fn send, void *send_ctx, rattle_diag_t *diag)
{
    if (ecu == NULL || calib == NULL || send == NULL) {
        return RATTLE_ERR_NULL;
    }
    const rattle_ecu_t zero = {0};
    *ecu = zero;
    rattle_err_t e = rattle_calib_verify(calib, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    const rattle_monitor_config_t cfg = {
        .est = calib->est, .oil = calib->oil, .params = NULL, .calib = calib};
    e = rattle_monitor_init(&ecu->mon, &cfg, ecu->pairs, calib->n_pairs, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    e = rattle_codec_rx_init(&ecu->rx);
    if (e != RATTLE_OK) {
        return e;
    }
    ecu->n_pairs = calib->n_pairs;
    ecu->speed_stale = true;
    ecu->state_stale = true;
    ecu->send = send;
    ecu->send_ctx = send_ctx;
    return RATTLE_OK;
}

static void count_reject(rattle_ecu_t *ecu, rattle_err_t e)
{
    switch (e) {
    case RATTLE_ERR_LENGTH:
        inc(&ecu->c.rej_length);
        break;
    case RATTLE_ERR_UNKNOWN_ID:
        inc(&ecu->c.rej_unknown_id);
        break;
    case RATTLE_ERR_CRC:
        inc(&ecu->c.rej_crc);
        break;
    case RATTLE_ERR_SEQUENCE:
        inc(&ecu->c.rej_sequence);
        break;
    default: /* BELOW_MIN / ABOVE_MAX and anything else the decoder finds out of range */
        inc(&ecu->c.rej_range);
        break;
    }
}

static void use_speed(rattle_ecu_t *ecu, const rattle_msg_pinion_speed_t *m, uint32_t t_us)
{
    uint32_t lost = 0u;
    if (ecu->have_speed) {
        lost = (uint8_t)(m->seq - ecu->last_seq - 1u); /* 8-bit frame sequence */
        if (lost == 0u && ecu->speed_stale) {
            lost = 256u; /* timed out and the sequence wrapped onto itself: at least a lap */
        }
    }
    if (lost > 0u) {
        add(&ecu->c.lost_frames, lost);
        inc(&ecu->c.gaps);
        (void)rattle_monitor_gap(&ecu->mon, lost * RATTLE_CODEC_SPEED_SAMPLES);
    }
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        if (m->speed[i] == RATTLE_SAMPLE_MISSING) {
            inc(&ecu->c.missing_samples);
        }
    }
    (void)rattle_monitor_push(&ecu->mon, m->speed, RATTLE_CODEC_SPEED_SAMPLES);
    ecu->last_seq = m->seq;
    ecu->have_speed = true;
    ecu->speed_stale = false;
    ecu->t_speed = t_us;
}

static void use_state(rattle_ecu_t *ecu, const rattle_msg_gearbox_state_t *m, uint32_t t_us)
{
    (void)rattle_monitor_set_state(&ecu->mon, m->trans_state);
    (void)rattle_monitor_set_oil(&ecu->mon, m->oil_temp, m->oil_temp_valid ? 1u : 0u);
    ecu->have_state = true;
    ecu->state_stale = false;
    ecu->t_state = t_us;
}

void rattle_ecu_on_frame(rattle_ecu_t *ecu, const rattle_can_frame_t *frame, uint32_t t_us)
{
    if (!ecu->started) {
        ecu->started = true;
        ecu->next_status = t_us + RATTLE_ECU_STATUS_PERIOD_US;
        ecu->next_diag = t_us + RATTLE_ECU_DIAG_PERIOD_US;
    }
    rattle_ecu_run(ecu, t_us);
    inc(&ecu->c.rx_frames);
    rattle_codec_msg_t msg;
    const rattle_err_t e = rattle_codec_decode(&ecu->rx, frame, &msg);
    if (e != RATTLE_OK) {
        count_reject(ecu, e);
        return;
    }
    if (msg.slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        use_speed(ecu, &msg.u.pinion_speed, t_us);
    } else if (msg.slot == RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        use_state(ecu, &msg.u.gearbox_state, t_us);
    } else {
        inc(&ecu->c.rej_unknown_id); /* a valid frame of the contract, but one of our outputs */
        return;
    }
    inc(&ecu->c.rx_used);
}

static void send_frame(rattle_ecu_t *ecu, rattle_err_t enc, const rattle_can_frame_t *f,
                       rattle_codec_slot_t slot)
{
    /* RATTLE_ERR_OVERFLOW: a value saturated, the frame is complete and protected */
    if ((enc == RATTLE_OK || enc == RATTLE_ERR_OVERFLOW) &&
        ecu->send(ecu->send_ctx, f) == RATTLE_OK) {
        inc(&ecu->c.tx_frames);
    } else {
        inc(&ecu->c.tx_errors);
    }
    ecu->tx_counter[slot] = (uint8_t)((ecu->tx_counter[slot] + 1u) & 0xFu);
}

static void check_stale(rattle_ecu_t *ecu, uint32_t t_us)
{
    const bool speed_old =
        !ecu->have_speed || (uint32_t)(t_us - ecu->t_speed) > RATTLE_ECU_SPEED_TIMEOUT_US;
    if (speed_old && !ecu->speed_stale) {
        inc(&ecu->c.stale);
    }
    ecu->speed_stale = speed_old;
    const bool state_old =
        !ecu->have_state || (uint32_t)(t_us - ecu->t_state) > RATTLE_ECU_STATE_TIMEOUT_US;
    if (state_old && !ecu->state_stale) {
        inc(&ecu->c.stale);
        (void)rattle_monitor_set_state(&ecu->mon, (uint8_t)RATTLE_TRANS_INVALID);
        (void)rattle_monitor_set_oil(&ecu->mon, 0, 0u);
    }
    ecu->state_stale = state_old;
}

static void status_task(rattle_ecu_t *ecu, uint32_t t_us)
{
    check_stale(ecu, t_us);
    inc(&ecu->c.status_runs);
    (void)rattle_monitor_update(&ecu->mon, ecu->reports, ecu->n_pairs);
    rattle_est_out_t out;
    (void)rattle_monitor_est(&ecu->mon, &out);
    const bool fresh = !ecu->speed_stale && !ecu->state_stale;
    rattle_can_frame_t f;
    rattle_msg_estimator_status_t es;
    rattle_ecu_est_msg(&out, !ecu->speed_stale, &es);
    rattle_codec_slot_t slot = RATTLE_CODEC_SLOT_ESTIMATOR_STATUS;
    send_frame(ecu, rattle_codec_encode_estimator_status(&es, ecu->tx_counter[slot], &f, NULL), &f,
               slot);
    for (uint8_t p = 0; p < ecu->n_pairs; p++) {
        rattle_msg_rattle_status_t rs;
        rattle_ecu_rattle_msg(&ecu->reports[p], p, fresh, &rs);
        slot = (rattle_codec_slot_t)((unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + p);
        send_frame(ecu, rattle_codec_encode_rattle_status(&rs, ecu->tx_counter[slot], &f, NULL), &f,
                   slot);
    }
}

static void diag_task(rattle_ecu_t *ecu)
{
    const rattle_msg_diagnostics_t d = {.rej_length = ecu->c.rej_length,
                                        .rej_unknown_id = ecu->c.rej_unknown_id,
                                        .rej_crc = ecu->c.rej_crc,
                                        .rej_sequence = ecu->c.rej_sequence,
                                        .rej_range = ecu->c.rej_range,
                                        .gaps = ecu->c.gaps,
                                        .stale = ecu->c.stale};
    rattle_can_frame_t f;
    const rattle_codec_slot_t slot = RATTLE_CODEC_SLOT_DIAGNOSTICS;
    send_frame(ecu, rattle_codec_encode_diagnostics(&d, ecu->tx_counter[slot], &f, NULL), &f, slot);
}

void rattle_ecu_run(rattle_ecu_t *ecu, uint32_t now_us)
{
    if (!ecu->started) {
        return;
    }
    /* Bounded: one pass per period boundary passed; a clock jump of more than 1000 periods
     * (100 s without a call) skips the missed runs instead of replaying them. */
    for (unsigned k = 0; k < 1000u && at_or_after(now_us, ecu->next_status); k++) {
        const uint32_t t = ecu->next_status;
        status_task(ecu, t);
        ecu->next_status = t + RATTLE_ECU_STATUS_PERIOD_US;
        if (at_or_after(t, ecu->next_diag)) {
            diag_task(ecu);
            ecu->next_diag += RATTLE_ECU_DIAG_PERIOD_US;
        }
    }
    if (at_or_after(now_us, ecu->next_status)) {
        ecu->next_status = now_us + RATTLE_ECU_STATUS_PERIOD_US;
    }
}
