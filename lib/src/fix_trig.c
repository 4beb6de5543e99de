/* sin/cos by a 1024-entry sine table (fix_tables.c) with a Taylor correction (precise) or a
 * linear interpolation (fast), and asin by CORDIC vectoring. Integer only. Measured costs:
 * docs/fixed-point.md (tests/bench, callgrind). */
#include "rattle/advanced/fix.h"

#include <stddef.h>

#include "fix_tables.h"

/* Table index step: 2^32 / 1024 phase units. */
#define SIN_SHIFT     22u
#define SIN_HALF      0x00200000u /* 2^(SIN_SHIFT - 1) */
#define SIN_FRAC_MASK 0x003FFFFFu /* 2^SIN_SHIFT - 1 */

/* Quarter turn as a signed phase. */
#define QUARTER_TURN ((int32_t)0x40000000)

/* Q31 product a * b rounded (half up), as int64 (no saturation needed by the callers). */
static int64_t mul31(int64_t a, int64_t b)
{
    return rattle_asr64((a * b) + 0x40000000LL, 31u);
}

/* The Taylor-corrected result as Q0.31. No clamp is needed: at the four table entries whose
 * value is +-1 (saturated to +-RATTLE_Q31_MAX) the other leg is exactly 0, so the result is
 * sa (1 - omc) with |sa| <= MAX; elsewhere |sin| <= cos(pi/1024) = 1 - 4.7e-6, i.e. 1e4 LSB
 * below MAX, far more than the error (< 3 LSB, tests/fix accuracy). */
static int32_t to_q31(int64_t v)
{
    return (int32_t)v;
}

/* round(sqrt(n)) for n <= 2^60. */
static uint32_t isqrt_round(uint64_t n)
{
    const uint32_t s = rattle_isqrt64(n);
    const uint64_t s64 = s;
    const uint64_t rem = n - (s64 * s64);
    uint32_t r = s;
    if (rem > s64) {
        r = s + 1u; /* sqrt(n) > s + 1/2 */
    }
    return r;
}

/* Split a phase into the nearest table index k (0..1023) and the offset d = phase - k 2^22 in
 * radians, Q0.31, |d| <= pi/1024. */
static void split_phase(rattle_angle_t phase, uint32_t *k, int64_t *d_rad)
{
    const uint32_t kr = (phase + SIN_HALF) >> SIN_SHIFT; /* wraps mod 2^32 */
    const uint32_t du = phase - (kr << SIN_SHIFT);       /* two's complement offset, |d| <= 2^21 */
    const uint32_t dneg = 0u - du;
    const int64_t d = ((du & 0x80000000u) == 0u) ? (int64_t)du : -(int64_t)dneg;
    *k = kr & (RATTLE_FIX_SIN_N - 1u);
    /* d turns * 2^-32 * 2 pi rad, in Q31: d * pi (Q29) / 2^29 */
    *d_rad = rattle_asr64((d * RATTLE_FIX_PI_Q29) + 0x10000000LL, 29u);
}

void rattle_sincos_q31(rattle_angle_t phase, rattle_q31_t *s, rattle_q31_t *c)
{
    uint32_t k;
    int64_t d;
    split_phase(phase, &k, &d);
    const int64_t sa = rattle_fix_sin_q31[k];
    const int64_t ca = rattle_fix_sin_q31[(k + (RATTLE_FIX_SIN_N / 4u)) & (RATTLE_FIX_SIN_N - 1u)];
    /* sin(a + d) = sa cos d + ca sin d; 1 - cos d = d^2/2 (error d^4/24 < 4e-12),
     * sin d = d - d^3/6 (error d^5/120 < 3e-15). */
    const int64_t d2 = mul31(d, d);
    const int64_t omc = rattle_asr64(d2 + 1, 1u);                    /* 1 - cos d */
    const int64_t sd = d - mul31(mul31(d, d2), RATTLE_FIX_INV6_Q31); /* sin d */
    if (s != NULL) {
        *s = to_q31(sa - mul31(sa, omc) + mul31(ca, sd));
    }
    if (c != NULL) {
        *c = to_q31(ca - mul31(ca, omc) - mul31(sa, sd));
    }
}

