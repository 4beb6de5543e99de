/* rattle_codec_decode(): dispatch on the CAN ID, run the E2E receiver, decode the message. */
#include "codec_layout.h"

static void clear_msg(rattle_codec_msg_t *out)
{
    rattle_codec_msg_t z = {0};
    *out = z;
    out->slot = RATTLE_CODEC_SLOT_COUNT;
    out->e2e = RATTLE_E2E_P2_NO_NEW_DATA;
}

/* The cleared message of a slot, as its decoder leaves it on error (speeds missing,
 * transmission state invalid, every validity flag false). */
static void clear_slot(rattle_codec_msg_t *out)
{
    if (out->slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
            out->u.pinion_speed.speed[i] = RATTLE_SAMPLE_MISSING;
        }
    } else if (out->slot == RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        out->u.gearbox_state.trans_state = (uint8_t)RATTLE_CODEC_TRANS_INVALID;
    } else {
        /* all-zero is the cleared state of the other messages */
    }
}

static rattle_err_t decode_slot(const rattle_can_frame_t *frame, rattle_codec_msg_t *out)
{
    switch (out->slot) {
    case RATTLE_CODEC_SLOT_PINION_SPEED:
        return rattle_codec_unpack_pinion_speed(frame, &out->u.pinion_speed);
    case RATTLE_CODEC_SLOT_GEARBOX_STATE:
        return rattle_codec_unpack_gearbox_state(frame, &out->u.gearbox_state);
    case RATTLE_CODEC_SLOT_ESTIMATOR_STATUS:
        return rattle_codec_unpack_estimator_status(frame, &out->u.estimator_status);
    case RATTLE_CODEC_SLOT_DIAGNOSTICS:
        return rattle_codec_unpack_diagnostics(frame, &out->u.diagnostics);
    default:
        return rattle_codec_unpack_rattle_status(
            frame, (uint8_t)((unsigned)out->slot - (unsigned)RATTLE_CODEC_SLOT_RATTLE_STATUS_0),
            &out->u.rattle_status);
    }
}

rattle_err_t rattle_codec_decode(rattle_codec_rx_t *rx, const rattle_can_frame_t *frame,
                                 rattle_codec_msg_t *out)
{
    if ((frame == NULL) || (out == NULL)) {
        return RATTLE_ERR_NULL;
    }
    clear_msg(out);
    rattle_codec_slot_t slot;
    rattle_err_t e = rattle_codec_slot_of(frame->id, &slot);
    if (e != RATTLE_OK) {
        return e;
    }
    out->slot = slot;
    clear_slot(out);
    const rattle_e2e_p2_config_t *cfg = rattle_codec_e2e_config(slot);
    if (frame->len != cfg->data_length) {
        return RATTLE_ERR_LENGTH;
    }
    out->counter = (uint8_t)(frame->data[1] & 0x0Fu);
    if (rx != NULL) {
        out->e2e = rattle_e2e_p2_check(cfg, &rx->e2e[slot], frame->data, frame->len);
        out->lost = rx->e2e[slot].lost;
    } else {
        out->e2e = (rattle_e2e_p2_crc(cfg, frame->data, frame->len) == frame->data[0])
                       ? RATTLE_E2E_P2_OK
                       : RATTLE_E2E_P2_WRONG_CRC;
    }
    e = rattle_e2e_p2_err(out->e2e);
    if (e != RATTLE_OK) {
        return e;
    }
    e = decode_slot(frame, out);
    if (e != RATTLE_OK) {
        /* the message decoder zeroed its part of the union; keep it that way */
        return e;
    }
    return RATTLE_OK;
}
