/* Unit checks run ON the target, against independent references: published CRC check values
 * (AUTOSAR / SAE J1850 vectors of docs/platform facts), exact integer properties of the
 * fixed-point math, codec round trips and rejections, and the E2E receiver state machine. */
#include <stdint.h>

#include "rattle/codec.h"
#include "rattle/advanced/e2e.h"
#include "rattle/advanced/fix.h"
#include "target_test.h"

#include "../../lib/src/estimator_internal.h"

int main(void);

static uint64_t rng = 0x9E3779B97F4A7C15ull;

static uint64_t rnd(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 0x2545F4914F6CDD1Dull;
}

static void test_crc8_published_vectors(void)
{
    static const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    static const uint8_t v0[] = {0x00, 0x00, 0x00, 0x00};
    static const uint8_t v1[] = {0xF2, 0x01, 0x83};
    static const uint8_t v2[] = {0x0F, 0xAA, 0x00, 0x55};
    static const uint8_t v3[] = {0xFF, 0xFF, 0xFF, 0xFF};
    TT_EQ(rattle_crc8_j1850(check, sizeof check), 0x4B);
    TT_EQ(rattle_crc8_j1850(v0, sizeof v0), 0x59);
    TT_EQ(rattle_crc8_j1850(v1, sizeof v1), 0x37);
    TT_EQ(rattle_crc8_j1850(v2, sizeof v2), 0x79);
    TT_EQ(rattle_crc8_j1850(v3, sizeof v3), 0x74);
    TT_EQ(rattle_crc8h2f(check, sizeof check), 0xDF);
    TT_EQ(rattle_crc8h2f(v0, sizeof v0), 0x12);
    TT_EQ(rattle_crc8h2f(v1, sizeof v1), 0xC2);
    TT_EQ(rattle_crc8h2f(v2, sizeof v2), 0xC6);
    TT_EQ(rattle_crc8h2f(v3, sizeof v3), 0x6C);
}

