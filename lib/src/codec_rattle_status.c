/* 0x3C0 + i RattleStatus_i: rattle severity of one gear pair. */
#include "codec_layout.h"

static const rattle_codec_sig_t sig_flag = RATTLE_L_RATTLE_STATUS_RATTLE_FLAG;
static const rattle_codec_sig_t sig_class = RATTLE_L_RATTLE_STATUS_IMPACT_CLASS;
static const rattle_codec_sig_t sig_valid = RATTLE_L_RATTLE_STATUS_STATUS_VALID;
static const rattle_codec_sig_t sig_uncertain = RATTLE_L_RATTLE_STATUS_UNCERTAIN;

/* The numeric fields in saturation-bit order, with their validity bit. */
#define RS_NUM 4u
static const rattle_codec_sig_t rs_sig_num[RS_NUM] = {
    RATTLE_L_RATTLE_STATUS_RMS_LEVEL, RATTLE_L_RATTLE_STATUS_INDEX, RATTLE_L_RATTLE_STATUS_LEVEL_DB,
    RATTLE_L_RATTLE_STATUS_VD};
static const uint8_t rs_valid_bit[RS_NUM] = {RATTLE_CODEC_RS_VALID_RMS, RATTLE_CODEC_RS_VALID_INDEX,
                                             RATTLE_CODEC_RS_VALID_DB, RATTLE_CODEC_RS_VALID_VD};

static rattle_q16_t *rs_field(rattle_msg_rattle_status_t *m, unsigned i)
{
    switch (i) {
    case 0u:
        return &m->rms_level;
    case 1u:
        return &m->index;
    case 2u:
        return &m->level_db;
    default:
        return &m->v_d;
    }
}

/* The contract's wire value of numeric field i (can-dbc/rattle.dbc), v a copy of the message:
 * - a valid status without rattle (RattleFlag 0) has RMS = 0: RmsLevel 0 ("RMS <= 1e-6"), Index 0,
 *   LevelDb -204.8 ("also means RMS = 0"), Vd 0, whatever the fields hold;
 * - RmsLevel below 0 dB and LevelDb below -204.8 dB are the floors of the DBC, not saturation;
 * - any other value outside its range is not representable: not available, saturation bit set. */
static int32_t rs_wire(rattle_msg_rattle_status_t *v, bool no_rattle, unsigned i, uint32_t *sat)
{
    const rattle_codec_sig_t *sig = &rs_sig_num[i];
    if (no_rattle) {
        return (i == 2u) ? sig->raw_min : 0;
    }
    if ((v->valid & rs_valid_bit[i]) == 0u) {
        return sig->na;
    }
    uint32_t s = 0u;
    const int32_t raw = rattle_codec_q16_to_raw(*rs_field(v, i), sig, &s, 1u);
    if ((s == 0u) || ((i != 1u) && (i != 3u) && (raw == sig->raw_min))) {
        return raw; /* in range, or a floor (RmsLevel, LevelDb) */
    }
    *sat |= (uint32_t)1u << i;
    return sig->na;
}

