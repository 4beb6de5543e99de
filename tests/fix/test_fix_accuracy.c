/* Accuracy of rattle/advanced/fix.h against the double reference (rattle_ref/ref_fix.h).
 *
 * Every function is swept over its whole documented domain (>= 100 000 points each, exhaustive
 * where the domain is small enough). For each function the test prints the number of points, the
 * max and p99 absolute error in LSB of the output format, the max and p99 relative error (over
 * points with |reference| >= 2^20 LSB (REL_FLOOR), >= 1e-3 of full scale for sin/cos/asin,
 * >= 1e9 LSB for exp2) and the documented bound, and
 * fails if any point exceeds the bound. The bounds are the ones stated in fix.h; for functions
 * rounded exactly (0.5 LSB) the bound adds the double reference's own rounding (|ref| * 2^-52),
 * since a double cannot represent a 64-bit product or quotient exactly. Bit-exactness of those
 * functions is proven separately with 128-bit integers in test_fix_unit.c. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "rattle/advanced/fix.h"
#include "rattle_ref/ref_fix.h"

#define MAX_POINTS 2200000u
#define REL_FLOOR  1048576.0             /* relative errors over |ref| >= 2^20 LSB */
#define REF_EPS    2.220446049250313e-16 /* 2^-52 */

typedef struct acc {
    const char *name;
    const char *lsb;   /* what one LSB is */
    const char *bound; /* documented bound, as text (the per-point check is in acc_add) */
    size_t n;
    size_t n_rel;
    size_t fails;
    double *err; /* |out - ref| in LSB */
    double *rel; /* |out - ref| / |ref| */
    double worst_input;
} acc_t;

static uint64_t rng_state = 0x0123456789ABCDEFu;

