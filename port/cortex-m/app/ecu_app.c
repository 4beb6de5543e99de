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
    /* frame cycle: RATTLE_CODEC_SPEED_SAMPLES samples at the sensor rate (3 ms at 1 kHz) */
    e = rattle_speed_seq_init(&ecu->seq, (RATTLE_CODEC_SPEED_SAMPLES * 1000000u) /
                                             (uint32_t)calib->est.sample_rate_hz);
    if (e != RATTLE_OK) {
        return e;
    }
    ecu->n_pairs = calib->n_pairs;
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

/* An input silent past its timeout is stale: counted once, and nothing derived from it stays
 * valid (the estimator re-settles; oil and transmission state become invalid). */
static void check_stale(rattle_ecu_t *ecu, uint32_t t_us)
{
    if (ecu->have_speed && !ecu->speed_stale && at_or_after(t_us, ecu->t_speed) &&
        (uint32_t)(t_us - ecu->t_speed) > RATTLE_ECU_SPEED_TIMEOUT_US) {
        ecu->speed_stale = true;
        inc(&ecu->c.stale);
        (void)rattle_monitor_gap(&ecu->mon, 1u); /* the sample stream is broken */
    }
    if (ecu->have_state && !ecu->state_stale && at_or_after(t_us, ecu->t_state) &&
        (uint32_t)(t_us - ecu->t_state) > RATTLE_ECU_STATE_TIMEOUT_US) {
        ecu->state_stale = true;
        inc(&ecu->c.stale);
        (void)rattle_monitor_set_oil(&ecu->mon, 0, 0u);
        (void)rattle_monitor_set_state(&ecu->mon, (uint8_t)RATTLE_TRANS_INVALID);
    }
}

/* The 8-bit sequence of a CRC-checked PinionSpeed frame; false: do not use it (counted). */
static bool speed_sequence(rattle_ecu_t *ecu, uint8_t seq, uint32_t t_us)
{
    uint32_t lost = 0u;
    switch (rattle_speed_seq_check(&ecu->seq, seq, t_us, &lost)) {
    case RATTLE_SPEED_SEQ_REPEATED:
    case RATTLE_SPEED_SEQ_WRONG:
        inc(&ecu->c.rej_sequence);
        return false;
    case RATTLE_SPEED_SEQ_LOST:
        add(&ecu->c.lost_frames, lost);
        inc(&ecu->c.gaps);
        ecu->prev_missing = false;
        (void)rattle_monitor_gap(&ecu->mon, (lost > (UINT32_MAX / RATTLE_CODEC_SPEED_SAMPLES))
                                                ? UINT32_MAX
                                                : lost * RATTLE_CODEC_SPEED_SAMPLES);
        return true;
    case RATTLE_SPEED_SEQ_RESYNC:
        inc(&ecu->c.seq_resyncs);
        inc(&ecu->c.gaps);
        ecu->prev_missing = false;
        (void)rattle_monitor_gap(&ecu->mon, RATTLE_CODEC_SPEED_SAMPLES);
        return true;
    default:
        return true;
    }
}

static void use_speed(rattle_ecu_t *ecu, const rattle_codec_msg_t *msg, uint32_t t_us)
{
    const rattle_msg_pinion_speed_t *m = &msg->u.pinion_speed;
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        const bool missing = m->speed[i] == RATTLE_SAMPLE_MISSING;
        if (missing) {
            inc(&ecu->c.missing_samples);
            if (!ecu->prev_missing) {
                inc(&ecu->c.gaps); /* a run of missing samples is one gap event */
            }
        }
        ecu->prev_missing = missing;
    }
    (void)rattle_monitor_push(&ecu->mon, m->speed, RATTLE_CODEC_SPEED_SAMPLES);
    ecu->have_speed = true;
    ecu->speed_stale = false;
    ecu->t_speed = t_us;
}

static void use_state(rattle_ecu_t *ecu, const rattle_msg_gearbox_state_t *m, uint32_t t_us)
{
    (void)rattle_monitor_set_oil(&ecu->mon, m->oil_temp, m->oil_temp_valid ? 1u : 0u);
    (void)rattle_monitor_set_state(&ecu->mon, m->trans_state);
    ecu->have_state = true;
    ecu->state_stale = false;
    ecu->t_state = t_us;
}

void rattle_ecu_on_frame(rattle_ecu_t *ecu, const rattle_can_frame_t *frame, uint32_t t_us)
{
    if ((frame->id & RATTLE_ECU_INPUT_MASK) != RATTLE_ECU_INPUT_BLOCK || frame->id > 0x7FFu) {
        inc(&ecu->c.rx_foreign); /* another node's traffic: a hardware filter drops it */
        return;
    }
    if (!ecu->started) {
        ecu->started = true;
        ecu->next_status = t_us + RATTLE_ECU_STATUS_PERIOD_US;
        ecu->next_diag = t_us + RATTLE_ECU_DIAG_PERIOD_US;
    }
    rattle_ecu_run(ecu, t_us);
    inc(&ecu->c.rx_frames);
    check_stale(ecu, t_us); /* a frame that revives a stale input still counts the gap */
    rattle_codec_msg_t msg;
    /* PinionSpeed: CRC only here; its sequence is checked with all 8 bits and the receive time
     * (the 4-bit E2E counter cannot see 16 lost frames). */
    const bool speed = frame->id == RATTLE_CAN_ID_PINION_SPEED;
    rattle_err_t e = rattle_codec_decode(speed ? NULL : &ecu->rx, frame, &msg);
    if (e == RATTLE_OK && msg.slot != RATTLE_CODEC_SLOT_PINION_SPEED &&
        msg.slot != RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        e = RATTLE_ERR_UNKNOWN_ID; /* a frame of the contract, but not one of our inputs */
    }
    if (e != RATTLE_OK) {
        count_reject(ecu, e);
        return;
    }
    if (speed && !speed_sequence(ecu, msg.u.pinion_speed.seq, t_us)) {
        return;
    }
    inc(&ecu->c.rx_used);
    if (msg.slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        use_speed(ecu, &msg, t_us);
    } else {
        use_state(ecu, &msg.u.gearbox_state, t_us);
    }
}

