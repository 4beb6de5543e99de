/* The first-half-period RMS factors g(zeta): the paper's approximation and the exact closed form,
 * computed once at initialisation in UQ4.60 (uint64, [0, 16), LSB 8.7e-19). */
#include "rattle/advanced/gear.h"

#include <stddef.h>

#include "gear_internal.h"
#include "wide.h"

#define Q60       60u
#define ONE60     ((uint64_t)1 << Q60)
#define PI60      ((uint64_t)3622009729038561421u)
#define TWO_PI60  ((uint64_t)7244019458077122842u)
#define FOUR_PI60 ((uint64_t)14488038916154245685u)

static uint64_t mul60(uint64_t a, uint64_t b)
{
    return rattle_mulshr_u64(a, b, Q60);
}

static uint64_t div60(uint64_t a, uint64_t b)
{
    rattle_u128_t n;
    n.hi = 0u;
    n.lo = a;
    return rattle_u128_div_round(rattle_u128_shl(n, Q60), b);
}

uint64_t rattle_gear_sqrt60(uint64_t x)
{
    rattle_u128_t n;
    n.hi = 0u;
    n.lo = x;
    return rattle_u128_isqrt(rattle_u128_shl(n, Q60));
}

/* 1 - e^(-x) for 0 <= x <= 2 (UQ4.60) by its alternating Taylor series (30 terms: the
 * truncation is below 2^-60 for x <= 2). */
static uint64_t expm1neg60(uint64_t x)
{
    uint64_t term = x;
    int64_t sum = 0;
    for (unsigned n = 1u; n <= 30u; n++) {
        sum += ((n & 1u) != 0u) ? (int64_t)term : -(int64_t)term;
        term = mul60(term, x) / ((uint64_t)n + 1u);
    }
    return (sum < 0) ? 0u : (uint64_t)sum;
}

uint64_t rattle_gear_zeta60(uint32_t zeta_u)
{
    return rattle_muldiv_u64(zeta_u, ONE60, 1000000u);
}

uint64_t rattle_gear_g_approx60(uint64_t z)
{
    uint64_t z2 = mul60(z, z);
    uint64_t e = expm1neg60(mul60(TWO_PI60, z));
    uint64_t num = mul60(e, ONE60 + (4u * mul60(z2, z2)));
    uint64_t den = mul60(FOUR_PI60, z);
    return rattle_gear_sqrt60(div60(num, den));
}

uint64_t rattle_gear_g_exact60(uint64_t z)
{
    uint64_t z2 = mul60(z, z);
    uint64_t s1 = rattle_gear_sqrt60(ONE60 - z2);
    uint64_t p = 2u * div60(z, s1);
    uint64_t a = div60(ONE60 - (2u * z2), s1);
    uint64_t e = expm1neg60(mul60(p, PI60));
    uint64_t p2 = mul60(p, p);
    uint64_t q = p2 + (4u * ONE60);
    uint64_t t = div60(e, mul60(p, q));
    uint64_t iss = 2u * t;
    uint64_t icc = mul60(t, p2 + (2u * ONE60));
    uint64_t isc = div60(e, q);
    uint64_t sum = mul60(mul60(a, a), iss) + mul60(4u * z2, icc) + mul60(mul60(4u * a, z), isc);
    return rattle_gear_sqrt60(div60(sum, PI60));
}

static rattle_err_t zeta_range(uint32_t zeta_u)
{
    if (zeta_u < RATTLE_GEAR_ZETA_MIN) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (zeta_u > RATTLE_GEAR_ZETA_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    return RATTLE_OK;
}

rattle_err_t rattle_gear_g_approx(uint32_t zeta_u, uint32_t *g)
{
    if (g == NULL) {
        return RATTLE_ERR_NULL;
    }
    *g = 0u;
    rattle_err_t err = zeta_range(zeta_u);
    if (err != RATTLE_OK) {
        return err;
    }
    *g = (uint32_t)((rattle_gear_g_approx60(rattle_gear_zeta60(zeta_u)) + ((uint64_t)1 << 29)) >>
                    30);
    return RATTLE_OK;
}

rattle_err_t rattle_gear_g_exact(uint32_t zeta_u, uint32_t *g)
{
    if (g == NULL) {
        return RATTLE_ERR_NULL;
    }
    *g = 0u;
    rattle_err_t err = zeta_range(zeta_u);
    if (err != RATTLE_OK) {
        return err;
    }
    *g =
        (uint32_t)((rattle_gear_g_exact60(rattle_gear_zeta60(zeta_u)) + ((uint64_t)1 << 29)) >> 30);
    return RATTLE_OK;
}
