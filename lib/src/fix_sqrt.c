/* Integer square roots (exact, bounded loops: at most 32 shift-subtract steps, no multiply or
 * divide; rattle_sqrt_uq adds one multiply). Measured costs: docs/fixed-point.md. */
#include "rattle/advanced/fix.h"

uint32_t rattle_isqrt64(uint64_t x)
{
    uint64_t rem = x;
    uint64_t root = 0u;
    uint64_t bit = (uint64_t)1u << 62;
    /* Classic digit-by-digit method: one result bit per step, 32 steps (a fixed count, which
     * compilers unroll; skipping leading zero pairs was measured slower on full-width input). */
    for (unsigned i = 0u; i < 32u; i++) {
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
