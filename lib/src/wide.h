/* Internal: 128-bit intermediates for the physics modules (gear, impact, report). Not public.
 * Portable C11 (32-bit limbs); on compilers with unsigned __int128 the multiplications use it. */
#ifndef RATTLE_WIDE_H
#define RATTLE_WIDE_H

#include <stdint.h>

/* Unsigned 128-bit value hi * 2^64 + lo. */
typedef struct rattle_u128 {
    uint64_t hi;
    uint64_t lo;
} rattle_u128_t;

/* Full product a * b. */
rattle_u128_t rattle_u128_mul(uint64_t a, uint64_t b);

/* x * 2^s (s 0..127), bits shifted out are lost. */
rattle_u128_t rattle_u128_shl(rattle_u128_t x, unsigned s);

/* round(x * 2^-s) (s 0..127, ties up), saturated to UINT64_MAX. */
uint64_t rattle_u128_shr_sat(rattle_u128_t x, unsigned s);

/* round(n / d) (ties up), saturated to UINT64_MAX; d == 0 gives UINT64_MAX. Bitwise long
 * division: at most 128 steps (initialisation paths and slow fallbacks only). */
uint64_t rattle_u128_div_round(rattle_u128_t n, uint64_t d);

/* floor(sqrt(x)) for any 128-bit x (64 steps). */
uint64_t rattle_u128_isqrt(rattle_u128_t x);

/* round(a * b * 2^-sh) (sh 0..127), saturated to UINT64_MAX. */
uint64_t rattle_mulshr_u64(uint64_t a, uint64_t b, unsigned sh);

/* round(a * b * 2^-sh) (sh 1..126, ties away from zero), saturated to INT64_MIN+1..INT64_MAX.
 * The hot path of the kinematic solver: inline where the compiler has a 128-bit type (same
 * results as the portable 32-bit-limb version in wide.c). */
#if defined(__SIZEOF_INT128__)
static inline int64_t rattle_mulshr_s64(int64_t a, int64_t b, unsigned sh)
{
    __int128 p = (__int128)a * b;
    unsigned __int128 m = (p < 0) ? (unsigned __int128)(-p) : (unsigned __int128)p;
    m = (m + ((unsigned __int128)1 << (sh - 1u))) >> sh;
    if (m > (unsigned __int128)INT64_MAX) {
        m = (unsigned __int128)INT64_MAX;
    }
    return (p < 0) ? -(int64_t)m : (int64_t)m;
}
#else
int64_t rattle_mulshr_s64(int64_t a, int64_t b, unsigned sh);
#endif

/* round(a * 2^sh / b) for signed a, b (b != 0, sh 0..63), saturated; b == 0 saturates by the
 * sign of a. Uses one 64-bit division when a * 2^sh fits 63 bits, else the bitwise path. */
int64_t rattle_divshl_s64(int64_t a, int64_t b, unsigned sh);

/* round(a * b / d) (d != 0), saturated to UINT64_MAX. */
uint64_t rattle_muldiv_u64(uint64_t a, uint64_t b, uint64_t d);

#endif /* RATTLE_WIDE_H */
