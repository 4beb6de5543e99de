/* 0x3B1 Diagnostics: free-running event counters (low 8 bits; stale events low 4 bits). */
#include "codec_layout.h"

#define DG_NUM 7u
static const rattle_codec_sig_t sig_cnt[DG_NUM] = {
    RATTLE_L_DIAGNOSTICS_REJ_LENGTH,  RATTLE_L_DIAGNOSTICS_REJ_UNKNOWN_ID,
    RATTLE_L_DIAGNOSTICS_REJ_CRC,     RATTLE_L_DIAGNOSTICS_REJ_SEQUENCE,
    RATTLE_L_DIAGNOSTICS_REJ_RANGE,   RATTLE_L_DIAGNOSTICS_GAPS,
    RATTLE_L_DIAGNOSTICS_STALE_EVENTS};

static uint32_t *dg_field(rattle_msg_diagnostics_t *m, unsigned i)
{
    switch (i) {
    case 0u:
        return &m->rej_length;
    case 1u:
        return &m->rej_unknown_id;
    case 2u:
        return &m->rej_crc;
    case 3u:
        return &m->rej_sequence;
    case 4u:
        return &m->rej_range;
    case 5u:
        return &m->gaps;
    default:
        return &m->stale;
    }
}

rattle_err_t rattle_codec_encode_diagnostics(const rattle_msg_diagnostics_t *m, uint8_t counter,
                                             rattle_can_frame_t *frame, uint32_t *sat)
{
    if ((m == NULL) || (frame == NULL)) {
        return RATTLE_ERR_NULL;
    }
    if (sat != NULL) {
        *sat = 0u; /* counters wrap by design; nothing saturates */
    }
    if (counter > 15u) {
        frame->len = 0u;
        return RATTLE_ERR_ABOVE_MAX;
    }
    rattle_msg_diagnostics_t v = *m;
    rattle_codec_frame_begin(frame, RATTLE_CODEC_SLOT_DIAGNOSTICS);
    uint64_t w = 0u;
    for (unsigned i = 0; i < DG_NUM; i++) {
        uint32_t mask = (1u << sig_cnt[i].len) - 1u; /* len 4..8 */
        uint32_t cnt = *dg_field(&v, i) & mask;
        rattle_codec_put_word(&w, &sig_cnt[i], (int32_t)cnt);
    }
    rattle_codec_store_word(frame->data, w);
    return rattle_codec_frame_end(frame, RATTLE_CODEC_SLOT_DIAGNOSTICS, counter);
}

rattle_err_t rattle_codec_decode_diagnostics(const rattle_can_frame_t *frame,
                                             rattle_msg_diagnostics_t *m, uint8_t *counter)
{
    if ((frame == NULL) || (m == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rattle_msg_diagnostics_t out = {0};
    *m = out;
    rattle_err_t e = rattle_codec_frame_check(frame, RATTLE_CODEC_SLOT_DIAGNOSTICS);
    if (e != RATTLE_OK) {
        return e;
    }
    if (counter != NULL) {
        *counter = (uint8_t)(frame->data[1] & 0x0Fu);
    }
    return rattle_codec_unpack_diagnostics(frame, m);
}

rattle_err_t rattle_codec_unpack_diagnostics(const rattle_can_frame_t *frame,
                                             rattle_msg_diagnostics_t *m)
{
    rattle_msg_diagnostics_t out = {0};
    for (unsigned i = 0; i < DG_NUM; i++) {
        *dg_field(&out, i) = (uint32_t)rattle_codec_get(frame->data, &sig_cnt[i]);
    }
    *m = out;
    return RATTLE_OK;
}
