/* 0x0C0 PinionSpeed: three pinion speed samples, 8-bit frame sequence (SpeedSeq:Counter). */
#include "codec_layout.h"

static const rattle_codec_sig_t sig_seq = RATTLE_L_PINION_SPEED_SPEED_SEQ;
static const rattle_codec_sig_t sig_speed[RATTLE_CODEC_SPEED_SAMPLES] = {
    RATTLE_L_PINION_SPEED_SPEED0, RATTLE_L_PINION_SPEED_SPEED1, RATTLE_L_PINION_SPEED_SPEED2};

rattle_err_t rattle_codec_encode_pinion_speed(const rattle_msg_pinion_speed_t *m,
                                              rattle_can_frame_t *frame, uint32_t *sat)
{
    if ((m == NULL) || (frame == NULL)) {
        return RATTLE_ERR_NULL;
    }
    uint32_t s = 0u;
    rattle_codec_frame_begin(frame, RATTLE_CODEC_SLOT_PINION_SPEED);
    rattle_codec_put(frame->data, &sig_seq, (int32_t)(m->seq >> 4));
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        int32_t raw = (m->speed[i] == RATTLE_SAMPLE_MISSING)
                          ? sig_speed[i].na
                          : rattle_codec_q16_to_raw(m->speed[i], &sig_speed[i], &s, 1u << i);
        rattle_codec_put(frame->data, &sig_speed[i], raw);
    }
    rattle_err_t e =
        rattle_codec_frame_end(frame, RATTLE_CODEC_SLOT_PINION_SPEED, (uint8_t)(m->seq & 0x0Fu));
    if (sat != NULL) {
        *sat = s;
    }
    if (e != RATTLE_OK) {
        return e;
    }
    return (s != 0u) ? RATTLE_ERR_OVERFLOW : RATTLE_OK;
}

static void ps_clear(rattle_msg_pinion_speed_t *m)
{
    m->seq = 0u;
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        m->speed[i] = RATTLE_SAMPLE_MISSING;
    }
}

rattle_err_t rattle_codec_decode_pinion_speed(const rattle_can_frame_t *frame,
                                              rattle_msg_pinion_speed_t *m)
{
    if ((frame == NULL) || (m == NULL)) {
        return RATTLE_ERR_NULL;
    }
    ps_clear(m);
    rattle_err_t e = rattle_codec_frame_check(frame, RATTLE_CODEC_SLOT_PINION_SPEED);
    if (e != RATTLE_OK) {
        return e;
    }
    return rattle_codec_unpack_pinion_speed(frame, m);
}

rattle_err_t rattle_codec_unpack_pinion_speed(const rattle_can_frame_t *frame,
                                              rattle_msg_pinion_speed_t *m)
{
    ps_clear(m);
    rattle_err_t e;
    rattle_msg_pinion_speed_t out;
    uint32_t seq_hi = (uint32_t)rattle_codec_get(frame->data, &sig_seq); /* 0..15 */
    out.seq = (uint8_t)((seq_hi << 4) | ((uint32_t)frame->data[1] & 0x0Fu));
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        int32_t raw = rattle_codec_get(frame->data, &sig_speed[i]);
        if (raw == sig_speed[i].na) {
            out.speed[i] = RATTLE_SAMPLE_MISSING;
            continue;
        }
        /* unreachable with the current DBC (every other u16 is in range), kept so a narrower
         * range in the DBC is enforced without code changes */
        e = rattle_codec_range(raw, &sig_speed[i]);
        if (e != RATTLE_OK) {
            return e;
        }
        out.speed[i] = rattle_codec_raw_to_q16(raw, &sig_speed[i]);
    }
    *m = out;
    return RATTLE_OK;
}
