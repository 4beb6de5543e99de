/* Bit packing, scaling and range checks shared by every message codec.
 * Every signal is Intel (little-endian) and lies within the 8 data bytes, so a frame is handled
 * as one 64-bit little-endian word: a signal is a shift and a mask of it, for any start bit and
 * length of the layout table, without a loop over bits. */
#include "codec_layout.h"

/* The 8 data bytes as a little-endian word (byte 0 in bits 0..7), independent of host order. */
static uint64_t load_le64(const uint8_t *data)
{
    uint32_t lo = (uint32_t)data[0] | ((uint32_t)data[1] << 8) | ((uint32_t)data[2] << 16) |
                  ((uint32_t)data[3] << 24);
    uint32_t hi = (uint32_t)data[4] | ((uint32_t)data[5] << 8) | ((uint32_t)data[6] << 16) |
                  ((uint32_t)data[7] << 24);
    return ((uint64_t)hi << 32) | lo;
}

static void store_le64(uint8_t *data, uint64_t w)
{
    for (unsigned i = 0u; i < 8u; i++) {
        unsigned sh = 8u * i; /* 0..56 */
        data[i] = (uint8_t)(w >> sh);
    }
}

/* Mask of a signal's len (1..32) low bits. */
static uint32_t len_mask(const rattle_codec_sig_t *s)
{
    return (s->len >= 32u) ? UINT32_MAX : (((uint32_t)1u << s->len) - 1u);
}

void rattle_codec_put_word(uint64_t *w, const rattle_codec_sig_t *s, int32_t raw)
{
    uint64_t m = (uint64_t)len_mask(s) << s->start;
    uint64_t v = (uint64_t)(uint32_t)raw << s->start; /* two's complement for signed signals */
    *w = (*w & ~m) | (v & m);
}

void rattle_codec_put(uint8_t *data, const rattle_codec_sig_t *s, int32_t raw)
{
    uint64_t w = load_le64(data);
    rattle_codec_put_word(&w, s, raw);
    store_le64(data, w);
}

void rattle_codec_store_word(uint8_t *data, uint64_t w)
{
    store_le64(data, w);
}

int32_t rattle_codec_get(const uint8_t *data, const rattle_codec_sig_t *s)
{
    uint32_t v = (uint32_t)(load_le64(data) >> s->start) & len_mask(s);
    if (s->is_signed && (s->len < 32u)) {
        uint32_t sign = (uint32_t)1u << (s->len - 1u); /* len 1..31 */
        uint32_t flipped = v ^ sign;
        return (int32_t)flipped - (int32_t)sign; /* sign-extend; both fit in 31 bits */
    }
    return (int32_t)v;
}
/* round(n / d) with ties away from zero, d > 0, |n| < 2^63. */
static int64_t codec_div_round(int64_t n, int64_t d)
{
    uint64_t mag = (n >= 0) ? (uint64_t)n : ((uint64_t)0 - (uint64_t)n);
    uint64_t half = (uint64_t)d / 2u;
    uint64_t q;
    if (((uint64_t)d <= UINT32_MAX) && (mag <= (UINT32_MAX - half))) {
        /* same quotient with the 32-bit divider (no 64-bit division helper); covers every
         * decode of the current DBC and ordinary encodes */
        uint32_t q32 = (uint32_t)(mag + half) / (uint32_t)d;
        q = q32;
    } else {
        q = (mag + half) / (uint64_t)d;
    }
    return (n >= 0) ? (int64_t)q : -(int64_t)q;
}

int32_t rattle_codec_q16_to_raw(rattle_q16_t v, const rattle_codec_sig_t *s, uint32_t *sat,
                                uint32_t bit)
{
    int64_t raw = codec_div_round((int64_t)v * s->den, (int64_t)s->num * 65536);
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
    int64_t q = codec_div_round((int64_t)raw * s->num * 65536, s->den);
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
