/* 0x0C1 GearboxState: oil temperature and transmission state. */
#include "codec_layout.h"

static const rattle_codec_sig_t sig_trans = RATTLE_L_GEARBOX_STATE_TRANS_STATE;
static const rattle_codec_sig_t sig_clutch = RATTLE_L_GEARBOX_STATE_CLUTCH_ENGAGED;
static const rattle_codec_sig_t sig_idle = RATTLE_L_GEARBOX_STATE_IDLE;
static const rattle_codec_sig_t sig_oil = RATTLE_L_GEARBOX_STATE_OIL_TEMP;

rattle_err_t rattle_codec_encode_gearbox_state(const rattle_msg_gearbox_state_t *m, uint8_t counter,
                                               rattle_can_frame_t *frame, uint32_t *sat)
{
    if ((m == NULL) || (frame == NULL)) {
        return RATTLE_ERR_NULL;
    }
    uint32_t s = 0u;
    if (sat != NULL) {
        *sat = 0u;
    }
    if ((counter > 15u) || (m->trans_state > (uint8_t)sig_trans.raw_max)) {
        frame->len = 0u;
        return RATTLE_ERR_ABOVE_MAX;
    }
    rattle_codec_frame_begin(frame, RATTLE_CODEC_SLOT_GEARBOX_STATE);
    rattle_codec_put(frame->data, &sig_trans, (int32_t)m->trans_state);
    rattle_codec_put(frame->data, &sig_clutch, m->clutch_engaged ? 1 : 0);
    rattle_codec_put(frame->data, &sig_idle, m->idle ? 1 : 0);
    rattle_codec_put(frame->data, &sig_oil,
                     m->oil_temp_valid ? rattle_codec_q16_to_raw(m->oil_temp, &sig_oil, &s, 1u)
                                       : sig_oil.na);
    rattle_err_t e = rattle_codec_frame_end(frame, RATTLE_CODEC_SLOT_GEARBOX_STATE, counter);
    if (sat != NULL) {
        *sat = s;
    }
    if (e != RATTLE_OK) {
        return e;
    }
    return (s != 0u) ? RATTLE_ERR_OVERFLOW : RATTLE_OK;
}

static void gs_clear(rattle_msg_gearbox_state_t *m)
{
    m->oil_temp = 0;
    m->oil_temp_valid = false;
    m->trans_state = RATTLE_CODEC_TRANS_INVALID;
    m->clutch_engaged = false;
    m->idle = false;
}

rattle_err_t rattle_codec_decode_gearbox_state(const rattle_can_frame_t *frame,
                                               rattle_msg_gearbox_state_t *m, uint8_t *counter)
{
    if ((frame == NULL) || (m == NULL)) {
        return RATTLE_ERR_NULL;
    }
    gs_clear(m);
    rattle_err_t e = rattle_codec_frame_check(frame, RATTLE_CODEC_SLOT_GEARBOX_STATE);
    if (e != RATTLE_OK) {
        return e;
    }
    if (counter != NULL) {
        *counter = (uint8_t)(frame->data[1] & 0x0Fu);
    }
    return rattle_codec_unpack_gearbox_state(frame, m);
}

rattle_err_t rattle_codec_unpack_gearbox_state(const rattle_can_frame_t *frame,
                                               rattle_msg_gearbox_state_t *m)
{
    gs_clear(m);
    int32_t raw = rattle_codec_get(frame->data, &sig_oil);
    bool valid = (raw != sig_oil.na);
    if (valid) {
        rattle_err_t e = rattle_codec_range(raw, &sig_oil);
        if (e != RATTLE_OK) {
            return e;
        }
    }
    m->oil_temp = valid ? rattle_codec_raw_to_q16(raw, &sig_oil) : 0;
    m->oil_temp_valid = valid;
    m->trans_state = (uint8_t)rattle_codec_get(frame->data, &sig_trans);
    m->clutch_engaged = rattle_codec_get(frame->data, &sig_clutch) != 0;
    m->idle = rattle_codec_get(frame->data, &sig_idle) != 0;
    return RATTLE_OK;
}
