/* Unit test of the lib bus node (rattle/node.h), without a port: frames built with the codec go
 * through rattle_node_on_frame() at chosen times, rattle_node_run() drives the schedule, and a
 * send callback captures what goes out. Every unused frame must land in exactly one counter; no
 * status may carry a valid value while an input is stale; the published messages must be what a
 * receiver decodes from the frames sent.
 * Usage: test_node TABLE1.ini CONTRACT.ini */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rattle/codec.h"
#include "rattle/node.h"
#include "rattle_conf/gearbox.h"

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

typedef struct sink {
    unsigned n;
    bool refuse;
    rattle_can_frame_t f[64];
    uint32_t t[64];
} sink_t;

static rattle_err_t capture(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    sink_t *s = ctx;
    if (s->refuse) {
        return RATTLE_ERR_CAPACITY;
    }
    s->f[s->n % 64u] = *frame;
    s->t[s->n % 64u] = t_us;
    s->n++;
    return RATTLE_OK;
}

static rattle_conf_gearbox_t g_conf;
static rattle_calib_t g_calib;
static rattle_monitor_config_t g_mc;

static int load(const char *path)
{
    char err[512];
    rattle_diag_t d;
    memset(&g_mc, 0, sizeof(g_mc));
    if (rattle_conf_load(path, &g_conf, err, sizeof(err)) != RATTLE_OK) {
        printf("cannot load %s: %s\n", path, err);
        return -1;
    }
    if (rattle_conf_to_calib(&g_conf, &g_calib, &d) != RATTLE_OK) {
        printf("%s: no calibration image (%s %s)\n", path, rattle_field_str(d.field),
               rattle_err_str(d.why));
        return -1;
    }
    g_mc.calib = &g_calib;
    return 0;
}

static rattle_node_t node;
static sink_t sink;

/* The node on the capture sink, its monitor from mc; false (and a failure) if init refuses. */
static bool start_from(const rattle_monitor_config_t *mc, uint32_t speed_timeout_us)
{
    rattle_node_config_t cfg;
    rattle_node_default_config(&cfg);
    cfg.send = capture;
    cfg.send_ctx = &sink;
    cfg.speed_timeout_us = speed_timeout_us;
    memset(&sink, 0, sizeof(sink));
    rattle_diag_t d;
    const bool ok = rattle_node_init(&node, &cfg, mc, (uint8_t)g_conf.n_pairs, &d) == RATTLE_OK;
    CHECK(ok, "init");
    return ok;
}

static void start(uint32_t speed_timeout_us)
{
    (void)start_from(&g_mc, speed_timeout_us);
}

typedef struct src {
    uint8_t seq;
    uint8_t state_ctr;
    uint64_t k;
    double delta; /* rad/s amplitude */
} src_t;

static void speed_frame(src_t *s, rattle_can_frame_t *f)
{
    rattle_msg_pinion_speed_t m;
    m.seq = s->seq++;
    for (unsigned i = 0; i < 3; i++) {
        double t = (double)(s->k + i) / 1000.0;
        double w = 83.78 + s->delta * cos(3.0 * 83.78 * t);
        m.speed[i] = (rattle_q16_t)lround(w * 65536.0);
    }
    s->k += 3;
    CHECK(rattle_codec_encode_pinion_speed(&m, f, NULL) == RATTLE_OK, "encode speed");
}

static void state_frame(src_t *s, rattle_can_frame_t *f)
{
    rattle_msg_gearbox_state_t m = {.oil_temp = 70 * 65536,
                                    .oil_temp_valid = true,
                                    .trans_state = RATTLE_CODEC_TRANS_NEUTRAL,
                                    .clutch_engaged = true,
                                    .idle = true};
    CHECK(rattle_codec_encode_gearbox_state(&m, s->state_ctr, f, NULL) == RATTLE_OK, "encode");
    s->state_ctr = (uint8_t)((s->state_ctr + 1u) % 16u);
}