/* E2E alive counter for the next frame of a slot (advances on every attempt). */
static uint8_t next_counter(rattle_ecu_t *ecu, rattle_codec_slot_t slot)
{
    const uint8_t c = ecu->tx_counter[slot];
    ecu->tx_counter[slot] = (uint8_t)((c + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
    return c;
}

static void send_frame(rattle_ecu_t *ecu, rattle_err_t enc, const rattle_can_frame_t *f)
{
    if (enc == RATTLE_OK && f->len != 0u && ecu->send(ecu->send_ctx, f) == RATTLE_OK) {
        inc(&ecu->c.tx_frames);
    } else {
        inc(&ecu->c.tx_errors);
    }
}

/* Saturation bit n of an encode -> the validity bit it clears: a saturated value is not
 * representable, so it travels as "not available", never as a clamped number flagged valid. */
static const uint8_t rs_sat_valid[4] = {RATTLE_CODEC_RS_VALID_RMS, RATTLE_CODEC_RS_VALID_INDEX,
                                        RATTLE_CODEC_RS_VALID_DB, RATTLE_CODEC_RS_VALID_VD};
static const uint8_t es_sat_valid[3] = {RATTLE_CODEC_ES_VALID_OMEGA_M, RATTLE_CODEC_ES_VALID_DELTA,
                                        RATTLE_CODEC_ES_VALID_QUALITY};

static rattle_err_t encode_rs(rattle_ecu_t *ecu, rattle_msg_rattle_status_t *m,
                              rattle_can_frame_t *f)
{
    const rattle_codec_slot_t slot =
        (rattle_codec_slot_t)((unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + m->pair);
    const uint8_t ctr = next_counter(ecu, slot);
    uint32_t sat = 0u;
    rattle_err_t e = rattle_codec_encode_rattle_status(m, ctr, f, &sat);
    if (e == RATTLE_ERR_OVERFLOW && sat != 0u) {
        for (unsigned b = 0; b < 4u; b++) {
            if ((sat & (1u << b)) != 0u) {
                m->valid = (uint8_t)(m->valid & ~rs_sat_valid[b]);
            }
        }
        e = rattle_codec_encode_rattle_status(m, ctr, f, &sat);
    }
    return e;
}

static rattle_err_t encode_es(rattle_ecu_t *ecu, rattle_msg_estimator_status_t *m,
                              rattle_can_frame_t *f)
{
    const uint8_t ctr = next_counter(ecu, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS);
    uint32_t sat = 0u;
    rattle_err_t e = rattle_codec_encode_estimator_status(m, ctr, f, &sat);
    if (e == RATTLE_ERR_OVERFLOW && sat != 0u) {
        for (unsigned b = 0; b < 3u; b++) {
            if ((sat & (1u << b)) != 0u) {
                m->valid = (uint8_t)(m->valid & ~es_sat_valid[b]);
            }
        }
        e = rattle_codec_encode_estimator_status(m, ctr, f, &sat);
    }
    return e;
}

static void status_task(rattle_ecu_t *ecu, uint32_t t_us)
{
    check_stale(ecu, t_us);
    inc(&ecu->c.status_runs);
    (void)rattle_monitor_update(&ecu->mon, ecu->reports, ecu->n_pairs);
    rattle_est_out_t out;
    (void)rattle_monitor_est(&ecu->mon, &out);
    const bool speed_fresh = ecu->have_speed && !ecu->speed_stale;
    const bool fresh = speed_fresh && ecu->have_state && !ecu->state_stale;
    rattle_can_frame_t f;
    rattle_msg_estimator_status_t es;
    rattle_ecu_est_msg(&out, speed_fresh, &es);
    send_frame(ecu, encode_es(ecu, &es, &f), &f);
    for (uint8_t p = 0; p < ecu->n_pairs; p++) {
        rattle_msg_rattle_status_t rs;
        rattle_ecu_rattle_msg(&ecu->reports[p], p, fresh, &rs);
        send_frame(ecu, encode_rs(ecu, &rs, &f), &f);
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
    const uint8_t ctr = next_counter(ecu, RATTLE_CODEC_SLOT_DIAGNOSTICS);
    send_frame(ecu, rattle_codec_encode_diagnostics(&d, ctr, &f, NULL), &f);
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
        ecu->t_task = t;
        status_task(ecu, t);
        if (at_or_after(t, ecu->next_diag)) {
            diag_task(ecu);
            ecu->next_diag += RATTLE_ECU_DIAG_PERIOD_US;
        }
        ecu->next_status = t + RATTLE_ECU_STATUS_PERIOD_US;
    }
    if (at_or_after(now_us, ecu->next_status)) {
        ecu->next_status = now_us + RATTLE_ECU_STATUS_PERIOD_US;
    }
}
