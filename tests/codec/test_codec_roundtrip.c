/* Round-trip properties of every message of the bus contract.
 *  1. Random physical values (in range, near the limits, far outside, special values):
 *     decode(encode(x)) is within 0.5 wire LSB + 0.5 Q16 LSB of x when x is in range, and equals
 *     the range limit with the field's saturation bit set when it is outside (input messages);
 *     the status messages follow the contract's rules instead (rattle/codec.h): outside the range
 *     a field is not available (saturation bit set) except below the RmsLevel / LevelDb floors,
 *     a valid status without rattle sends RMS = 0, and the encoder's *sent is what decodes.
 *  2. Exhaustive over every raw value of every numeric field: decode gives raw * factor (within
 *     0.5 Q16 LSB) or a range error or "not available", and re-encoding the decoded message
 *     reproduces the frame bit for bit.
 * The scalings below are written from the bus contract (docs/bus.md), not read from the generated
 * layout, so the test also checks lib/src/codec_layout.h. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/codec.h"

/* ---- deterministic PRNG (xorshift64*) ---- */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rnd(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 2685821657736338717ull;
}
static uint32_t rnd_below(uint32_t n)
{
    return (uint32_t)(rnd() % n);
}

typedef struct {
    double factor, min, max;
} range_t;

static const range_t R_SPEED = {0.01, 0.0, 655.34};
static const range_t R_OIL = {0.1, -40.0, 150.0};
static const range_t R_RMS = {0.0625, 0.0, 255.875};
static const range_t R_INDEX = {0.01, 0.0, 40.94};
static const range_t R_DB = {0.1, -204.8, 204.6};
static const range_t R_VD = {0.005, 0.0, 10.23};
static const range_t R_QUALITY = {0.004, 0.0, 1.0};

/* A Q16 test value for a field: mostly in range, some near the limits, some far outside. */
static rattle_q16_t draw(const range_t *r)
{
    double span = r->max - r->min;
    switch (rnd_below(10)) {
    case 0:
        return (rattle_q16_t)(int32_t)(uint32_t)rnd(); /* anything, incl. INT32_MIN/MAX region */
    case 1:
        return (rattle_q16_t)lround((r->min + (double)rnd_below(5) * r->factor * 0.25 - r->factor) *
                                    65536.0);
    case 2:
        return (rattle_q16_t)lround((r->max + (double)rnd_below(5) * r->factor * 0.25 - r->factor) *
                                    65536.0);
    case 3: {
        double x = r->min - 0.2 * span + 1.4 * span * (double)rnd_below(1000000) / 1e6;
        return (rattle_q16_t)lround(x * 65536.0);
    }
    default: {
        double x = r->min + span * (double)rnd_below(1000001) / 1e6;
        return (rattle_q16_t)lround(x * 65536.0) + (rattle_q16_t)rnd_below(65536) - 32768;
    }
    }
}

static unsigned checked_in, checked_sat, n_uncertain;

/* in -> out through the wire with saturation bit `bit` of `sat`. */
static void check_field(const char *what, rattle_q16_t in, rattle_q16_t out, uint32_t sat,
                        uint32_t bit, const range_t *r)
{
    double x = (double)in / 65536.0, y = (double)out / 65536.0;
    double lo = r->min - 0.5 * r->factor, hi = r->max + 0.5 * r->factor;
    double margin = 0.01 * r->factor;
    if (x > lo + margin && x < hi - margin) {
        double err = fabs(x - y) * 65536.0;
        if ((sat & bit) != 0u || err > 0.5 * r->factor * 65536.0 + 0.5 + 1e-9) {
            fail_msg("%s: in %.9f out %.9f sat %u err %.3f Q16 LSB", what, x, y, sat & bit, err);
        }
        checked_in++;
    } else if (x < lo - margin || x > hi + margin) {
        double lim = x < lo ? r->min : r->max;
        if ((sat & bit) == 0u || fabs(y - lim) * 65536.0 > 0.5 + 1e-9) {
            fail_msg("%s: in %.9f out %.9f expected saturation to %.9f", what, x, y, lim);
        }
        checked_sat++;
    } else if ((sat & bit) != 0u &&
               fabs(y - (x < 0.5 * (r->min + r->max) ? r->min : r->max)) * 65536.0 > 0.5 + 1e-9) {
        fail_msg("%s: tie region in %.9f out %.9f", what, x, y);
    }
}

