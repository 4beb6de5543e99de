/* CRC8 SAE-J1850 (poly 0x1D) and CRC8H2F (poly 0x2F), bitwise, MSB first, no reflection.
 * Bitwise rather than table-driven: 8 bytes per frame, no 256-byte tables in flash. */
#include "rattle/e2e.h"

static uint8_t crc8_update(uint8_t crc, uint8_t poly, const uint8_t *data, size_t len)
{
    if (data == NULL) {
        return crc;
    }
    for (size_t i = 0; i < len; i++) {
        crc = (uint8_t)(crc ^ data[i]);
        for (unsigned b = 0; b < 8u; b++) {
            if ((crc & 0x80u) != 0u) {
                crc = (uint8_t)((uint8_t)(crc << 1) ^ poly);
            } else {
                crc = (uint8_t)(crc << 1);
            }
        }
    }
    return crc;
}

uint8_t rattle_crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len)
{
    return crc8_update(crc, 0x1Du, data, len);
}

uint8_t rattle_crc8_j1850(const uint8_t *data, size_t len)
{
    return (uint8_t)(rattle_crc8_j1850_update(RATTLE_CRC8_J1850_INIT, data, len) ^
                     RATTLE_CRC8_XOROUT);
}

uint8_t rattle_crc8h2f_update(uint8_t crc, const uint8_t *data, size_t len)
{
    return crc8_update(crc, 0x2Fu, data, len);
}

uint8_t rattle_crc8h2f(const uint8_t *data, size_t len)
{
    return (uint8_t)(rattle_crc8h2f_update(RATTLE_CRC8_J1850_INIT, data, len) ^ RATTLE_CRC8_XOROUT);
}
