/* Edge input guards: saturations and clamps that no physical edge stream reaches (absurd states
 * set through the private header), so that each is known to hold; the HIGH / LOW checks of an
 * interval that passed the pitch comparison; and the gap fill's tables over every valid
 * configuration (docs/tooth-wheel.md, Method 5). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <stdio.h>

#include "edge_internal.h"

static rattle_edge_config_t cfg(unsigned gap)
{
    const rattle_edge_config_t c = {
        .clock_hz = 8000000u,
        .teeth = 60u,
        .gap = (uint8_t)gap,
        .cylinders = 6u,
        .strokes = 4u,
        .speed_min = 20 << 16,
        .speed_max = 400 << 16,
        .win_blocks = 1u,
        .settle_blocks = 3u,
        .learn_shift = 3u,
    };
    return c;
}

static void test_high_low_after_pitch(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* a confirmed pitch just above the fastest, then one below it: about one pitch, too fast */
    const uint32_t p = e.dt_min + (e.dt_min / 10u);
    const uint32_t ts[4] = {1000u, 1000u + p, 1000u + (2u * p), 1000u + (3u * p)};
    assert_int_equal(rattle_edge_push(&e, ts, 4u), RATTLE_OK);
    const uint32_t fast = ts[3] + e.dt_min - (e.dt_min / 10u);
    assert_int_equal(rattle_edge_push(&e, &fast, 1u), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.high, 1u);
    /* with a gap, an interval up to 3 slowest pitches passes the first check: a pitch just below
     * the slowest, then one above it */
    c = cfg(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    const uint32_t q = e.dt_max - (e.dt_max / 20u);
    const uint32_t us[4] = {5u, 5u + q, 5u + (2u * q), 5u + (3u * q)};
    assert_int_equal(rattle_edge_push(&e, us, 4u), RATTLE_OK);
    const uint32_t slow = us[3] + e.dt_max + (e.dt_max / 20u);
    assert_int_equal(rattle_edge_push(&e, &slow, 1u), RATTLE_OK);
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.low, 1u);
}

/* The push's fast path (edge_fast(): bounds kept from the last pitch) accepts exactly the
 * intervals the full checks accept as one pitch: ceil(5 p / 8) and floor(8 p / 5) pass, one
 * count beyond either is an extra / a lost edge; on a synced stream with a confirmed pitch p. */
static void test_fast_band(void **state)
{
    (void)state;
    static rattle_edge_t e;
    const rattle_edge_config_t c = cfg(0u);
    const uint32_t p = 20001u; /* 5 p / 8 = 12500.6, 8 p / 5 = 32001.6 */
    const uint32_t dts[4] = {12500u, 12501u, 32001u, 32002u};
    const uint32_t extra[4] = {1u, 0u, 0u, 0u};
    const uint32_t lost[4] = {0u, 0u, 0u, 1u};
    for (unsigned i = 0u; i < 4u; i++) {
        assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
        const uint32_t ts[5] = {7u, 7u + p, 7u + (2u * p), 7u + (3u * p), 7u + (3u * p) + dts[i]};
        assert_int_equal(rattle_edge_push(&e, ts, 4u), RATTLE_OK);
        assert_int_equal(e.synced, 1u);
        assert_int_equal(e.has_dt, 2u);
        assert_int_equal(e.fast_lo, 12501u);
        assert_int_equal(e.fast_hi, 32001u);
        assert_int_equal(rattle_edge_push(&e, &ts[4], 1u), RATTLE_OK);
        rattle_edge_counters_t k;
        assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
        assert_int_equal(k.extra, extra[i]);
        assert_int_equal(k.lost, lost[i]);
        const uint32_t accepted = (extra[i] + lost[i] == 0u) ? 1u : 0u;
        assert_int_equal(k.edges, 4u + accepted);
        assert_int_equal(e.pos, 2u * accepted); /* a fault restarts the block */
        if (accepted != 0u) {
            assert_int_equal(e.prev_dt, dts[i]);
            assert_int_equal(e.blk_t[e.pos], p + dts[i]);
        }
    }
}

/* A normal pitch where the gap is due in the second revolution of a block (the fast path's
 * second gap position) is GAP_MISSING, as in the first. */
