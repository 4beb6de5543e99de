/* Internal 128-bit helpers for the physics modules (see wide.h). */
#include "wide.h"

#include <stdbool.h>

rattle_u128_t rattle_u128_mul(uint64_t a, uint64_t b)
{
    rattle_u128_t r;
#if defined(__SIZEOF_INT128__)
    unsigned __int128 p = (unsigned __int128)a * b;
    r.hi = (uint64_t)(p >> 64);
    r.lo = (uint64_t)p;
#else
    uint64_t a0 = a & 0xFFFFFFFFu;
    uint64_t a1 = a >> 32;
    uint64_t b0 = b & 0xFFFFFFFFu;
    uint64_t b1 = b >> 32;
    uint64_t p00 = a0 * b0;
    uint64_t p01 = a0 * b1;
    uint64_t p10 = a1 * b0;
    uint64_t p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
    r.lo = (mid << 32) | (p00 & 0xFFFFFFFFu);
    r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
#endif
    return r;
}

rattle_u128_t rattle_u128_shl(rattle_u128_t x, unsigned s)
{
    rattle_u128_t r;
    if (s == 0u) {
        return x;
    }
    if (s >= 128u) {
        r.hi = 0u;
        r.lo = 0u;
    } else if (s >= 64u) {
        r.hi = x.lo << (s - 64u);
        r.lo = 0u;
    } else {
        r.hi = (x.hi << s) | (x.lo >> (64u - s));
        r.lo = x.lo << s;
    }
    return r;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-010 */
uint64_t rattle_u128_shr_sat(rattle_u128_t x, unsigned s)
{
    if (s == 0u) {
        return (x.hi != 0u) ? UINT64_MAX : x.lo;
    }
    if (s >= 128u) {
        return 0u;
    }
    /* add 2^(s-1) for rounding */
    rattle_u128_t h;
    unsigned r = s - 1u; /* 0..126 */
    if (r >= 64u) {
        unsigned rh = r - 64u;
        h.hi = (uint64_t)1 << rh;
        h.lo = 0u;
    } else {
        h.hi = 0u;
        h.lo = (uint64_t)1 << r;
    }
    uint64_t lo = x.lo + h.lo;
    uint64_t hi = x.hi + h.hi + ((lo < x.lo) ? 1u : 0u);
    if (hi < x.hi) {
        return UINT64_MAX; /* carry out of 128 bits */
    }
    if (s >= 64u) {
        unsigned sh = s - 64u;
        return hi >> sh;
    }
    if ((hi >> s) != 0u) {
        return UINT64_MAX;
    }
    unsigned sl = 64u - s; /* 1..63 */
    return (hi << sl) | (lo >> s);
}

uint64_t rattle_u128_div_round(rattle_u128_t n, uint64_t d)
{
    if (d == 0u) {
        return UINT64_MAX;
    }
    /* n + floor(d / 2) for rounding */
    uint64_t half = d >> 1;
    uint64_t lo = n.lo + half;
    uint64_t hi = n.hi + ((lo < n.lo) ? 1u : 0u);
    if ((hi < n.hi) || (hi >= d)) {
        return UINT64_MAX; /* quotient does not fit 64 bits */
    }
#if defined(__SIZEOF_INT128__)
    return (uint64_t)((((unsigned __int128)hi << 64) | lo) / d);
#else
    /* hi < d: the quotient fits; restoring division over the 64 low bits */
    uint64_t rem = hi;
    uint64_t q = 0u;
    for (unsigned i = 0u; i < 64u; i++) {
        uint64_t top = rem >> 63;
        rem = (rem << 1) | (lo >> 63);
        lo <<= 1;
        q <<= 1;
        if ((top != 0u) || (rem >= d)) {
            rem -= d;
            q |= 1u;
        }
    }
    return q;
#endif
}

uint64_t rattle_u128_isqrt(rattle_u128_t x)
{
#if defined(__SIZEOF_INT128__)
    unsigned __int128 n = ((unsigned __int128)x.hi << 64) | x.lo;
    if (n == 0u) {
        return 0u;
    }
    /* Newton from above: y0 = 2^ceil(bits/2) >= sqrt(n); at most 70 steps, typically 7 */
    unsigned bits = (x.hi != 0u) ? (128u - (unsigned)__builtin_clzll(x.hi))
                                 : (64u - (unsigned)__builtin_clzll(x.lo));
    unsigned __int128 y = (unsigned __int128)1 << ((bits + 1u) / 2u);
    for (unsigned i = 0u; i < 70u; i++) {
        unsigned __int128 z = (y + (n / y)) >> 1;
        if (z >= y) {
            break;
        }
        y = z;
    }
    return (y >> 64) ? UINT64_MAX : (uint64_t)y;
#else
    /* bitwise: result bit by bit from the top, comparing (r + bit)^2 <= x */
    uint64_t r = 0u;
    for (unsigned i = 0u; i < 64u; i++) {
        unsigned sh = 63u - i;
        uint64_t cand = r | ((uint64_t)1 << sh);
        rattle_u128_t sq = rattle_u128_mul(cand, cand);
        if ((sq.hi < x.hi) || ((sq.hi == x.hi) && (sq.lo <= x.lo))) {
            r = cand;
        }
    }
    return r;
#endif
}

uint64_t rattle_mulshr_u64(uint64_t a, uint64_t b, unsigned sh)
{
#if defined(__SIZEOF_INT128__)
    unsigned __int128 p = (unsigned __int128)a * b;
    if (sh == 0u) {
        return (p >> 64) ? UINT64_MAX : (uint64_t)p;
    }
    if (sh >= 128u) {
        return 0u;
    }
    unsigned __int128 r = (p >> sh) + ((p >> (sh - 1u)) & 1u);
    return (r >> 64) ? UINT64_MAX : (uint64_t)r;
#else
    if (((a >> 32) == 0u) && ((b >> 32) == 0u) && (sh > 0u) && (sh < 64u)) {
        /* 32 x 32 bits: one multiply, and the rounded shift cannot overflow */
        const uint64_t p = a * b;
        const unsigned sm1 = sh - 1u;
        return (p >> sh) + ((p >> sm1) & 1u);
    }
    const rattle_u128_t p = rattle_u128_mul(a, b);
    if ((sh > 0u) && (sh < 64u)) {
        /* rattle_u128_shr_sat for 1 <= sh <= 63: p.hi <= 2^64 - 2, so the carry cannot wrap */
        const unsigned sm1 = sh - 1u;
        const uint64_t lo = p.lo + ((uint64_t)1 << sm1);
        const uint64_t hi = p.hi + ((lo < p.lo) ? 1u : 0u);
        if ((hi >> sh) != 0u) {
            return UINT64_MAX;
        }
        const unsigned up = 64u - sh;
        return (hi << up) | (lo >> sh);
    }
    return rattle_u128_shr_sat(p, sh);
#endif
}

#if !defined(__SIZEOF_INT128__)
int64_t rattle_mulshr_s64(int64_t a, int64_t b, unsigned sh)
{
    bool neg = ((a < 0) != (b < 0));
    uint64_t ua = (a < 0) ? (uint64_t)0 - (uint64_t)a : (uint64_t)a;
    uint64_t ub = (b < 0) ? (uint64_t)0 - (uint64_t)b : (uint64_t)b;
    uint64_t m = rattle_mulshr_u64(ua, ub, sh);
    if (m > (uint64_t)INT64_MAX) {
        m = (uint64_t)INT64_MAX;
    }
    return neg ? -(int64_t)m : (int64_t)m;
}
#endif

int64_t rattle_divshl_s64(int64_t a, int64_t b, unsigned sh)
{
    bool neg = ((a < 0) != (b < 0));
    uint64_t ua = (a < 0) ? (uint64_t)0 - (uint64_t)a : (uint64_t)a;
    uint64_t ub = (b < 0) ? (uint64_t)0 - (uint64_t)b : (uint64_t)b;
    uint64_t q;
    unsigned room = 62u - sh; /* used only for sh < 63 (the && below) */
    if (ub == 0u) {
        q = (uint64_t)INT64_MAX;
    } else if ((sh < 63u) && ((ua >> room) == 0u)) {
        uint64_t n = ua << sh;
        q = (n + (ub >> 1)) / ub;
    } else {
#if defined(__SIZEOF_INT128__)
        unsigned __int128 n = ((unsigned __int128)ua << sh) + (ub >> 1);
        unsigned __int128 qq = n / ub;
        q = (qq >> 63) ? (uint64_t)INT64_MAX : (uint64_t)qq;
#else
        rattle_u128_t n;
        n.hi = 0u;
        n.lo = ua;
        q = rattle_u128_div_round(rattle_u128_shl(n, sh), ub);
#endif
    }
    if (q > (uint64_t)INT64_MAX) {
        q = (uint64_t)INT64_MAX;
    }
    return neg ? -(int64_t)q : (int64_t)q;
}

uint64_t rattle_muldiv_u64(uint64_t a, uint64_t b, uint64_t d)
{
    return rattle_u128_div_round(rattle_u128_mul(a, b), d);
}
