/* Integer square roots (exact, bounded loops: at most 32 shift-subtract steps, no multiply or
 * divide; rattle_sqrt_uq adds one multiply). Measured costs: docs/fixed-point.md. */
#include "rattle/fix.h"

uint32_t rattle_isqrt64(uint64_t x)
{
    uint64_t rem = x;
    uint64_t root = 0u;
    /* Start at the highest power of 4 <= x (bounded binary search, 5 steps), so that small
     * arguments take fewer steps: ceil(bits(x) / 2) steps, at most 32. */
    unsigned p = 0u; /* even bit position of the start bit */
    for (unsigned s = 32u; s > 1u; s >>= 1) {
        if ((x >> (p + s)) != 0u) {
            p += s;
        }
    }
    uint64_t bit = (uint64_t)1u << p;
    const unsigned steps = (p / 2u) + 1u;
    /* Classic digit-by-digit method: one result bit per step. */
    for (unsigned i = 0u; i < steps; i++) {
        const uint64_t trial = root + bit;
        if (rem >= trial) {
            rem -= trial;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)root;
}

uint32_t rattle_sqrt_uq(uint32_t x, unsigned frac)
{
    uint32_t r = 0u;
    if (frac <= 32u) {
        /* sqrt(x 2^-frac) 2^frac = sqrt(x 2^frac); x 2^frac < 2^64 */
        const uint64_t n = (uint64_t)x << frac;
        const uint32_t s = rattle_isqrt64(n);
        /* round to nearest: sqrt(n) > s + 1/2  <=>  n - s^2 > s (no ties for integers).
         * n <= (2^32 - 1) 2^32 < (2^32 - 1/2)^2, so s + 1 never exceeds UINT32_MAX. */
        if ((n - ((uint64_t)s * s)) > (uint64_t)s) {
            r = s + 1u;
        } else {
            r = s;
        }
    }
    return r;
}
