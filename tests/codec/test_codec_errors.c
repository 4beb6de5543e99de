/* Every error path of the codec: NULL arguments, unknown IDs, wrong lengths, CRC errors, E2E
 * sequence errors, out-of-range values on decode, unrepresentable values on encode, and the
 * contract metadata accessors. Each malformed frame must yield an error and a zeroed message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/codec.h"

static void good_gearbox(uint8_t counter, rattle_can_frame_t *f)
{
    rattle_msg_gearbox_state_t m = {25 * 65536, true, RATTLE_CODEC_TRANS_NEUTRAL, true, true};
    assert_int_equal(rattle_codec_encode_gearbox_state(&m, counter, f, NULL), RATTLE_OK);
}

/* overwrite bits [start, start+len) with raw and re-protect so only the range is wrong */
static void poke(rattle_can_frame_t *f, rattle_codec_slot_t slot, unsigned start, unsigned len,
                 uint32_t raw)
{
    for (unsigned i = 0; i < len; i++) {
        unsigned b = start + i;
        f->data[b / 8] =
            (uint8_t)((f->data[b / 8] & ~(1u << (b % 8))) | (((raw >> i) & 1u) << (b % 8)));
    }
    assert_int_equal(
        rattle_e2e_p2_protect(rattle_codec_e2e_config(slot), f->data[1] & 15u, f->data, 8),
        RATTLE_OK);
}

