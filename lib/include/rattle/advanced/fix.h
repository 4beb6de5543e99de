/* rattle fixed-point types and math. Pure integer arithmetic, no state, no libm.
 *
 * Naming carries the format: rattle_q16_* works on Q15.16, rattle_q31_* on Q0.31, *_uq(x, frac)
 * takes an unsigned value with `frac` fractional bits. Every function documents its domain, its
 * resolution and what it does on overflow (all saturate unless stated; none wraps silently).
 * Error budgets, measured against the double reference, are in docs/fixed-point.md. */
#ifndef RATTLE_FIX_H
#define RATTLE_FIX_H

#include <stdint.h>

#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t rattle_q16_t;    /* Q15.16: [-32768, 32768), LSB 2^-16 = 1.53e-5 */
typedef int32_t rattle_q31_t;    /* Q0.31: [-1, 1), LSB 2^-31 = 4.66e-10 */
typedef int32_t rattle_q30_t;    /* Q1.30: [-2, 2), LSB 2^-30 = 9.31e-10 */
typedef int32_t rattle_log2_t;   /* base-2 logarithm in Q7.24: [-128, 128), LSB 2^-24 = 5.96e-8 */
typedef uint32_t rattle_angle_t; /* phase as a fraction of one turn: 2^32 LSB = 2 pi rad */

#define RATTLE_Q16_ONE    ((rattle_q16_t)0x00010000)
#define RATTLE_Q16_MAX    ((rattle_q16_t)INT32_MAX)
#define RATTLE_Q16_MIN    ((rattle_q16_t)INT32_MIN)
#define RATTLE_Q30_ONE    ((rattle_q30_t)0x40000000)
#define RATTLE_Q31_MAX    ((rattle_q31_t)INT32_MAX)
#define RATTLE_LOG2_ONE   ((rattle_log2_t)0x01000000)
#define RATTLE_ANGLE_HALF ((rattle_angle_t)0x80000000u)

/* Arithmetic right shift: floor(v / 2^s), s 0..63 (0..31 for the 32-bit form). The one place
 * in rattle where a negative signed value is shifted right: C leaves this implementation-
 * defined, and every supported compiler (gcc, clang, arm-none-eabi-gcc) documents it as an
 * arithmetic (sign-extending) shift; one instruction. MISRA deviation DEV-001
 * (docs/misra-deviations.md). */
static inline int64_t rattle_asr64(int64_t v, unsigned s)
{
    /* cppcheck-suppress [misra-c2012-10.1, shiftNegativeLHS, shiftTooManyBitsSigned] ; DEV-001 */
    return v >> s;
}

static inline int32_t rattle_asr32(int32_t v, unsigned s)
{
    /* cppcheck-suppress [misra-c2012-10.1, shiftNegativeLHS, shiftTooManyBitsSigned] ; DEV-001 */
    return v >> s;
}

/* x * 2^-s rounded to nearest, ties away from zero: the value of rattle_rshift_round(x, s), for
 * 1 <= s <= 62 and |x| + 2^(s-1) < 2^63 (e.g. any product of an int32 and a uint32). Branch-free
 * and inline, a few instructions for a constant s: floor((x + 2^(s-1) - 1) 2^-s) for x < 0. */
static inline int64_t rattle_round_shr64(int64_t x, unsigned s)
{
    const uint64_t neg = (uint64_t)x >> 63;
    const unsigned sm1 = s - 1u;
    const uint64_t half = (uint64_t)1 << sm1;
    const int64_t h = (int64_t)half - (int64_t)neg;
    return rattle_asr64(x + h, s);
}

/* Saturate a 64-bit value to int32. */
int32_t rattle_sat32(int64_t x);

/* x * 2^-sh rounded to nearest (ties away from zero); exact for sh = 0, 0 for sh >= 64. */
int64_t rattle_rshift_round(int64_t x, unsigned sh);

/* Q15.16 a + b, saturating at RATTLE_Q16_MIN / RATTLE_Q16_MAX. */
rattle_q16_t rattle_q16_add_sat(rattle_q16_t a, rattle_q16_t b);

/* Q15.16 a - b, saturating. */
rattle_q16_t rattle_q16_sub_sat(rattle_q16_t a, rattle_q16_t b);

/* Q15.16 a * b rounded to nearest, saturating. Error <= 0.5 LSB. */
rattle_q16_t rattle_q16_mul(rattle_q16_t a, rattle_q16_t b);

/* Q0.31 a * b rounded to nearest; (-1) * (-1) saturates to RATTLE_Q31_MAX. Error <= 0.5 LSB. */
rattle_q31_t rattle_q31_mul(rattle_q31_t a, rattle_q31_t b);

/* Q1.30 a * b rounded to nearest, saturating. Error <= 0.5 LSB. */
rattle_q30_t rattle_q30_mul(rattle_q30_t a, rattle_q30_t b);

