/* Fast decimal formatting (see numfmt.h).
 *
 * The digits are the exact binary value times a power of ten, rounded to an integer q < 2^52:
 * with s = 10^k exact (|k| <= 22), p = a s rounded and the error e = fma(a, s, -p) give
 * a s = p + e exactly (for k < 0, p = a / s and the residual fma(-p, s, a) has the sign of
 * a / s - p). p rounded to even gives q unless p lies exactly halfway between two integers,
 * where the sign of e decides, or keeps the even one when e = 0 (a true tie); e is computed
 * only then (its fma is a library call without hardware FMA in the build). Since
 * p < 2^52, its ulp divides 0.5, so a p that is not halfway cannot have its exact value on the
 * other side of a half. */
#include "numfmt.h"

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define TWO52 4503599627370496.0 /* 2^52 */

static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static const uint64_t u10[17] = {1u,
                                 10u,
                                 100u,
                                 1000u,
                                 10000u,
                                 100000u,
                                 1000000u,
                                 10000000u,
                                 100000000u,
                                 1000000000u,
                                 10000000000u,
                                 100000000000u,
                                 1000000000000u,
                                 10000000000000u,
                                 100000000000000u,
                                 1000000000000000u,
                                 10000000000000000u};

#if defined(__GNUC__)
#define NUMFMT_COLD __attribute__((cold, noinline))
#else
#define NUMFMT_COLD
#endif

/* r (= p rounded to even) corrected where p = a s or a / s lies exactly halfway (d = p - r =
 * +-0.5): by the sign of p's rounding error, an fma (a libm call without hardware FMA), only
 * here; out of line, so that round_scaled stays small enough to be inlined everywhere. */
static NUMFMT_COLD double round_tie(double a, double s, double p, bool mul, double r, double d)
{
    const double e = mul ? fma(a, s, -p) : fma(-p, s, a);
    if (d == 0.5 && e > 0.0) {
        return r + 1.0;
    }
    if (d == -0.5 && e < 0.0) {
        return r - 1.0;
    }
    return r;
}

/* q = a 10^k rounded to the nearest integer, ties to even (a >= 0 finite, |k| <= 22); false if
 * the scaled value is not below 2^52 (the caller then falls back to snprintf). */
static inline bool round_scaled(double a, int k, uint64_t *q)
{
    double s, p;
    if (k >= 0) {
        s = p10[k];
        p = a * s;
    } else {
        s = p10[-k];
        p = a / s;
    }
    if (!(p < TWO52)) {
        return false;
    }
    double r = (p + TWO52) - TWO52; /* round to nearest even */
    double d = p - r;               /* exact */
    if (d == 0.5 || d == -0.5) {
        r = round_tie(a, s, p, k >= 0, r, d);
    }
    *q = (uint64_t)(int64_t)r; /* r <= 2^52 + 1: the signed conversion, one instruction */
    return true;
}

static const char digit_pairs[201] = "00010203040506070809"
                                     "10111213141516171819"
                                     "20212223242526272829"
                                     "30313233343536373839"
                                     "40414243444546474849"
                                     "50515253545556575859"
                                     "60616263646566676869"
                                     "70717273747576777879"
                                     "80818283848586878889"
                                     "90919293949596979899";

/* The decimal digits of v, at least w of them (zero padded), end at t + 20 (t has 20 chars);
 * returns the count. Two digits per division, 32-bit divisions once v fits. */
static inline unsigned digits(char *t, uint64_t v, unsigned w)
{
    char *e = t + 20, *p = e;
    while (v > UINT32_MAX) {
        unsigned r = (unsigned)(v % 100u);
        v /= 100u;
        p -= 2;
        p[0] = digit_pairs[2u * r];
        p[1] = digit_pairs[2u * r + 1u];
    }
    uint32_t u = (uint32_t)v;
    while (u >= 100u) {
        uint32_t r = u % 100u;
        u /= 100u;
        p -= 2;
        p[0] = digit_pairs[2u * r];
        p[1] = digit_pairs[2u * r + 1u];
    }
    if (u >= 10u) {
        p -= 2;
        p[0] = digit_pairs[2u * u];
        p[1] = digit_pairs[2u * u + 1u];
    } else {
        *--p = (char)('0' + (int)u);
    }
    while ((unsigned)(e - p) < w) {
        *--p = '0';
    }
    return (unsigned)(e - p);
}