static void test_null_args(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    rattle_codec_msg_t m;
    rattle_msg_pinion_speed_t ps = {0};
    rattle_msg_gearbox_state_t gs = {0};
    rattle_msg_rattle_status_t rs = {0};
    rattle_msg_estimator_status_t es = {0};
    rattle_msg_diagnostics_t dg = {0};
    good_gearbox(0, &f);
    assert_int_equal(rattle_codec_encode_pinion_speed(NULL, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_gearbox_state(NULL, 0, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 0, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_rattle_status(NULL, 0, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_estimator_status(NULL, 0, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_diagnostics(NULL, 0, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_encode_diagnostics(&dg, 0, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_pinion_speed(NULL, &ps), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_pinion_speed(&f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_gearbox_state(NULL, &gs, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_gearbox_state(&f, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_rattle_status(NULL, &rs, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_rattle_status(&f, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_estimator_status(NULL, &es, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_estimator_status(&f, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_diagnostics(NULL, &dg, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode_diagnostics(&f, NULL, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode(NULL, NULL, &m), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_decode(NULL, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_rx_init(NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_slot_of(0x0C0, NULL), RATTLE_ERR_NULL);
}

static void test_unknown_ids(void **state)
{
    (void)state;
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    unsigned known = 0;
    for (uint32_t id = 0; id <= 0x800; id++) {
        rattle_can_frame_t f;
        good_gearbox(0, &f);
        f.id = id;
        rattle_codec_msg_t m;
        rattle_err_t e = rattle_codec_decode(&rx, &f, &m);
        bool contract = id == 0x0C0 || id == 0x0C1 || id == 0x3B0 || id == 0x3B1 ||
                        (id >= 0x3C0 && id <= 0x3C7);
        if (contract) {
            known++;
            /* a GearboxState payload under another contract ID fails its CRC (data IDs differ) */
            assert_int_equal(e, id == 0x0C1 ? RATTLE_OK : RATTLE_ERR_CRC);
        } else {
            assert_int_equal(e, RATTLE_ERR_UNKNOWN_ID);
            assert_int_equal(m.slot, RATTLE_CODEC_SLOT_COUNT);
        }
    }
    assert_int_equal(known, 12);
    /* per-message decoders check the ID too */
    rattle_can_frame_t f;
    good_gearbox(0, &f);
    rattle_msg_pinion_speed_t ps;
    rattle_msg_rattle_status_t rs;
    rattle_msg_estimator_status_t es;
    rattle_msg_diagnostics_t dg;
    assert_int_equal(rattle_codec_decode_pinion_speed(&f, &ps), RATTLE_ERR_UNKNOWN_ID);
    assert_int_equal(ps.speed[0], RATTLE_SAMPLE_MISSING);
    assert_int_equal(rattle_codec_decode_rattle_status(&f, &rs, NULL), RATTLE_ERR_UNKNOWN_ID);
    assert_int_equal(rattle_codec_decode_estimator_status(&f, &es, NULL), RATTLE_ERR_UNKNOWN_ID);
    assert_int_equal(rattle_codec_decode_diagnostics(&f, &dg, NULL), RATTLE_ERR_UNKNOWN_ID);
    f.id = 0x7C0; /* 0x3C0 | flag-like bit: not a RattleStatus */
    assert_int_equal(rattle_codec_decode_rattle_status(&f, &rs, NULL), RATTLE_ERR_UNKNOWN_ID);
    rattle_msg_gearbox_state_t gs;
    f.id = 0x0C0;
    assert_int_equal(rattle_codec_decode_gearbox_state(&f, &gs, NULL), RATTLE_ERR_UNKNOWN_ID);
    assert_false(gs.oil_temp_valid);
}

static void test_lengths(void **state)
{
    (void)state;
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    for (uint8_t len = 0; len <= 9; len++) {
        if (len == 8) {
            continue;
        }
        rattle_can_frame_t f;
        good_gearbox(0, &f);
        f.len = len;
        rattle_codec_msg_t m;
        assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_LENGTH);
        assert_int_equal(m.slot, RATTLE_CODEC_SLOT_GEARBOX_STATE);
        rattle_msg_gearbox_state_t gs;
        assert_int_equal(rattle_codec_decode_gearbox_state(&f, &gs, NULL), RATTLE_ERR_LENGTH);
    }
    /* the E2E receiver never saw those frames */
    assert_true(rx.e2e[RATTLE_CODEC_SLOT_GEARBOX_STATE].waiting);
}

static void test_crc_errors(void **state)
{
    (void)state;
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    rattle_can_frame_t good;
    good_gearbox(3, &good);
    for (unsigned bit = 0; bit < 64; bit++) {
        rattle_can_frame_t f = good;
        f.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        rattle_codec_msg_t m;
        assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_CRC);
        assert_int_equal(m.e2e, RATTLE_E2E_P2_WRONG_CRC);
        assert_false(m.u.gearbox_state.oil_temp_valid);
        assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_CRC);
        rattle_msg_gearbox_state_t gs;
        assert_int_equal(rattle_codec_decode_gearbox_state(&f, &gs, NULL), RATTLE_ERR_CRC);
    }
    rattle_codec_msg_t m;
    assert_int_equal(rattle_codec_decode(&rx, &good, &m), RATTLE_OK);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_INITIAL);
}

static void test_sequence_errors(void **state)
{
    (void)state;
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    rattle_can_frame_t f;
    rattle_codec_msg_t m;
    good_gearbox(0, &f);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_INITIAL);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_SEQUENCE); /* repeated */
    assert_int_equal(m.e2e, RATTLE_E2E_P2_REPEATED);
    assert_false(m.u.gearbox_state.oil_temp_valid);
    assert_int_equal(m.u.gearbox_state.trans_state, RATTLE_CODEC_TRANS_INVALID);
    good_gearbox(1, &f);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_OK);
    good_gearbox(3, &f); /* GearboxState tolerates a jump of 2 (E2EMaxDeltaCounter) */
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_OK_SOME_LOST);
    assert_int_equal(m.lost, 1);
    good_gearbox(6, &f);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_SEQUENCE);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_WRONG_SEQUENCE);
    good_gearbox(7, &f);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    /* PinionSpeed tolerates a jump of 4; the receivers of other messages are independent */
    rattle_msg_pinion_speed_t ps = {0x10, {65536, 65536, 65536}};
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    ps.seq = 0x14;
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    assert_int_equal(m.lost, 3);
    ps.seq = 0x19;
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_SEQUENCE);
    assert_int_equal(m.u.pinion_speed.speed[0], RATTLE_SAMPLE_MISSING);
}

static void test_decode_range_errors(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    rattle_codec_msg_t m;
    /* oil temperature 150.1 degC and -40.1 degC */
    good_gearbox(0, &f);
    poke(&f, RATTLE_CODEC_SLOT_GEARBOX_STATE, 16, 16, 1501);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_ABOVE_MAX);
    assert_false(m.u.gearbox_state.oil_temp_valid);
    poke(&f, RATTLE_CODEC_SLOT_GEARBOX_STATE, 16, 16, (uint32_t)(65536 - 401));
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_BELOW_MIN);
    /* estimator state 5..15, quality 251..254 */
    rattle_msg_estimator_status_t es = {1, RATTLE_CODEC_ES_VALID_ALL, 80 * 65536, 65536, 65536, 1};
    for (uint32_t st = 5; st < 16; st++) {
        assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, &f, NULL), RATTLE_OK);
        poke(&f, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, 12, 4, st);
        assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_ABOVE_MAX);
        assert_int_equal(m.u.estimator_status.valid, 0);
    }
    for (uint32_t q = 251; q < 255; q++) {
        assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, &f, NULL), RATTLE_OK);
        poke(&f, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, 48, 8, q);
        assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_ABOVE_MAX);
    }
    /* a valid rattle status must carry a class 0..2 */
    rattle_msg_rattle_status_t rs = {
        4, RATTLE_CODEC_RS_VALID_ALL, true, 1, 65536, 65536, 0, 0, false, 0u};
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, NULL), RATTLE_OK);
    poke(&f, RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 4, 13, 2, 3);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(m.u.rattle_status.valid, 0);
    /* ... but an invalid status may (and does) carry class 3 */
    rs.valid = 0;
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_int_equal(m.u.rattle_status.valid, 0);
    assert_false(m.u.rattle_status.rattle);
    /* the range error comes after the E2E check: the receiver advanced (frame was received) */
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    good_gearbox(5, &f);
    poke(&f, RATTLE_CODEC_SLOT_GEARBOX_STATE, 16, 16, 2000);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_INITIAL);
    good_gearbox(6, &f);
    assert_int_equal(rattle_codec_decode(&rx, &f, &m), RATTLE_OK);
    assert_int_equal(m.e2e, RATTLE_E2E_P2_OK);
}

