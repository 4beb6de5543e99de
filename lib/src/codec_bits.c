/* Bit packing, scaling and range checks shared by every message codec. */
#include "codec_layout.h"

void rattle_codec_put(uint8_t *data, const rattle_codec_sig_t *s, int32_t raw)
{
    uint32_t v = (uint32_t)raw; /* two's complement for signed signals */
    for (unsigned i = 0; i < s->len; i++) {
        unsigned bit = (unsigned)s->start + i;
        uint8_t mask = (uint8_t)(1u << (bit & 7u));
        if (((v >> i) & 1u) != 0u) {
            data[bit >> 3] = (uint8_t)(data[bit >> 3] | mask);
        } else {
            data[bit >> 3] = (uint8_t)(data[bit >> 3] & (uint8_t)~mask);
        }
    }
}

int32_t rattle_codec_get(const uint8_t *data, const rattle_codec_sig_t *s)
{
    uint32_t v = 0u;
    for (unsigned i = 0; i < s->len; i++) {
        unsigned bit = (unsigned)s->start + i;
        v |= (((uint32_t)data[bit >> 3] >> (bit & 7u)) & 1u) << i;
    }
    if (s->is_signed && s->len < 32u && ((v >> (s->len - 1u)) & 1u) != 0u) {
        return (int32_t)((int64_t)v - ((int64_t)1 << s->len)); /* sign-extend */
    }
    return (int32_t)v;
}

/* round(n / d) with ties away from zero, d > 0. */
static int64_t div_round(int64_t n, int64_t d)
{
    return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}

int32_t rattle_codec_q16_to_raw(rattle_q16_t v, const rattle_codec_sig_t *s, uint32_t *sat,
                                uint32_t bit)
{
    int64_t raw = div_round((int64_t)v * s->den, (int64_t)s->num * 65536);
    if (raw < s->raw_min) {
        *sat |= bit;
        return s->raw_min;
    }
    if (raw > s->raw_max) {
        *sat |= bit;
        return s->raw_max;
    }
    return (int32_t)raw;
}

rattle_q16_t rattle_codec_raw_to_q16(int32_t raw, const rattle_codec_sig_t *s)
{
    int64_t q = div_round((int64_t)raw * s->num * 65536, s->den);
    if (q > INT32_MAX) {
        return INT32_MAX;
    }
    if (q < -INT32_MAX) {
        return -INT32_MAX;
    }
    return (rattle_q16_t)q;
}

rattle_err_t rattle_codec_range(int32_t raw, const rattle_codec_sig_t *s)
{
    if (raw < s->raw_min) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (raw > s->raw_max) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    return RATTLE_OK;
}