static void test_fast_gap_second_rev(void **state)
{
    (void)state;
    static rattle_edge_t e;
    const rattle_edge_config_t c = cfg(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    const uint32_t p = 20000u;
    uint32_t t = 100u;
    unsigned pushed = 0u;
    /* an ideal 60-2 wheel from tooth 10: 58 edges a turn, the gap after tooth 57 */
    for (unsigned k = 10u; (pushed < 400u) && !((e.synced != 0u) && (e.pos == e.fast_gap2)); k++) {
        t += p;
        if ((k % 60u) < 58u) {
            assert_int_equal(rattle_edge_push(&e, &t, 1u), RATTLE_OK);
            pushed++;
        }
    }
    assert_int_equal(e.synced, 1u);
    assert_int_equal(e.pos, 117u);
    const uint32_t normal = e.prev_ts + p;
    assert_int_equal(rattle_edge_push(&e, &normal, 1u), RATTLE_OK);
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(&e, &k), RATTLE_OK);
    assert_int_equal(k.gap_missing, 1u);
    assert_int_equal(k.lost + k.extra, 0u);
    assert_int_equal(e.state, (uint8_t)RATTLE_EST_GAP);
}

static void test_saturations(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* counters and periods saturate in the mapping */
    e.counters.lost = UINT32_MAX;
    e.counters.stopped = UINT32_MAX;
    e.counters.duplicate = UINT32_MAX;
    e.counters.extra = UINT32_MAX;
    e.hist_n = UINT32_MAX;
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.counters.missing, UINT32_MAX);
    assert_int_equal(o.counters.gap_events, UINT32_MAX);
    assert_int_equal(o.counters.step, UINT32_MAX);
    assert_int_equal(o.periods, UINT32_MAX);
    /* tooth speed saturates for a pitch of one count */
    e.has_dt = 2u;
    e.prev_dt = 1u;
    assert_int_equal(rattle_edge_tooth_speed(&e), INT32_MAX);
}

static void test_block_guards(void **state)
{
    (void)state;
    static rattle_edge_t e;
    rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    /* a history at the counters' limits, a window of one block whose length gives a mean above
     * INT32_MAX, and a phasor far beyond any speed: clamps and saturations, no overflow */
    e.hist_n = UINT32_MAX - 1u;
    e.fin_n = UINT32_MAX - 1u;
    for (uint32_t i = 0u; i <= RATTLE_EDGE_HIST; i++) {
        e.zm[i] = INT32_MAX;
        e.za[i] = INT32_MAX;
        e.zb[i] = INT32_MIN;
        e.zt[i] = 1u;
    }
    for (uint32_t p = 0u; p < e.block_len; p++) {
        e.blk_t[p] = p;
    }
    e.win_t = 0u;
    rattle_edge_block_end(&e, 0u); /* no duration: ignored */
    assert_int_equal(e.counters.blocks, 0u);
    rattle_edge_block_end(&e, 1u);
    assert_int_equal(e.hist_n, UINT32_MAX);
    assert_int_equal(e.fin_n, UINT32_MAX);
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_OK);
    assert_int_equal(e.counters.outputs, 1u);
    /* the gap fill (a gap configured, a block closing) with absurd phasors keeps every missing
     * position strictly between the edges around it, both ways */
    c = cfg(2u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_true(e.fill_k > 0u);
    for (int32_t sign = -1; sign <= 1; sign += 2) {
        const uint32_t n = e.block_len;
        for (uint32_t p = 0u; p < n; p++) {
            e.blk_t[p] = 1000u * p;
        }
        e.zm[0] = 1 << 16;
        for (uint32_t i = 0u; i < e.fill_k; i++) {
            e.harm[i].a = (sign > 0) ? INT32_MAX : INT32_MIN;
            e.harm[i].bn = (sign > 0) ? INT32_MAX : INT32_MIN; /* b = -bn */
        }
        e.zt[0] = 1000u * n;
        e.hist_n = 2u;
        rattle_edge_block_end(&e, 1000u * n);
        for (uint32_t p = 1u; p < n; p++) {
            assert_true(e.blk_t[p] > e.blk_t[p - 1u]);
        }
        assert_true(e.blk_t[n - 1u] < 1000u * n);
    }
    /* the kernel's cosine in every quadrant */
    assert_int_equal(rattle_edge_cos_q30(0u, 8u), 1073741824);
    assert_true(rattle_edge_cos_q30(2u, 8u) < 8 && rattle_edge_cos_q30(2u, 8u) > -8);
    assert_true(rattle_edge_cos_q30(4u, 8u) < -1073741816);
    assert_true(rattle_edge_cos_q30(7u, 8u) > 759250000 && rattle_edge_cos_q30(7u, 8u) < 759250200);
}