static void test_encode_unrepresentable(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    uint32_t sat = 77;
    rattle_msg_gearbox_state_t gs = {0, true, 4, false, false};
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 0, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.len, 0);
    assert_int_equal(sat, 0);
    gs.trans_state = 3;
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 16, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.len, 0);
    rattle_msg_rattle_status_t rs = {8, RATTLE_CODEC_RS_VALID_ALL, false, 0, 0, 0, 0, 0, false, 0u};
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.len, 0);
    rs.pair = 7;
    rs.impact_class = 3;
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    rs.valid = 0; /* class is ignored when the status is not valid */
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, &sat), RATTLE_OK);
    assert_int_equal(f.id, 0x3C7);
    rs.impact_class = 0;
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 16, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    rattle_msg_estimator_status_t es = {5, 0, 0, 0, 0, 0};
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.len, 0);
    es.state = 0;
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 16, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    rattle_msg_diagnostics_t dg = {0};
    assert_int_equal(rattle_codec_encode_diagnostics(&dg, 16, &f, &sat), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(f.len, 0);
}

static void test_saturation_reported(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    uint32_t sat;
    rattle_msg_pinion_speed_t ps = {0, {-65536, 700 * 65536, 100 * 65536}};
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 3u);
    assert_int_equal(f.len, 8); /* the frame is complete and protected */
    rattle_codec_msg_t m;
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_int_equal(m.u.pinion_speed.speed[0], 0);
    assert_int_equal(m.u.pinion_speed.speed[1], 42948362); /* round(65534 * 65536 / 100) */
    rattle_msg_gearbox_state_t gs = {200 * 65536, true, 0, false, false};
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 0, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 1u);
    gs.oil_temp_valid = false; /* the value of an invalid field is not looked at */
    assert_int_equal(rattle_codec_encode_gearbox_state(&gs, 0, &f, &sat), RATTLE_OK);
    assert_int_equal(sat, 0u);
    rattle_msg_rattle_status_t rs = {
        0, RATTLE_CODEC_RS_VALID_ALL, true, 2, -65536, 100 * 65536, -300 * 65536, 30 * 65536, false,
        0u};
    /* the contract: RmsLevel and LevelDb below their floors are the floors (not saturation);
     * Index and Vd beyond their maxima are not available */
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 0, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 0xAu);
    assert_int_equal(f.len, 8);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_int_equal(m.u.rattle_status.valid,
                     RATTLE_CODEC_RS_VALID_ALL &
                         ~(RATTLE_CODEC_RS_VALID_INDEX | RATTLE_CODEC_RS_VALID_VD));
    assert_int_equal(m.u.rattle_status.rms_level, 0);
    assert_int_equal(m.u.rattle_status.level_db, -13421773); /* -204.8 dB */
    assert_int_equal(m.u.rattle_status.index, 0);
    /* a valid status without rattle: RMS = 0, levels as the DBC defines them, all valid */
    rs.rattle = false;
    rs.valid = RATTLE_CODEC_RS_VALID_STATUS; /* even with no value given */
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 1, &f, &sat), RATTLE_OK);
    assert_int_equal(sat, 0u);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_int_equal(m.u.rattle_status.valid, RATTLE_CODEC_RS_VALID_ALL);
    assert_int_equal(m.u.rattle_status.rms_level, 0);
    assert_int_equal(m.u.rattle_status.index, 0);
    assert_int_equal(m.u.rattle_status.level_db, -13421773);
    assert_int_equal(m.u.rattle_status.v_d, 0);
    rattle_msg_estimator_status_t es = {1, RATTLE_CODEC_ES_VALID_ALL, 0, -65536, 2 * 65536, 0};
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, &f, &sat), RATTLE_ERR_OVERFLOW);
    assert_int_equal(sat, 6u);
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_int_equal(m.u.estimator_status.valid, RATTLE_CODEC_ES_VALID_OMEGA_M); /* rest n/a */
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 0, &f, NULL), RATTLE_ERR_OVERFLOW);
}

