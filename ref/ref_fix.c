/* Double-precision reference of rattle/advanced/fix.h (see rattle_ref/ref_fix.h). Host only. */
#include "rattle_ref/ref_fix.h"

#include <math.h>
#include <stddef.h>

static const double TWO_PI = 6.283185307179586476925286766559;

/* round half away from zero and saturate to [lo, hi]; NaN -> 0 */
static double round_sat(double v, double lo, double hi)
{
    double r;
    if (isnan(v)) {
        r = 0.0;
    } else {
        r = round(v);
        if (r < lo) {
            r = lo;
        } else if (r > hi) {
            r = hi;
        } else {
            /* in range */
        }
    }
    return r;
}

static int32_t to_i32_scaled(double x, int frac)
{
    return (int32_t)round_sat(ldexp(x, frac), (double)INT32_MIN, (double)INT32_MAX);
}

double rattle_ref_from_q16(rattle_q16_t x)
{
    return ldexp((double)x, -16);
}

rattle_q16_t rattle_ref_to_q16(double x)
{
    return to_i32_scaled(x, 16);
}

double rattle_ref_from_q31(rattle_q31_t x)
{
    return ldexp((double)x, -31);
}

rattle_q31_t rattle_ref_to_q31(double x)
{
    return to_i32_scaled(x, 31);
}

double rattle_ref_from_q30(rattle_q30_t x)
{
    return ldexp((double)x, -30);
}

rattle_q30_t rattle_ref_to_q30(double x)
{
    return to_i32_scaled(x, 30);
}

double rattle_ref_from_log2(rattle_log2_t x)
{
    return ldexp((double)x, -24);
}

rattle_log2_t rattle_ref_to_log2(double x)
{
    return to_i32_scaled(x, 24);
}

double rattle_ref_from_angle(rattle_angle_t a)
{
    return ldexp((double)a, -32);
}

rattle_angle_t rattle_ref_to_angle(double turns)
{
    double f = turns - floor(turns); /* [0, 1] */
    double r = round(ldexp(f, 32));
    if (r >= 4294967296.0) {
        r -= 4294967296.0;
    }
    return (rattle_angle_t)r;
}

double rattle_ref_from_uq(uint64_t x, unsigned frac)
{
    return ldexp((double)x, -(int)frac);
}

double rattle_ref_mul(double a, double b)
{
    return a * b;
}

double rattle_ref_div(double num, double den, unsigned frac)
{
    return ldexp(num / den, (int)frac);
}

double rattle_ref_sqrt(double x)
{
    return sqrt(x);
}

double rattle_ref_log2(double x)
{
    return log2(x);
}

double rattle_ref_exp2(double y)
{
    return exp2(y);
}

double rattle_ref_exp(double x)
{
    return exp(x);
}

void rattle_ref_sincos_turns(double turns, double *s, double *c)
{
    /* reduce first so that large turn counts keep full precision */
    const double a = (turns - floor(turns)) * TWO_PI;
    if (s != NULL) {
        *s = sin(a);
    }
    if (c != NULL) {
        *c = cos(a);
    }
}

double rattle_ref_asin_turns(double x)
{
    const double v = (x > 1.0) ? 1.0 : ((x < -1.0) ? -1.0 : x);
    return asin(v) / TWO_PI;
}