/* Sum of the counters a frame of the input block lands in (used or one rejection). */
static uint32_t landed(const rattle_node_counters_t *c)
{
    return c->rx_used + c->rej_length + c->rej_unknown_id + c->rej_crc + c->rej_sequence +
           c->rej_range;
}

/* The published messages are what a receiver decodes from the last frames sent. */
static void check_published(void)
{
    const unsigned per = 1u + node.n_pairs;
    unsigned first = sink.n;
    for (unsigned k = 1u; k <= per + 1u && k <= sink.n; k++) {
        if (sink.f[(sink.n - k) % 64u].id == RATTLE_CAN_ID_ESTIMATOR_STATUS) {
            first = sink.n - k; /* the last status task's frames (a Diagnostics may follow) */
            break;
        }
    }
    if (sink.refuse || first + per > sink.n) {
        return;
    }
    for (unsigned i = 0; i < per; i++) {
        const rattle_can_frame_t *f = &sink.f[(first + i) % 64u];
        rattle_codec_msg_t m;
        CHECK(rattle_codec_decode(NULL, f, &m) == RATTLE_OK, "sent frame decodes");
        if (i == 0u) {
            CHECK(memcmp(&m.u.estimator_status, &node.est, sizeof(node.est)) == 0,
                  "published EstimatorStatus = decoded frame");
        } else {
            CHECK(memcmp(&m.u.rattle_status, &node.status[i - 1u], sizeof(node.status[0])) == 0,
                  "published RattleStatus_%u = decoded frame", i - 1u);
        }
    }
}

/* Nominal stream from *t for dur_us (GearboxState every 99 ms unless no_state), the schedule
 * run before every frame; checks the stale invariant and the published messages per task. */
static void run(src_t *s, uint32_t *t, uint32_t dur_us, bool no_state)
{
    const uint32_t end = *t + dur_us;
    for (; (int32_t)(end - *t) > 0; *t += 3000u) {
        rattle_can_frame_t f;
        const uint32_t runs = node.c.status_runs;
        rattle_node_run(&node, *t);
        if (node.c.status_runs != runs) {
            check_published();
            const bool stale = node.speed_stale || node.state_stale;
            bool any = node.est.valid != 0u;
            for (unsigned i = 0; i < node.n_pairs; i++) {
                any = any || node.status[i].valid != 0u;
            }
            CHECK(!(any && stale), "valid value while stale");
        }
        if (!no_state && (s->k / 3u) % 33u == 0u) {
            state_frame(s, &f);
            rattle_node_on_frame(&node, &f, *t);
        }
        speed_frame(s, &f);
        rattle_node_on_frame(&node, &f, *t);
    }
}

static void test_init_errors(void)
{
    rattle_node_t n;
    rattle_node_config_t cfg;
    rattle_node_default_config(&cfg);
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_NULL, "send NULL");
    cfg.send = capture;
    cfg.send_ctx = &sink;
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 0u, NULL) == RATTLE_ERR_CAPACITY, "0 pairs");
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 9u, NULL) == RATTLE_ERR_CAPACITY, "9 pairs");
    cfg.status_period_us = 0u;
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_BELOW_MIN, "period 0");
    cfg.status_period_us = 100000u;
    cfg.diag_period_us = 50000u;
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_INCONSISTENT, "diag < status");
    cfg.diag_period_us = 1000000u;
    cfg.state_timeout_us = (1u << 30) + 1u;
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_ABOVE_MAX, "timeout 2^30+1");
}