/* Vd (52|11, 0.005 m/s, 0 .. 10.23 m/s): saturation at the new maximum. The largest Q16 value
 * that rounds to raw 2046 is sent, the next one (raw 2047 would be the not-available code) and
 * anything above are not available with saturation bit 3. */
static void test_vd_saturation_at_max(void **state)
{
    (void)state;
    const rattle_q16_t last = 670597; /* 10.2324982 m/s: raw 2046.4996 -> 2046 = 10.23 m/s */
    const rattle_q16_t v[] = {last - 1, last, last + 1, 20 * 65536, RATTLE_Q16_MAX};
    const bool ok[] = {true, true, false, false, false};
    for (unsigned k = 0; k < sizeof v / sizeof v[0]; k++) {
        rattle_msg_rattle_status_t rs = {
            3, RATTLE_CODEC_RS_VALID_ALL, true, 2, 140 * 65536, 65536, 0, v[k], false, 0u};
        rs.uncertain = true;
        rattle_can_frame_t f;
        uint32_t sat = 0;
        rattle_msg_rattle_status_t sent;
        const rattle_err_t e = rattle_codec_encode_rattle_status_sent(&rs, 2, &f, &sat, &sent);
        assert_int_equal(e, ok[k] ? RATTLE_OK : RATTLE_ERR_OVERFLOW);
        assert_int_equal(sat, ok[k] ? 0u : 8u);
        const unsigned raw = ((unsigned)f.data[6] >> 4 | (unsigned)f.data[7] << 4) & 0x7FFu;
        assert_int_equal(raw, ok[k] ? 2046u : 0x7FFu);
        assert_int_equal(f.data[7] >> 7, 1u); /* Uncertain, next to Vd, untouched */
        rattle_msg_rattle_status_t d;
        assert_int_equal(rattle_codec_decode_rattle_status(&f, &d, NULL), RATTLE_OK);
        assert_memory_equal(&d, &sent, sizeof d);
        assert_int_equal((d.valid & RATTLE_CODEC_RS_VALID_VD) != 0u, ok[k]);
        assert_int_equal(d.v_d, ok[k] ? 670433 : 0); /* 10.23 m/s = round(10.23 * 65536) */
        assert_true(d.uncertain);
    }
}

