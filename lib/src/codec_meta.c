/* Contract metadata (IDs, cycle times, E2E data-ID lists), frame framing and the E2E receivers. */
#include "codec_layout.h"

static const rattle_codec_slot_info_t slot_table[RATTLE_CODEC_SLOT_COUNT] = RATTLE_L_SLOTS;

const rattle_codec_slot_info_t *rattle_codec_slot_info(rattle_codec_slot_t slot)
{
    if ((unsigned)slot >= (unsigned)RATTLE_CODEC_SLOT_COUNT) {
        return NULL;
    }
    return &slot_table[slot];
}

rattle_err_t rattle_codec_slot_of(uint32_t id, rattle_codec_slot_t *slot)
{
    if (slot == NULL) {
        return RATTLE_ERR_NULL;
    }
    for (unsigned i = 0; i < (unsigned)RATTLE_CODEC_SLOT_COUNT; i++) {
        if (slot_table[i].id == id) {
            *slot = (rattle_codec_slot_t)i;
            return RATTLE_OK;
        }
    }
    return RATTLE_ERR_UNKNOWN_ID;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
uint32_t rattle_codec_id_of(rattle_codec_slot_t slot)
{
    const rattle_codec_slot_info_t *si = rattle_codec_slot_info(slot);
    return (si != NULL) ? si->id : 0xFFFFFFFFu;
}

uint16_t rattle_codec_cycle_ms(rattle_codec_slot_t slot)
{
    const rattle_codec_slot_info_t *si = rattle_codec_slot_info(slot);
    return (si != NULL) ? si->cycle_ms : 0u;
}

const rattle_e2e_p2_config_t *rattle_codec_e2e_config(rattle_codec_slot_t slot)
{
    const rattle_codec_slot_info_t *si = rattle_codec_slot_info(slot);
    return (si != NULL) ? &si->e2e : NULL;
}

const char *rattle_codec_name(rattle_codec_slot_t slot)
{
    const rattle_codec_slot_info_t *si = rattle_codec_slot_info(slot);
    return (si != NULL) ? si->name : "?";
}

rattle_err_t rattle_codec_rx_init(rattle_codec_rx_t *rx)
{
    if (rx == NULL) {
        return RATTLE_ERR_NULL;
    }
    for (unsigned i = 0; i < (unsigned)RATTLE_CODEC_SLOT_COUNT; i++) {
        rattle_err_t e = rattle_e2e_p2_rx_init(&rx->e2e[i], slot_table[i].max_delta);
        if (e != RATTLE_OK) {
            return e;
        }
    }
    return RATTLE_OK;
}

void rattle_codec_frame_begin(rattle_can_frame_t *frame, rattle_codec_slot_t slot)
{
    frame->id = rattle_codec_id_of(slot);
    frame->len = RATTLE_CODEC_DLC;
    for (unsigned i = 0; i < RATTLE_CAN_MAX_LEN; i++) {
        frame->data[i] = 0u;
    }
}

rattle_err_t rattle_codec_frame_end(rattle_can_frame_t *frame, rattle_codec_slot_t slot,
                                    uint8_t counter)
{
    rattle_err_t e =
        rattle_e2e_p2_protect(rattle_codec_e2e_config(slot), counter, frame->data, frame->len);
    if (e != RATTLE_OK) {
        frame->len = 0u;
    }
    return e;
}

rattle_err_t rattle_codec_frame_check(const rattle_can_frame_t *frame, rattle_codec_slot_t slot)
{
    const rattle_codec_slot_info_t *si = rattle_codec_slot_info(slot);
    if ((si == NULL) || (frame->id != si->id)) {
        return RATTLE_ERR_UNKNOWN_ID;
    }
    if (frame->len != si->e2e.data_length) {
        return RATTLE_ERR_LENGTH;
    }
    if (rattle_e2e_p2_crc(&si->e2e, frame->data, frame->len) != frame->data[0]) {
        return RATTLE_ERR_CRC;
    }
    return RATTLE_OK;
}