/* Every unused frame in exactly one counter; foreign frames ignored. */
static void test_routing(void)
{
    start(RATTLE_NODE_SPEED_TIMEOUT_US);
    src_t s = {.delta = 12.57};
    uint32_t t = 1000u;
    run(&s, &t, 300000u, false);
    rattle_can_frame_t f;
    rattle_node_counters_t c = node.c;
    speed_frame(&s, &f);
    f.id = 0x3C0u; /* an output of the contract: outside the input block */
    rattle_node_on_frame(&node, &f, t);
    CHECK(node.c.rx_foreign == c.rx_foreign + 1u && node.c.rx_frames == c.rx_frames, "foreign");
    f.id = 0x0C5u; /* reserved in the block */
    rattle_node_on_frame(&node, &f, t);
    CHECK(node.c.rej_unknown_id == c.rej_unknown_id + 1u, "unknown id");
    speed_frame(&s, &f);
    f.len = 6u;
    rattle_node_on_frame(&node, &f, t);
    CHECK(node.c.rej_length == c.rej_length + 1u, "length");
    speed_frame(&s, &f);
    f.data[0] ^= 0x5Au;
    rattle_node_on_frame(&node, &f, t);
    CHECK(node.c.rej_crc == c.rej_crc + 1u, "crc");
    state_frame(&s, &f);
    rattle_node_on_frame(&node, &f, t);
    rattle_node_on_frame(&node, &f, t); /* the same GearboxState again: repeated */
    CHECK(node.c.rej_sequence == c.rej_sequence + 1u, "repeated");
    CHECK(landed(&node.c) - landed(&c) == node.c.rx_frames - c.rx_frames,
          "every frame of the block counted once: %u landed, %u frames",
          landed(&node.c) - landed(&c), node.c.rx_frames - c.rx_frames);
    /* two PinionSpeed frames skipped: lost, with the three rejected above (their numbers never
     * arrived in a used frame): five, counted exactly, one gap event */
    s.seq = (uint8_t)(s.seq + 2u);
    s.k += 6u;
    c = node.c;
    speed_frame(&s, &f);
    rattle_node_on_frame(&node, &f, t + 9000u);
    CHECK(node.c.lost_frames == c.lost_frames + 5u, "lost %u", node.c.lost_frames - c.lost_frames);
    CHECK(node.c.gaps == c.gaps + 1u, "gap event");
}

/* Staleness: a GearboxState outage > 500 ms is one stale event; nothing valid meanwhile (run()
 * checks); the input revives. A refused send is counted, never retried. */
static void test_stale_and_send(void)
{
    start(RATTLE_NODE_SPEED_TIMEOUT_US);
    src_t s = {.delta = 12.57};
    uint32_t t = 5000u;
    run(&s, &t, 2000000u, false);
    CHECK(node.est.valid != 0u, "estimator valid after 2 s");
    const rattle_node_counters_t c = node.c;
    run(&s, &t, 800000u, true);
    CHECK(node.c.stale_state == c.stale_state + 1u, "one stale event");
    CHECK(node.state_stale && node.gearbox.trans_state == RATTLE_CODEC_TRANS_INVALID,
          "stale state published invalid");
    run(&s, &t, 300000u, false);
    CHECK(!node.state_stale, "revived");
    sink.refuse = true;
    const rattle_node_counters_t d = node.c;
    run(&s, &t, 200000u, false);
    CHECK(node.c.tx_errors - d.tx_errors == (node.c.status_runs - d.status_runs) * 2u,
          "refused frames counted: %u errors in %u runs", node.c.tx_errors - d.tx_errors,
          node.c.status_runs - d.status_runs);
    CHECK(node.c.tx_frames == d.tx_frames, "nothing counted as sent");
    sink.refuse = false;
    /* an input break: every fresh input turns stale, one gap more than the stale ones */
    const rattle_node_counters_t e = node.c;
    rattle_node_restart(&node);
    CHECK(node.speed_stale && node.state_stale, "restart: inputs stale");
    CHECK(node.c.stale_speed == e.stale_speed + 1u && node.c.stale_state == e.stale_state + 1u,
          "restart counted");
}

/* The schedule: one status run per 100 ms boundary and a Diagnostics every tenth, across the
 * wrap of the 32-bit us clock; counters wrap too (documented). */