/* A status field through the wire by the contract's rules (rattle/codec.h): within the range it
 * is sent rounded; outside, below a DBC floor (floor = true: RmsLevel, LevelDb) it is the floor,
 * else it is not available with its saturation bit set. ok: the field's valid bit after decode. */
static void check_status_field(const char *what, rattle_q16_t in, rattle_q16_t out, bool ok,
                               uint32_t sat, uint32_t bit, const range_t *r, bool floor)
{
    double x = (double)in / 65536.0, y = (double)out / 65536.0;
    double lo = r->min - 0.5 * r->factor, hi = r->max + 0.5 * r->factor;
    double margin = 0.01 * r->factor;
    if (x > lo + margin && x < hi - margin) {
        double err = fabs(x - y) * 65536.0;
        if (!ok || (sat & bit) != 0u || err > 0.5 * r->factor * 65536.0 + 0.5 + 1e-9) {
            fail_msg("%s: in %.9f out %.9f sat %u err %.3f Q16 LSB", what, x, y, sat & bit, err);
        }
        checked_in++;
    } else if (x < lo - margin && floor) {
        if (!ok || (sat & bit) != 0u || fabs(y - r->min) * 65536.0 > 0.5 + 1e-9) {
            fail_msg("%s: in %.9f out %.9f expected the floor %.9f", what, x, y, r->min);
        }
        checked_sat++;
    } else if (x < lo - margin || x > hi + margin) {
        if (ok || (sat & bit) == 0u || out != 0) {
            fail_msg("%s: in %.9f out %.9f (valid %d) expected not available", what, x, y, ok);
        }
        checked_sat++;
    } else if (ok == ((sat & bit) != 0u)) {
        fail_msg("%s: tie region in %.9f: valid %d with saturation bit %u", what, x, ok, sat & bit);
    }
}

static rattle_codec_rx_t rx;
static uint8_t counter_of[RATTLE_CODEC_SLOT_COUNT];

static int setup(void **state)
{
    (void)state;
    assert_int_equal(rattle_codec_rx_init(&rx), RATTLE_OK);
    return 0;
}

/* decode through the dispatcher with the E2E state machine; must be usable */
static void decode_ok(const rattle_can_frame_t *f, rattle_codec_slot_t slot, rattle_codec_msg_t *m)
{
    rattle_err_t e = rattle_codec_decode(&rx, f, m);
    assert_int_equal(e, RATTLE_OK);
    assert_int_equal(m->slot, slot);
    assert_true(m->e2e == RATTLE_E2E_P2_OK || m->e2e == RATTLE_E2E_P2_INITIAL);
}

#define N_RANDOM 100000

static void test_pinion_speed_random(void **state)
{
    (void)state;
    uint8_t seq = 0;
    for (int n = 0; n < N_RANDOM; n++, seq++) {
        rattle_msg_pinion_speed_t in;
        in.seq = seq;
        for (int i = 0; i < 3; i++) {
            in.speed[i] = rnd_below(10) == 0 ? RATTLE_SAMPLE_MISSING : draw(&R_SPEED);
        }
        rattle_can_frame_t f;
        uint32_t sat = 0xDEADu;
        rattle_err_t e = rattle_codec_encode_pinion_speed(&in, &f, &sat);
        assert_int_equal(e, sat != 0u ? RATTLE_ERR_OVERFLOW : RATTLE_OK);
        assert_int_equal(f.id, 0x0C0);
        assert_int_equal(f.len, 8);
        assert_int_equal(f.data[1], seq); /* SpeedSeq:Counter = the 8-bit sequence */
        rattle_codec_msg_t m;
        decode_ok(&f, RATTLE_CODEC_SLOT_PINION_SPEED, &m);
        assert_int_equal(m.u.pinion_speed.seq, seq);
        assert_int_equal(m.counter, seq & 15u);
        for (int i = 0; i < 3; i++) {
            if (in.speed[i] == RATTLE_SAMPLE_MISSING) {
                assert_int_equal(m.u.pinion_speed.speed[i], RATTLE_SAMPLE_MISSING);
                assert_int_equal(f.data[2 + 2 * i], 0xFF);
                assert_int_equal(f.data[3 + 2 * i], 0xFF);
                assert_int_equal(sat & (1u << i), 0u);
            } else {
                assert_int_not_equal(m.u.pinion_speed.speed[i], RATTLE_SAMPLE_MISSING);
                check_field("speed", in.speed[i], m.u.pinion_speed.speed[i], sat, 1u << i,
                            &R_SPEED);
            }
        }
        assert_int_equal(sat & ~7u, 0u);
    }
}

