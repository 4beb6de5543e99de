/* Fast decimal formatting of doubles for the simulator's large text outputs (traces, sensor
 * samples, impacts, candump log). Each function writes exactly what snprintf writes for the
 * stated conversion, including the rounding of the exact binary value (ties to even, the C
 * library's default rounding mode) and the sign of negative values that round to zero. The
 * fast path covers the ranges the outputs use; outside it (NaN, infinities, magnitudes whose
 * scaled digits reach 2^53, exponents beyond the exact powers of ten) the function calls
 * snprintf itself, so the result is always the C library's. tests/sim checks it against snprintf
 * on random and edge values. Double precision, host only. */
#ifndef RATTLE_SIM_NUMFMT_H
#define RATTLE_SIM_NUMFMT_H

#include <stddef.h>
#include <stdint.h>

/* Longest text any of these functions writes, including the terminating NUL ("%.9f" of
 * -DBL_MAX has 320 characters). */
#define SIM_NUMFMT_MAX 330

/* "%llu": the decimal digits of v (no leading zeros, "0" for 0) at buf (>= 20 chars, no NUL);
 * returns the count. */
unsigned sim_fmt_uint(char *buf, uint64_t v);

/* "%.*f": x with dec (0 .. 12) decimals into buf (>= SIM_NUMFMT_MAX chars); returns the length. */
size_t sim_fmt_fixed(char *buf, double x, unsigned dec);

/* "%.*e": x with dec (0 .. 15) decimals in the mantissa; returns the length. */
size_t sim_fmt_exp(char *buf, double x, unsigned dec);

/* "%.*g": x with prec (1 .. 16) significant digits, trailing zeros removed; returns the
 * length. */
size_t sim_fmt_gen(char *buf, double x, unsigned prec);

#endif /* RATTLE_SIM_NUMFMT_H */
