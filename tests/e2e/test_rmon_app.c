/* Unit test of rattlemon's frame handling (rmon_app, no socket): frames built with the lib codec
 * go through rmon_app_on_frame() at chosen times; every fault must land in exactly its counter,
 * and no status may carry a valid value while an input is stale or the estimator is not valid.
 * Usage: test_rmon_app GEARBOX.ini */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/codec.h"
#include "rattle/advanced/e2e.h"
#include "rmon_app.h"

static int g_fail;

#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            g_fail++;                                                                              \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                            \
            printf(__VA_ARGS__);                                                                   \
            printf("\n");                                                                          \
        }                                                                                          \
    } while (0)

typedef struct src {
    uint8_t seq;
    uint8_t state_ctr;
    uint64_t k; /* sample index */
} src_t;

static void speed_frame(src_t *s, rattle_can_frame_t *f)
{
    rattle_msg_pinion_speed_t m;
    m.seq = s->seq++;
    for (unsigned i = 0; i < 3; i++) {
        double t = (double)(s->k + i) / 1000.0;
        double w = 83.78 + 12.57 * cos(3.0 * 83.78 * t);
        m.speed[i] = (rattle_q16_t)lround(w * 65536.0);
    }
    s->k += 3;
    const rattle_err_t e = rattle_codec_encode_pinion_speed(&m, f, NULL);
    CHECK(e == RATTLE_OK, "encode PinionSpeed: %s", rattle_err_str(e));
}

static void state_frame(src_t *s, rattle_can_frame_t *f)
{
    rattle_msg_gearbox_state_t m;
    memset(&m, 0, sizeof(m));
    m.oil_temp = 70 * 65536;
    m.oil_temp_valid = true;
    m.trans_state = RATTLE_CODEC_TRANS_NEUTRAL;
    m.clutch_engaged = true;
    m.idle = true;
    const rattle_err_t e = rattle_codec_encode_gearbox_state(&m, s->state_ctr, f, NULL);
    CHECK(e == RATTLE_OK, "encode GearboxState: %s", rattle_err_str(e));
    s->state_ctr = (uint8_t)((s->state_ctr + 1u) % 16u);
}

/* Run the nominal stream from *t for dur_ns, ticking every 100 ms; returns the statuses seen
 * valid / invalid through *n_valid, and checks the validity invariant on every tick. */