static void test_gearbox_state_random(void **state)
{
    (void)state;
    for (int n = 0; n < N_RANDOM; n++) {
        rattle_msg_gearbox_state_t in = {draw(&R_OIL), rnd_below(8) != 0, (uint8_t)rnd_below(4),
                                         rnd_below(2) != 0, rnd_below(2) != 0};
        rattle_can_frame_t f;
        uint32_t sat;
        uint8_t ctr = counter_of[RATTLE_CODEC_SLOT_GEARBOX_STATE]++ & 15u;
        rattle_err_t e = rattle_codec_encode_gearbox_state(&in, ctr, &f, &sat);
        assert_int_equal(e, sat != 0u ? RATTLE_ERR_OVERFLOW : RATTLE_OK);
        assert_int_equal(f.id, 0x0C1);
        assert_memory_equal(&f.data[4], "\0\0\0\0", 4); /* reserved bytes */
        rattle_codec_msg_t m;
        decode_ok(&f, RATTLE_CODEC_SLOT_GEARBOX_STATE, &m);
        const rattle_msg_gearbox_state_t *o = &m.u.gearbox_state;
        assert_int_equal(o->oil_temp_valid, in.oil_temp_valid);
        assert_int_equal(o->trans_state, in.trans_state);
        assert_int_equal(o->clutch_engaged, in.clutch_engaged);
        assert_int_equal(o->idle, in.idle);
        if (in.oil_temp_valid) {
            check_field("oil", in.oil_temp, o->oil_temp, sat, 1u, &R_OIL);
        } else {
            assert_int_equal(sat, 0u);
            assert_int_equal(f.data[2] | (f.data[3] << 8), 0x7FFF);
        }
    }
}