static void test_isqrt64_exact(void)
{
    uint32_t bad = 0;
    for (int i = 0; i < 3000; i++) {
        const uint64_t x = rnd() >> (rnd() % 64u);
        const uint64_t r = rattle_isqrt64(x);
        /* r = floor(sqrt(x)) <=> r^2 <= x < (r+1)^2, with (r+1)^2 computed without overflow */
        const int ok = r * r <= x && (r == 0xFFFFFFFFu || (r + 1u) * (r + 1u) > x);
        bad += ok ? 0u : 1u;
    }
    TT_EQ(bad, 0);
    TT_EQ_U(rattle_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
    TT_EQ_U(rattle_isqrt64(0), 0);
}

/* The estimator's 64-bit by 32-bit division on 32-bit divisions against libgcc's 64-bit
 * division: divisors below 2^16, 8-bit digits from 2^16 to 2^24 - 1 (and their edges),
 * normalized ones from 2^24 to 2^32 - 1 (every shift), and the edges where a digit estimate
 * needs its corrections; also its inline forms
 * (rattle_est_udiv16(), rattle_est_sdiv32()). */
static void test_est_udiv_exact(void)
{
    static const uint64_t edge_d[] = {1u,          2u,          0xFFFFu,     0x10000u,
                                      0x10001u,    0x7FFFFFFFu, 0x80000000u, 0x80000001u,
                                      0xFFFFFFFFu, 0x1FFFFu,    0xFFFF0001u, 0x100000000u,
                                      0xFFFFFFu,   0x1000000u,  0x10000FFu,  0xFFFF01u};
    uint32_t bad = 0;
    for (int i = 0; i < 6000; i++) {
        const uint64_t num = rnd() >> (rnd() % 64u);
        uint64_t d = (rnd() >> 32) >> (rnd() % 32u);
        if (i < (int)(sizeof edge_d / sizeof edge_d[0])) {
            d = edge_d[i];
        }
        d = (d == 0u) ? 1u : d;
        bad += (rattle_est_udiv(num, d) == (num / d)) ? 0u : 1u;
        bad += (rattle_est_udiv(UINT64_MAX - num, d) == ((UINT64_MAX - num) / d)) ? 0u : 1u;
        bad += (rattle_est_sdiv(-(int64_t)(num >> 1), d) == (-(int64_t)(num >> 1) / (int64_t)d))
                   ? 0u
                   : 1u;
        /* the per-period path's inline forms (16-bit divisors, and below 2^32 signed) */
        if (d <= 0xFFFFu) {
            bad += (rattle_est_udiv16(num, (uint32_t)d) == (num / d)) ? 0u : 1u;
        }
        if (d <= 0xFFFFFFFFu) {
            const int64_t a = -(int64_t)(num >> 1);
            bad += (rattle_est_sdiv32(a, (uint32_t)d) == (a / (int64_t)d)) ? 0u : 1u;
            bad += (rattle_est_sdiv32(-a, (uint32_t)d) == (-a / (int64_t)d)) ? 0u : 1u;
        }
    }
    TT_EQ(bad, 0);
}

static void test_q16_mul_rounding(void)
{
    uint32_t bad = 0;
    for (int i = 0; i < 3000; i++) {
        const int32_t a = (int32_t)(uint32_t)rnd() >> (rnd() % 24u);
        const int32_t b = (int32_t)(uint32_t)rnd() >> (rnd() % 24u);
        const int64_t p = (int64_t)a * b;
        /* nearest, ties away from zero, then saturate */
        const int64_t mag = (p < 0 ? -p : p);
        const int64_t q = ((mag + 0x8000) >> 16) * (p < 0 ? -1 : 1);
        const int64_t want = q > INT32_MAX ? INT32_MAX : (q < INT32_MIN ? INT32_MIN : q);
        bad += (rattle_q16_mul(a, b) == (int32_t)want) ? 0u : 1u;
    }
    TT_EQ(bad, 0);
    TT_EQ(rattle_q16_mul(3 << 15, 2 << 16), 3 << 16); /* 1.5 * 2 = 3 */
    TT_EQ(rattle_q16_add_sat(RATTLE_Q16_MAX, 1), RATTLE_Q16_MAX);
    TT_EQ(rattle_q16_sub_sat(RATTLE_Q16_MIN, 1), RATTLE_Q16_MIN);
}

static void test_sincos_unit_circle(void)
{
    int64_t worst = 0;
    for (int i = 0; i < 2000; i++) {
        rattle_q31_t s = 0;
        rattle_q31_t c = 0;
        rattle_sincos_q31((rattle_angle_t)rnd(), &s, &c);
        const int64_t r2 = (((int64_t)s * s) >> 31) + (((int64_t)c * c) >> 31); /* Q0.31 */
        const int64_t err = r2 - ((int64_t)1 << 31);
        const int64_t a = err < 0 ? -err : err;
        worst = a > worst ? a : worst;
    }
    tt_note("max |sin^2 + cos^2 - 1| in 2^-31 units", worst);
    TT_CHECK(worst < 1024); /* |err| <= 2^-24 each -> sum of squares within ~2^-22 */
}

static void test_codec_round_trip_and_rejects(void)
{
    const rattle_msg_pinion_speed_t m = {
        .seq = 0x5Au, .speed = {83 * 65536 + 51119, RATTLE_SAMPLE_MISSING, 12 * 65536}};
    rattle_can_frame_t f;
    TT_EQ(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    TT_EQ(f.id, RATTLE_CAN_ID_PINION_SPEED);
    TT_EQ(f.len, 8);
    rattle_msg_pinion_speed_t d;
    TT_EQ(rattle_codec_decode_pinion_speed(&f, &d), RATTLE_OK);
    TT_EQ(d.seq, 0x5A);
    TT_EQ(d.speed[1], RATTLE_SAMPLE_MISSING);
    const int32_t e0 = d.speed[0] - m.speed[0];
    TT_CHECK(e0 <= 328 && e0 >= -328); /* 0.5 wire LSB (0.005 rad/s) + 0.5 Q16 LSB */
    TT_CHECK(d.speed[2] - m.speed[2] <= 328 && d.speed[2] - m.speed[2] >= -328);
    rattle_can_frame_t bad = f;
    bad.data[5] ^= 0x10u; /* one bit flipped: CRC must catch it */
    TT_EQ(rattle_codec_decode_pinion_speed(&bad, &d), RATTLE_ERR_CRC);
    TT_EQ(d.speed[0], RATTLE_SAMPLE_MISSING); /* nothing valid returned */
    bad = f;
    bad.len = 7u;
    TT_EQ(rattle_codec_decode_pinion_speed(&bad, &d), RATTLE_ERR_LENGTH);
    bad = f;
    bad.id = 0x123u;
    rattle_codec_msg_t msg;
    TT_EQ(rattle_codec_decode(NULL, &bad, &msg), RATTLE_ERR_UNKNOWN_ID);
}

static void test_e2e_receiver_sequence(void)
{
    rattle_codec_rx_t rx;
    TT_EQ(rattle_codec_rx_init(&rx), RATTLE_OK);
    rattle_codec_msg_t msg;
    rattle_can_frame_t f;
    rattle_msg_pinion_speed_t m = {.seq = 0u, .speed = {80 << 16, 80 << 16, 80 << 16}};
    TT_EQ(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    TT_EQ(rattle_codec_decode(&rx, &f, &msg), RATTLE_OK);
    TT_EQ(msg.e2e, RATTLE_E2E_P2_INITIAL);
    TT_EQ(rattle_codec_decode(&rx, &f, &msg), RATTLE_ERR_SEQUENCE); /* same counter again */
    TT_EQ(msg.e2e, RATTLE_E2E_P2_REPEATED);
    m.seq = 1u;
    TT_EQ(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    TT_EQ(rattle_codec_decode(&rx, &f, &msg), RATTLE_OK);
    TT_EQ(msg.e2e, RATTLE_E2E_P2_OK);
    m.seq = 3u; /* one frame lost */
    TT_EQ(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    TT_EQ(rattle_codec_decode(&rx, &f, &msg), RATTLE_OK);
    TT_EQ(msg.e2e, RATTLE_E2E_P2_OK_SOME_LOST);
    TT_EQ(msg.lost, 1);
    m.seq = 13u; /* a jump far beyond any tolerated loss */
    TT_EQ(rattle_codec_encode_pinion_speed(&m, &f, NULL), RATTLE_OK);
    TT_EQ(rattle_codec_decode(&rx, &f, &msg), RATTLE_ERR_SEQUENCE);
    TT_EQ(msg.e2e, RATTLE_E2E_P2_WRONG_SEQUENCE);
}

static const tt_case_t cases[] = {
    TT_CASE(test_crc8_published_vectors), TT_CASE(test_isqrt64_exact),
    TT_CASE(test_est_udiv_exact),         TT_CASE(test_q16_mul_rounding),
    TT_CASE(test_sincos_unit_circle),     TT_CASE(test_codec_round_trip_and_rejects),
    TT_CASE(test_e2e_receiver_sequence)};

int main(void)
{
    return tt_run("unit-on-target", cases, sizeof cases / sizeof cases[0]);
}