static uint64_t rnd64(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static uint64_t rnd_bits(void)
{
    const unsigned len = (unsigned)(rnd64() % 65u);
    return (len == 0u) ? 0u : (rnd64() >> (64u - len));
}

static int64_t rnd_signed(void)
{
    const uint64_t m = rnd_bits() >> 1; /* < 2^63 */
    return (rnd64() & 1u) ? -(int64_t)m : (int64_t)m;
}

static void acc_init(acc_t *a, const char *name, const char *lsb, const char *bound)
{
    a->name = name;
    a->lsb = lsb;
    a->bound = bound;
    a->n = 0u;
    a->n_rel = 0u;
    a->fails = 0u;
    a->err = malloc(MAX_POINTS * sizeof(double));
    a->rel = malloc(MAX_POINTS * sizeof(double));
    a->worst_input = 0.0;
    if ((a->err == NULL) || (a->rel == NULL)) {
        fprintf(stderr, "out of memory\n");
        exit(2);
    }
}

/* Record one point: out and ref in LSB units, bound in LSB for this point, full = the value
 * above which a relative error is meaningful (|ref| >= full). */
static void acc_add(acc_t *a, double out, double ref, double bound, double full, double input)
{
    const double e = fabs(out - ref);
    if (a->n < MAX_POINTS) {
        a->err[a->n] = e;
        a->n++;
        if (fabs(ref) >= full && ref != 0.0 && a->n_rel < MAX_POINTS) {
            a->rel[a->n_rel++] = e / fabs(ref);
        }
    }
    if (!(e <= bound)) {
        if (a->fails < 5u) {
            printf("  FAIL %s: input %.17g out %.17g ref %.17g err %.4g > bound %.4g LSB\n",
                   a->name, input, out, ref, e, bound);
        }
        a->fails++;
    }
    (void)a->worst_input;
}

static int cmp_d(const void *x, const void *y)
{
    const double a = *(const double *)x;
    const double b = *(const double *)y;
    return (a > b) - (a < b);
}

static void pct(double *v, size_t n, double *mx, double *p99)
{
    if (n == 0u) {
        *mx = 0.0;
        *p99 = 0.0;
        return;
    }
    qsort(v, n, sizeof(double), cmp_d);
    *mx = v[n - 1u];
    *p99 = v[(size_t)((double)(n - 1u) * 0.99)];
}

static int acc_report(acc_t *a)
{
    double mx, p99, rmx, rp99;
    pct(a->err, a->n, &mx, &p99);
    pct(a->rel, a->n_rel, &rmx, &rp99);
    printf("%-22s %8zu  %10.4g %10.4g  %10.3g %10.3g  %-22s %-10s %s\n", a->name, a->n, mx, p99,
           rmx, rp99, a->bound, a->lsb, a->fails == 0u ? "PASS" : "FAIL");
    free(a->err);
    free(a->rel);
    return a->fails == 0u ? 0 : 1;
}

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static int check_mul(void)
{
    int fail = 0;
    acc_t a16, a31, a30;
    acc_init(&a16, "rattle_q16_mul", "2^-16", "0.5 LSB+ref");
    acc_init(&a31, "rattle_q31_mul", "2^-31", "0.5 LSB+ref");
    acc_init(&a30, "rattle_q30_mul", "2^-30", "0.5 LSB+ref");
    for (unsigned i = 0u; i < 300000u; i++) {
        const int32_t x = (int32_t)rnd_signed();
        const int32_t y = (int32_t)(i < 150000u ? (int64_t)(int32_t)rnd64() : rnd_signed());
        const double xd = (double)x;
        const double yd = (double)y;
        /* reference in LSB units, saturated to the int32 range like the function */
        const double r16 = clampd(rattle_ref_mul(xd, yd) / 65536.0, INT32_MIN, INT32_MAX);
        const double r31 = clampd(rattle_ref_mul(xd, yd) / 2147483648.0, INT32_MIN, INT32_MAX);
        const double r30 = clampd(rattle_ref_mul(xd, yd) / 1073741824.0, INT32_MIN, INT32_MAX);
        acc_add(&a16, rattle_q16_mul(x, y), r16, 0.5 + fabs(r16) * REF_EPS, REL_FLOOR, xd);
        acc_add(&a31, rattle_q31_mul(x, y), r31, 0.5 + fabs(r31) * REF_EPS, REL_FLOOR, xd);
        acc_add(&a30, rattle_q30_mul(x, y), r30, 0.5 + fabs(r30) * REF_EPS, REL_FLOOR, xd);
    }
    fail |= acc_report(&a16);
    fail |= acc_report(&a31);
    fail |= acc_report(&a30);
    return fail;
}

static int check_div(void)
{
    int fail = 0;
    acc_t ad, au;
    acc_init(&ad, "rattle_div_q", "2^-frac", "0.5 LSB+ref");
    acc_init(&au, "rattle_udiv_q64", "2^-frac", "0.5 LSB+ref");
    for (unsigned i = 0u; i < 300000u; i++) {
        const int64_t num = rnd_signed();
        int64_t den = rnd_signed();
        const unsigned frac = (unsigned)(rnd64() % 63u);
        if (den == 0) {
            den = 1;
        }
        int32_t q = 0;
        const rattle_err_t e = rattle_div_q(num, den, frac, &q);
        const double ref = rattle_ref_div((double)num, (double)den, frac);
        const double refc = clampd(ref, INT32_MIN, INT32_MAX);
        /* reference uncertainty: num, den and the quotient each rounded once in double */
        acc_add(&ad, q, refc, 0.5 + fabs(refc) * 3.0 * REF_EPS, REL_FLOOR, (double)num);
        if ((e == RATTLE_ERR_OVERFLOW) != ((ref >= 2147483647.5 * (1.0 + 3.0 * REF_EPS)) ||
                                           (ref < -2147483648.5 * (1.0 + 3.0 * REF_EPS)))) {
            /* status must match unless the reference is within its uncertainty of the edge */
            if (fabs(fabs(ref) - 2147483648.0) > 1.0) {
                printf("  FAIL rattle_div_q status %d for %lld/%lld frac %u\n", (int)e,
                       (long long)num, (long long)den, frac);
                ad.fails++;
            }
        }
        const uint64_t un = rnd_bits();
        uint64_t ud = rnd_bits();
        const unsigned ufrac = (unsigned)(rnd64() % 64u);
        if (ud == 0u) {
            ud = 1u;
        }
        uint64_t uq = 0u;
        (void)rattle_udiv_q64(un, ud, ufrac, &uq);
        const double uref =
            clampd(rattle_ref_div((double)un, (double)ud, ufrac), 0.0, 18446744073709551615.0);
        acc_add(&au, (double)uq, uref, 0.5 + uref * 4.0 * REF_EPS, REL_FLOOR, (double)un);
    }
    fail |= acc_report(&ad);
    fail |= acc_report(&au);
    return fail;
}

static int check_sqrt(void)
{
    int fail = 0;
    acc_t ai, as;
    acc_init(&ai, "rattle_isqrt64", "1", "1 LSB (floor)+ref");
    acc_init(&as, "rattle_sqrt_uq", "2^-frac", "0.5 LSB+ref");
    for (unsigned i = 0u; i < 300000u; i++) {
        const uint64_t x = rnd_bits();
        const double r = rattle_ref_sqrt((double)x);
        /* floor: 0 <= sqrt(x) - out < 1 */
        acc_add(&ai, rattle_isqrt64(x), r, 1.0 + r * REF_EPS, REL_FLOOR, (double)x);
        const uint32_t y = (uint32_t)rnd_bits();
        const unsigned frac = (unsigned)(rnd64() % 33u);
        const double rs = rattle_ref_sqrt(rattle_ref_from_uq(y, frac)) * ldexp(1.0, (int)frac);
        acc_add(&as, rattle_sqrt_uq(y, frac), rs, 0.5 + rs * 2.0 * REF_EPS, REL_FLOOR, (double)y);
    }
    fail |= acc_report(&ai);
    fail |= acc_report(&as);
    return fail;
}

static int check_log_exp(void)
{
    int fail = 0;
    acc_t al, ae, an;
    acc_init(&al, "rattle_log2_uq", "2^-24", "4 LSB");
    acc_init(&ae, "rattle_exp2_uq", "2^-frac", "2.4e-7 rel+0.5 LSB");
    acc_init(&an, "rattle_exp_neg_q16", "2^-30", "4 LSB");
    for (unsigned i = 0u; i < 400000u; i++) {
        uint64_t x = rnd_bits();
        if (x == 0u) {
            x = 1u;
        }
        const unsigned frac = (unsigned)(rnd64() % 64u);
        rattle_log2_t l = 0;
        (void)rattle_log2_uq(x, frac, &l);
        /* log2(x) - frac; log2 of the double conversion of x is within 2^-53/ln2 */
        const double ref = (rattle_ref_log2((double)x) - (double)frac) * 16777216.0;
        acc_add(&al, l, ref, 4.0 + 64.0 * 16777216.0 * REF_EPS, REL_FLOOR, (double)x);
    }
    for (unsigned i = 0u; i < 400000u; i++) {
        const rattle_log2_t y = (rattle_log2_t)rnd64(); /* the whole Q7.24 range */
        const unsigned frac = (unsigned)(rnd64() % 64u);
        uint64_t o = 0u;
        const rattle_err_t e = rattle_exp2_uq(y, frac, &o);
        const double ref = rattle_ref_exp2(rattle_ref_from_log2(y) + (double)frac);
        if (ref >= 18446744073709551616.0) {
            if ((e != RATTLE_ERR_OVERFLOW) || (o != UINT64_MAX)) {
                printf("  FAIL rattle_exp2_uq: no overflow for y=%d frac=%u\n", (int)y, frac);
                ae.fails++;
            }
            continue;
        }
        /* bound: 2.4e-7 relative plus 0.5 LSB of the output (plus the reference's rounding) */
        acc_add(&ae, (double)o, ref, 2.4e-7 * ref + 0.5 + ref * 2.0 * REF_EPS, 1e9,
                rattle_ref_from_log2(y));
    }
    /* e^x: exhaustive over [-23, 0] (every Q16 value), then random over the rest of the domain */
    for (int32_t x = 0; x >= -23 * 65536; x--) {
        rattle_q30_t o = 0;
        (void)rattle_exp_neg_q16(x, &o);
        const double ref = rattle_ref_exp(rattle_ref_from_q16(x)) * 1073741824.0;
        acc_add(&an, o, ref, 4.0, REL_FLOOR, rattle_ref_from_q16(x));
    }
    for (unsigned i = 0u; i < 100000u; i++) {
        const int32_t x = (int32_t)(0u - (uint32_t)(rnd64() % 2147483649u));
        rattle_q30_t o = 0;
        (void)rattle_exp_neg_q16(x, &o);
        const double ref = rattle_ref_exp(rattle_ref_from_q16(x)) * 1073741824.0;
        acc_add(&an, o, ref, 4.0, REL_FLOOR, rattle_ref_from_q16(x));
    }
    fail |= acc_report(&al);
    fail |= acc_report(&ae);
    fail |= acc_report(&an);
    return fail;
}

static int check_trig(void)
{
    int fail = 0;
    acc_t as, af, aa;
    acc_init(&as, "rattle_sincos_q31", "2^-31", "128 LSB (2^-24)");          /* 2^-24 */
    acc_init(&af, "rattle_sincos_fast_q31", "2^-31", "16384 LSB (2^-17)");   /* 2^-17 */
    acc_init(&aa, "rattle_asin_q30", "2^-32 turn", "1024 LSB (2^-22 turn)"); /* 2^-22 turn */
    const uint32_t off = (uint32_t)rnd64() & 0x3FFu;
    for (uint32_t k = 0u; k < (1u << 20); k++) {
        /* uniform over the full turn, 2^20 phases, with a random sub-step offset */
        const rattle_angle_t p = (k << 12) + off + ((uint32_t)rnd64() & 0xC00u);
        double rs, rc;
        rattle_ref_sincos_turns(rattle_ref_from_angle(p), &rs, &rc);
        rs *= 2147483648.0;
        rc *= 2147483648.0;
        rattle_q31_t s, c;
        rattle_sincos_q31(p, &s, &c);
        acc_add(&as, s, rs, 128.0, 2147483.648, (double)p);
        acc_add(&as, c, rc, 128.0, 2147483.648, (double)p);
        rattle_sincos_fast_q31(p, &s, &c);
        acc_add(&af, s, rs, 16384.0, 2147483.648, (double)p);
        acc_add(&af, c, rc, 16384.0, 2147483.648, (double)p);
    }
    /* asin: 2^21 points uniform over [-1, 1], then every Q30 value within 2^-13 of +-1 */
    for (uint32_t k = 0u; k <= (1u << 21); k++) {
        const int32_t x = (int32_t)((int64_t)k * 1024 - (int64_t)RATTLE_Q30_ONE);
        int32_t ph = 0;
        (void)rattle_asin_q30(x, &ph);
        const double ref = rattle_ref_asin_turns(rattle_ref_from_q30(x)) * 4294967296.0;
        acc_add(&aa, ph, ref, 1024.0, 4294967.296, rattle_ref_from_q30(x));
    }
    for (int32_t d = 0; d < (1 << 17); d++) {
        int32_t ph = 0;
        const int32_t x = RATTLE_Q30_ONE - d;
        (void)rattle_asin_q30(x, &ph);
        double ref = rattle_ref_asin_turns(rattle_ref_from_q30(x)) * 4294967296.0;
        acc_add(&aa, ph, ref, 1024.0, 4294967.296, rattle_ref_from_q30(x));
        (void)rattle_asin_q30(-x, &ph);
        ref = rattle_ref_asin_turns(rattle_ref_from_q30(-x)) * 4294967296.0;
        acc_add(&aa, ph, ref, 1024.0, 4294967.296, rattle_ref_from_q30(-x));
    }
    fail |= acc_report(&as);
    fail |= acc_report(&af);
    fail |= acc_report(&aa);
    return fail;
}

int main(void)
{
    int fail = 0;
    printf("rattle fixed-point accuracy vs double reference (errors in LSB of the output format;\n"
           "relative errors over |ref| >= 2^20 LSB; sin/cos/asin over |ref| >= 1e-3 full scale;\n"
           "exp2 over |ref| >= 1e9 LSB; '+ref' = plus the double reference's own rounding)\n");
    printf("%-22s %8s  %10s %10s  %10s %10s  %-22s %-10s %s\n", "function", "points", "max LSB",
           "p99 LSB", "max rel", "p99 rel", "bound", "LSB", "result");
    fail |= check_mul();
    fail |= check_div();
    fail |= check_sqrt();
    fail |= check_log_exp();
    fail |= check_trig();
    printf("%s\n", fail ? "ACCURACY FAILED" : "ALL WITHIN BOUNDS");
    return fail;
}
