/* Inline sine, cosine and exponential for the simulator's closed forms (host only, double).
 *
 * The event-driven integrator evaluates sin, cos and exp at every step, root iteration, segment
 * start and exact integral; through libm's general entry points (argument checks, the full
 * range reduction, errno and the PLT call) that was about half of its instructions. These are the
 * same classical algorithms inline:
 *  - sim_sincos: reduction by pi/2 in two parts (Cody-Waite, pi/2 to 86 bits: exact enough for
 *    |x| <= 2^20 pi/2, beyond which it calls libm), then the fdlibm/musl kernels __sin and
 *    __cos on [-pi/4, pi/4] with the reduction's tail;
 *  - sim_exp: x = k ln2 + r, |r| <= ln2 / 2 (ln2 in two parts), the fdlibm e_exp rational
 *    approximation of e^r, times 2^k from the exponent bits; libm outside |x| <= 700.
 * sim_llround is libm's llround without the call (exact).
 * Their error is below 1 ulp (libm's below 0.5 to 1 ulp): tests/sim (sim_unit) prints the largest
 * difference from libm over the integrator's argument ranges. */
#ifndef RATTLE_SIM_FASTMATH_H
#define RATTLE_SIM_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* sin(x) of the reduced argument x + y, |x + y| <= pi/4 (musl __sin with the tail). */
static inline double sim_ksin(double x, double y)
{
    const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                 S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                 S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    double z = x * x, w = z * z;
    double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    double v = z * x;
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/* cos(x) of the reduced argument x + y, |x + y| <= pi/4 (musl __cos). */
static inline double sim_kcos(double x, double y)
{
    const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                 C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                 C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    double z = x * x, w = z * z;
    double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    double hz = 0.5 * z;
    w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * r - x * y));
}

/* *s = sin(x), *c = cos(x), x in radians (any finite value; |x| > 2^20 pi/2 goes to libm). */
static inline void sim_sincos(double x, double *s, double *c)
{
    const double invpio2 = 6.36619772367581382433e-01, pio2_1 = 1.57079632673412561417e+00,
                 pio2_1t = 6.07710050650619224932e-11, toint = 6755399441055744.0; /* 1.5 2^52 */
    if (!(fabs(x) <= 1647099.0)) {                                                 /* 2^20 pi/2 */
        *s = sin(x);
        *c = cos(x);
        return;
    }
    double fn = (x * invpio2 + toint) - toint; /* nearest integer */
    double r = x - fn * pio2_1;                /* exact: fn has at most 21 bits, pio2_1 33 */
    double w = fn * pio2_1t;
    double y0 = r - w, y1 = (r - y0) - w;
    double sn = sim_ksin(y0, y1), cs = sim_kcos(y0, y1);
    switch ((unsigned)(int)fn & 3u) {
    case 0u:
        *s = sn;
        *c = cs;
        break;
    case 1u:
        *s = cs;
        *c = -sn;
        break;
    case 2u:
        *s = -sn;
        *c = -cs;
        break;
    default:
        *s = -cs;
        *c = sn;
        break;
    }
}

/* e^x (|x| > 700 and non-finite x go to libm). */
static inline double sim_exp(double x)
{
    const double ln2hi = 6.93147180369123816490e-01, ln2lo = 1.90821492927058770002e-10,
                 invln2 = 1.44269504088896338700e+00, P1 = 1.66666666666666019037e-01,
                 P2 = -2.77777777770155933842e-03, P3 = 6.61375632143793436117e-05,
                 P4 = -1.65339022054652515390e-06, P5 = 4.13813679705723846039e-08;
    if (!(fabs(x) <= 700.0)) {
        return exp(x);
    }
    double kf = (invln2 * x + 6755399441055744.0) - 6755399441055744.0; /* nearest integer */
    double hi = x - kf * ln2hi, lo = kf * ln2lo, r = hi - lo;
    double t = r * r;
    double cc = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    double y = 1.0 - ((lo - (r * cc) / (2.0 - cc)) - hi);
    uint64_t bits = (uint64_t)((int64_t)kf + 1023) << 52; /* 2^k, k in [-1010, 1010] */
    double scale;
    memcpy(&scale, &bits, sizeof scale);
    return y * scale;
}

/* llround(x): the nearest integer, halfway cases away from zero, the same value as libm's; inline
 * for |x| < 2^62 (trunc by conversion, a - t exact), libm beyond and for NaN (the bus frames'
 * Q16 speeds: the libm call cost about three times this). */
static inline long long sim_llround(double x)
{
    const double a = fabs(x);
    if (!(a < 4611686018427387904.0)) { /* 2^62 */
        return llround(x);
    }
    double t = (double)(long long)a;
    if (a - t >= 0.5) {
        t += 1.0;
    }
    return (long long)(x < 0.0 ? -t : t);
}

#endif /* RATTLE_SIM_FASTMATH_H */
