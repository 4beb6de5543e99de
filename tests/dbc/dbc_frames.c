/* Writes frames produced by the C codec, with the physical values the C side means, as JSON lines
 * for crosscheck.js (which decodes the same frames with the third-party DBC parser candied).
 *   line 1: {"meta":[{id,name,cycle_ms,max_delta,data_ids}...]}   (contract metadata of the C API)
 *   then:   {"id":N,"data":[8 bytes],"sig":{"Name":{"x":input,"v":decoded,"sat":0|1}|null,...}}
 * x is the value given to the encoder, v the value the C decoder returns (null = not available,
 * missing or invalid), sat = the encoder reported saturation for that field. Every signal of the
 * DBC must appear; crosscheck.js fails on a signal the C side does not describe.
 * Usage: dbc_frames [frames-per-message] */
#include <stdio.h>
#include <stdlib.h>

#include "rattle/codec.h"

static unsigned long long rng = 0x2545F4914F6CDD1Dull;
static unsigned long long rnd(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return rng * 2685821657736338717ull;
}
static unsigned below(unsigned n)
{
    return (unsigned)(rnd() % n);
}

/* a Q16 value: mostly uniform in [lo, hi], sometimes up to 10 % outside (saturation) */
static rattle_q16_t draw(double lo, double hi)
{
    double span = hi - lo;
    double x = below(8) == 0 ? lo - 0.1 * span + 1.2 * span * (double)below(1000000) / 1e6
                             : lo + span * (double)below(1000001) / 1e6;
    return (rattle_q16_t)(x * 65536.0);
}

static double q(rattle_q16_t v)
{
    return (double)v / 65536.0;
}

static int first;
static void begin(const rattle_can_frame_t *f)
{
    printf("{\"id\":%u,\"data\":[", (unsigned)f->id);
    for (unsigned i = 0; i < 8; i++) {
        printf("%s%u", i ? "," : "", f->data[i]);
    }
    printf("],\"sig\":{");
    first = 1;
}
static void sig_int(const char *name, long x, long v)
{
    printf("%s\"%s\":{\"x\":%ld,\"v\":%ld,\"sat\":0}", first ? "" : ",", name, x, v);
    first = 0;
}
static void sig_q(const char *name, bool valid, rattle_q16_t x, rattle_q16_t v, bool sat)
{
    if (!valid) {
        printf("%s\"%s\":null", first ? "" : ",", name);
    } else {
        printf("%s\"%s\":{\"x\":%.9f,\"v\":%.9f,\"sat\":%d}", first ? "" : ",", name, q(x), q(v),
               sat ? 1 : 0);
    }
    first = 0;
}
static void end(void)
{
    printf("}}\n");
}

static void need(rattle_err_t e, const char *what)
{
    if (e != RATTLE_OK && e != RATTLE_ERR_OVERFLOW) {
        fprintf(stderr, "dbc_frames: %s: %s\n", what, rattle_err_str(e));
        exit(1);
    }
}

static void common(const rattle_can_frame_t *f)
{
    sig_int("Crc", f->data[0], f->data[0]);
    sig_int("Counter", f->data[1] & 15, f->data[1] & 15);
}

