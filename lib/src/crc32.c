/* CRC-32/ISO-HDLC (zlib), bitwise and table-free: the calibration image checksum. */
#include "rattle/calib.h"

uint32_t rattle_crc32(uint32_t crc, const uint8_t *data, size_t n)
{
    uint32_t c = ~crc;
    for (size_t i = 0u; i < n; i++) {
        c ^= data[i];
        for (unsigned b = 0u; b < 8u; b++) {
            uint32_t mask = (uint32_t)0u - (c & 1u);
            c = (c >> 1) ^ (0xEDB88320u & mask);
        }
    }
    return ~c;
}