static void run(rmon_app_t *app, src_t *s, uint64_t *t, uint64_t dur_ns, unsigned *n_valid)
{
    uint64_t end = *t + dur_ns;
    for (; *t < end; *t += 3000000u) {
        rattle_can_frame_t f;
        if ((*t / 3000000u) % 33u == 0u) {
            state_frame(s, &f);
            rmon_app_on_frame(app, &f, *t);
        }
        speed_frame(s, &f);
        rmon_app_on_frame(app, &f, *t);
        if ((*t / 3000000u) % 33u == 32u) {
            rattle_can_frame_t out[RMON_TX_MAX];
            rmon_status_t st;
            unsigned n = rmon_app_tick(app, *t, out, &st);
            CHECK(n == 1u + app->n_pairs, "tick produced %u frames", n);
            bool any = st.est.valid != 0u;
            for (unsigned i = 0; i < st.n_pairs; i++) {
                any = any || st.pairs[i].valid != 0u;
            }
            CHECK(!(any && (st.speed_stale || st.state_stale)), "valid value while stale");
            CHECK(!(any && st.est.state != RATTLE_CODEC_EST_VALID),
                  "valid value while the estimator is not valid");
            if (n_valid != NULL && st.est.valid == RATTLE_CODEC_ES_VALID_ALL &&
                st.pairs[0].valid != 0u) {
                (*n_valid)++;
                CHECK(labs((long)st.est.omega_m - (long)(83.78 * 65536)) < 66000, "omega_m %d off",
                      (int)st.est.omega_m);
            }
        }
    }
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_rmon_app GEARBOX.ini\n");
        return 2;
    }
    static rattle_conf_gearbox_t conf;
    static rmon_app_t app;
    char err[512];
    if (rattle_conf_load(argv[1], &conf, err, sizeof(err)) != RATTLE_OK) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    rmon_app_options_t opt;
    rmon_app_default_options(&opt);
    CHECK(rmon_app_init(&app, &conf, &opt, err, sizeof(err)) == 0, "init: %s", err);
    src_t s = {0, 0, 0};
    uint64_t t = 1000000000u;
    unsigned valid = 0;

    run(&app, &s, &t, 2000000000u, &valid);
    CHECK(valid > 5u, "nominal: %u valid updates in 2 s", valid);
    CHECK(app.c.rx_used == app.c.rx_frames, "nominal: all used");

    /* one of each fault, each in exactly its counter */
    rmon_counters_t c0 = app.c;
    rattle_can_frame_t f;
    speed_frame(&s, &f);
    f.data[0] ^= 0xFFu;
    s.seq--; /* the bad frame does not consume a sequence number */
    s.k -= 3;
    rmon_app_on_frame(&app, &f, t);
    CHECK(app.c.rej_crc == c0.rej_crc + 1u, "crc");
    speed_frame(&s, &f);
    rmon_app_on_frame(&app, &f, t);
    rmon_app_on_frame(&app, &f, t); /* repeated */
    CHECK(app.c.rej_sequence == c0.rej_sequence + 1u, "repeat");
    speed_frame(&s, &f);
    f.len = 4;
    s.seq--; /* rejected before the E2E check: its counter is not consumed */
    s.k -= 3;
    rmon_app_on_frame(&app, &f, t);
    CHECK(app.c.rej_length == c0.rej_length + 1u, "length");
    memset(&f, 0, sizeof(f));
    f.id = 0x0C5;
    f.len = 8;
    rmon_app_on_frame(&app, &f, t);
    CHECK(app.c.rej_unknown_id == c0.rej_unknown_id + 1u, "unknown");
    f.id = 0x123;
    rmon_app_on_frame(&app, &f, t);
    CHECK(app.c.rx_foreign == c0.rx_foreign + 1u && app.c.rej_unknown_id == c0.rej_unknown_id + 1u,
          "foreign frames are not faults");
    state_frame(&s, &f);
    f.data[2] = 0xD0;
    f.data[3] = 0x07; /* 200.0 degC */
    (void)rattle_e2e_p2_protect(rattle_codec_e2e_config(RATTLE_CODEC_SLOT_GEARBOX_STATE),
                                (uint8_t)((s.state_ctr + 15u) % 16u), f.data, f.len);
    rmon_app_on_frame(&app, &f, t);
    CHECK(app.c.rej_range == c0.rej_range + 1u, "range: %llu",
          (unsigned long long)(app.c.rej_range - c0.rej_range));
    s.seq = (uint8_t)(s.seq + 2u); /* two frames lost */
    s.k += 6;
    run(&app, &s, &t, 30000000u, NULL);
    CHECK(app.c.lost_frames == c0.lost_frames + 2u && app.c.gaps == c0.gaps + 1u, "lost");
    /* a sequence jump the receive time does not back (a restarted sender): the first frame is
     * rejected, the next one in order from it resyncs the stream (a gap, losses unknown) */
    s.seq = (uint8_t)(s.seq + 100u);
    run(&app, &s, &t, 30000000u, NULL);
    CHECK(app.c.rej_sequence == c0.rej_sequence + 2u && app.c.gaps == c0.gaps + 2u &&
              app.c.seq_resyncs == c0.seq_resyncs + 1u && app.c.lost_frames == c0.lost_frames + 2u,
          "jump");
    CHECK(app.c.rej_crc == c0.rej_crc + 1u && app.c.rej_length == c0.rej_length + 1u &&
              app.c.rej_range == c0.rej_range + 1u && app.c.stale_speed == c0.stale_speed,
          "no other counter moved");

    /* a receive time a little before the previous one (live: the clock offset is read once per
     * batch) is the same time, not a silence of 584 years: no resync */
    {
        rmon_counters_t c1 = app.c;
        speed_frame(&s, &f);
        rmon_app_on_frame(&app, &f, t - 1000u);
        CHECK(app.c.seq_resyncs == c1.seq_resyncs && app.c.rx_speed == c1.rx_speed + 1u,
              "time a little back: used, no resync");
    }

    /* stale input: 200 ms without PinionSpeed (timeout 50 ms), status invalid meanwhile */
    rattle_can_frame_t out[RMON_TX_MAX];
    rmon_status_t st;
    t += 200000000u;
    (void)rmon_app_tick(&app, t, out, &st);
    CHECK(st.speed_stale && st.est.valid == 0u && st.pairs[0].valid == 0u, "stale -> invalid");
    CHECK(app.c.stale_speed == c0.stale_speed + 1u, "stale counted once");
    valid = 0;
    run(&app, &s, &t, 3000000000u, &valid);
    CHECK(valid > 5u && app.c.stale_speed == c0.stale_speed + 1u, "valid again after stale");

    printf(
        "rmon_app: %llu frames, counters rej_crc %llu rej_sequence %llu rej_length %llu "
        "rej_unknown_id %llu rej_range %llu lost %llu gaps %llu stale %llu/%llu: %d failure(s)\n",
        (unsigned long long)app.c.rx_frames, (unsigned long long)app.c.rej_crc,
        (unsigned long long)app.c.rej_sequence, (unsigned long long)app.c.rej_length,
        (unsigned long long)app.c.rej_unknown_id, (unsigned long long)app.c.rej_range,
        (unsigned long long)app.c.lost_frames, (unsigned long long)app.c.gaps,
        (unsigned long long)app.c.stale_speed, (unsigned long long)app.c.stale_state, g_fail);
    return g_fail == 0 ? 0 : 1;
}
