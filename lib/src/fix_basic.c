/* Saturating add/sub/mul, rounding shift and rounded division for the rattle Q formats.
 *
 * Cost notes: add/sub/mul are a handful of instructions and inline-friendly. rattle_div_q /
 * rattle_udiv_q64 use one 64-bit division (on Cortex-M4 a call to libgcc's __aeabi_uldivmod, which
 * has no hardware 64-bit divide) and, only when the scaled remainder does not fit 64 bits, a
 * bounded shift-subtract loop of at most 63 steps. Keep them off per-sample paths.
 */
#include "rattle/advanced/fix.h"

#include <stdbool.h>
#include <stddef.h>

int32_t rattle_sat32(int64_t x)
{
    int32_t r;
    if (x > (int64_t)INT32_MAX) {
        r = INT32_MAX;
    } else if (x < (int64_t)INT32_MIN) {
        r = (int32_t)INT32_MIN;
    } else {
        r = (int32_t)x;
    }
    return r;
}

int64_t rattle_rshift_round(int64_t x, unsigned sh)
{
    int64_t r;
    if (sh == 0u) {
        r = x;
    } else if (sh >= 64u) {
        r = 0; /* |x| / 2^64 < 0.5 */
    } else {
        /* floor quotient and its non-negative remainder (the low sh bits); round up when the
         * remainder exceeds half, or equals it for x >= 0 (ties away from zero: for x < 0 the
         * floor already is the value away from zero). q + 1 cannot overflow for sh >= 1. */
        const int64_t q = rattle_asr64(x, sh);
        const unsigned keep = 64u - sh;
        const uint64_t mask = UINT64_MAX >> keep;
        const uint64_t rem = (uint64_t)x & mask;
        const unsigned sm1 = sh - 1u;
        const uint64_t half = (uint64_t)1u << sm1;
        const bool up = (rem > half) || ((rem == half) && (x >= 0));
        r = q;
        if (up) {
            r = q + 1;
        }
    }
    return r;
}

rattle_q16_t rattle_q16_add_sat(rattle_q16_t a, rattle_q16_t b)
{
    return rattle_sat32((int64_t)a + (int64_t)b);
}

rattle_q16_t rattle_q16_sub_sat(rattle_q16_t a, rattle_q16_t b)
{
    return rattle_sat32((int64_t)a - (int64_t)b);
}

rattle_q16_t rattle_q16_mul(rattle_q16_t a, rattle_q16_t b)
{
    return rattle_sat32(rattle_round_shr64((int64_t)a * (int64_t)b, 16u));
}

rattle_q31_t rattle_q31_mul(rattle_q31_t a, rattle_q31_t b)
{
    return rattle_sat32(rattle_round_shr64((int64_t)a * (int64_t)b, 31u));
}

rattle_q30_t rattle_q30_mul(rattle_q30_t a, rattle_q30_t b)
{
    return rattle_sat32(rattle_round_shr64((int64_t)a * (int64_t)b, 30u));
}

/* round(n * 2^frac / d) for d != 0, frac 0..63. Returns false (and *q = limit) if the result
 * exceeds limit. Ties round up (away from zero for the magnitude). */
static bool udiv_round(uint64_t n, uint64_t d, unsigned frac, uint64_t limit, uint64_t *q)
{
    const uint64_t q0 = n / d;
    uint64_t r = n % d;
    bool ok = true;

    if (q0 > (limit >> frac)) {
        ok = false;
    } else {
        uint64_t f = 0u;
        uint64_t res;
        if (frac == 0u) {
            /* nothing to add: r is the rounding remainder */
        } else if (r <= (UINT64_MAX >> frac)) {
            const uint64_t num = r << frac;
            f = num / d; /* < 2^frac because r < d */
            r = num % d;
        } else {
            /* Long division, one bit per step; r < d always, 2r may carry out of 64 bits. */
            for (unsigned i = 0u; i < frac; i++) {
                const bool carry = (r >> 63) != 0u;
                r <<= 1;
                f <<= 1;
                if (carry || (r >= d)) {
                    r -= d; /* wraps back to the true value 2r - d < d when carry */
                    f |= 1u;
                }
            }
        }
        res = (q0 << frac) | f;
        if (res > limit) {
            ok = false;
        } else if (r >= (d - r)) { /* remainder >= d/2: round up */
            if (res == limit) {
                ok = false;
            } else {
                res++;
            }
        } else {
            /* rounded down */
        }
        if (ok) {
            *q = res;
        }
    }
    if (!ok) {
        *q = limit;
    }
    return ok;
}

rattle_err_t rattle_div_q(int64_t num, int64_t den, unsigned frac, int32_t *out)
{
    rattle_err_t err = RATTLE_OK;
    RATTLE_ASSERT(out != NULL);
    if (den == 0) {
        *out = 0;
        err = RATTLE_ERR_DIV0;
    } else if (frac > 62u) {
        *out = 0;
        err = RATTLE_ERR_ABOVE_MAX;
    } else {
        const bool neg = ((num < 0) != (den < 0));
        const uint64_t n = (num < 0) ? (0u - (uint64_t)num) : (uint64_t)num;
        const uint64_t d = (den < 0) ? (0u - (uint64_t)den) : (uint64_t)den;
        const uint64_t limit = neg ? ((uint64_t)INT32_MAX + 1u) : (uint64_t)INT32_MAX;
        uint64_t q = 0u;
        if (!udiv_round(n, d, frac, limit, &q)) {
            err = RATTLE_ERR_OVERFLOW;
        }
        /* q <= 2^31: the negation is done in int64 */
        *out = neg ? (int32_t)(-(int64_t)q) : (int32_t)q;
    }
    return err;
}

rattle_err_t rattle_udiv_q64(uint64_t num, uint64_t den, unsigned frac, uint64_t *out)
{
    rattle_err_t err = RATTLE_OK;
    RATTLE_ASSERT(out != NULL);
    if (den == 0u) {
        *out = 0u;
        err = RATTLE_ERR_DIV0;
    } else if (frac > 63u) {
        *out = 0u;
        err = RATTLE_ERR_ABOVE_MAX;
    } else if (!udiv_round(num, den, frac, UINT64_MAX, out)) {
        err = RATTLE_ERR_OVERFLOW;
    } else {
        /* OK */
    }
    return err;
}