static void test_schedule_wrap(void)
{
    start(RATTLE_NODE_SPEED_TIMEOUT_US);
    src_t s = {.delta = 12.57};
    uint32_t t = UINT32_MAX - 1500000u; /* the clock wraps 1.5 s in */
    const uint32_t t0 = t;
    run(&s, &t, 3000000u, false);
    const uint32_t runs = node.c.status_runs;
    /* first run 100 ms after the first frame; the last due at or before the last frame */
    const uint32_t expect = (uint32_t)((t - 3000u - t0) / 100000u);
    CHECK(runs == expect, "status runs %u, expected %u", runs, expect);
    const uint32_t diags = node.c.tx_frames - runs * (1u + node.n_pairs);
    CHECK(diags == runs / 10u, "diagnostics %u for %u runs", diags, runs);
    CHECK(sink.t[(sink.n - 1u) % 64u] == t0 + runs * 100000u, "task time of the last frame");
    node.c.rx_foreign = UINT32_MAX;
    rattle_can_frame_t f = {.id = 0x123u, .len = 8u};
    rattle_node_on_frame(&node, &f, t);
    CHECK(node.c.rx_foreign == 0u, "counters wrap modulo 2^32");
}

/* The contract's pairs (contract.ini): a pair that does not rattle with fresh inputs is sent
 * with RMS = 0 (RmsLevel 0, LevelDb -204.8 dB, all valid); a saturated index as not available. */
static void test_contract_pairs(void)
{
    start(RATTLE_NODE_SPEED_TIMEOUT_US);
    src_t s = {.delta = 12.57};
    uint32_t t = 0u;
    run(&s, &t, 3000000u, false);
    CHECK(node.n_pairs == 3u, "contract.ini: 3 pairs");
    const rattle_msg_rattle_status_t *q = &node.status[2];
    CHECK(q->valid == RATTLE_CODEC_RS_VALID_ALL && !q->rattle, "quiet pair valid, no rattle");
    CHECK(q->rms_level == 0 && q->index == 0 && q->v_d == 0 && q->level_db == -13421773,
          "quiet pair levels %d %d %d %d", q->rms_level, q->index, q->level_db, q->v_d);
    const rattle_msg_rattle_status_t *x = &node.status[1];
    CHECK(x->rattle && (x->valid & RATTLE_CODEC_RS_VALID_INDEX) == 0u &&
              (x->valid & RATTLE_CODEC_RS_VALID_RMS) != 0u,
          "saturated index not available, RMS valid (valid 0x%x)", x->valid);
}

/* The API's remaining contracts: NULL arguments, the calibration path, IDs beyond 11 bits in the
 * input block's low bits, and a clock jump of more than 1000 status periods (bounded work). */