/* The learning's division (rattle_edge_div_trunc) equals C's truncating division in each of its
 * three ways: both in 32 bits, a small divisor with a numerator below 2^47 (two 32-bit
 * divisions), and the 64-bit division otherwise; both signs, exact multiples and the edges. */
static void test_div_trunc(void **state)
{
    (void)state;
    const int64_t nums[] = {0,
                            1,
                            -1,
                            32767,
                            -32768,
                            2147483647,
                            -2147483647,
                            2147483648LL,
                            -2147483648LL,
                            80000LL * 65536,
                            123456789012LL,
                            -123456789012LL,
                            (1LL << 47) - 1,
                            -((1LL << 47) - 1),
                            1LL << 47,
                            -(1LL << 47),
                            4611686018427387903LL,
                            -4611686018427387903LL};
    const int64_t dens[] = {1,      3,          7200,         79999,       131071,
                            131072, 2147483647, 2147483648LL, 6000000000LL};
    unsigned checked = 0u;
    for (size_t i = 0u; i < sizeof nums / sizeof nums[0]; i++) {
        for (size_t j = 0u; j < sizeof dens / sizeof dens[0]; j++) {
            assert_true(rattle_edge_div_trunc(nums[i], dens[j]) == nums[i] / dens[j]);
            checked++;
        }
    }
    /* a pseudo-random sweep over the small-divisor range */
    uint64_t x = 0x9E3779B97F4A7C15ULL;
    for (unsigned k = 0u; k < 20000u; k++) {
        x ^= x << 13u;
        x ^= x >> 7u;
        x ^= x << 17u;
        const int64_t num = (int64_t)(x >> 17u) - (1LL << 46);
        const int64_t den = (int64_t)(1u + (uint32_t)(x % 131071u));
        assert_true(rattle_edge_div_trunc(num, den) == num / den);
        checked++;
    }
    assert_true(checked > 20000u);
}

/* A correction that takes a position's time below the block's start (an absurd state): the
 * learning and the harmonics pass clamp the corrected time (Q15 counts) at 0, and the learning
 * pulls that correction back. */