/* Uncertain (bit 63): sent only with a valid status, rattle and a valid RmsLevel; a frame that
 * sets it without them is refused (RATTLE_ERR_INCONSISTENT, message cleared). */
static void test_uncertain_rules(void **state)
{
    (void)state;
    /* encoder: all 16 combinations of the four conditions */
    for (unsigned c = 0; c < 16u; c++) {
        const bool flag = (c & 1u) != 0u, sv = (c & 2u) != 0u, rattle = (c & 4u) != 0u;
        const bool rms = (c & 8u) != 0u;
        rattle_msg_rattle_status_t rs = {
            1, RATTLE_CODEC_RS_VALID_ALL, rattle, 2, 100 * 65536, 65536, 0, 65536 / 5, false, 0u};
        rs.uncertain = flag;
        rs.valid = (uint8_t)(RATTLE_CODEC_RS_VALID_ALL & ~(sv ? 0u : RATTLE_CODEC_RS_VALID_STATUS) &
                             ~(rms ? 0u : RATTLE_CODEC_RS_VALID_RMS));
        rattle_can_frame_t f;
        rattle_msg_rattle_status_t sent;
        assert_int_equal(rattle_codec_encode_rattle_status_sent(&rs, 5, &f, NULL, &sent),
                         RATTLE_OK);
        /* without rattle the contract sends RMS = 0 (valid): still no Uncertain */
        const bool want = flag && sv && rattle && rms;
        assert_int_equal(f.data[7] >> 7, want ? 1u : 0u);
        assert_int_equal(sent.uncertain, want);
        rattle_msg_rattle_status_t d;
        assert_int_equal(rattle_codec_decode_rattle_status(&f, &d, NULL), RATTLE_OK);
        assert_memory_equal(&d, &sent, sizeof d);
    }
    /* decoder: the bit poked into frames that lack one condition each */
    rattle_msg_rattle_status_t base = {
        5, RATTLE_CODEC_RS_VALID_ALL, true, 1, 90 * 65536, 65536, 0, 65536 / 4, false, 0u};
    rattle_msg_rattle_status_t bad[3] = {base, base, base};
    bad[0].valid = 0;      /* status not valid */
    bad[1].rattle = false; /* no rattle (RMS = 0 by the contract) */
    bad[2].valid = RATTLE_CODEC_RS_VALID_ALL & ~RATTLE_CODEC_RS_VALID_RMS; /* no RmsLevel */
    for (unsigned k = 0; k < 3u; k++) {
        rattle_can_frame_t f;
        assert_int_equal(rattle_codec_encode_rattle_status(&bad[k], 7, &f, NULL), RATTLE_OK);
        rattle_msg_rattle_status_t d;
        assert_int_equal(rattle_codec_decode_rattle_status(&f, &d, NULL), RATTLE_OK);
        assert_false(d.uncertain);
        poke(&f, RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 5, 63, 1, 1);
        assert_int_equal(rattle_codec_decode_rattle_status(&f, &d, NULL), RATTLE_ERR_INCONSISTENT);
        assert_int_equal(d.valid, 0);
        assert_false(d.uncertain);
        rattle_codec_msg_t m;
        assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_ERR_INCONSISTENT);
        assert_int_equal(m.u.rattle_status.valid, 0);
        assert_false(m.u.rattle_status.uncertain);
    }
    /* ... and into the frame that has them all: decodes with uncertain set */
    rattle_can_frame_t f;
    assert_int_equal(rattle_codec_encode_rattle_status(&base, 7, &f, NULL), RATTLE_OK);
    poke(&f, RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 5, 63, 1, 1);
    rattle_codec_msg_t m;
    assert_int_equal(rattle_codec_decode(NULL, &f, &m), RATTLE_OK);
    assert_true(m.u.rattle_status.uncertain);
    assert_int_equal(m.u.rattle_status.valid, RATTLE_CODEC_RS_VALID_ALL);
    base.uncertain = true;
    rattle_can_frame_t g;
    assert_int_equal(rattle_codec_encode_rattle_status(&base, 7, &g, NULL), RATTLE_OK);
    assert_memory_equal(g.data, f.data, 8); /* the encoder writes the same frame */
}