/* n bytes (n < 20: a byte loop beats a memcpy call) */
static inline char *copy(char *o, const char *s, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        o[i] = s[i];
    }
    return o + n;
}

/* Decimal digits of v (no leading zeros, "0" for 0); returns the count. */
static size_t put_uint(char *o, uint64_t v)
{
    char t[20];
    unsigned n = digits(t, v, 1);
    (void)copy(o, t + 20 - n, n);
    return n;
}

/* The two digits of r < 100 at o[0], o[1]. */
static inline void put_pair(char *o, unsigned r)
{
    o[0] = digit_pairs[2u * r];
    o[1] = digit_pairs[2u * r + 1u];
}

/* Exactly w digits of v (v < 10^w, w <= 20), zero padded, written in place from the last. */
static inline void put_padded(char *o, uint64_t v, unsigned w)
{
    char *p = o + w;
    while (v > UINT32_MAX && p - o >= 2) {
        p -= 2;
        put_pair(p, (unsigned)(v % 100u));
        v /= 100u;
    }
    uint32_t u = (uint32_t)v;
    while (p - o >= 2) {
        p -= 2;
        put_pair(p, u % 100u);
        u /= 100u;
    }
    if (p > o) {
        *--p = (char)('0' + (int)(u % 10u));
    }
}

/* Number of decimal digits of v (1 for 0), v < 10^16. */
static inline unsigned n_digits(uint64_t v)
{
    unsigned bits = 64u - (unsigned)__builtin_clzll(v | 1u);
    unsigned t = (bits * 1233u) >> 12; /* floor(log10 v) or one more */
    return t + (v >= u10[t] ? 1u : 0u) + (v == 0u ? 1u : 0u);
}

unsigned sim_fmt_uint(char *buf, uint64_t v)
{
    if (v >= u10[16]) { /* beyond n_digits' range */
        char t[20];
        unsigned n = digits(t, v, 1u);
        (void)copy(buf, t + 20 - n, n);
        return n;
    }
    unsigned n = n_digits(v);
    put_padded(buf, v, n); /* in place: no copy (a memcpy call for a variable count) */
    return n;
}

size_t sim_fmt_fixed(char *buf, double x, unsigned dec)
{
    uint64_t q = 0;
    if (dec > 12 || !isfinite(x) || !round_scaled(fabs(x), (int)dec, &q)) {
        return (size_t)snprintf(buf, SIM_NUMFMT_MAX, "%.*f", (int)dec, x);
    }
    char *o = buf;
    if (signbit(x)) {
        *o++ = '-';
    }
    /* the digits in place from the last: dec decimals, the point, ni >= 1 integer digits */
    unsigned nq = n_digits(q), ni = nq > dec ? nq - dec : 1u;
    char *end = o + ni + (dec > 0 ? dec + 1u : 0u), *p = end;
    unsigned k = dec;
    for (; k >= 2u && q > UINT32_MAX; k -= 2u) {
        p -= 2;
        put_pair(p, (unsigned)(q % 100u));
        q /= 100u;
    }
    if (q <= UINT32_MAX) { /* the rest in 32-bit arithmetic (cheaper divisions by constants) */
        uint32_t u = (uint32_t)q;
        for (; k >= 2u; k -= 2u) {
            p -= 2;
            put_pair(p, u % 100u);
            u /= 100u;
        }
        q = u;
    }
    if (k > 0u) {
        *--p = (char)('0' + (int)(q % 10u));
        q /= 10u;
    }
    if (dec > 0) {
        *--p = '.';
    }
    put_padded(o, q, ni);
    *end = '\0';
    return (size_t)(end - buf);
}

/* x != 0 finite: q (dec + 1 digits) and the decimal exponent X of x rounded to dec + 1
 * significant digits; false outside the fast range. */