static void test_learn_clamp(void **state)
{
    (void)state;
    static rattle_edge_t e;
    const rattle_edge_config_t c = cfg(0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_int_equal(rattle_edge_learn(&e, 1u), RATTLE_OK);
    assert_true(e.harm_on != 0u);
    const uint32_t n = e.block_len;
    for (uint32_t p = 0u; p < n; p++) {
        e.blk_t[p] = 1000u * p;
    }
    e.blk_t[1] = 990u;
    e.corr[1] = 32767; /* 999.97 counts: tooth 1's first time, 990, below 0 */
    e.pitch_ct = 1000u;
    const int32_t m = (int32_t)(e.k_mean / (1000u * n));
    e.zm[0] = m;
    e.zm[1] = m;
    e.hist_n = 3u;
    e.harm_wait = 0u; /* this block is measured */
    rattle_edge_block_end(&e, 1000u * n);
    assert_int_equal(e.counters.learned, 1u);
    assert_true(e.corr[1] < 32767);
    assert_int_equal(e.harm_pend, 1u);
}

/* The learning's parabola stepped without a division (rattle_edge_parab_init() / _step(),
 * edge_learn_block()) equals floor(num(x) 2^15 / (2 N^2)) of the parabola's numerator num(x) =
 * 2 t_n x (2N - x) + t_end x (x - N), taken directly in 128 bits, at every tooth k of both
 * revolutions (x = k, k + N): the extremes of its documented range (N 8 and 200, t_n, t_end 0 and
 * 2^31 - 1: num reaches 2^48 and, where the second revolution is more than 3 times the first,
 * turns negative) and 1000 pseudo-random wheels and blocks, uniform t_n, t_end below 2^31 and
 * around a steady speed (t_end ~ 2 t_n). */
static int64_t parab_ref(int64_t t_n, int64_t t_end, int64_t n, int64_t x)
{
    const __int128 num = ((__int128)2 * t_n * x * ((2 * n) - x)) + ((__int128)t_end * x * (x - n));
    const __int128 v = num * 32768;
    const __int128 d = (__int128)(2 * n * n);
    __int128 q = v / d;
    if ((v % d) < 0) {
        q -= 1; /* floor */
    }
    return (int64_t)q;
}

static unsigned parab_check(int64_t t_n, int64_t t_end, uint32_t teeth, unsigned *negative)
{
    rattle_edge_parab_t pb;
    rattle_edge_parab_init(&pb, t_n, t_end, teeth);
    unsigned checked = 0u;
    for (uint32_t k = 1u; k < teeth; k++) {
        int64_t p1;
        int64_t p2;
        rattle_edge_parab_step(&pb, &p1, &p2);
        assert_true(p1 == parab_ref(t_n, t_end, teeth, k));
        assert_true(p2 == parab_ref(t_n, t_end, teeth, (int64_t)k + teeth));
        *negative += (p1 < 0) ? 1u : 0u;
        checked += 2u;
    }
    return checked;
}

static void test_learn_parabola(void **state)
{
    (void)state;
    const int64_t big = 2147483647LL;
    const int64_t ts[][2] = {{0, 0},   {big, big},     {0, big},       {big, 0},
                             {1, big}, {big / 2, big}, {big / 7, big}, {12345, 24691}};
    const uint32_t teeth[] = {8u, 9u, 60u, 199u, 200u};
    unsigned checked = 0u, negative = 0u;
    for (size_t i = 0u; i < sizeof ts / sizeof ts[0]; i++) {
        for (size_t j = 0u; j < sizeof teeth / sizeof teeth[0]; j++) {
            checked += parab_check(ts[i][0], ts[i][1], teeth[j], &negative);
        }
    }
    uint64_t x = 0xD1B54A32D192ED03ULL;
    for (unsigned k = 0u; k < 1000u; k++) {
        x ^= x << 13u;
        x ^= x >> 7u;
        x ^= x << 17u;
        const uint32_t n = 8u + (uint32_t)(x % 193u);
        int64_t t_n = (int64_t)((x >> 8u) & 0x7FFFFFFFu);
        int64_t t_end = (int64_t)((x >> 33u) & 0x7FFFFFFFu);
        if ((k & 1u) != 0u) {
            /* a steady block: t_end = 2 t_n within +-1 % */
            t_n = t_n / 2;
            t_end = (2 * t_n) + ((t_end % 1001) - 500) * (t_n / 50000 + 1);
        }
        checked += parab_check(t_n, t_end, n, &negative);
    }
    printf("learning parabola: %u values equal to the 128-bit floor division, %u of them "
           "negative\n",
           checked, negative);
    assert_true(negative > 0u && checked > 200000u);
}

/* The gap fill's tables (kern, fill_m) of every valid wheel with a gap (teeth 8 .. 200, 1 or 2
 * missing, every excitation order): the largest entry of (I - K_gg)^-1 (the Gauss-Jordan's
 * products stay in range below 8), and the noise gain of the firing-order sum of the filled
 * block against the same block without a gap, sqrt(sum |w_p|^2 / n) with the effective weights
 * w_p = e^{-i P x_p} + sum_g L_gp e^{-i P x_g} of the present positions, L = (I - K_gg)^-1 K_gp
 * (from the fixed-point tables). */
static void test_fill_tables(void **state)
{
    (void)state;
    static rattle_edge_t e;
    const double two_pi = 6.283185307179586;
    unsigned configs = 0u;
    double m_max = 0.0, gain_max = 0.0, gain_coarse = 0.0;
    for (unsigned teeth = 8u; teeth <= 200u; teeth++) {
        for (unsigned gap = 1u; gap <= 2u; gap++) {
            for (unsigned strokes = 2u; strokes <= 4u; strokes += 2u) {
                for (unsigned cyl = 1u; cyl <= 16u; cyl++) {
                    rattle_edge_config_t c = cfg(gap);
                    c.teeth = (uint8_t)teeth;
                    c.cylinders = (uint8_t)cyl;
                    c.strokes = (uint8_t)strokes;
                    c.speed_max = 20 << 16;
                    c.speed_min = 1 << 16;
                    if (rattle_edge_init(&e, &c, NULL) != RATTLE_OK) {
                        continue;
                    }
                    configs++;
                    const unsigned n = e.block_len, ng = 2u * gap;
                    unsigned gp[4];
                    for (unsigned i = 0u; i < ng; i++) {
                        gp[i] = (i < gap) ? teeth - gap + i : n - gap + (i - gap);
                        for (unsigned j = 0u; j < ng; j++) {
                            m_max = fmax(m_max, fabs(e.fill_m[i][j] / 16777216.0));
                        }
                    }
                    double sum = 0.0;
                    for (unsigned p = 0u; p < n; p++) {
                        if ((p % teeth) + gap >= teeth) {
                            continue;
                        }
                        double wr = cos(two_pi * e.periods * p / n);
                        double wi = -sin(two_pi * e.periods * p / n);
                        for (unsigned g = 0u; g < ng; g++) {
                            double l = 0.0;
                            for (unsigned i = 0u; i < ng; i++) {
                                const unsigned m = (gp[i] + n - p) % n;
                                l += e.fill_m[g][i] / 16777216.0 * e.kern[(m > teeth) ? n - m : m] /
                                     1073741824.0;
                            }
                            wr += l * cos(two_pi * e.periods * gp[g] / n);
                            wi -= l * sin(two_pi * e.periods * gp[g] / n);
                        }
                        sum += wr * wr + wi * wi;
                    }
                    const double gain = sqrt(sum / n);
                    gain_max = fmax(gain_max, gain);
                    if (teeth == 20u || teeth == 36u) {
                        gain_coarse = fmax(gain_coarse, gain);
                    }
                }
            }
        }
    }
    printf("gap fill over %u valid configurations with a gap: largest (I - K_gg)^-1 entry %.3f; "
           "noise gain of the firing-order sum against no gap: max %.3f (20 and 36 teeth: %.3f)\n",
           configs, m_max, gain_max, gain_coarse);
    assert_true(configs > 5000u);
    assert_true(m_max < 8.0);
    assert_true(gain_max < 2.0);
}

/* xorshift64 step */
static uint64_t guard_rand(uint64_t *x)
{
    *x ^= *x << 13u;
    *x ^= *x >> 7u;
    *x ^= *x << 17u;
    return *x;
}

/* The gap model's angle (rattle_edge_fill_dev_of: a 32 x 32-bit product where g / 2^16 fits in
 * 32 bits, the clamp of the 64-bit product otherwise) equals the 64-bit form over the whole range
 * of its operands: g up to 2^53, 2^40 / m from 512 (m = INT32_MAX) to 2^24 (m = 1 rad/s), blocks
 * up to 2^30 counts, and g just inside and outside 32 bits after the shift. */
static void test_fill_dev_of(void **state)
{
    (void)state;
    rattle_edge_fill_ctx_t f = {0};
    f.on = false;
    assert_true(rattle_edge_fill_dev_of(&f, 123456789) == 0);
    f.on = true;
    uint64_t x = 0x9E3779B97F4A7C15ULL;
    const int64_t edges[] = {0,
                             1,
                             -1,
                             65535,
                             -65536,
                             (1LL << 47) - 1,
                             -(1LL << 47),
                             (1LL << 47),
                             -(1LL << 47) - 1,
                             (1LL << 47) + 65536,
                             1LL << 53,
                             -(1LL << 53)};
    unsigned clamped = 0u;
    for (unsigned k = 0u; k < 200000u; k++) {
        const int64_t g = (k < 12000u) ? edges[k % 12u]
                                       : (int64_t)(guard_rand(&x) >> (10u + (k % 30u))) -
                                             (int64_t)((1ULL << 53u) >> (k % 30u));
        const uint32_t inv_sel = (uint32_t)(guard_rand(&x) % 4u);
        f.inv_m = (inv_sel == 0u)   ? 512
                  : (inv_sel == 1u) ? 16777216
                                    : (int64_t)(512u + (guard_rand(&x) % 16776705u));
        f.t_blk = (int64_t)(512u + (guard_rand(&x) % 1073741312u));
        const int64_t r23 = rattle_edge_fill_clamp(
            rattle_asr64(rattle_asr64(g, 16u) * f.inv_m, 16u), RATTLE_EDGE_FILL_R23_MAX);
        clamped +=
            ((r23 == RATTLE_EDGE_FILL_R23_MAX) || (r23 == -RATTLE_EDGE_FILL_R23_MAX)) ? 1u : 0u;
        const int64_t num = rattle_asr64(r23 * f.t_blk, 7u);
        const int64_t want = rattle_asr64((num * 10430) + 2147483648LL, 32u);
        assert_true(rattle_edge_fill_dev_of(&f, g) == want);
    }
    assert_true(clamped > 1000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_high_low_after_pitch),
        cmocka_unit_test(test_fast_band),
        cmocka_unit_test(test_fast_gap_second_rev),
        cmocka_unit_test(test_saturations),
        cmocka_unit_test(test_block_guards),
        cmocka_unit_test(test_fill_tables),
        cmocka_unit_test(test_div_trunc),
        cmocka_unit_test(test_learn_parabola),
        cmocka_unit_test(test_learn_clamp),
        cmocka_unit_test(test_fill_dev_of),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