static void test_metadata(void **state)
{
    (void)state;
    const uint32_t ids[RATTLE_CODEC_SLOT_COUNT] = {0x0C0, 0x0C1, 0x3B0, 0x3B1, 0x3C0, 0x3C1,
                                                   0x3C2, 0x3C3, 0x3C4, 0x3C5, 0x3C6, 0x3C7};
    const uint16_t cyc[RATTLE_CODEC_SLOT_COUNT] = {3,   100, 100, 1000, 100, 100,
                                                   100, 100, 100, 100,  100, 100};
    for (unsigned s = 0; s < RATTLE_CODEC_SLOT_COUNT; s++) {
        rattle_codec_slot_t got;
        assert_int_equal(rattle_codec_id_of((rattle_codec_slot_t)s), ids[s]);
        assert_int_equal(rattle_codec_cycle_ms((rattle_codec_slot_t)s), cyc[s]);
        assert_int_equal(rattle_codec_slot_of(ids[s], &got), RATTLE_OK);
        assert_int_equal(got, s);
    }
    assert_string_equal(rattle_codec_name(RATTLE_CODEC_SLOT_PINION_SPEED), "PinionSpeed");
    assert_string_equal(
        rattle_codec_name((rattle_codec_slot_t)(RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 3)),
        "RattleStatus_3");
    assert_string_equal(rattle_codec_name(RATTLE_CODEC_SLOT_COUNT), "?");
    assert_int_equal(rattle_codec_id_of(RATTLE_CODEC_SLOT_COUNT), 0xFFFFFFFFu);
    assert_int_equal(rattle_codec_cycle_ms(RATTLE_CODEC_SLOT_COUNT), 0);
    assert_null(rattle_codec_e2e_config(RATTLE_CODEC_SLOT_COUNT));
    rattle_codec_rx_t rx;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    assert_int_equal(rx.e2e[RATTLE_CODEC_SLOT_PINION_SPEED].max_delta, 4);
    assert_int_equal(rx.e2e[RATTLE_CODEC_SLOT_DIAGNOSTICS].max_delta, 2);
}