void rattle_sincos_fast_q31(rattle_angle_t phase, rattle_q31_t *s, rattle_q31_t *c)
{
    const uint32_t mask = RATTLE_FIX_SIN_N - 1u;
    const uint32_t k = phase >> SIN_SHIFT;     /* 0..1023 */
    const uint32_t fu = phase & SIN_FRAC_MASK; /* fraction, Q0.22 */
    const int64_t f = (int64_t)fu;
    const uint32_t kc = (k + (RATTLE_FIX_SIN_N / 4u)) & mask;
    const int64_t s0 = rattle_fix_sin_q31[k];
    const int64_t s1 = rattle_fix_sin_q31[(k + 1u) & mask];
    const int64_t c0 = rattle_fix_sin_q31[kc];
    const int64_t c1 = rattle_fix_sin_q31[(kc + 1u) & mask];
    /* s0 + (s1 - s0) f, rounded; a convex combination of two table entries, so always within
     * [-RATTLE_Q31_MAX, RATTLE_Q31_MAX]. */
    const int64_t half = (int64_t)SIN_HALF;
    if (s != NULL) {
        *s = (rattle_q31_t)(s0 + rattle_asr64(((s1 - s0) * f) + half, SIN_SHIFT));
    }
    if (c != NULL) {
        *c = (rattle_q31_t)(c0 + rattle_asr64(((c1 - c0) * f) + half, SIN_SHIFT));
    }
}

rattle_err_t rattle_asin_q30(rattle_q30_t x, int32_t *phase)
{
    rattle_err_t err = RATTLE_OK;
    RATTLE_ASSERT(phase != NULL);
    if ((x > RATTLE_Q30_ONE) || (x < -RATTLE_Q30_ONE)) {
        *phase = (x > 0) ? QUARTER_TURN : -QUARTER_TURN;
        err = RATTLE_ERR_DOMAIN;
    } else {
        /* asin x = atan2(x, sqrt(1 - x^2)); 1 - x^2 is exact in Q60 and its root is rounded to
         * Q30. Both legs are then scaled to Q50 so the CORDIC shifts lose nothing relevant;
         * the vector grows by 1.647 per run, |v| < 2^52 fits int64. */
        const int64_t xx = (int64_t)x * x; /* <= 2^60 */
        const uint64_t one_m = 0x1000000000000000ULL - (uint64_t)xx;
        const uint32_t root = isqrt_round(one_m);
        int64_t vx = (int64_t)root * 0x100000LL; /* * 2^20 */
        int64_t vy = (int64_t)x * 0x100000LL;
        uint32_t z = 0u; /* accumulated angle, turns * 2^32, two's complement */
        for (unsigned i = 0u; i < RATTLE_FIX_ATAN_N; i++) {
            const int64_t sx = rattle_asr64(vx, i);
            const int64_t sy = rattle_asr64(vy, i);
            if (vy > 0) {
                vx += sy;
                vy -= sx;
                z += rattle_fix_atan_turn32[i];
            } else if (vy < 0) {
                vx -= sy;
                vy += sx;
                z -= rattle_fix_atan_turn32[i];
            } else {
                /* on the axis: done, the remaining steps change nothing */
            }
        }
        /* z is within a few LSB of [-2^30, 2^30] (two's complement); CORDIC may overshoot
         * +-1/4 turn by its residual, so clamp to the documented range. */
        const uint32_t zneg = 0u - z;
        int32_t zs = ((z & 0x80000000u) == 0u) ? (int32_t)z : -(int32_t)zneg;
        if (zs > QUARTER_TURN) {
            zs = QUARTER_TURN;
        } else if (zs < -QUARTER_TURN) {
            zs = -QUARTER_TURN;
        } else {
            /* in range */
        }
        *phase = zs;
    }
    return err;
}
