/* The portable 128-bit path (32-bit limbs, used where the compiler has no unsigned __int128, e.g.
 * Cortex-M4) against the host's __int128 path: the physics sources are compiled a second time in
 * this file with __SIZEOF_INT128__ undefined and their external names prefixed `portable_`, and
 * must give bit-identical results: kinematic solver over 20 000 random cases, coefficient init
 * over 2 000 random pairs. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

/* second compilation of the sources, portable path: every external name renamed before the
 * headers declare it */
#undef __SIZEOF_INT128__
#define rattle_u128_mul        portable_u128_mul
#define rattle_u128_shl        portable_u128_shl
#define rattle_u128_shr_sat    portable_u128_shr_sat
#define rattle_u128_div_round  portable_u128_div_round
#define rattle_u128_isqrt      portable_u128_isqrt
#define rattle_mulshr_u64      portable_mulshr_u64
#define rattle_mulshr_s64      portable_mulshr_s64
#define rattle_divshl_s64      portable_divshl_s64
#define rattle_muldiv_u64      portable_muldiv_u64
#define rattle_impact_solve_nd portable_impact_solve_nd
#define rattle_gear_coef_init  portable_gear_coef_init
#define rattle_gear_zeta60     portable_gear_zeta60
#define rattle_gear_g_approx60 portable_gear_g_approx60
#define rattle_gear_g_exact60  portable_gear_g_exact60
#define rattle_gear_sqrt60     portable_gear_sqrt60
#define rattle_gear_g_approx   portable_gear_g_approx
#define rattle_gear_g_exact    portable_gear_g_exact
#include "rattle/advanced/gear.h"
#include "rattle/advanced/impact.h"
#include "../../lib/src/gear_coef.c"
#undef ONE60
#include "../../lib/src/gear_rms.c"
#include "../../lib/src/impact_kinematic.c"
#include "../../lib/src/wide.c"
#undef rattle_impact_solve_nd
#undef rattle_gear_coef_init
#undef rattle_u128_mul
#undef rattle_u128_shl
#undef rattle_u128_shr_sat
#undef rattle_u128_div_round
#undef rattle_u128_isqrt
#undef rattle_mulshr_u64
#undef rattle_divshl_s64
#undef rattle_muldiv_u64

/* the library's own (host) 128-bit helpers (lib/src/wide.h, compiled with __int128) */
rattle_u128_t rattle_u128_mul(uint64_t a, uint64_t b);
rattle_u128_t rattle_u128_shl(rattle_u128_t x, unsigned s);
uint64_t rattle_u128_shr_sat(rattle_u128_t x, unsigned s);
uint64_t rattle_u128_div_round(rattle_u128_t n, uint64_t d);
uint64_t rattle_u128_isqrt(rattle_u128_t x);
uint64_t rattle_mulshr_u64(uint64_t a, uint64_t b, unsigned sh);
int64_t rattle_divshl_s64(int64_t a, int64_t b, unsigned sh);
uint64_t rattle_muldiv_u64(uint64_t a, uint64_t b, uint64_t d);

/* the library's own (host, __int128) entry points */
rattle_err_t rattle_impact_solve_nd(uint64_t eps_q62, uint64_t beta_q40, rattle_impact_nd_t *out);
rattle_err_t rattle_gear_coef_init(const rattle_gear_params_t *params, rattle_gear_coef_t *coef,
                                   rattle_diag_t *diag);