static bool sig_digits(double a, unsigned dec, uint64_t *q, int *X)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    int e2 = (int)((bits >> 52) & 0x7FFu) - 1022; /* a in [2^(e2-1), 2^e2) for normal a */
    if (e2 == -1022) {
        (void)frexp(a, &e2); /* subnormal */
    }
    /* E = floor((e2 - 1) log10 2), 78913 / 2^18 = log10 2 - 2.7e-8 (exact for |e2| < 1100) */
    int t = (e2 - 1) * 78913;
    int E = t >= 0 ? t / 262144 : -((-t + 262143) / 262144);
    /* 10^E <= a < 10^(E+2): one of E, E + 1 is the exponent */
    for (int pass = 0; pass < 2; ++pass) {
        int k = (int)dec - E;
        if (k < -22 || k > 22 || !round_scaled(a, k, q)) {
            return false;
        }
        if (*q < u10[dec + 1]) {
            break;
        }
        ++E; /* a >= 10^(E+1), or rounding carried into a new digit */
    }
    if (*q == u10[dec + 1]) { /* 9.99..5 -> 10.0: the second pass's rounding carried */
        *q = u10[dec];
        ++E;
    }
    if (*q < u10[dec] || *q > u10[dec + 1]) {
        return false; /* not reached for |E| <= 330 (the estimate is E or E - 1) */
    }
    *X = E;
    return true;
}

/* "e+05": sign and at least two exponent digits. */
static size_t put_exp10(char *o, int X)
{
    size_t n = 0;
    o[n++] = 'e';
    o[n++] = X < 0 ? '-' : '+';
    unsigned m = (unsigned)(X < 0 ? -X : X);
    if (m < 10u) {
        o[n++] = '0';
    }
    n += put_uint(o + n, m);
    return n;
}

size_t sim_fmt_exp(char *buf, double x, unsigned dec)
{
    uint64_t q = 0;
    int X = 0;
    if (dec > 15 || !isfinite(x) || (x != 0.0 && !sig_digits(fabs(x), dec, &q, &X))) {
        return (size_t)snprintf(buf, SIM_NUMFMT_MAX, "%.*e", (int)dec, x);
    }
    char *o = buf;
    if (signbit(x)) {
        *o++ = '-';
    }
    char d[17];
    put_padded(d, q, dec + 1); /* q = 0 for x = 0 */
    *o++ = d[0];
    if (dec > 0) {
        *o++ = '.';
        for (unsigned i = 1; i <= dec; ++i) {
            *o++ = d[i];
        }
    }
    o += put_exp10(o, X);
    *o = '\0';
    return (size_t)(o - buf);
}

size_t sim_fmt_gen(char *buf, double x, unsigned prec)
{
    unsigned P = prec == 0 ? 1u : prec;
    uint64_t q = 0;
    int X = 0;
    if (P > 16 || !isfinite(x) || (x != 0.0 && !sig_digits(fabs(x), P - 1, &q, &X))) {
        return (size_t)snprintf(buf, SIM_NUMFMT_MAX, "%.*g", (int)prec, x);
    }
    char *o = buf;
    if (signbit(x)) {
        *o++ = '-';
    }
    char d[17];
    put_padded(d, q, P);
    unsigned nd = P; /* significant digits without the trailing zeros */
    while (nd > 1 && d[nd - 1] == '0') {
        --nd;
    }
    if (X < -4 || X >= (int)P) {
        *o++ = d[0];
        if (nd > 1) {
            *o++ = '.';
            for (unsigned i = 1; i < nd; ++i) {
                *o++ = d[i];
            }
        }
        o += put_exp10(o, X);
    } else if (X >= 0) {
        unsigned ni = (unsigned)X + 1u; /* integer digits, <= P */
        for (unsigned i = 0; i < ni; ++i) {
            *o++ = d[i];
        }
        if (nd > ni) {
            *o++ = '.';
            for (unsigned i = ni; i < nd; ++i) {
                *o++ = d[i];
            }
        }
    } else {
        *o++ = '0';
        *o++ = '.';
        for (int i = -1; i > X; --i) {
            *o++ = '0';
        }
        for (unsigned i = 0; i < nd; ++i) {
            *o++ = d[i];
        }
    }
    *o = '\0';
    return (size_t)(o - buf);
}
