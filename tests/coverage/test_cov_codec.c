/* Coverage of rattle/codec.h paths the codec tests do not reach, through the public API only:
 * decoders called without a counter pointer, and encodes of values far outside a signal's range
 * (the wide rounding path), which must saturate to the DBC limit, set the field's saturation bit
 * and return RATTLE_ERR_OVERFLOW with a complete frame that decodes to the limit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "rattle/codec.h"

#define Q16_ONE 65536

static void test_decode_without_counter(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    const rattle_msg_gearbox_state_t gs = {.oil_temp = 80 * Q16_ONE,
                                           .oil_temp_valid = true,
                                           .trans_state = RATTLE_CODEC_TRANS_IN_GEAR,
                                           .clutch_engaged = true,
                                           .idle = false};
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 9u, &f, NULL), RATTLE_OK);
    rattle_msg_gearbox_state_t g2;
    assert_int_equal(rattle_codec_decode_gearbox_state(&f, &g2, NULL), RATTLE_OK);
    assert_true(g2.oil_temp_valid);
    assert_int_equal(g2.oil_temp, 80 * Q16_ONE); /* 80 degC is a multiple of every LSB */
    assert_int_equal(g2.trans_state, RATTLE_CODEC_TRANS_IN_GEAR);
    assert_true(g2.clutch_engaged);
    assert_false(g2.idle);
    /* the counter travels in the low nibble of byte 1 either way */
    uint8_t ctr = 0u;
    assert_int_equal(rattle_codec_decode_gearbox_state(&f, &g2, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 9u);

    const rattle_msg_diagnostics_t dg = {.rej_length = 1u,
                                         .rej_unknown_id = 2u,
                                         .rej_crc = 3u,
                                         .rej_sequence = 4u,
                                         .rej_range = 5u,
                                         .gaps = 300u, /* 8 bits on the wire: 300 mod 256 */
                                         .stale = 17u /* 4 bits: 17 mod 16 */};
    assert_int_equal(rattle_codec_encode_diagnostics(&dg, 3u, &f, NULL), RATTLE_OK);
    rattle_msg_diagnostics_t d2;
    assert_int_equal(rattle_codec_decode_diagnostics(&f, &d2, NULL), RATTLE_OK);
    assert_int_equal(d2.rej_length, 1u);
    assert_int_equal(d2.rej_unknown_id, 2u);
    assert_int_equal(d2.rej_crc, 3u);
    assert_int_equal(d2.rej_sequence, 4u);
    assert_int_equal(d2.rej_range, 5u);
    assert_int_equal(d2.gaps, 300u % 256u);
    assert_int_equal(d2.stale, 17u % 16u);
}

/* omega_m = 32767.99 rad/s (limit 655.34) and delta_omega = -32767.99 (limit 0): not
 * representable, sent as not available (the contract), bits 0 and 1 set, quality untouched. */
static void test_estimator_status_far_out_of_range(void **state)
{
    (void)state;
    const rattle_msg_estimator_status_t m = {.state = RATTLE_CODEC_EST_VALID,
                                             .valid = RATTLE_CODEC_ES_VALID_ALL,
                                             .omega_m = INT32_MAX,
                                             .delta_omega = -INT32_MAX,
                                             .quality = Q16_ONE / 2,
                                             .periods = 7u};
    rattle_can_frame_t f;
    uint32_t sat = 0u;
    assert_int_equal(rattle_codec_encode_estimator_status(&m, 1u, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 0x3u);
    assert_int_equal(f.len, RATTLE_CODEC_DLC);
    rattle_msg_estimator_status_t d;
    uint8_t ctr = 0u;
    assert_int_equal(rattle_codec_decode_estimator_status(&f, &d, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 1u);
    assert_int_equal(d.valid, RATTLE_CODEC_ES_VALID_QUALITY);
    assert_int_equal(d.omega_m, 0);
    assert_int_equal(d.delta_omega, 0);
    /* 0.5 within one wire LSB (0.004) */
    assert_true(d.quality >= Q16_ONE / 2 - 263 && d.quality <= Q16_ONE / 2 + 263);
    assert_int_equal(d.periods, 7u);
}

/* RattleStatus: v_d and level_db far beyond their ranges in both directions. */
static void test_rattle_status_far_out_of_range(void **state)
{
    (void)state;
    const rattle_msg_rattle_status_t m = {.pair = 2u,
                                          .valid = RATTLE_CODEC_RS_VALID_ALL,
                                          .rattle = true,
                                          .impact_class = RATTLE_CODEC_IMPACT_DOUBLE,
                                          .rms_level = 100 * Q16_ONE,
                                          .index = Q16_ONE,
                                          .level_db = -INT32_MAX,
                                          .v_d = INT32_MAX};
    rattle_can_frame_t f;
    uint32_t sat = 0u;
    assert_int_equal(rattle_codec_encode_rattle_status(&m, 4u, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 1u << 3); /* level_db below -204.8 is the floor, v_d not available */
    rattle_msg_rattle_status_t d;
    assert_int_equal(rattle_codec_decode_rattle_status(&f, &d, NULL), RATTLE_OK);
    assert_int_equal(d.pair, 2u);
    assert_int_equal(d.valid, RATTLE_CODEC_RS_VALID_ALL & ~RATTLE_CODEC_RS_VALID_VD);
    assert_true(d.rattle);
    assert_int_equal(d.impact_class, RATTLE_CODEC_IMPACT_DOUBLE);
    assert_int_equal(d.rms_level, 100 * Q16_ONE);
    assert_int_equal(d.index, Q16_ONE);
    /* the DBC floor: LevelDb -204.8 (raw -2048, 0.1 dB); Q15.16 rounding within 1 LSB */
    assert_true(d.level_db >= -(rattle_q16_t)((2048LL * Q16_ONE + 5) / 10) - 1);
    assert_true(d.level_db <= -(rattle_q16_t)((2048LL * Q16_ONE + 5) / 10) + 1);
    assert_int_equal(d.v_d, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decode_without_counter),
        cmocka_unit_test(test_estimator_status_far_out_of_range),
        cmocka_unit_test(test_rattle_status_far_out_of_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
