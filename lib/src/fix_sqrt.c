/* Integer square roots (exact). rattle_isqrt64: Zimmermann's recursive square root (Karatsuba
 * square root) on 32-bit words: a normalised input, the root of its top 4 bits, then four steps
 * that each double the root's bits with one 32-bit division; no loop. rattle_sqrt_uq adds one
 * multiply. Costs: bench.fix_isqrt64, bench.fix_sqrt_uq (host), the target report's per-call
 * counts of the estimator that calls it. */
#include "rattle/advanced/fix.h"

#include "inline_hint.h"

/* Leading zero bits of x != 0 (0..31): one CLZ instruction where the compiler has the builtin,
 * else a bounded loop. */
static inline RATTLE_ALWAYS_INLINE unsigned clz32(uint32_t x)
{
#if defined(__GNUC__) || defined(__clang__)
    return (unsigned)__builtin_clz(x);
#else
    unsigned n = 0u;
    uint32_t v = x;
    while ((v & 0x80000000u) == 0u) { /* x != 0: at most 31 steps */
        v <<= 1;
        n++;
    }
    return n;
#endif
}

/* One step of the recursive square root in base 2^k (k 2..8): from s' = floor(sqrt(N')) and
 * *r = N' - s'^2 of the top part N' >= 2^(2k - 2) (so s' >= 2^(k - 1)), the root of
 * N = N' 2^2k + a1 2^k + a0 (a1, a0 < 2^k), returned, and its remainder, in *r. The quotient q of
 * (r' 2^k + a1) by 2 s' overestimates the root's low half by at most 1, which the sign of the
 * remainder shows (P. Zimmermann, Karatsuba Square Root, INRIA RR-3805, 1999). Every term is
 * below 2^(2k + 2) <= 2^18. */
static inline RATTLE_ALWAYS_INLINE uint32_t sqrt_step(uint32_t sp, uint32_t *r, uint32_t a1,
                                                      uint32_t a0, unsigned k)
{
    /* floor((r' 2^k + a1) / 2) over s': the division by 2 s' */
    const uint32_t m = (*r << (k - 1u)) | (a1 >> 1);
    const uint32_t q = m / sp;
    const uint32_t u = ((m - (q * sp)) << 1) | (a1 & 1u);
    const uint32_t ua = (u << k) | a0;
    const uint32_t qq = q * q;
    uint32_t s = (sp << k) + q;
    uint32_t rem = ua - qq;
    if (ua < qq) {
        /* one too large: r + 2 s - 1 with this s is r + 2 (s - 1) + 1 */
        rem += (2u * s) - 1u;
        s--;
    }
    *r = rem;
    return s;
}

uint32_t rattle_isqrt64(uint64_t x)
{
    uint32_t hi = (uint32_t)(x >> 32);
    uint32_t lo = (uint32_t)x;
    unsigned sh = 0u; /* the even left shift that normalises x: its top 2 bits not both 0 */
    if (hi == 0u) {
        if (lo == 0u) {
            return 0u;
        }
        hi = lo;
        lo = 0u;
        sh = 32u;
    }
    const unsigned z = clz32(hi) & 30u;
    if (z != 0u) {
        hi = (hi << z) | (lo >> (32u - z));
        lo <<= z;
    }
    sh += z;
    /* every even-length top part of the normalised value is >= a quarter of its range: the
     * steps' condition. The top 4 bits (4 .. 15): root 2 or 3. */
    const uint32_t t4 = hi >> 28;
    uint32_t s = 2u;
    if (t4 >= 9u) {
        s = 3u;
    }
    uint32_t r = t4 - (s * s);
    s = sqrt_step(s, &r, (hi >> 26) & 3u, (hi >> 24) & 3u, 2u);
    s = sqrt_step(s, &r, (hi >> 20) & 0xFu, (hi >> 16) & 0xFu, 4u);
    s = sqrt_step(s, &r, (hi >> 8) & 0xFFu, hi & 0xFFu, 8u);
    /* the last step in base 2^16 (s' 2^15 .. 2^16 - 1, r' <= 2 s'): the dividend
     * r' 2^15 + a1 / 2 < 2^32, the remainder's terms up to 2^33 in 64 bits; only the root */
    const uint32_t a1 = lo >> 16;
    const uint32_t m = (r << 15) | (a1 >> 1);
    const uint32_t q = m / s;
    const uint32_t u = ((m - (q * s)) << 1) | (a1 & 1u);
    const uint64_t ua = ((uint64_t)u << 16) | (lo & 0xFFFFu);
    /* the root s 2^16 + q, less one if the remainder is negative; below 2^32 (modulo 2^32
     * before the correction) */
    uint32_t root = (s << 16) + q;
    if (ua < ((uint64_t)q * q)) {
        root--;
    }
    return root >> (sh / 2u);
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