/* The per-message decoders on good frames: counter out-parameter, and a CRC error each. */
static void test_per_message_decoders(void **state)
{
    (void)state;
    rattle_can_frame_t f;
    uint8_t ctr = 99;
    rattle_msg_gearbox_state_t gs;
    good_gearbox(9, &f);
    assert_int_equal(rattle_codec_decode_gearbox_state(&f, &gs, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 9);
    assert_true(gs.oil_temp_valid && gs.clutch_engaged && gs.idle);
    rattle_msg_rattle_status_t rs = {
        6, RATTLE_CODEC_RS_VALID_ALL, true, 1, 65536, 65536, 0, 0, false, 0u};
    rattle_msg_rattle_status_t rso;
    assert_int_equal(rattle_codec_encode_rattle_status(&rs, 10, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode_rattle_status(&f, &rso, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 10);
    assert_int_equal(rso.pair, 6);
    assert_int_equal(rso.impact_class, 1);
    f.data[3] ^= 0x10u;
    assert_int_equal(rattle_codec_decode_rattle_status(&f, &rso, &ctr), RATTLE_ERR_CRC);
    assert_int_equal(rso.valid, 0);
    rattle_msg_estimator_status_t es = {1, RATTLE_CODEC_ES_VALID_ALL, 65536, 65536, 32768, 3};
    rattle_msg_estimator_status_t eso;
    assert_int_equal(rattle_codec_encode_estimator_status(&es, 11, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode_estimator_status(&f, &eso, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 11);
    assert_int_equal(eso.periods, 3);
    f.data[7] ^= 0x01u;
    assert_int_equal(rattle_codec_decode_estimator_status(&f, &eso, &ctr), RATTLE_ERR_CRC);
    rattle_msg_diagnostics_t dg = {1, 2, 3, 4, 5, 6, 7};
    rattle_msg_diagnostics_t dgo;
    assert_int_equal(rattle_codec_encode_diagnostics(&dg, 12, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode_diagnostics(&f, &dgo, &ctr), RATTLE_OK);
    assert_int_equal(ctr, 12);
    assert_int_equal(dgo.stale, 7);
    assert_int_equal(dgo.rej_range, 5);
    f.data[2] ^= 0x80u;
    assert_int_equal(rattle_codec_decode_diagnostics(&f, &dgo, &ctr), RATTLE_ERR_CRC);
    assert_int_equal(dgo.rej_length, 0);
    f.len = 7;
    assert_int_equal(rattle_codec_decode_diagnostics(&f, &dgo, NULL), RATTLE_ERR_LENGTH);
    rattle_msg_pinion_speed_t ps = {0x42, {65536, RATTLE_SAMPLE_MISSING, 0}};
    rattle_msg_pinion_speed_t pso;
    assert_int_equal(rattle_codec_encode_pinion_speed(&ps, &f, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode_pinion_speed(&f, &pso), RATTLE_OK);
    assert_int_equal(pso.seq, 0x42);
    assert_int_equal(pso.speed[1], RATTLE_SAMPLE_MISSING);
    f.data[4] ^= 0x01u;
    assert_int_equal(rattle_codec_decode_pinion_speed(&f, &pso), RATTLE_ERR_CRC);
    assert_int_equal(pso.speed[0], RATTLE_SAMPLE_MISSING);
    /* E2E helpers on bad arguments */
    const rattle_e2e_p2_config_t *c = rattle_codec_e2e_config(RATTLE_CODEC_SLOT_DIAGNOSTICS);
    assert_int_equal(rattle_e2e_p2_crc(NULL, f.data, 8), 0);
    assert_int_equal(rattle_e2e_p2_crc(c, NULL, 8), 0);
    assert_int_equal(rattle_e2e_p2_crc(c, f.data, 1), 0);
    const rattle_e2e_p2_status_t all[] = {RATTLE_E2E_P2_OK,
                                          RATTLE_E2E_P2_NO_NEW_DATA,
                                          RATTLE_E2E_P2_WRONG_CRC,
                                          RATTLE_E2E_P2_INITIAL,
                                          RATTLE_E2E_P2_REPEATED,
                                          RATTLE_E2E_P2_OK_SOME_LOST,
                                          RATTLE_E2E_P2_WRONG_SEQUENCE};
    const char *names[] = {"OK",       "NO_NEW_DATA",  "WRONG_CRC",     "INITIAL",
                           "REPEATED", "OK_SOME_LOST", "WRONG_SEQUENCE"};
    for (unsigned i = 0; i < 7; i++) {
        assert_string_equal(rattle_e2e_p2_status_str(all[i]), names[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_args),
        cmocka_unit_test(test_unknown_ids),
        cmocka_unit_test(test_lengths),
        cmocka_unit_test(test_crc_errors),
        cmocka_unit_test(test_sequence_errors),
        cmocka_unit_test(test_decode_range_errors),
        cmocka_unit_test(test_encode_unrepresentable),
        cmocka_unit_test(test_saturation_reported),
        cmocka_unit_test(test_vd_saturation_at_max),
        cmocka_unit_test(test_uncertain_rules),
        cmocka_unit_test(test_metadata),
        cmocka_unit_test(test_per_message_decoders),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