static void test_rattle_status_random(void **state)
{
    (void)state;
    for (int n = 0; n < N_RANDOM; n++) {
        rattle_msg_rattle_status_t in;
        in.pair = (uint8_t)rnd_below(8);
        in.valid = (uint8_t)rnd_below(32);
        in.rattle = rnd_below(2) != 0;
        in.impact_class = (uint8_t)rnd_below(3);
        in.rms_level = draw(&R_RMS);
        in.index = draw(&R_INDEX);
        in.level_db = draw(&R_DB);
        in.v_d = draw(&R_VD);
        in.uncertain = rnd_below(2) != 0;
        in.uncertain_why = (uint8_t)rnd_below(4); /* host-side only: not on the wire */
        rattle_codec_slot_t slot =
            (rattle_codec_slot_t)(RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + in.pair);
        rattle_can_frame_t f;
        uint32_t sat;
        rattle_msg_rattle_status_t sent;
        rattle_err_t e =
            rattle_codec_encode_rattle_status_sent(&in, counter_of[slot]++ & 15u, &f, &sat, &sent);
        assert_int_equal(e, sat != 0u ? RATTLE_ERR_OVERFLOW : RATTLE_OK);
        assert_int_equal(f.id, 0x3C0u + in.pair);
        rattle_codec_msg_t m;
        decode_ok(&f, slot, &m);
        const rattle_msg_rattle_status_t *o = &m.u.rattle_status;
        /* what the encoder says it sent is what a receiver decodes, but the reason of the
         * Uncertain bit, which is not on the wire: the sender's copy keeps it with the flag */
        assert_int_equal(o->uncertain_why, 0u);
        assert_int_equal(sent.uncertain_why, sent.uncertain ? in.uncertain_why : 0u);
        rattle_msg_rattle_status_t dec = *o;
        dec.uncertain_why = sent.uncertain_why;
        assert_memory_equal(&sent, &dec, sizeof(sent));
        assert_int_equal(o->pair, in.pair);
        bool sv = (in.valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u;
        assert_int_equal(o->valid & RATTLE_CODEC_RS_VALID_STATUS,
                         in.valid & RATTLE_CODEC_RS_VALID_STATUS);
        assert_int_equal(o->rattle, sv && in.rattle);
        assert_int_equal(o->impact_class, sv ? in.impact_class : 0);
        if (!sv) {
            assert_int_equal((f.data[1] >> 5) & 3u, 3u); /* ImpactClass NotAvailable on the wire */
        }
        /* Uncertain (bit 63) only qualifies a rattling pair's RMS that is on the wire */
        const bool unc =
            in.uncertain && sv && in.rattle && (o->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u;
        assert_int_equal(o->uncertain, unc);
        assert_int_equal(f.data[7] >> 7, unc ? 1u : 0u);
        n_uncertain += unc ? 1u : 0u;
        const rattle_q16_t ins[4] = {in.rms_level, in.index, in.level_db, in.v_d};
        const rattle_q16_t outs[4] = {o->rms_level, o->index, o->level_db, o->v_d};
        const range_t *rs[4] = {&R_RMS, &R_INDEX, &R_DB, &R_VD};
        const uint8_t vb[4] = {RATTLE_CODEC_RS_VALID_RMS, RATTLE_CODEC_RS_VALID_INDEX,
                               RATTLE_CODEC_RS_VALID_DB, RATTLE_CODEC_RS_VALID_VD};
        if (sv && !in.rattle) {
            /* no rattle: RMS = 0 by the contract, every level valid whatever was given */
            assert_int_equal(o->valid, RATTLE_CODEC_RS_VALID_ALL);
            assert_int_equal(sat, 0u);
            assert_int_equal(o->rms_level, 0);
            assert_int_equal(o->index, 0);
            assert_int_equal(o->v_d, 0);
            assert_int_equal(o->level_db, -13421773); /* -204.8 dB in Q15.16, rounded */
            continue;
        }
        for (int i = 0; i < 4; i++) {
            if ((in.valid & vb[i]) != 0u) {
                check_status_field("rattle status", ins[i], outs[i], (o->valid & vb[i]) != 0u, sat,
                                   1u << i, rs[i], i == 0 || i == 2);
            } else {
                assert_int_equal(o->valid & vb[i], 0u);
                assert_int_equal(outs[i], 0);
                assert_int_equal(sat & (1u << i), 0u);
            }
        }
    }
}

static void test_estimator_status_random(void **state)
{
    (void)state;
    for (int n = 0; n < N_RANDOM; n++) {
        rattle_msg_estimator_status_t in;
        in.state = (uint8_t)rnd_below(4);
        in.valid = (uint8_t)rnd_below(8);
        in.omega_m = draw(&R_SPEED);
        in.delta_omega = draw(&R_SPEED);
        in.quality = draw(&R_QUALITY);
        in.periods = (uint8_t)rnd_below(256);
        rattle_can_frame_t f;
        uint32_t sat;
        rattle_msg_estimator_status_t sent;
        rattle_err_t e = rattle_codec_encode_estimator_status_sent(
            &in, counter_of[RATTLE_CODEC_SLOT_ESTIMATOR_STATUS]++ & 15u, &f, &sat, &sent);
        assert_int_equal(e, sat != 0u ? RATTLE_ERR_OVERFLOW : RATTLE_OK);
        rattle_codec_msg_t m;
        decode_ok(&f, RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, &m);
        const rattle_msg_estimator_status_t *o = &m.u.estimator_status;
        assert_memory_equal(&sent, o, sizeof(sent));
        assert_int_equal(o->state, in.state);
        assert_int_equal(o->periods, in.periods);
        const rattle_q16_t ins[3] = {in.omega_m, in.delta_omega, in.quality};
        const rattle_q16_t outs[3] = {o->omega_m, o->delta_omega, o->quality};
        const range_t *rs[3] = {&R_SPEED, &R_SPEED, &R_QUALITY};
        for (int i = 0; i < 3; i++) {
            if ((in.valid & (1u << i)) != 0u) {
                check_status_field("estimator status", ins[i], outs[i],
                                   (o->valid & (1u << i)) != 0u, sat, 1u << i, rs[i], false);
            } else {
                assert_int_equal(o->valid & (1u << i), 0u);
                assert_int_equal(outs[i], 0);
            }
        }
    }
}

static void test_diagnostics_random(void **state)
{
    (void)state;
    for (int n = 0; n < N_RANDOM; n++) {
        rattle_msg_diagnostics_t in = {(uint32_t)rnd(), (uint32_t)rnd(), (uint32_t)rnd(),
                                       (uint32_t)rnd(), (uint32_t)rnd(), (uint32_t)rnd(),
                                       (uint32_t)rnd()};
        rattle_can_frame_t f;
        uint32_t sat = 1;
        assert_int_equal(rattle_codec_encode_diagnostics(
                             &in, counter_of[RATTLE_CODEC_SLOT_DIAGNOSTICS]++ & 15u, &f, &sat),
                         RATTLE_OK);
        assert_int_equal(sat, 0u);
        rattle_codec_msg_t m;
        decode_ok(&f, RATTLE_CODEC_SLOT_DIAGNOSTICS, &m);
        const rattle_msg_diagnostics_t *o = &m.u.diagnostics;
        assert_int_equal(o->rej_length, in.rej_length & 0xFFu);
        assert_int_equal(o->rej_unknown_id, in.rej_unknown_id & 0xFFu);
        assert_int_equal(o->rej_crc, in.rej_crc & 0xFFu);
        assert_int_equal(o->rej_sequence, in.rej_sequence & 0xFFu);
        assert_int_equal(o->rej_range, in.rej_range & 0xFFu);
        assert_int_equal(o->gaps, in.gaps & 0xFFu);
        assert_int_equal(o->stale, in.stale & 0x0Fu);
    }
}

/* ---- exhaustive raw sweep ---- */
typedef struct {
    const char *name;
    rattle_codec_slot_t slot;
    unsigned start, len;
    bool is_signed;
    range_t r;
    long na;   /* -99999: none */
    int field; /* index into the decoded value accessor */
} field_t;

static rattle_q16_t value_of(const rattle_codec_msg_t *m, int field, bool *valid)
{
    switch (field) {
    case 0:
    case 1:
    case 2:
        *valid = m->u.pinion_speed.speed[field] != RATTLE_SAMPLE_MISSING;
        return m->u.pinion_speed.speed[field];
    case 3:
        *valid = m->u.gearbox_state.oil_temp_valid;
        return m->u.gearbox_state.oil_temp;
    case 4:
        *valid = (m->u.rattle_status.valid & RATTLE_CODEC_RS_VALID_RMS) != 0u;
        return m->u.rattle_status.rms_level;
    case 5:
        *valid = (m->u.rattle_status.valid & RATTLE_CODEC_RS_VALID_INDEX) != 0u;
        return m->u.rattle_status.index;
    case 6:
        *valid = (m->u.rattle_status.valid & RATTLE_CODEC_RS_VALID_DB) != 0u;
        return m->u.rattle_status.level_db;
    case 7:
        *valid = (m->u.rattle_status.valid & RATTLE_CODEC_RS_VALID_VD) != 0u;
        return m->u.rattle_status.v_d;
    case 8:
        *valid = (m->u.estimator_status.valid & RATTLE_CODEC_ES_VALID_OMEGA_M) != 0u;
        return m->u.estimator_status.omega_m;
    case 9:
        *valid = (m->u.estimator_status.valid & RATTLE_CODEC_ES_VALID_DELTA) != 0u;
        return m->u.estimator_status.delta_omega;
    default:
        *valid = (m->u.estimator_status.valid & RATTLE_CODEC_ES_VALID_QUALITY) != 0u;
        return m->u.estimator_status.quality;
    }
}

static const field_t fields[] = {
    {"Speed0", RATTLE_CODEC_SLOT_PINION_SPEED, 16, 16, false, {0.01, 0, 655.34}, 65535, 0},
    {"Speed1", RATTLE_CODEC_SLOT_PINION_SPEED, 32, 16, false, {0.01, 0, 655.34}, 65535, 1},
    {"Speed2", RATTLE_CODEC_SLOT_PINION_SPEED, 48, 16, false, {0.01, 0, 655.34}, 65535, 2},
    {"OilTemp", RATTLE_CODEC_SLOT_GEARBOX_STATE, 16, 16, true, {0.1, -40, 150}, 32767, 3},
    {"RmsLevel",
     RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 5,
     16,
     12,
     false,
     {0.0625, 0, 255.875},
     4095,
     4},
    {"Index", RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 1, 28, 12, false, {0.01, 0, 40.94}, 4095, 5},
    {"LevelDb", RATTLE_CODEC_SLOT_RATTLE_STATUS_0 + 7, 40, 12, true, {0.1, -204.8, 204.6}, 2047, 6},
    {"Vd", RATTLE_CODEC_SLOT_RATTLE_STATUS_0, 52, 11, false, {0.005, 0, 10.23}, 2047, 7},
    {"OmegaM", RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, 16, 16, false, {0.01, 0, 655.34}, 65535, 8},
    {"DeltaOmega", RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, 32, 16, false, {0.01, 0, 655.34}, 65535, 9},
    {"Quality", RATTLE_CODEC_SLOT_ESTIMATOR_STATUS, 48, 8, false, {0.004, 0, 1}, 255, 10},
};

static void base_frame(rattle_codec_slot_t slot, uint8_t counter, rattle_can_frame_t *f)
{
    uint32_t sat;
    if (slot == RATTLE_CODEC_SLOT_PINION_SPEED) {
        rattle_msg_pinion_speed_t m = {(uint8_t)(0x70u | counter), {65536, 2 * 65536, 3 * 65536}};
        assert_int_equal(rattle_codec_encode_pinion_speed(&m, f, &sat), RATTLE_OK);
    } else if (slot == RATTLE_CODEC_SLOT_GEARBOX_STATE) {
        rattle_msg_gearbox_state_t m = {20 * 65536, true, 1, true, false};
        assert_int_equal(rattle_codec_encode_gearbox_state(&m, counter, f, &sat), RATTLE_OK);
    } else if (slot == RATTLE_CODEC_SLOT_ESTIMATOR_STATUS) {
        rattle_msg_estimator_status_t m = {
            1, RATTLE_CODEC_ES_VALID_ALL, 80 * 65536, 12 * 65536, 32768, 9};
        assert_int_equal(rattle_codec_encode_estimator_status(&m, counter, f, &sat), RATTLE_OK);
    } else {
        rattle_msg_rattle_status_t m = {(uint8_t)(slot - RATTLE_CODEC_SLOT_RATTLE_STATUS_0),
                                        RATTLE_CODEC_RS_VALID_ALL,
                                        true,
                                        2,
                                        140 * 65536,
                                        65536,
                                        3 * 65536,
                                        65536 / 2,
                                        false,
                                        0u};
        assert_int_equal(rattle_codec_encode_rattle_status(&m, counter, f, &sat), RATTLE_OK);
    }
}

static rattle_err_t reencode(const rattle_codec_msg_t *m, rattle_can_frame_t *f)
{
    uint32_t sat;
    switch (m->slot) {
    case RATTLE_CODEC_SLOT_PINION_SPEED:
        return rattle_codec_encode_pinion_speed(&m->u.pinion_speed, f, &sat);
    case RATTLE_CODEC_SLOT_GEARBOX_STATE:
        return rattle_codec_encode_gearbox_state(&m->u.gearbox_state, m->counter, f, &sat);
    case RATTLE_CODEC_SLOT_ESTIMATOR_STATUS:
        return rattle_codec_encode_estimator_status(&m->u.estimator_status, m->counter, f, &sat);
    case RATTLE_CODEC_SLOT_DIAGNOSTICS:
        return rattle_codec_encode_diagnostics(&m->u.diagnostics, m->counter, f, &sat);
    default:
        return rattle_codec_encode_rattle_status(&m->u.rattle_status, m->counter, f, &sat);
    }
}

static void test_exhaustive_raw(void **state)
{
    (void)state;
    unsigned n_ok = 0, n_range = 0, n_na = 0;
    double max_err = 0.0;
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
        const field_t *fd = &fields[k];
        for (uint32_t raw = 0; raw < (1u << fd->len); raw++) {
            rattle_can_frame_t f;
            uint8_t ctr = (uint8_t)(raw & 15u);
            base_frame(fd->slot, ctr, &f);
            for (unsigned i = 0; i < fd->len; i++) {
                unsigned bit = fd->start + i;
                f.data[bit / 8] = (uint8_t)((f.data[bit / 8] & ~(1u << (bit % 8))) |
                                            (((raw >> i) & 1u) << (bit % 8)));
            }
            assert_int_equal(
                rattle_e2e_p2_protect(rattle_codec_e2e_config(fd->slot), ctr, f.data, 8),
                RATTLE_OK);
            long sraw =
                fd->is_signed && (raw >> (fd->len - 1)) ? (long)raw - (1L << fd->len) : (long)raw;
            double phys = (double)sraw * fd->r.factor;
            rattle_codec_msg_t m;
            rattle_err_t e = rattle_codec_decode(NULL, &f, &m);
            bool valid;
            if (sraw == fd->na) {
                assert_int_equal(e, RATTLE_OK);
                (void)value_of(&m, fd->field, &valid);
                assert_false(valid);
                n_na++;
            } else if (phys < fd->r.min - 1e-9 || phys > fd->r.max + 1e-9) {
                if (e != (phys < fd->r.min ? RATTLE_ERR_BELOW_MIN : RATTLE_ERR_ABOVE_MAX)) {
                    fail_msg("%s raw %ld: expected range error, got %d", fd->name, sraw, e);
                }
                n_range++;
                continue;
            } else {
                assert_int_equal(e, RATTLE_OK);
                rattle_q16_t v = value_of(&m, fd->field, &valid);
                assert_true(valid);
                double err = fabs((double)v - phys * 65536.0);
                if (err > 0.5 + 1e-6) {
                    fail_msg("%s raw %ld: %d vs %.3f", fd->name, sraw, v, phys * 65536.0);
                }
                max_err = err > max_err ? err : max_err;
                n_ok++;
            }
            rattle_can_frame_t g;
            assert_int_equal(reencode(&m, &g), RATTLE_OK);
            assert_int_equal(g.id, f.id);
            assert_int_equal(g.len, 8);
            if (memcmp(g.data, f.data, 8) != 0) {
                fail_msg("%s raw %ld: re-encoded frame differs", fd->name, sraw);
            }
        }
    }
    printf("exhaustive raw sweep: %u in range (max decode error %.3f Q16 LSB), %u range errors, "
           "%u not-available codes; every decodable frame re-encodes bit-exact\n",
           n_ok, max_err, n_range, n_na);
}

static void test_report(void **state)
{
    (void)state;
    printf("random round trips: %u in-range fields within 0.5 wire LSB + 0.5 Q16 LSB, %u saturated "
           "fields flagged\n",
           checked_in, checked_sat);
    printf("random round trips: %u RattleStatus frames sent with Uncertain = 1\n", n_uncertain);
    assert_true(checked_in > 100000u);
    assert_true(checked_sat > 10000u);
    assert_true(n_uncertain > 1000u);
}

/* RmsLevel helper against double math. */
static void test_rms_level_helper(void **state)
{
    (void)state;
    double max_err = 0.0;
    for (int n = 0; n < 200000; n++) {
        uint64_t x = rnd() >> rnd_below(64);
        unsigned frac = rnd_below(64);
        if (x == 0) {
            continue;
        }
        rattle_q16_t lv;
        assert_int_equal(rattle_codec_rms_level(x, frac, &lv), RATTLE_OK);
        double want = 20.0 * log10(ldexp((double)x, -(int)frac) / 1e-6);
        double err = fabs((double)lv / 65536.0 - want);
        max_err = err > max_err ? err : max_err;
    }
    printf("rattle_codec_rms_level: max error %.3g dB over 200000 random values\n", max_err);
    assert_true(max_err < 3e-6 + 0.5 / 65536.0);
    rattle_q16_t lv = 123;
    assert_int_equal(rattle_codec_rms_level(0, 0, &lv), RATTLE_ERR_DOMAIN);
    assert_int_equal(lv, 0);
    assert_int_equal(rattle_codec_rms_level(1, 64, &lv), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_codec_rms_level(1, 0, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_codec_rms_level(1, 0, &lv), RATTLE_OK); /* 1 m/s^2 = 120 dB */
    assert_true(lv >= 120 * 65536 - 1 && lv <= 120 * 65536 + 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pinion_speed_random),  cmocka_unit_test(test_gearbox_state_random),
        cmocka_unit_test(test_rattle_status_random), cmocka_unit_test(test_estimator_status_random),
        cmocka_unit_test(test_diagnostics_random),   cmocka_unit_test(test_report),
        cmocka_unit_test(test_exhaustive_raw),       cmocka_unit_test(test_rms_level_helper),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