int main(int argc, char **argv)
{
    unsigned n = argc > 1 ? (unsigned)strtoul(argv[1], NULL, 10) : 2000u;
    printf("{\"meta\":[");
    for (unsigned s = 0; s < RATTLE_CODEC_SLOT_COUNT; s++) {
        const rattle_e2e_p2_config_t *c = rattle_codec_e2e_config((rattle_codec_slot_t)s);
        rattle_codec_rx_t rx;
        need(rattle_codec_rx_init(&rx), "rx_init");
        printf("%s{\"id\":%u,\"name\":\"%s\",\"cycle_ms\":%u,\"max_delta\":%u,\"data_ids\":[",
               s ? "," : "", (unsigned)rattle_codec_id_of((rattle_codec_slot_t)s),
               rattle_codec_name((rattle_codec_slot_t)s),
               (unsigned)rattle_codec_cycle_ms((rattle_codec_slot_t)s), rx.e2e[s].max_delta);
        for (unsigned i = 0; i < 16; i++) {
            printf("%s%u", i ? "," : "", c->data_id_list[i]);
        }
        printf("]}");
    }
    printf("]}\n");
    rattle_can_frame_t f;
    rattle_codec_msg_t d;
    uint32_t sat;
    for (unsigned k = 0; k < n; k++) {
        uint8_t ctr = (uint8_t)(k & 15u);
        /* PinionSpeed */
        rattle_msg_pinion_speed_t ps;
        ps.seq = (uint8_t)below(256);
        for (unsigned i = 0; i < 3; i++) {
            ps.speed[i] = below(10) == 0 ? RATTLE_SAMPLE_MISSING : draw(0.0, 655.34);
        }
        need(rattle_codec_encode_pinion_speed(&ps, &f, &sat), "encode PinionSpeed");
        need(rattle_codec_decode(NULL, &f, &d), "decode PinionSpeed");
        begin(&f);
        common(&f);
        sig_int("SpeedSeq", ps.seq >> 4, d.u.pinion_speed.seq >> 4);
        const char *sn[3] = {"Speed0", "Speed1", "Speed2"};
        for (unsigned i = 0; i < 3; i++) {
            sig_q(sn[i], ps.speed[i] != RATTLE_SAMPLE_MISSING, ps.speed[i],
                  d.u.pinion_speed.speed[i], (sat >> i) & 1u);
        }
        end();
        /* GearboxState */
        rattle_msg_gearbox_state_t gs = {draw(-40.0, 150.0), below(8) != 0, (uint8_t)below(4),
                                         below(2) != 0, below(2) != 0};
        need(rattle_codec_encode_gearbox_state(&gs, ctr, &f, &sat), "encode GearboxState");
        need(rattle_codec_decode(NULL, &f, &d), "decode GearboxState");
        begin(&f);
        common(&f);
        sig_int("TransState", gs.trans_state, d.u.gearbox_state.trans_state);
        sig_int("ClutchEngaged", gs.clutch_engaged, d.u.gearbox_state.clutch_engaged);
        sig_int("Idle", gs.idle, d.u.gearbox_state.idle);
        sig_q("OilTemp", gs.oil_temp_valid, gs.oil_temp, d.u.gearbox_state.oil_temp, sat & 1u);
        end();
        /* RattleStatus_i */
        rattle_msg_rattle_status_t rs;
        rs.pair = (uint8_t)below(8);
        rs.valid = (uint8_t)(below(4) == 0 ? below(32) : RATTLE_CODEC_RS_VALID_ALL);
        rs.rattle = below(2) != 0;
        rs.impact_class = (uint8_t)below(3);
        rs.rms_level = draw(0.0, 255.875);
        rs.index = draw(0.0, 40.94);
        rs.level_db = draw(-204.8, 204.6);
        rs.v_d = draw(0.0, 10.23);
        rs.uncertain = below(2) != 0;
        need(rattle_codec_encode_rattle_status(&rs, ctr, &f, &sat), "encode RattleStatus");
        need(rattle_codec_decode(NULL, &f, &d), "decode RattleStatus");
        const rattle_msg_rattle_status_t *o = &d.u.rattle_status;
        bool sv = (rs.valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u;
        begin(&f);
        common(&f);
        sig_int("StatusValid", sv, (o->valid & RATTLE_CODEC_RS_VALID_STATUS) != 0u);
        /* an invalid status travels as flag 0 and class NotAvailable (3) */
        sig_int("RattleFlag", sv && rs.rattle, o->rattle);
        sig_int("ImpactClass", sv ? rs.impact_class : 3, sv ? o->impact_class : 3);
        /* the contract (rattle/codec.h): a valid status without rattle means RMS = 0 (levels 0
         * and -204.8 dB, sent valid); a value outside its range travels as not available */
        const bool no_rattle = sv && !rs.rattle;
        const char *rs_name[4] = {"RmsLevel", "Index", "LevelDb", "Vd"};
        const rattle_q16_t rs_in[4] = {rs.rms_level, rs.index, rs.level_db, rs.v_d};
        const rattle_q16_t rs_out[4] = {o->rms_level, o->index, o->level_db, o->v_d};
        const rattle_q16_t rs_zero[4] = {0, 0, (rattle_q16_t)(-2048 * 65536 / 10), 0};
        for (unsigned i = 0; i < 4u; i++) {
            const bool given = (rs.valid & (RATTLE_CODEC_RS_VALID_RMS << i)) != 0u;
            const bool wire = no_rattle || (given && ((sat >> i) & 1u) == 0u);
            /* below the floor of RmsLevel / LevelDb: the floor (checked as a saturation) */
            const bool floor = !no_rattle && (i % 2u == 0u) && rs_in[i] < rs_zero[i];
            sig_q(rs_name[i], wire || (given && floor), no_rattle ? rs_zero[i] : rs_in[i],
                  rs_out[i], floor);
        }
        /* Uncertain qualifies a rattling pair's RmsLevel that is on the wire (below the floor it
         * is sent as the floor, not saturated) */
        const bool rms_wire = (rs.valid & RATTLE_CODEC_RS_VALID_RMS) != 0u && (sat & 1u) == 0u;
        sig_int("Uncertain", rs.uncertain && sv && rs.rattle && rms_wire, o->uncertain);
        end();
        /* EstimatorStatus */
        rattle_msg_estimator_status_t es;
        es.state = (uint8_t)below(4);
        es.valid = (uint8_t)(below(4) == 0 ? below(8) : RATTLE_CODEC_ES_VALID_ALL);
        es.omega_m = draw(0.0, 655.34);
        es.delta_omega = draw(0.0, 655.34);
        es.quality = draw(0.0, 1.0);
        es.periods = (uint8_t)below(256);
        need(rattle_codec_encode_estimator_status(&es, ctr, &f, &sat), "encode EstimatorStatus");
        need(rattle_codec_decode(NULL, &f, &d), "decode EstimatorStatus");
        const rattle_msg_estimator_status_t *eo = &d.u.estimator_status;
        begin(&f);
        common(&f);
        sig_int("EstState", es.state, eo->state);
        /* a value outside its range travels as not available (the contract) */
        sig_q("OmegaM", (es.valid & RATTLE_CODEC_ES_VALID_OMEGA_M) != 0u && (sat & 1u) == 0u,
              es.omega_m, eo->omega_m, false);
        sig_q("DeltaOmega", (es.valid & RATTLE_CODEC_ES_VALID_DELTA) != 0u && (sat & 2u) == 0u,
              es.delta_omega, eo->delta_omega, false);
        sig_q("Quality", (es.valid & RATTLE_CODEC_ES_VALID_QUALITY) != 0u && (sat & 4u) == 0u,
              es.quality, eo->quality, false);
        sig_int("Periods", es.periods, eo->periods);
        end();
        /* Diagnostics */
        rattle_msg_diagnostics_t dg = {(uint32_t)rnd(), (uint32_t)rnd(), (uint32_t)rnd(),
                                       (uint32_t)rnd(), (uint32_t)rnd(), (uint32_t)rnd(),
                                       (uint32_t)rnd()};
        need(rattle_codec_encode_diagnostics(&dg, ctr, &f, &sat), "encode Diagnostics");
        need(rattle_codec_decode(NULL, &f, &d), "decode Diagnostics");
        const rattle_msg_diagnostics_t *go = &d.u.diagnostics;
        begin(&f);
        common(&f);
        sig_int("RejLength", (long)(dg.rej_length & 0xFFu), (long)go->rej_length);
        sig_int("RejUnknownId", (long)(dg.rej_unknown_id & 0xFFu), (long)go->rej_unknown_id);
        sig_int("RejCrc", (long)(dg.rej_crc & 0xFFu), (long)go->rej_crc);
        sig_int("RejSequence", (long)(dg.rej_sequence & 0xFFu), (long)go->rej_sequence);
        sig_int("RejRange", (long)(dg.rej_range & 0xFFu), (long)go->rej_range);
        sig_int("Gaps", (long)(dg.gaps & 0xFFu), (long)go->gaps);
        sig_int("StaleEvents", (long)(dg.stale & 0x0Fu), (long)go->stale);
        end();
    }
    return 0;
}
