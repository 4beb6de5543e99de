/* Double-precision reference of rattle/advanced/fix.h, host only. The ideal (real-number) value of
 * every fixed-point function, evaluated with libm, plus exact-rounding conversions between double
 * and the rattle Q formats. Tests and benchmarks compare lib/ against these. */
#ifndef RATTLE_REF_FIX_H
#define RATTLE_REF_FIX_H

#include <stdint.h>

#include "rattle/advanced/fix.h"

#ifdef __cplusplus
extern "C" {
#endif

/* --- conversions (round to nearest, ties away from zero; saturating) --- */

/* Q15.16 -> real. */
double rattle_ref_from_q16(rattle_q16_t x);
/* real -> Q15.16, saturated to [RATTLE_Q16_MIN, RATTLE_Q16_MAX]; NaN gives 0. */
rattle_q16_t rattle_ref_to_q16(double x);
/* Q0.31 -> real in [-1, 1). */
double rattle_ref_from_q31(rattle_q31_t x);
/* real -> Q0.31, saturated to [INT32_MIN, INT32_MAX]; NaN gives 0. */
rattle_q31_t rattle_ref_to_q31(double x);
/* Q1.30 -> real in [-2, 2). */
double rattle_ref_from_q30(rattle_q30_t x);
/* real -> Q1.30, saturated; NaN gives 0. */
rattle_q30_t rattle_ref_to_q30(double x);
/* Q7.24 log2 value -> real. */
double rattle_ref_from_log2(rattle_log2_t x);
/* real -> Q7.24, saturated; NaN gives 0. */
rattle_log2_t rattle_ref_to_log2(double x);
/* Phase (2^32 per turn) -> turns in [0, 1). */
double rattle_ref_from_angle(rattle_angle_t a);
/* Turns (any real) -> phase, reduced modulo one turn and rounded. */
rattle_angle_t rattle_ref_to_angle(double turns);
/* x * 2^-frac -> real, for an unsigned value with frac fractional bits. */
double rattle_ref_from_uq(uint64_t x, unsigned frac);

/* --- reference functions (real arguments, real results) --- */

/* a * b. */
double rattle_ref_mul(double a, double b);
/* num / den * 2^frac (den != 0). */
double rattle_ref_div(double num, double den, unsigned frac);
/* sqrt(x), x >= 0. */
double rattle_ref_sqrt(double x);
/* log2(x), x > 0. */
double rattle_ref_log2(double x);
/* 2^y. */
double rattle_ref_exp2(double y);
/* e^x. */
double rattle_ref_exp(double x);
/* sin and cos of an angle given in turns (1 turn = 2 pi rad); either pointer may be NULL. */
void rattle_ref_sincos_turns(double turns, double *s, double *c);
/* asin(x) in turns, x in [-1, 1] (clamped outside). */
double rattle_ref_asin_turns(double x);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_FIX_H */
