/* Unit tests of rattle/advanced/fix.h: edge cases, saturation, each error code, and exact-rounding
 * properties of mul/div/sqrt checked with 128-bit integer arithmetic (host compilers only). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rattle/advanced/fix.h"

#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

typedef __int128 i128;
typedef unsigned __int128 u128;

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

/* splitmix64: deterministic pseudo-random test inputs */
static uint64_t rnd64(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* A random value with a random bit length, so small and large magnitudes are both covered. */
static uint64_t rnd_bits(void)
{
    const unsigned len = (unsigned)(rnd64() % 65u);
    return (len == 0u) ? 0u : (rnd64() >> (64u - len));
}

static i128 abs128(i128 v)
{
    return v < 0 ? -v : v;
}

/* out is the correctly rounded (ties away from zero) value of num / 2^sh, i.e. of exact / div. */
static void assert_round_nearest(i128 out, i128 num, i128 den)
{
    /* |out * den - num| <= |den| / 2, and on an exact tie |out| > |num / den| */
    const i128 diff = abs128(out * den - num);
    const i128 half2 = abs128(den); /* compare 2 diff with |den| */
    assert_true(2 * diff <= half2);
    if (2 * diff == half2) {
        assert_true(abs128(out * den) > abs128(num));
    }
}

static void test_sat32(void **state)
{
    (void)state;
    assert_int_equal(rattle_sat32(0), 0);
    assert_int_equal(rattle_sat32((int64_t)INT32_MAX), INT32_MAX);
    assert_int_equal(rattle_sat32((int64_t)INT32_MAX + 1), INT32_MAX);
    assert_int_equal(rattle_sat32((int64_t)INT32_MIN), INT32_MIN);
    assert_int_equal(rattle_sat32((int64_t)INT32_MIN - 1), INT32_MIN);
    assert_int_equal(rattle_sat32(INT64_MAX), INT32_MAX);
    assert_int_equal(rattle_sat32(INT64_MIN), INT32_MIN);
}

static void test_rshift_round(void **state)
{
    (void)state;
    assert_true(rattle_rshift_round(3, 1u) == 2);   /* 1.5 -> 2 */
    assert_true(rattle_rshift_round(-3, 1u) == -2); /* -1.5 -> -2 */
    assert_true(rattle_rshift_round(5, 2u) == 1);   /* 1.25 -> 1 */
    assert_true(rattle_rshift_round(-5, 2u) == -1);
    assert_true(rattle_rshift_round(-7, 2u) == -2); /* -1.75 -> -2 */
    assert_true(rattle_rshift_round(12345, 0u) == 12345);
    assert_true(rattle_rshift_round(INT64_MIN, 0u) == INT64_MIN);
    assert_true(rattle_rshift_round(INT64_MIN, 1u) == INT64_MIN / 2);
    assert_true(rattle_rshift_round(INT64_MAX, 1u) == ((int64_t)1 << 62));
    assert_true(rattle_rshift_round(INT64_MAX, 63u) == 1);
    assert_true(rattle_rshift_round(INT64_MIN, 63u) == -1);
    assert_true(rattle_rshift_round(INT64_MAX, 64u) == 0);
    assert_true(rattle_rshift_round(INT64_MIN, 200u) == 0);
    for (int i = 0; i < 100000; i++) {
        const int64_t x = (int64_t)rnd64();
        const unsigned sh = (unsigned)(rnd64() % 63u) + 1u;
        const int64_t r = rattle_rshift_round(x, sh);
        assert_round_nearest(r, x, (i128)1 << sh);
    }
}

static void test_add_sub_sat(void **state)
{
    (void)state;
    assert_int_equal(rattle_q16_add_sat(RATTLE_Q16_ONE, RATTLE_Q16_ONE), 2 * RATTLE_Q16_ONE);
    assert_int_equal(rattle_q16_add_sat(RATTLE_Q16_MAX, 1), RATTLE_Q16_MAX);
    assert_int_equal(rattle_q16_add_sat(RATTLE_Q16_MIN, -1), RATTLE_Q16_MIN);
    assert_int_equal(rattle_q16_add_sat(RATTLE_Q16_MAX, RATTLE_Q16_MIN), -1);
    assert_int_equal(rattle_q16_sub_sat(RATTLE_Q16_MIN, 1), RATTLE_Q16_MIN);
    assert_int_equal(rattle_q16_sub_sat(RATTLE_Q16_MAX, -1), RATTLE_Q16_MAX);
    assert_int_equal(rattle_q16_sub_sat(0, RATTLE_Q16_MIN), RATTLE_Q16_MAX);
    assert_int_equal(rattle_q16_sub_sat(-5, 7), -12);
}

static void test_q16_mul(void **state)
{
    (void)state;
    assert_int_equal(rattle_q16_mul(RATTLE_Q16_ONE, RATTLE_Q16_ONE), RATTLE_Q16_ONE);
    assert_int_equal(rattle_q16_mul(-RATTLE_Q16_ONE, -RATTLE_Q16_ONE), RATTLE_Q16_ONE);
    assert_int_equal(rattle_q16_mul(3 * RATTLE_Q16_ONE, -RATTLE_Q16_ONE / 2), -98304);
    assert_int_equal(rattle_q16_mul(1, RATTLE_Q16_ONE / 2), 1);   /* 0.5 LSB -> away from 0 */
    assert_int_equal(rattle_q16_mul(-1, RATTLE_Q16_ONE / 2), -1); /* symmetric */
    assert_int_equal(rattle_q16_mul(1, RATTLE_Q16_ONE / 2 - 1), 0);
    assert_int_equal(rattle_q16_mul(RATTLE_Q16_MAX, RATTLE_Q16_MAX), RATTLE_Q16_MAX);
    assert_int_equal(rattle_q16_mul(RATTLE_Q16_MIN, RATTLE_Q16_MIN), RATTLE_Q16_MAX);
    assert_int_equal(rattle_q16_mul(RATTLE_Q16_MIN, RATTLE_Q16_MAX), RATTLE_Q16_MIN);
    assert_int_equal(rattle_q16_mul(RATTLE_Q16_MIN, RATTLE_Q16_ONE), RATTLE_Q16_MIN);
    for (int i = 0; i < 100000; i++) {
        const int32_t a = (int32_t)rnd64();
        const int32_t b = (int32_t)(rnd64() >> (rnd64() % 40u)); /* many non-saturating cases */
        const i128 p = (i128)a * b;
        const int32_t r = rattle_q16_mul(a, b);
        if (p >= ((i128)INT32_MAX << 16) + (1 << 15)) {
            assert_int_equal(r, INT32_MAX);
        } else if (p <= ((i128)INT32_MIN * 65536) - (1 << 15)) {
            assert_int_equal(r, INT32_MIN);
        } else {
            assert_round_nearest(r, p, (i128)1 << 16);
        }
    }
}

static void test_q31_q30_mul(void **state)
{
    (void)state;
    assert_int_equal(rattle_q31_mul(INT32_MIN, INT32_MIN), RATTLE_Q31_MAX); /* (-1)(-1) */
    assert_int_equal(rattle_q31_mul(INT32_MIN, RATTLE_Q31_MAX), -RATTLE_Q31_MAX);
    assert_int_equal(rattle_q31_mul(0x40000000, 0x40000000), 0x20000000); /* 0.5 * 0.5 */
    assert_int_equal(rattle_q31_mul(1, 0x40000000), 1);                   /* 0.5 LSB */
    assert_int_equal(rattle_q30_mul(RATTLE_Q30_ONE, RATTLE_Q30_ONE), RATTLE_Q30_ONE);
    assert_int_equal(rattle_q30_mul(INT32_MIN, INT32_MIN), INT32_MAX);      /* 4 saturates */
    assert_int_equal(rattle_q30_mul(INT32_MIN, RATTLE_Q30_ONE), INT32_MIN); /* -2 * 1 */
    assert_int_equal(rattle_q30_mul(INT32_MAX, -RATTLE_Q30_ONE), -INT32_MAX);
    for (int i = 0; i < 100000; i++) {
        const int32_t a = (int32_t)rnd64();
        const int32_t b = (int32_t)rnd64();
        const i128 p = (i128)a * b;
        if ((a == INT32_MIN) && (b == INT32_MIN)) {
            assert_int_equal(rattle_q31_mul(a, b), RATTLE_Q31_MAX);
        } else {
            assert_round_nearest(rattle_q31_mul(a, b), p, (i128)1 << 31);
        }
        const int32_t r30 = rattle_q30_mul(a, b);
        if (p >= ((i128)INT32_MAX << 30) + (1 << 29)) {
            assert_int_equal(r30, INT32_MAX);
        } else if (p <= ((i128)INT32_MIN * ((i128)1 << 30)) - (1 << 29)) {
            assert_int_equal(r30, INT32_MIN);
        } else {
            assert_round_nearest(r30, p, (i128)1 << 30);
        }
    }
}

static void test_div_q_errors(void **state)
{
    (void)state;
    int32_t q = 77;
    assert_int_equal(rattle_div_q(1, 0, 16u, &q), RATTLE_ERR_DIV0);
    assert_int_equal(q, 0);
    q = 77;
    assert_int_equal(rattle_div_q(1, 3, 63u, &q), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(q, 0);
    assert_int_equal(rattle_div_q(1, 1, 31u, &q), RATTLE_ERR_OVERFLOW); /* 2^31 */
    assert_int_equal(q, INT32_MAX);
    assert_int_equal(rattle_div_q(-1, 1, 31u, &q), RATTLE_OK); /* -2^31 fits */
    assert_int_equal(q, INT32_MIN);
    assert_int_equal(rattle_div_q(-1, 1, 32u, &q), RATTLE_ERR_OVERFLOW);
    assert_int_equal(q, INT32_MIN);
    assert_int_equal(rattle_div_q(INT64_MIN, -1, 0u, &q), RATTLE_ERR_OVERFLOW);
    assert_int_equal(q, INT32_MAX);
    assert_int_equal(rattle_div_q(INT64_MIN, INT64_MIN, 30u, &q), RATTLE_OK);
    assert_int_equal(q, 1 << 30);
    /* just below / at the rounding limit: (2^31 - 0.5) rounds up to 2^31 -> overflow */
    assert_int_equal(rattle_div_q(((int64_t)1 << 32) - 1, 2, 0u, &q), RATTLE_ERR_OVERFLOW);
    assert_int_equal(rattle_div_q(((int64_t)1 << 32) - 3, 2, 0u, &q), RATTLE_OK);
    assert_int_equal(q, INT32_MAX);
    assert_int_equal(rattle_div_q(1, 3, 16u, &q), RATTLE_OK);
    assert_int_equal(q, 21845);
    assert_int_equal(rattle_div_q(2, 3, 16u, &q), RATTLE_OK);
    assert_int_equal(q, 43691);
    assert_int_equal(rattle_div_q(-1, 2, 0u, &q), RATTLE_OK); /* -0.5 -> -1 */
    assert_int_equal(q, -1);
    assert_int_equal(rattle_div_q(1, -2, 0u, &q), RATTLE_OK);
    assert_int_equal(q, -1);
    assert_int_equal(rattle_div_q(0, -5, 62u, &q), RATTLE_OK);
    assert_int_equal(q, 0);
}

static void test_div_q_random(void **state)
{
    (void)state;
    for (int i = 0; i < 200000; i++) {
        const int64_t num = (int64_t)rnd_bits() * ((rnd64() & 1u) ? -1 : 1);
        int64_t den = (int64_t)rnd_bits() * ((rnd64() & 1u) ? -1 : 1);
        const unsigned frac = (unsigned)(rnd64() % 63u);
        if (den == 0) {
            den = 1;
        }
        int32_t q = 0;
        const rattle_err_t e = rattle_div_q(num, den, frac, &q);
        const i128 n = (i128)num * ((i128)1 << frac);
        /* exact rounded quotient, computed independently with 128-bit floor division */
        const i128 an = abs128(n);
        const i128 ad = abs128((i128)den);
        i128 mag = (2 * an + ad) / (2 * ad); /* floor(|n|/|d| + 1/2) */
        const i128 exact = ((n < 0) != (den < 0)) ? -mag : mag;
        if (exact > INT32_MAX) {
            assert_int_equal(e, RATTLE_ERR_OVERFLOW);
            assert_int_equal(q, INT32_MAX);
        } else if (exact < INT32_MIN) {
            assert_int_equal(e, RATTLE_ERR_OVERFLOW);
            assert_int_equal(q, INT32_MIN);
        } else {
            assert_int_equal(e, RATTLE_OK);
            assert_true((i128)q == exact);
        }
    }
}

static void test_udiv_q64(void **state)
{
    (void)state;
    uint64_t q = 9u;
    assert_int_equal(rattle_udiv_q64(1u, 0u, 0u, &q), RATTLE_ERR_DIV0);
    assert_true(q == 0u);
    assert_int_equal(rattle_udiv_q64(1u, 1u, 64u, &q), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_udiv_q64(UINT64_MAX, 1u, 0u, &q), RATTLE_OK);
    assert_true(q == UINT64_MAX);
    assert_int_equal(rattle_udiv_q64(UINT64_MAX, 1u, 1u, &q), RATTLE_ERR_OVERFLOW);
    assert_true(q == UINT64_MAX);
    assert_int_equal(rattle_udiv_q64(1u, 1u, 63u, &q), RATTLE_OK);
    assert_true(q == ((uint64_t)1u << 63));
    assert_int_equal(rattle_udiv_q64(2u, 1u, 63u, &q), RATTLE_ERR_OVERFLOW);
    /* long-division path: remainder too large to shift; 2^63 (1 + 1/(2^64 - 2)) rounds up */
    assert_int_equal(rattle_udiv_q64(UINT64_MAX, UINT64_MAX - 1u, 63u, &q), RATTLE_OK);
    assert_true(q == ((uint64_t)1u << 63) + 1u);
    /* (2^64 - 1) / 2 = 2^63 - 0.5 rounds up to 2^63 */
    assert_int_equal(rattle_udiv_q64(UINT64_MAX, 2u, 0u, &q), RATTLE_OK);
    assert_true(q == ((uint64_t)1u << 63));
    /* rounding up would exceed UINT64_MAX: (2^64 - 1) * 2 / 3 * ... choose value just below */
    assert_int_equal(rattle_udiv_q64(UINT64_MAX, UINT64_MAX, 63u, &q), RATTLE_OK);
    assert_true(q == ((uint64_t)1u << 63));
    for (int i = 0; i < 200000; i++) {
        const uint64_t num = rnd_bits();
        uint64_t den = rnd_bits();
        const unsigned frac = (unsigned)(rnd64() % 64u);
        if (den == 0u) {
            den = 1u;
        }
        const rattle_err_t e = rattle_udiv_q64(num, den, frac, &q);
        const u128 n = (u128)num << frac; /* < 2^127 */
        const u128 exact = n / den + (((n % den) >= ((u128)den - n % den)) ? 1u : 0u);
        if (exact > UINT64_MAX) {
            assert_int_equal(e, RATTLE_ERR_OVERFLOW);
            assert_true(q == UINT64_MAX);
        } else {
            assert_int_equal(e, RATTLE_OK);
            assert_true((u128)q == exact);
        }
    }
}

static void test_isqrt(void **state)
{
    (void)state;
    assert_int_equal(rattle_isqrt64(0u), 0);
    assert_int_equal(rattle_isqrt64(1u), 1);
    assert_int_equal(rattle_isqrt64(3u), 1);
    assert_int_equal(rattle_isqrt64(4u), 2);
    assert_true(rattle_isqrt64(UINT64_MAX) == UINT32_MAX);
    assert_true(rattle_isqrt64((uint64_t)UINT32_MAX * UINT32_MAX) == UINT32_MAX);
    assert_true(rattle_isqrt64((uint64_t)UINT32_MAX * UINT32_MAX - 1u) == UINT32_MAX - 1u);
    /* every value up to 2^16 (each root of the first steps), and the squares of roots of
     * every bit length and their neighbours, where the steps' correction decides */
    for (uint64_t x = 0u; x <= 65536u; x++) {
        const u128 s = rattle_isqrt64(x);
        assert_true((s * s <= x) && ((s + 1u) * (s + 1u) > x));
    }
    for (unsigned b = 1u; b <= 32u; b++) {
        for (int i = 0; i < 64; i++) {
            /* b bits: 2^(b - 1) plus b - 1 random bits; the largest roots at b = 32 */
            const uint64_t low = (b > 1u) ? (rnd64() >> (65u - b)) : 0u;
            const uint64_t s =
                (b == 32u) ? (UINT32_MAX - (uint64_t)i) : (((uint64_t)1u << (b - 1u)) + low);
            const uint64_t sq = s * s;
            assert_true(rattle_isqrt64(sq) == s);
            assert_true(rattle_isqrt64(sq - 1u) == s - 1u);
            if (s < UINT32_MAX) {
                assert_true(rattle_isqrt64(sq + (2u * s)) == s); /* (s + 1)^2 - 1 */
            }
        }
    }
    for (int i = 0; i < 200000; i++) {
        const uint64_t x = rnd_bits();
        const u128 s = rattle_isqrt64(x);
        assert_true(s * s <= x);
        assert_true((s + 1u) * (s + 1u) > x);
    }
}

static void test_sqrt_uq(void **state)
{
    (void)state;
    assert_true(rattle_sqrt_uq(4u << 16, 16u) == (2u << 16));
    assert_true(rattle_sqrt_uq(2u, 0u) == 1u);                  /* 1.414 */
    assert_true(rattle_sqrt_uq(3u, 0u) == 2u);                  /* 1.732 */
    assert_true(rattle_sqrt_uq(1u << 30, 32u) == 1u << 31);     /* sqrt(0.25) = 0.5 */
    assert_true(rattle_sqrt_uq(UINT32_MAX, 32u) == UINT32_MAX); /* no overflow at the top */
    assert_true(rattle_sqrt_uq(UINT32_MAX, 0u) == 65536u);
    assert_true(rattle_sqrt_uq(12345u, 33u) == 0u); /* outside the contract */
    for (int i = 0; i < 200000; i++) {
        const uint32_t x = (uint32_t)rnd_bits();
        const unsigned frac = (unsigned)(rnd64() % 33u);
        const u128 n = (u128)x << frac;
        const u128 r = rattle_sqrt_uq(x, frac);
        /* r = round(sqrt(n)): (r - 1/2)^2 <= n < (r + 1/2)^2, i.e. in 4x: */
        assert_true((2 * r + 1) * (2 * r + 1) > 4 * n);
        if (r > 0u) {
            assert_true((2 * r - 1) * (2 * r - 1) <= 4 * n);
        }
    }
}

static void test_log2(void **state)
{
    (void)state;
    rattle_log2_t l = 5;
    assert_int_equal(rattle_log2_uq(0u, 0u, &l), RATTLE_ERR_DOMAIN);
    assert_int_equal(l, INT32_MIN);
    l = 5;
    assert_int_equal(rattle_log2_uq(1u, 64u, &l), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(l, INT32_MIN);
    /* exact on every power of two, for every frac */
    for (unsigned k = 0u; k < 64u; k++) {
        for (unsigned f = 0u; f < 64u; f++) {
            assert_int_equal(rattle_log2_uq((uint64_t)1u << k, f, &l), RATTLE_OK);
            assert_int_equal(l, ((int32_t)k - (int32_t)f) * RATTLE_LOG2_ONE);
        }
    }
    /* the top of the range: log2(2^64 - 1) = 64 - 2^-64/ln2 -> 64 * 2^24 */
    assert_int_equal(rattle_log2_uq(UINT64_MAX, 0u, &l), RATTLE_OK);
    assert_int_equal(l, 64 * RATTLE_LOG2_ONE);
    /* log2(3) = 1.5849625007 -> 26591258.3 in Q24, within 4 LSB */
    assert_int_equal(rattle_log2_uq(3u, 0u, &l), RATTLE_OK);
    assert_in_range(l, 26591258 - 4, 26591258 + 4);
    /* monotonic over a dense range of mantissas */
    rattle_log2_t prev = INT32_MIN;
    for (uint64_t x = 1u << 20; x < (1u << 20) + 100000u; x++) {
        assert_int_equal(rattle_log2_uq(x, 20u, &l), RATTLE_OK);
        assert_true(l >= prev);
        prev = l;
    }
}

static void test_exp2(void **state)
{
    (void)state;
    uint64_t o = 3u;
    assert_int_equal(rattle_exp2_uq(0, 64u, &o), RATTLE_ERR_ABOVE_MAX);
    assert_true(o == 0u);
    /* integers are exact */
    for (int n = -63; n < 64; n++) {
        for (unsigned f = 0u; f < 64u; f++) {
            const int s = n + (int)f;
            const rattle_err_t e = rattle_exp2_uq(n * RATTLE_LOG2_ONE, f, &o);
            if (s >= 64) {
                assert_int_equal(e, RATTLE_ERR_OVERFLOW);
                assert_true(o == UINT64_MAX);
            } else if (s >= 0) {
                assert_int_equal(e, RATTLE_OK);
                assert_true(o == ((uint64_t)1u << s));
            } else if (s == -1) {
                assert_int_equal(e, RATTLE_OK); /* 0.5 LSB rounds up */
                assert_true(o == 1u);
            } else {
                assert_int_equal(e, RATTLE_OK); /* below 0.5 LSB */
                assert_true(o == 0u);
            }
        }
    }
    assert_int_equal(rattle_exp2_uq(INT32_MAX, 0u, &o), RATTLE_ERR_OVERFLOW);
    assert_true(o == UINT64_MAX);
    assert_int_equal(rattle_exp2_uq(INT32_MIN, 63u, &o), RATTLE_OK);
    assert_true(o == 0u);
    /* just below 2^64 fits: 2^(64 - 2^-24) = 2^64 (1 - 4.1e-8) */
    assert_int_equal(rattle_exp2_uq(64 * RATTLE_LOG2_ONE - 1, 0u, &o), RATTLE_OK);
    assert_true(o > UINT64_MAX - (UINT64_MAX >> 22));
}

static void test_exp_neg(void **state)
{
    (void)state;
    rattle_q30_t o = 5;
    assert_int_equal(rattle_exp_neg_q16(1, &o), RATTLE_ERR_DOMAIN);
    assert_int_equal(o, RATTLE_Q30_ONE);
    assert_int_equal(rattle_exp_neg_q16(RATTLE_Q16_MAX, &o), RATTLE_ERR_DOMAIN);
    assert_int_equal(rattle_exp_neg_q16(0, &o), RATTLE_OK);
    assert_int_equal(o, RATTLE_Q30_ONE);
    assert_int_equal(rattle_exp_neg_q16(RATTLE_Q16_MIN, &o), RATTLE_OK);
    assert_int_equal(o, 0);
    assert_int_equal(rattle_exp_neg_q16(-22 * RATTLE_Q16_ONE, &o), RATTLE_OK);
    assert_int_equal(o, 0);
    /* e^-1 = 0.36787944117 -> 395007542.3 in Q30 */
    assert_int_equal(rattle_exp_neg_q16(-RATTLE_Q16_ONE, &o), RATTLE_OK);
    assert_in_range(o, 395007542 - 4, 395007542 + 4);
    /* e^-(2^-16) = 1 - 2^-16 + 2^-33 -> 1073725440.1 in Q30 */
    assert_int_equal(rattle_exp_neg_q16(-1, &o), RATTLE_OK);
    assert_in_range(o, 1073725440 - 4, 1073725440 + 4);
    /* strictly decreasing until it reaches 0 */
    rattle_q30_t prev = RATTLE_Q30_ONE;
    for (int32_t x = -1; x > -23 * RATTLE_Q16_ONE; x -= 37) {
        assert_int_equal(rattle_exp_neg_q16(x, &o), RATTLE_OK);
        assert_true(o <= prev);
        assert_true(o >= 0);
        prev = o;
    }
}

static void test_sincos(void **state)
{
    (void)state;
    rattle_q31_t s = 1;
    rattle_q31_t c = 1;
    const rattle_angle_t q = 0x40000000u;
    rattle_sincos_q31(0u, &s, &c);
    assert_int_equal(s, 0);
    assert_int_equal(c, RATTLE_Q31_MAX);
    rattle_sincos_q31(q, &s, &c);
    assert_int_equal(s, RATTLE_Q31_MAX);
    assert_int_equal(c, 0);
    rattle_sincos_q31(2u * q, &s, &c);
    assert_int_equal(s, 0);
    assert_int_equal(c, -RATTLE_Q31_MAX);
    rattle_sincos_q31(3u * q, &s, &c);
    assert_int_equal(s, -RATTLE_Q31_MAX);
    assert_int_equal(c, 0);
    rattle_sincos_q31(12345u, NULL, NULL);    /* both outputs optional */
    rattle_sincos_q31(0x20000000u, &s, NULL); /* 45 deg: sqrt(0.5) = 1518500249.99 */
    assert_in_range(s, 1518500250 - 128, 1518500250 + 128);
    rattle_sincos_q31(0x20000000u, NULL, &c);
    assert_in_range(c, 1518500250 - 128, 1518500250 + 128);
    rattle_sincos_fast_q31(q, &s, &c);
    assert_int_equal(s, RATTLE_Q31_MAX);
    assert_int_equal(c, 0);
    rattle_sincos_fast_q31(7u, NULL, NULL);
    /* never outside [-MAX, MAX], sin^2 + cos^2 = 1 within the error bound */
    for (int i = 0; i < 100000; i++) {
        const rattle_angle_t p = (rattle_angle_t)rnd64();
        rattle_sincos_q31(p, &s, &c);
        assert_true(s >= -RATTLE_Q31_MAX && c >= -RATTLE_Q31_MAX);
        const int64_t n = ((int64_t)s * s + (int64_t)c * c) >> 31; /* ~ 2^31 */
        assert_in_range(n, ((int64_t)1 << 31) - 512, ((int64_t)1 << 31) + 512);
        rattle_sincos_fast_q31(p, &s, &c);
        assert_true(s >= -RATTLE_Q31_MAX && c >= -RATTLE_Q31_MAX);
    }
}

static void test_asin(void **state)
{
    (void)state;
    int32_t p = 5;
    assert_int_equal(rattle_asin_q30(RATTLE_Q30_ONE + 1, &p), RATTLE_ERR_DOMAIN);
    assert_int_equal(p, 0x40000000);
    assert_int_equal(rattle_asin_q30(INT32_MIN, &p), RATTLE_ERR_DOMAIN);
    assert_int_equal(p, -0x40000000);
    assert_int_equal(rattle_asin_q30(0, &p), RATTLE_OK);
    assert_int_equal(p, 0);
    assert_int_equal(rattle_asin_q30(RATTLE_Q30_ONE, &p), RATTLE_OK);
    assert_in_range(p, 0x40000000 - 1024, 0x40000000);
    assert_int_equal(rattle_asin_q30(-RATTLE_Q30_ONE, &p), RATTLE_OK);
    assert_in_range(p, -0x40000000, -0x40000000 + 1024);
    /* asin(1/2) = 1/12 turn = 357913941.33 */
    assert_int_equal(rattle_asin_q30(RATTLE_Q30_ONE / 2, &p), RATTLE_OK);
    assert_in_range(p, 357913941 - 1024, 357913941 + 1024);
    /* odd and monotonic */
    int32_t prev = INT32_MIN;
    for (int32_t x = -RATTLE_Q30_ONE; x <= RATTLE_Q30_ONE - 65521; x += 65521) {
        int32_t m = 0;
        assert_int_equal(rattle_asin_q30(x, &p), RATTLE_OK);
        assert_int_equal(rattle_asin_q30(-x, &m), RATTLE_OK);
        assert_int_equal(p, -m);
        assert_true(p >= prev);
        prev = p;
    }
}

/* A broken contract (a NULL output pointer) must stop the program at RATTLE_ASSERT, not return.
 * Each call runs in a child; its SIGILL / SIGTRAP handler exits with 42 through exit() so that a
 * coverage build still writes the child's counters. The parent checks that status. */
#define TRAPPED 42
static void on_trap(int sig)
{
    (void)sig;
    exit(TRAPPED); /* NOLINT: the child ends here; exit() flushes the coverage counters */
}

static void expect_trap(void (*call)(void), const char *what)
{
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        (void)signal(SIGILL, on_trap);
        (void)signal(SIGTRAP, on_trap);
        call();
        _exit(0); /* returned: the contract was not enforced */
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    if (!WIFEXITED(st) || (WEXITSTATUS(st) != TRAPPED)) {
        fail_msg("%s with a NULL output did not stop at RATTLE_ASSERT (status 0x%x)", what, st);
    }
}

static void null_div_q(void)
{
    (void)rattle_div_q(1, 3, 16u, NULL);
}
static void null_udiv_q64(void)
{
    (void)rattle_udiv_q64(1u, 1u, 0u, NULL);
}
static void null_log2(void)
{
    (void)rattle_log2_uq(1u, 0u, NULL);
}
static void null_exp2(void)
{
    (void)rattle_exp2_uq(0, 0u, NULL);
}
static void null_exp_neg(void)
{
    (void)rattle_exp_neg_q16(0, NULL);
}
static void null_asin(void)
{
    (void)rattle_asin_q30(0, NULL);
}

static void test_null_outputs_trap(void **state)
{
    (void)state;
    expect_trap(null_div_q, "rattle_div_q");
    expect_trap(null_udiv_q64, "rattle_udiv_q64");
    expect_trap(null_log2, "rattle_log2_uq");
    expect_trap(null_exp2, "rattle_exp2_uq");
    expect_trap(null_exp_neg, "rattle_exp_neg_q16");
    expect_trap(null_asin, "rattle_asin_q30");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sat32),        cmocka_unit_test(test_rshift_round),
        cmocka_unit_test(test_add_sub_sat),  cmocka_unit_test(test_q16_mul),
        cmocka_unit_test(test_q31_q30_mul),  cmocka_unit_test(test_div_q_errors),
        cmocka_unit_test(test_div_q_random), cmocka_unit_test(test_udiv_q64),
        cmocka_unit_test(test_isqrt),        cmocka_unit_test(test_sqrt_uq),
        cmocka_unit_test(test_log2),         cmocka_unit_test(test_exp2),
        cmocka_unit_test(test_exp_neg),      cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_asin),         cmocka_unit_test(test_null_outputs_trap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