rattle_err_t rattle_codec_encode_rattle_status_sent(const rattle_msg_rattle_status_t *m,
                                                    uint8_t counter, rattle_can_frame_t *frame,
                                                    uint32_t *sat, rattle_msg_rattle_status_t *sent)
{
    if ((m == NULL) || (frame == NULL)) {
        return RATTLE_ERR_NULL;
    }
    if (sat != NULL) {
        *sat = 0u;
    }
    bool status_valid = (m->valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u;
    if ((counter > 15u) || (m->pair >= RATTLE_CODEC_PAIRS) ||
        (status_valid && (m->impact_class > (uint8_t)RATTLE_CODEC_IMPACT_DOUBLE))) {
        frame->len = 0u;
        return RATTLE_ERR_ABOVE_MAX;
    }
    unsigned slot_n = (unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + m->pair;
    rattle_codec_slot_t slot = (rattle_codec_slot_t)slot_n;
    rattle_msg_rattle_status_t v = *m; /* non-const copy for rs_field() */
    const bool no_rattle = status_valid && !m->rattle;
    uint32_t s = 0u;
    rattle_codec_frame_begin(frame, slot);
    uint64_t w = 0u;
    rattle_codec_put_word(&w, &sig_valid, status_valid ? 1 : 0);
    rattle_codec_put_word(&w, &sig_flag, (status_valid && m->rattle) ? 1 : 0);
    rattle_codec_put_word(
        &w, &sig_class, status_valid ? (int32_t)m->impact_class : (int32_t)RATTLE_CODEC_IMPACT_NA);
    const int32_t rms_raw = rs_wire(&v, no_rattle, 0u, &s);
    rattle_codec_put_word(&w, &rs_sig_num[0], rms_raw);
    for (unsigned i = 1u; i < RS_NUM; i++) {
        rattle_codec_put_word(&w, &rs_sig_num[i], rs_wire(&v, no_rattle, i, &s));
    }
    /* the contract: Uncertain only qualifies a severity that is on the wire (a rattling pair's
     * RmsLevel) */
    const bool uncertain =
        m->uncertain && status_valid && m->rattle && (rms_raw != rs_sig_num[0].na);
    rattle_codec_put_word(&w, &sig_uncertain, uncertain ? 1 : 0);
    rattle_codec_store_word(frame->data, w);
    rattle_err_t e = rattle_codec_frame_end(frame, slot, counter);
    if (sat != NULL) {
        *sat = s;
    }
    if ((e == RATTLE_OK) && (sent != NULL)) {
        /* what a receiver reads: the frame's own unpacking (every value was put in range) */
        e = rattle_codec_unpack_rattle_status(frame, m->pair, sent);
        if (e == RATTLE_OK) {
            /* the reason is not on the wire: the sender's, with the flag it qualifies */
            sent->uncertain_why = sent->uncertain ? m->uncertain_why : 0u;
        }
    }
    if (e != RATTLE_OK) {
        return e;
    }
    return (s != 0u) ? RATTLE_ERR_OVERFLOW : RATTLE_OK;
}

rattle_err_t rattle_codec_encode_rattle_status(const rattle_msg_rattle_status_t *m, uint8_t counter,
                                               rattle_can_frame_t *frame, uint32_t *sat)
{
    return rattle_codec_encode_rattle_status_sent(m, counter, frame, sat, NULL);
}

rattle_err_t rattle_codec_decode_rattle_status(const rattle_can_frame_t *frame,
                                               rattle_msg_rattle_status_t *m, uint8_t *counter)
{
    if ((frame == NULL) || (m == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rattle_msg_rattle_status_t out = {0};
    *m = out;
    rattle_codec_slot_t slot;
    rattle_err_t e = rattle_codec_slot_of(frame->id, &slot);
    if ((e != RATTLE_OK) || (slot < RATTLE_CODEC_SLOT_RATTLE_STATUS_0)) {
        return RATTLE_ERR_UNKNOWN_ID;
    }
    e = rattle_codec_frame_check(frame, slot);
    if (e != RATTLE_OK) {
        return e;
    }
    if (counter != NULL) {
        *counter = (uint8_t)(frame->data[1] & 0x0Fu);
    }
    return rattle_codec_unpack_rattle_status(
        frame, (uint8_t)((unsigned)slot - (unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0), m);
}

rattle_err_t rattle_codec_unpack_rattle_status(const rattle_can_frame_t *frame, uint8_t pair,
                                               rattle_msg_rattle_status_t *m)
{
    rattle_msg_rattle_status_t out = {0};
    *m = out;
    rattle_err_t e;
    out.pair = pair;
    if (rattle_codec_get(frame->data, &sig_valid) != 0) {
        int32_t cls = rattle_codec_get(frame->data, &sig_class);
        if (cls > (int32_t)RATTLE_CODEC_IMPACT_DOUBLE) {
            return RATTLE_ERR_ABOVE_MAX; /* a valid status must carry a class */
        }
        out.valid |= RATTLE_CODEC_RS_VALID_STATUS;
        out.impact_class = (uint8_t)cls;
        out.rattle = rattle_codec_get(frame->data, &sig_flag) != 0;
    }
    for (unsigned i = 0; i < RS_NUM; i++) {
        int32_t raw = rattle_codec_get(frame->data, &rs_sig_num[i]);
        if (raw == rs_sig_num[i].na) {
            continue;
        }
        e = rattle_codec_range(raw, &rs_sig_num[i]);
        if (e != RATTLE_OK) {
            return e;
        }
        *rs_field(&out, i) = rattle_codec_raw_to_q16(raw, &rs_sig_num[i]);
        out.valid |= rs_valid_bit[i];
    }
    if (rattle_codec_get(frame->data, &sig_uncertain) != 0) {
        if (!out.rattle || ((out.valid & RATTLE_CODEC_RS_VALID_RMS) == 0u)) {
            return RATTLE_ERR_INCONSISTENT; /* flags a severity that is not on the wire */
        }
        out.uncertain = true;
    }
    *m = out;
    return RATTLE_OK;
}