/* Division: *out = round(num / den * 2^frac) (ties away from zero), frac 0..62, saturated to
 * int32. Returns RATTLE_ERR_DIV0 if den == 0 (*out = 0), RATTLE_ERR_ABOVE_MAX if frac > 62
 * (*out = 0), RATTLE_ERR_OVERFLOW if saturated, else OK. out != NULL (RATTLE_ASSERT).
 * Error <= 0.5 LSB when not saturated. Cost: one 64-bit division (__aeabi_uldivmod on
 * Cortex-M4), plus up to 63 shift-subtract steps when |num % den| >= 2^(64 - frac): keep it
 * off per-sample paths. */
rattle_err_t rattle_div_q(int64_t num, int64_t den, unsigned frac, int32_t *out);

/* Unsigned 64-bit division with rounding: round(num * 2^frac / den) (ties up), frac 0..63,
 * saturated to UINT64_MAX. Returns RATTLE_ERR_DIV0 / RATTLE_ERR_ABOVE_MAX (frac > 63) /
 * RATTLE_ERR_OVERFLOW / OK as rattle_div_q, out != NULL. Same cost as rattle_div_q. */
rattle_err_t rattle_udiv_q64(uint64_t num, uint64_t den, unsigned frac, uint64_t *out);

/* floor(sqrt(x)) for any 64-bit x; exact. No loop: four 32-bit divisions and a 32x32->64
 * multiply (Zimmermann's recursive square root on 32-bit words). */
uint32_t rattle_isqrt64(uint64_t x);

/* sqrt of an unsigned value with `frac` fractional bits (frac 0..32), returned with the same
 * number of fractional bits, rounded to nearest. Error <= 0.5 LSB (exact rounding). Never
 * overflows. frac > 32 is outside the contract and returns 0 (frac is meant to be a constant
 * at each call site; there is no error channel so the hot path stays a plain value). */
uint32_t rattle_sqrt_uq(uint32_t x, unsigned frac);

/* log2 of x * 2^-frac for x > 0 (x any uint64, frac 0..63), in Q7.24 (result in [-63, 64)).
 * Error <= 4 LSB (2.4e-7). Returns RATTLE_ERR_DOMAIN for x == 0 and RATTLE_ERR_ABOVE_MAX for
 * frac > 63 (*out = INT32_MIN for both); out != NULL (RATTLE_ASSERT). Exact (0 error) for
 * powers of two. */
rattle_err_t rattle_log2_uq(uint64_t x, unsigned frac, rattle_log2_t *out);

/* 2^y as an unsigned value with `frac` fractional bits (frac 0..63), y in Q7.24.
 * Relative error <= 2.4e-7 (plus 0.5 LSB of the output). Saturates to UINT64_MAX with
 * RATTLE_ERR_OVERFLOW when the result does not fit; results below 0.5 LSB give 0 and OK.
 * frac > 63 returns RATTLE_ERR_ABOVE_MAX (*out = 0); out != NULL (RATTLE_ASSERT). */
rattle_err_t rattle_exp2_uq(rattle_log2_t y, unsigned frac, uint64_t *out);

/* e^x for x <= 0 in Q15.16 (x > 0 is clamped to 0: *out = RATTLE_Q30_ONE and RATTLE_ERR_DOMAIN),
 * result in Q1.30 (e^0 = RATTLE_Q30_ONE, exact). Absolute error <= 4 LSB of Q1.30. x <= -22
 * gives 0 (e^-22 < 0.5 LSB). out != NULL (RATTLE_ASSERT). */
rattle_err_t rattle_exp_neg_q16(rattle_q16_t x, rattle_q30_t *out);

/* sin and cos of a phase (full turn = 2^32), in Q0.31, saturated to [-RATTLE_Q31_MAX, MAX].
 * Absolute error <= 2^-24. Either output pointer may be NULL. 1024-entry const table (4 KiB,
 * shared with rattle_sincos_fast_q31) plus a 3rd-order Taylor correction: 6 multiplies. */
void rattle_sincos_q31(rattle_angle_t phase, rattle_q31_t *s, rattle_q31_t *c);

/* Fast sin and cos for per-sample use: linear interpolation in the same 1024-entry table
 * (2 multiplies, no branch). Output within [-RATTLE_Q31_MAX, RATTLE_Q31_MAX] by construction.
 * Absolute error <= 2^-17 (7.6e-6; interpolation error (2 pi / 1024)^2 / 8 = 4.7e-6).
 * Either output pointer may be NULL. */
void rattle_sincos_fast_q31(rattle_angle_t phase, rattle_q31_t *s, rattle_q31_t *c);

/* asin(x) for x in Q1.30 within [-1, 1], as a phase (full turn = 2^32) in [-1/4, 1/4] turn,
 * two's complement. |x| > 1 returns RATTLE_ERR_DOMAIN with the result clamped to +-1/4 turn;
 * phase != NULL (RATTLE_ASSERT). Absolute error <= 2^-22 turn (1.5e-6 rad) over the
 * whole domain [-1, 1] (sqrt(1 - x^2) is exact-rounded, then 31 CORDIC steps). */
rattle_err_t rattle_asin_q30(rattle_q30_t x, int32_t *phase);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_FIX_H */