static void test_api_edges(void)
{
    rattle_node_default_config(NULL); /* no effect, no crash */
    rattle_node_t n;
    rattle_node_config_t cfg;
    rattle_node_default_config(&cfg);
    cfg.send = capture;
    cfg.send_ctx = &sink;
    CHECK(rattle_node_init(NULL, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_NULL, "node NULL");
    CHECK(rattle_node_init(&n, NULL, &g_mc, 1u, NULL) == RATTLE_ERR_NULL, "cfg NULL");
    CHECK(rattle_node_init(&n, &cfg, NULL, 1u, NULL) == RATTLE_ERR_NULL, "monitor config NULL");
    cfg.speed_timeout_us = 0u;
    CHECK(rattle_node_init(&n, &cfg, &g_mc, 1u, NULL) == RATTLE_ERR_BELOW_MIN, "timeout 0");

    /* the ECU's path: the monitor from the sealed calibration image */
    rattle_calib_t calib;
    rattle_diag_t d;
    CHECK(rattle_conf_to_calib(NULL, &calib, &d) == RATTLE_ERR_NULL, "conf NULL");
    CHECK(rattle_conf_to_calib(&g_conf, NULL, &d) == RATTLE_ERR_NULL, "image NULL");
    rattle_conf_gearbox_t bad = g_conf;
    bad.n_pairs = 0u;
    CHECK(rattle_conf_to_calib(&bad, &calib, &d) == RATTLE_ERR_CAPACITY, "0 pairs");
    bad.n_pairs = RATTLE_CALIB_MAX_PAIRS + 1u;
    CHECK(rattle_conf_to_calib(&bad, &calib, &d) == RATTLE_ERR_CAPACITY, "9 pairs");
    CHECK(rattle_conf_to_calib(&g_conf, &calib, &d) == RATTLE_OK, "calibration image");
    rattle_monitor_config_t mc;
    memset(&mc, 0, sizeof(mc));
    mc.calib = &calib;
    if (!start_from(&mc, RATTLE_NODE_SPEED_TIMEOUT_US)) {
        return;
    }

    /* an ID of the input block's low 11 bits but wider than 11 bits is not an input */
    src_t src = {.delta = 12.57};
    rattle_can_frame_t f;
    speed_frame(&src, &f);
    f.id = 0x10C0u;
    const rattle_node_counters_t before = node.c;
    rattle_node_on_frame(&node, &f, 1000u);
    CHECK(node.c.rx_used == before.rx_used, "a 29-bit ID used");
    CHECK(landed(&node.c) + node.c.rx_foreign == landed(&before) + before.rx_foreign + 1u,
          "a 29-bit ID in no counter");

    /* a clock jump of 200 s: at most 1000 status runs, then the schedule restarts from now */
    uint32_t t = 2000u;
    speed_frame(&src, &f);
    rattle_node_on_frame(&node, &f, t);
    const uint32_t runs = node.c.status_runs;
    t += 200000000u;
    rattle_node_run(&node, t);
    CHECK(node.c.status_runs - runs == 1000u, "clock jump: %u status runs",
          (unsigned)(node.c.status_runs - runs));
    CHECK(node.next_status == t + RATTLE_NODE_STATUS_PERIOD_US, "schedule restarts from now");
}

/* A careless integrator: NULL arguments, a zeroed node never initialized, a node whose init
 * refused its calibration (bad CRC) driven anyway: nothing happens and nothing is sent; a
 * monitor that refuses the samples (forced) leaves the speed input unrefreshed and the
 * EstimatorStatus not valid. */
static void test_guards(void)
{
    src_t s = {.delta = 12.57};
    rattle_can_frame_t f;
    speed_frame(&s, &f);
    rattle_node_on_frame(NULL, &f, 1000u);
    rattle_node_run(NULL, 1000u);
    rattle_node_status_task(NULL, 1000u);
    rattle_node_diag_task(NULL, 1000u);
    rattle_node_check_stale(NULL, 1000u);
    rattle_node_restart(NULL);
    static rattle_node_t bad; /* zeroed, never initialized */
    static rattle_calib_t broken;
    memset(&sink, 0, sizeof(sink));
    for (unsigned pass = 0u; pass < 2u; pass++) {
        if (pass == 1u) { /* init refuses the image: the node stays uninitialized */
            broken = g_calib;
            broken.crc ^= 1u;
            rattle_monitor_config_t mc = {.calib = &broken};
            rattle_node_config_t cfg;
            rattle_node_default_config(&cfg);
            cfg.send = capture;
            cfg.send_ctx = &sink;
            CHECK(rattle_node_init(&bad, &cfg, &mc, (uint8_t)g_conf.n_pairs, NULL) ==
                      RATTLE_ERR_CRC,
                  "bad CRC refused");
        }
        for (uint32_t t = 1000u; t < 400000u; t += 3000u) {
            rattle_node_run(&bad, t);
            speed_frame(&s, &f);
            rattle_node_on_frame(&bad, &f, t);
        }
        rattle_node_status_task(&bad, 500000u);
        rattle_node_diag_task(&bad, 500000u);
        rattle_node_check_stale(&bad, 500000u);
        rattle_node_restart(&bad);
        const uint32_t cnt = 1u;
        CHECK(rattle_node_on_edges(&bad, &cnt, 1u, 500000u) == RATTLE_ERR_STATE, "edges refused");
        CHECK(sink.n == 0u && bad.c.rx_frames == 0u && bad.c.status_runs == 0u &&
                  bad.c.gaps == 0u && !bad.started,
              "pass %u: uninitialized node did something: %u frames sent", pass, sink.n);
    }
    /* an initialized node: a NULL frame is ignored, not counted */
    start(RATTLE_NODE_SPEED_TIMEOUT_US);
    rattle_node_on_frame(&node, NULL, 1000u);
    CHECK(node.c.rx_frames == 0u && node.c.rx_foreign == 0u && !node.started, "NULL frame");
    /* the monitor refuses the samples (forced): the speed input is not refreshed, the
     * EstimatorStatus (its est error handled) carries nothing valid */
    node.mon.initialized = 0u;
    uint32_t t = 1000u;
    for (; t < 300000u; t += 3000u) {
        rattle_node_run(&node, t);
        speed_frame(&s, &f);
        rattle_node_on_frame(&node, &f, t);
    }
    CHECK(node.c.rx_used > 0u && !node.have_speed, "refused samples refreshed the input");
    CHECK(node.c.status_runs > 0u && node.est.valid == 0u && node.est.state == 0u,
          "EstimatorStatus from a refused estimate: valid %u state %u", node.est.valid,
          node.est.state);
}

/* A clock that goes back (rewound by 1 s, or restarted at 0): counted once in clock_back, the
 * node restarts and its schedule goes on at the new time (status frames keep coming, the
 * estimator re-settles); a frame stamped 2 ms before the last run(now) is jitter. */
static void test_clock_back(void)
{
    const uint32_t rewind[2] = {1000000u, 0u}; /* 0: the clock restarts at 0 */
    for (unsigned k = 0u; k < 2u; k++) {
        start(RATTLE_NODE_SPEED_TIMEOUT_US);
        src_t s = {.delta = 12.57};
        uint32_t t = 5000000u;
        run(&s, &t, 2000000u, false);
        CHECK(node.est.valid != 0u, "estimator valid after 2 s");
        rattle_can_frame_t f;
        rattle_node_run(&node, t + 2000u);
        speed_frame(&s, &f);
        rattle_node_on_frame(&node, &f, t); /* jitter */
        t += 3000u;
        CHECK(node.c.clock_back == 0u && node.have_speed && !node.speed_stale, "jitter");
        const rattle_node_counters_t c = node.c;
        t = (rewind[k] != 0u) ? t - rewind[k] : 0u;
        run(&s, &t, 2000000u, false);
        const uint32_t runs = node.c.status_runs - c.status_runs;
        CHECK(node.c.clock_back == 1u, "clock back %u counted %u", k, node.c.clock_back);
        CHECK(node.c.gaps > c.gaps && node.c.stale_speed == c.stale_speed + 1u,
              "clock back: a restart");
        CHECK(runs >= 19u && runs <= 20u, "clock back %u: %u status runs in 2 s", k, runs);
        CHECK(node.est.valid != 0u && !node.speed_stale && !node.state_stale,
              "clock back %u: valid again", k);
    }
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        printf("usage: %s TABLE1.ini CONTRACT.ini\n", argv[0]);
        return 2;
    }
    if (load(argv[1]) != 0) {
        return 2;
    }
    test_init_errors();
    test_routing();
    test_stale_and_send();
    test_schedule_wrap();
    test_api_edges();
    test_guards();
    test_clock_back();
    if (load(argv[2]) != 0) {
        return 2;
    }
    test_contract_pairs();
    printf("%s: %d failure(s)\n", argv[0], g_fail);
    return g_fail != 0 ? 1 : 0;
}
