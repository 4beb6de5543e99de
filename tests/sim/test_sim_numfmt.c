/* The simulator's fast number formats (host-sim/numfmt.h) against snprintf with the same
 * conversion: random bit patterns (every exponent, NaN and infinities), random values in the
 * ranges the outputs use, decimal near-ties k / 10^d +- a few ulp, exact binary ties, carries
 * into a new digit, signed zeros, subnormals and the fast range's edges. Every text must be
 * identical; the counts are printed. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "numfmt.h"

static uint64_t rng = 0x243F6A8885A308D3ull;

static uint64_t next(void)
{
    uint64_t z = (rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

typedef struct tally {
    unsigned long n, bad;
} tally_t;

/* x through every conversion and precision the functions take (and one beyond, the fallback). */
static void check(double x, tally_t *t)
{
    char a[SIM_NUMFMT_MAX], b[SIM_NUMFMT_MAX];
    for (unsigned d = 0; d <= 13; ++d) {
        size_t n = sim_fmt_fixed(a, x, d);
        snprintf(b, sizeof b, "%.*f", (int)d, x);
        t->n++;
        if (strcmp(a, b) != 0 || n != strlen(b)) {
            if (t->bad++ < 10) {
                printf("%%.%uf of %a: \"%s\", snprintf \"%s\"\n", d, x, a, b);
            }
        }
    }
    for (unsigned d = 0; d <= 16; ++d) {
        size_t n = sim_fmt_exp(a, x, d);
        snprintf(b, sizeof b, "%.*e", (int)d, x);
        t->n++;
        if (strcmp(a, b) != 0 || n != strlen(b)) {
            if (t->bad++ < 10) {
                printf("%%.%ue of %a: \"%s\", snprintf \"%s\"\n", d, x, a, b);
            }
        }
    }
    for (unsigned d = 0; d <= 17; ++d) {
        size_t n = sim_fmt_gen(a, x, d);
        snprintf(b, sizeof b, "%.*g", (int)d, x);
        t->n++;
        if (strcmp(a, b) != 0 || n != strlen(b)) {
            if (t->bad++ < 10) {
                printf("%%.%ug of %a: \"%s\", snprintf \"%s\"\n", d, x, a, b);
            }
        }
    }
}

static void test_random(void **state)
{
    (void)state;
    tally_t t = {0, 0};
    for (int i = 0; i < 6000; ++i) {
        uint64_t r = next();
        double x;
        memcpy(&x, &r, sizeof x); /* any bit pattern */
        check(x, &t);
        /* the outputs' ranges: 1e-12 .. 1e10, both signs */
        x = ldexp((double)(next() >> 11), -53) * pow(10.0, (double)(next() % 23) - 12.0);
        check((r & 1u) ? -x : x, &t);
    }
    printf("random: %lu texts, %lu different from snprintf\n", t.n, t.bad);
    assert_int_equal(t.bad, 0);
}

static void test_ties_and_edges(void **state)
{
    (void)state;
    tally_t t = {0, 0};
    /* decimal near-ties: (k + 1/2) / 10^d and its neighbours */
    for (int i = 0; i < 4000; ++i) {
        unsigned d = (unsigned)(next() % 10u);
        double k = (double)(next() % 100000000u);
        double x = (k + 0.5) / pow(10.0, (double)d);
        check(x, &t);
        check(nextafter(x, 0.0), &t);
        check(nextafter(x, HUGE_VAL), &t);
        check(-x, &t);
    }
    /* exact binary ties (halves, quarters, eighths ...) and carries 9.99.. -> 10 */
    for (int k = -4000; k <= 4000; ++k) {
        check((double)k / 8.0, &t);
        check((double)k / 1024.0, &t);
    }
    for (int e = -20; e <= 20; ++e) {
        double p = pow(10.0, (double)e);
        check(p, &t);
        check(nextafter(p, 0.0), &t);
        check(9.9999995 * p, &t);
        check(9.99999949999 * p, &t);
        check(0.99999999995 * p, &t);
    }
    static const double edge[] = {0.0,
                                  -0.0,
                                  -1e-300,
                                  1e-320,
                                  DBL_MIN,
                                  DBL_TRUE_MIN,
                                  DBL_MAX,
                                  -DBL_MAX,
                                  HUGE_VAL,
                                  -HUGE_VAL,
                                  (double)NAN,
                                  -(double)NAN,
                                  4503599627370495.5,
                                  4503599627370496.0,
                                  4503599.627370495,
                                  4503599.627370497,
                                  1700000000.123456,
                                  1700000000.1234565,
                                  0.0005,
                                  -0.0049,
                                  83.780000005,
                                  1e22,
                                  1e23,
                                  1e-22,
                                  1e-23};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; ++i) {
        check(edge[i], &t);
    }
    printf("ties and edges: %lu texts, %lu different from snprintf\n", t.n, t.bad);
    assert_int_equal(t.bad, 0);
}

/* sim_fmt_uint (the integers of the outputs: timer counts, teeth) against "%llu": every count of
 * digits 1 .. 20, its powers of ten and their neighbours, random values of each length. */
static void test_uint(void **state)
{
    (void)state;
    unsigned long n = 0, bad = 0;
    uint64_t p = 1u;
    for (unsigned d = 1; d <= 20; ++d) {
        const uint64_t span = d < 20 ? 9u * p : UINT64_MAX - p; /* the d-digit values above p */
        uint64_t v[6] = {p, p - 1u, p + 1u, p + next() % span, 0u, UINT64_MAX - next() % 1000u};
        for (unsigned i = 0; i < 6; ++i) {
            char a[24], b[24];
            unsigned k = sim_fmt_uint(a, v[i]);
            a[k] = '\0';
            (void)snprintf(b, sizeof b, "%llu", (unsigned long long)v[i]);
            if (strcmp(a, b) != 0) {
                printf("%%llu of %llu: \"%s\"\n", (unsigned long long)v[i], a);
                bad++;
            }
            n++;
        }
        if (d < 20) {
            p *= 10u;
        }
    }
    printf("integers: %lu texts, %lu different from snprintf\n", n, bad);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_ties_and_edges),
        cmocka_unit_test(test_uint),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
