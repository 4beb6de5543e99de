/* AUTOSAR E2E Profile 2: protect (sender) and check (receiver state machine). */
#include "rattle/advanced/e2e.h"

#define P2_MIN_LEN 2u /* CRC byte + counter byte */

uint8_t rattle_e2e_p2_crc(const rattle_e2e_p2_config_t *cfg, const uint8_t *data, uint8_t len)
{
    if ((cfg == NULL) || (data == NULL) || (len < P2_MIN_LEN)) {
        return 0u;
    }
    uint8_t counter = (uint8_t)(data[1] & 0x0Fu);
    uint8_t crc = rattle_crc8h2f_update(RATTLE_CRC8_J1850_INIT, &data[1], (size_t)len - 1u);
    crc = rattle_crc8h2f_update(crc, &cfg->data_id_list[counter], 1u);
    return (uint8_t)(crc ^ RATTLE_CRC8_XOROUT);
}

rattle_err_t rattle_e2e_p2_rx_init(rattle_e2e_p2_rx_t *rx, uint8_t max_delta)
{
    if (rx == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (max_delta < 1u) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (max_delta > 15u) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    rx->max_delta = max_delta;
    rx->last = 0u;
    rx->lost = 0u;
    rx->waiting = true;
    rx->status = RATTLE_E2E_P2_NO_NEW_DATA;
    return RATTLE_OK;
}

rattle_err_t rattle_e2e_p2_protect(const rattle_e2e_p2_config_t *cfg, uint8_t counter,
                                   uint8_t *data, uint8_t len)
{
    if ((cfg == NULL) || (data == NULL)) {
        return RATTLE_ERR_NULL;
    }
    if ((len != cfg->data_length) || (len < P2_MIN_LEN) || (len > 8u)) {
        return RATTLE_ERR_LENGTH;
    }
    if (counter > 15u) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    data[1] = (uint8_t)((data[1] & 0xF0u) | counter);
    data[0] = rattle_e2e_p2_crc(cfg, data, len);
    return RATTLE_OK;
}

rattle_e2e_p2_status_t rattle_e2e_p2_check(const rattle_e2e_p2_config_t *cfg,
                                           rattle_e2e_p2_rx_t *rx, const uint8_t *data, uint8_t len)
{
    if ((cfg == NULL) || (rx == NULL)) {
        return RATTLE_E2E_P2_WRONG_CRC;
    }
    rx->lost = 0u;
    if (data == NULL) {
        rx->status = RATTLE_E2E_P2_NO_NEW_DATA;
        return rx->status;
    }
    if ((len != cfg->data_length) || (len < P2_MIN_LEN) || (len > 8u) ||
        (rattle_e2e_p2_crc(cfg, data, len) != data[0])) {
        rx->status = RATTLE_E2E_P2_WRONG_CRC;
        return rx->status;
    }
    uint8_t counter = (uint8_t)(data[1] & 0x0Fu);
    if (rx->waiting) {
        rx->waiting = false;
        rx->last = counter;
        rx->status = RATTLE_E2E_P2_INITIAL;
        return rx->status;
    }
    uint8_t delta = (uint8_t)((counter - rx->last) & 0x0Fu);
    if (delta == 0u) {
        rx->status = RATTLE_E2E_P2_REPEATED;
    } else if (delta == 1u) {
        rx->status = RATTLE_E2E_P2_OK;
        rx->last = counter;
    } else if (delta <= rx->max_delta) {
        rx->status = RATTLE_E2E_P2_OK_SOME_LOST;
        rx->lost = (uint8_t)(delta - 1u);
        rx->last = counter;
    } else {
        /* Too large a jump: do not use this frame, but take its counter as the new reference so
         * the next in-order frame is OK again (AUTOSAR resynchronisation). */
        rx->status = RATTLE_E2E_P2_WRONG_SEQUENCE;
        rx->last = counter;
    }
    return rx->status;
}

bool rattle_e2e_p2_usable(rattle_e2e_p2_status_t st)
{
    return (st == RATTLE_E2E_P2_OK) || (st == RATTLE_E2E_P2_OK_SOME_LOST) ||
           (st == RATTLE_E2E_P2_INITIAL);
}

rattle_err_t rattle_e2e_p2_err(rattle_e2e_p2_status_t st)
{
    switch (st) {
    case RATTLE_E2E_P2_OK:
    case RATTLE_E2E_P2_OK_SOME_LOST:
    case RATTLE_E2E_P2_INITIAL:
        return RATTLE_OK;
    case RATTLE_E2E_P2_REPEATED:
    case RATTLE_E2E_P2_WRONG_SEQUENCE:
        return RATTLE_ERR_SEQUENCE;
    case RATTLE_E2E_P2_NO_NEW_DATA:
        return RATTLE_ERR_STALE;
    case RATTLE_E2E_P2_WRONG_CRC:
    default:
        return RATTLE_ERR_CRC;
    }
}

const char *rattle_e2e_p2_status_str(rattle_e2e_p2_status_t st)
{
    switch (st) {
    case RATTLE_E2E_P2_OK:
        return "OK";
    case RATTLE_E2E_P2_NO_NEW_DATA:
        return "NO_NEW_DATA";
    case RATTLE_E2E_P2_WRONG_CRC:
        return "WRONG_CRC";
    case RATTLE_E2E_P2_INITIAL:
        return "INITIAL";
    case RATTLE_E2E_P2_REPEATED:
        return "REPEATED";
    case RATTLE_E2E_P2_OK_SOME_LOST:
        return "OK_SOME_LOST";
    case RATTLE_E2E_P2_WRONG_SEQUENCE:
        return "WRONG_SEQUENCE";
    default:
        return "UNKNOWN";
    }
}
