/* 0x3B0 EstimatorStatus: omega_m, delta_omega, quality, estimator state, periods. */
#include "codec_layout.h"

static const rattle_codec_sig_t sig_state = RATTLE_L_ESTIMATOR_STATUS_EST_STATE;
static const rattle_codec_sig_t sig_periods = RATTLE_L_ESTIMATOR_STATUS_PERIODS;

#define ES_NUM 3u
static const rattle_codec_sig_t es_sig_num[ES_NUM] = {RATTLE_L_ESTIMATOR_STATUS_OMEGA_M,
                                                      RATTLE_L_ESTIMATOR_STATUS_DELTA_OMEGA,
                                                      RATTLE_L_ESTIMATOR_STATUS_QUALITY};
static const uint8_t es_valid_bit[ES_NUM] = {
    RATTLE_CODEC_ES_VALID_OMEGA_M, RATTLE_CODEC_ES_VALID_DELTA, RATTLE_CODEC_ES_VALID_QUALITY};

static rattle_q16_t *es_field(rattle_msg_estimator_status_t *m, unsigned i)
{
    switch (i) {
    case 0u:
        return &m->omega_m;
    case 1u:
        return &m->delta_omega;
    default:
        return &m->quality;
    }
}

rattle_err_t rattle_codec_encode_estimator_status_sent(const rattle_msg_estimator_status_t *m,
                                                       uint8_t counter, rattle_can_frame_t *frame,
                                                       uint32_t *sat,
                                                       rattle_msg_estimator_status_t *sent)
{
    if ((m == NULL) || (frame == NULL)) {
        return RATTLE_ERR_NULL;
    }
    if (sat != NULL) {
        *sat = 0u;
    }
    if ((counter > 15u) || (m->state > (uint8_t)sig_state.raw_max)) {
        frame->len = 0u;
        return RATTLE_ERR_ABOVE_MAX;
    }
    rattle_msg_estimator_status_t v = *m;
    uint32_t s = 0u;
    rattle_codec_frame_begin(frame, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS);
    uint64_t w = 0u;
    rattle_codec_put_word(&w, &sig_state, (int32_t)m->state);
    rattle_codec_put_word(&w, &sig_periods, (int32_t)m->periods);
    for (unsigned i = 0; i < ES_NUM; i++) {
        int32_t raw = es_sig_num[i].na;
        if ((m->valid & es_valid_bit[i]) != 0u) {
            /* a value outside the range is not representable: not available (contract) */
            uint32_t f = 0u;
            raw = rattle_codec_q16_to_raw(*es_field(&v, i), &es_sig_num[i], &f, 1u);
            if (f != 0u) {
                s |= (uint32_t)1u << i;
                raw = es_sig_num[i].na;
            }
        }
        rattle_codec_put_word(&w, &es_sig_num[i], raw);
    }
    rattle_codec_store_word(frame->data, w);
    rattle_err_t e = rattle_codec_frame_end(frame, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, counter);
    if (sat != NULL) {
        *sat = s;
    }
    if ((e == RATTLE_OK) && (sent != NULL)) {
        /* what a receiver reads: the frame's own unpacking (every value was put in range) */
        e = rattle_codec_unpack_estimator_status(frame, sent);
    }
    if (e != RATTLE_OK) {
        return e;
    }
    return (s != 0u) ? RATTLE_ERR_OVERFLOW : RATTLE_OK;
}

rattle_err_t rattle_codec_encode_estimator_status(const rattle_msg_estimator_status_t *m,
                                                  uint8_t counter, rattle_can_frame_t *frame,
                                                  uint32_t *sat)
{
    return rattle_codec_encode_estimator_status_sent(m, counter, frame, sat, NULL);
}

rattle_err_t rattle_codec_decode_estimator_status(const rattle_can_frame_t *frame,
                                                  rattle_msg_estimator_status_t *m,
                                                  uint8_t *counter)
{
    if ((frame == NULL) || (m == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rattle_msg_estimator_status_t out = {0};
    *m = out;
    rattle_err_t e = rattle_codec_frame_check(frame, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS);
    if (e != RATTLE_OK) {
        return e;
    }
    if (counter != NULL) {
        *counter = (uint8_t)(frame->data[1] & 0x0Fu);
    }
    return rattle_codec_unpack_estimator_status(frame, m);
}

rattle_err_t rattle_codec_unpack_estimator_status(const rattle_can_frame_t *frame,
                                                  rattle_msg_estimator_status_t *m)
{
    rattle_msg_estimator_status_t out = {0};
    *m = out;
    rattle_err_t e;
    int32_t st = rattle_codec_get(frame->data, &sig_state);
    e = rattle_codec_range(st, &sig_state);
    if (e != RATTLE_OK) {
        return e;
    }
    out.state = (uint8_t)st;
    out.periods = (uint8_t)rattle_codec_get(frame->data, &sig_periods);
    for (unsigned i = 0; i < ES_NUM; i++) {
        int32_t raw = rattle_codec_get(frame->data, &es_sig_num[i]);
        if (raw == es_sig_num[i].na) {
            continue;
        }
        e = rattle_codec_range(raw, &es_sig_num[i]);
        if (e != RATTLE_OK) {
            return e;
        }
        *es_field(&out, i) = rattle_codec_raw_to_q16(raw, &es_sig_num[i]);
        out.valid |= es_valid_bit[i];
    }
    *m = out;
    return RATTLE_OK;
}
