/* RMS acceleration -> RmsLevel (dB re 1 um/s^2), in the log2 domain of rattle/advanced/fix.h. */
#include "rattle/codec.h"

/* 20 log10(2) in Q8.24: 101008905 / 2^24 = 6.0205999017 (error -1.2e-8). */
#define DB_PER_OCTAVE_Q24 101008905LL
/* 20 log10(1 / 1e-6) = 120 dB, Q15.16 */
#define LEVEL_OFFSET_Q16 (120LL * 65536LL)

rattle_err_t rattle_codec_rms_level(uint64_t x, unsigned frac, rattle_q16_t *level)
{
    if (level == NULL) {
        return RATTLE_ERR_NULL;
    }
    *level = 0;
    if (frac > 63u) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    rattle_log2_t l2;
    rattle_err_t e = rattle_log2_uq(x, frac, &l2);
    if (e != RATTLE_OK) {
        return e; /* x == 0: RATTLE_ERR_DOMAIN, *level = 0 */
    }
    /* Q7.24 * Q8.24 = Q48; to Q16 with rounding (|l2| < 2^31, product < 2^58) */
    int64_t db = rattle_rshift_round((int64_t)l2 * DB_PER_OCTAVE_Q24, 32u) + LEVEL_OFFSET_Q16;
    *level = (rattle_q16_t)db; /* |db| <= 385 dB * 65536: fits */
    return RATTLE_OK;
}