static double urand(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static void test_solver_bit_identical(void **state)
{
    (void)state;
    unsigned long long s = 99ULL;
    for (int i = 0; i < 20000; i++) {
        double eps = pow(10.0, -6.0 * urand(&s));
        if (urand(&s) < 0.3) {
            eps = 1.0 - pow(10.0, -6.0 * urand(&s));
        }
        double beta = pow(10.0, -5.0 + 11.0 * urand(&s));
        uint64_t e62 = (uint64_t)llround(ldexp(eps, 62));
        uint64_t b40 = (uint64_t)llround(fmin(ldexp(beta, 40), 9.2e18));
        rattle_impact_nd_t a;
        rattle_impact_nd_t b;
        rattle_err_t ea = rattle_impact_solve_nd(e62, b40, &a);
        rattle_err_t eb = portable_impact_solve_nd(e62, b40, &b);
        assert_int_equal(ea, eb);
        assert_int_equal(a.klass, b.klass);
        assert_int_equal(a.regime, b.regime);
        assert_int_equal(a.iterations, b.iterations);
        assert_int_equal(a.cycle, b.cycle);
        assert_int_equal(a.log2_u, b.log2_u);
    }
}

static void test_coef_bit_identical(void **state)
{
    (void)state;
    unsigned long long s = 7ULL;
    for (int i = 0; i < 2000; i++) {
        rattle_gear_params_t p;
        memset(&p, 0, sizeof(p));
        p.inertia_w = (uint32_t)lround(1e-4 * pow(100.0, urand(&s)) * 1e9);
        p.stiffness = (uint32_t)lround(5e7 * pow(20.0, urand(&s)));
        p.zeta = (uint32_t)lround(0.01 * pow(20.0, urand(&s)) * 1e6);
        p.half_backlash = (uint32_t)lround(5e-6 * pow(60.0, urand(&s)) * 1e9);
        p.rb_pinion = (uint32_t)lround(0.01 * pow(15.0, urand(&s)) * 1e6);
        p.rb_wheel = (uint32_t)lround(0.01 * pow(15.0, urand(&s)) * 1e6);
        p.pinion_ratio = 65536u;
        p.rms_ref = 1000000u;
        p.rms_model = (uint8_t)(i & 1);
        p.drag.t_const = 50000u;
        rattle_gear_coef_t a;
        rattle_gear_coef_t b;
        rattle_diag_t d;
        memset(&a, 0, sizeof(a));
        memset(&b, 0, sizeof(b));
        assert_int_equal(rattle_gear_coef_init(&p, &a, &d), RATTLE_OK);
        assert_int_equal(portable_gear_coef_init(&p, &b, &d), RATTLE_OK);
        assert_true(a.omega_n == b.omega_n && a.omega_d == b.omega_d && a.c_g == b.c_g);
        assert_true(a.g_approx == b.g_approx && a.g_exact == b.g_exact && a.c19 == b.c19);
        assert_true(a.aw_per_torque == b.aw_per_torque && a.crit_per_torque == b.crit_per_torque);
        assert_true(a.backlash_q64 == b.backlash_q64 && a.rb_pinion_m == b.rb_pinion_m);
        assert_true(a.log2_omega_n_g == b.log2_omega_n_g && a.log2_4b == b.log2_4b);
        assert_true(a.log2_omega_n == b.log2_omega_n);
    }
}

static rattle_u128_t w(uint64_t hi, uint64_t lo)
{
    rattle_u128_t r;
    r.hi = hi;
    r.lo = lo;
    return r;
}

/* edge cases of every 128-bit helper, both paths, against the expected values */
static void test_wide_edges(void **state)
{
    (void)state;
    const uint64_t M = UINT64_MAX;
    rattle_u128_t x = w(0x0123456789ABCDEFu, 0xFEDCBA9876543210u);
    for (int path = 0; path < 2; path++) {
        rattle_u128_t (*shl)(rattle_u128_t, unsigned) = path ? portable_u128_shl : rattle_u128_shl;
        uint64_t (*shr)(rattle_u128_t, unsigned) =
            path ? portable_u128_shr_sat : rattle_u128_shr_sat;
        uint64_t (*dv)(rattle_u128_t, uint64_t) =
            path ? portable_u128_div_round : rattle_u128_div_round;
        uint64_t (*sq)(rattle_u128_t) = path ? portable_u128_isqrt : rattle_u128_isqrt;
        uint64_t (*mu)(uint64_t, uint64_t, unsigned) =
            path ? portable_mulshr_u64 : rattle_mulshr_u64;
        int64_t (*ds)(int64_t, int64_t, unsigned) = path ? portable_divshl_s64 : rattle_divshl_s64;
        rattle_u128_t (*mul)(uint64_t, uint64_t) = path ? portable_u128_mul : rattle_u128_mul;
        rattle_u128_t y = shl(x, 0u);
        assert_true(y.hi == x.hi && y.lo == x.lo);
        y = shl(x, 128u);
        assert_true(y.hi == 0u && y.lo == 0u);
        y = shl(x, 70u);
        assert_true(y.hi == (x.lo << 6) && y.lo == 0u);
        assert_true(shr(w(1u, 5u), 0u) == M);
        assert_true(shr(w(0u, 5u), 0u) == 5u);
        assert_true(shr(x, 128u) == 0u);
        assert_true(shr(w(1u << 10, 0u), 74u) == 1u); /* 2^74 >> 74 */
        assert_true(shr(w(M, M), 1u) == M);           /* carry out of 128 bits */
        assert_true(shr(w(4u, 0u), 1u) == M);         /* does not fit 64 bits */
        assert_true(shr(w(0u, 3u), 1u) == 2u);        /* 1.5 rounds up */
        assert_true(dv(x, 0u) == M);
        assert_true(dv(w(7u, 0u), 7u) == M);   /* quotient >= 2^64 */
        assert_true(dv(w(0u, 10u), 4u) == 3u); /* 2.5 rounds up */
        assert_true(dv(w(1u, 0u), 3u) == 6148914691236517205u);
        assert_true(sq(w(0u, 0u)) == 0u);
        assert_true(sq(w((uint64_t)1 << 62, 0u)) == ((uint64_t)1 << 63));
        assert_true(sq(w(M, M)) == M);
        assert_true(sq(w(0u, 99u)) == 9u);
        assert_true(mu(M, M, 0u) == M);
        assert_true(mu(3u, 5u, 0u) == 15u);
        assert_true(mu(M, M, 128u) == 0u);
        assert_true(mu(M, M, 64u) == M - 1u);
        assert_true(ds(5, 0, 3u) == INT64_MAX);
        assert_true(ds(-5, 0, 3u) == -INT64_MAX);
        assert_true(ds(INT64_MAX, 1, 40u) == INT64_MAX); /* saturates */
        assert_true(ds(-3, 2, 0u) == -2);                /* -1.5 rounds away from zero */
        assert_true(ds((int64_t)1 << 40, 3, 22u) ==
                    1537228672809129301); /* 2^62 / 3, 128-bit path */
        rattle_u128_t p = mul(M, M);
        assert_true(p.hi == M - 1u && p.lo == 1u);
    }
    assert_true(portable_muldiv_u64(6u, 7u, 4u) == rattle_muldiv_u64(6u, 7u, 4u));
    assert_true(portable_mulshr_s64(INT64_MAX, INT64_MAX, 1u) == INT64_MAX);
    assert_true(portable_mulshr_s64(-INT64_MAX, INT64_MAX, 1u) == -INT64_MAX);
    assert_true(portable_mulshr_s64(-3, 1, 1u) == -2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solver_bit_identical),
        cmocka_unit_test(test_coef_bit_identical),
        cmocka_unit_test(test_wide_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
