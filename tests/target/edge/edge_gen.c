/* Host program, run at build time: records the edge replay's stream and the host build of lib's
 * run of it.  usage: edge_gen <edge_stream.c> <edge_expected.txt>
 *
 * The stream (tests/edge/edge_wheel.h, deterministic): a 60-2 wheel with pitch errors of up to
 * +-0.1 deg and a runout of 0.3 %, 50 ns timing jitter, a 16 MHz timer that wraps after 1.05 s,
 * a 6-cylinder 4-stroke at 800 rpm (83.8 rad/s) with a slow drift and wander, order 3 of 10 rad/s
 * plus order 6 and order 1.5 nuisances from 3 s on, pitch learning on (no firing) until 2.7 s,
 * and from 5 s on one bad-stream event every 1.5 s: a duplicate, a backwards timestamp, an extra
 * edge, a lost edge, a stopped timer, an edge in the reference gap, and 0.5 s without edges (the
 * timeout of rattle_edge_idle()). One main-loop pass per millisecond.
 *
 * The host run plays the script straight into lib (each pass's edges in one rattle_edge_push(),
 * then rattle_edge_idle()); the target plays it through the capture interrupt and the ring.
 * Exits non-zero if the host run did not reach valid outputs or missed one of the events: the
 * comparison would then prove less than it claims. */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "edge_report.h"
#include "edge_stream.h"
#include "edge_wheel.h"

#define CLOCK   16000000.0
#define COUNT0  0xFF000000u
#define T_END   15.8
#define MAX_REC 40000u

static const rattle_edge_config_t cfg = {
    .clock_hz = 16000000u,
    .teeth = 60u,
    .gap = 2u,
    .cylinders = 6u,
    .strokes = 4u,
    .speed_min = 20 << 16,
    .speed_max = 400 << 16,
    .win_blocks = 2u,
    .settle_blocks = 3u,
    .learn_shift = 3u,
};

static es_rec_t rec[MAX_REC];
static uint32_t n_rec;

static void emit(uint32_t kind, uint32_t v)
{
    if (n_rec < MAX_REC) {
        rec[n_rec] = (es_rec_t){kind, v};
    }
    n_rec++;
}

static uint32_t count_at(double t)
{
    return COUNT0 + (uint32_t)(int64_t)(t * CLOCK);
}

static void wheel(ew_t *g)
{
    memset(g, 0, sizeof(*g));
    g->rng.s = 0x5EED0E14u;
    g->order = 3.0;
    g->w0 = 83.78;
    g->dw = 10.0;
    g->drift = 0.4;
    g->t_drift = 1.0;
    g->wander_amp = 0.3;
    g->wander_period = 7.0;
    g->phi0 = 0.7;
    g->t_fire = 3.0;
    g->n_extra = 2u;
    g->extra[0].order = 6.0;
    g->extra[0].amp = 2.0;
    g->extra[0].phase = 0.3;
    g->extra[1].order = 1.5;
    g->extra[1].amp = 1.0;
    g->extra[1].phase = 1.1;
    g->teeth = cfg.teeth;
    g->gap = cfg.gap;
    for (unsigned k = 0; k < g->teeth; k++) {
        g->pitch[k] = 0.1 * EW_TWO_PI / 360.0 * (2.0 * ew_urand(&g->rng) - 1.0);
    }
    g->runout = 0.003;
    g->runout_phase = 0.5;
    g->jitter = 50e-9;
    g->clock = CLOCK;
    g->count0 = COUNT0;
    ew_start(g, 0.3);
}

/* The script: passes every millisecond, the edges between them, the events. */
static void record(void)
{
    ew_t g;
    wheel(&g);
    double t_pass = 1e-3;
    unsigned event = 0u;
    double t_event = 5.0;
    uint32_t prev = 0u;
    int learning = 1;
    emit(ES_LEARN, 1u);
    for (;;) {
        double t;
        uint32_t c;
        const unsigned long pos = ew_next(&g, &t, &c);
        while (t_pass < t && t_pass < T_END) {
            emit(ES_PASS, count_at(t_pass));
            t_pass += 1e-3;
        }
        if (t >= T_END) {
            break;
        }
        if (learning && t >= 2.7) {
            emit(ES_LEARN, 0u);
            learning = 0;
        }
        const unsigned tooth = (unsigned)(pos % g.teeth);
        if (event < 7u && t >= t_event && (event != 5u || tooth == g.teeth - g.gap - 1u)) {
            switch (event) {
            case 0u: /* duplicate */
                emit(ES_EDGE, c);
                emit(ES_EDGE, c);
                break;
            case 1u: /* backwards: a capture 1 ms before the previous edge */
                emit(ES_EDGE, prev - 16000u);
                break;
            case 2u: /* an extra edge from noise a fifth of a pitch after the last */
                emit(ES_EDGE, prev + (c - prev) / 5u);
                emit(ES_EDGE, c);
                break;
            case 3u: /* a lost edge */
                break;
            case 4u: /* timer stopped: the capture register holds its value */
                for (unsigned i = 0; i < 4u; i++) {
                    emit(ES_EDGE, prev);
                }
                break;
            case 5u: /* an edge in the reference gap (the last tooth before it, then one pitch
                        into the gap) */
                emit(ES_EDGE, c);
                emit(ES_EDGE, c + (c - prev));
                break;
            default: /* no edge for 0.5 s */
                while (t < t_event + 0.5) {
                    (void)ew_next(&g, &t, &c);
                    while (t_pass < t) {
                        emit(ES_PASS, count_at(t_pass));
                        t_pass += 1e-3;
                    }
                }
                emit(ES_EDGE, c);
                break;
            }
            event++;
            t_event += 1.5;
        } else {
            emit(ES_EDGE, c);
        }
        prev = c;
    }
}

/* The host build of lib over the script; returns 0 if it exercised what it should. */
static int play(FILE *out)
{
    static rattle_edge_t e;
    rattle_diag_t d;
    if (rattle_edge_init(&e, &cfg, &d) != RATTLE_OK) {
        fprintf(stderr, "edge_gen: configuration rejected (field %u)\n", (unsigned)d.field);
        return 1;
    }
    edge_report_t rep;
    edge_report_init(&rep);
    char line[EDGE_REPORT_LINE];
    uint32_t buf[256];
    uint32_t n = 0u, pass = 0u, valid = 0u;
    int bad = 0;
    for (uint32_t i = 0; i < n_rec; i++) {
        const es_rec_t *r = &rec[i];
        if (r->kind == ES_EDGE) {
            if (n == sizeof buf / sizeof buf[0]) {
                fprintf(stderr, "edge_gen: more than %u edges in one pass\n", n);
                return 1;
            }
            buf[n++] = r->v;
        } else if (r->kind == ES_LEARN) {
            bad |= rattle_edge_learn(&e, (uint8_t)r->v) != RATTLE_OK;
        } else {
            bad |= rattle_edge_push(&e, buf, n) != RATTLE_OK;
            bad |= rattle_edge_idle(&e, r->v) != RATTLE_OK;
            n = 0u;
            rattle_est_out_t o;
            valid += (edge_report_pass(&rep, &e, pass, line) > 0u) &&
                     rattle_edge_get(&e, &o) == RATTLE_OK;
            fputs(line, out);
            pass++;
        }
    }
    (void)edge_report_end(&e, line);
    fputs(line, out);
    rattle_edge_counters_t c;
    bad |= rattle_edge_counters(&e, &c) != RATTLE_OK;
    fprintf(stderr,
            "edge_gen: %" PRIu32 " records, %" PRIu32 " passes, %" PRIu32 " edges, %" PRIu32
            " valid outputs, %" PRIu32 " resets, %" PRIu32 " blocks learned\n",
            n_rec, pass, c.edges, valid, c.resets, c.learned);
    const uint32_t need[] = {c.duplicate, c.backwards,   c.extra,   c.lost,
                             c.stopped,   c.gap_missing, c.timeout, c.learned};
    for (unsigned k = 0; k < sizeof need / sizeof need[0]; k++) {
        if (need[k] == 0u) {
            fprintf(stderr, "edge_gen: event %u of the stream was not counted\n", k);
            bad = 1;
        }
    }
    if (valid < 15u) {
        fprintf(stderr, "edge_gen: only %" PRIu32 " valid outputs\n", valid);
        bad = 1;
    }
    return bad;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: edge_gen <edge_stream.c> <edge_expected.txt>\n");
        return 2;
    }
    record();
    if (n_rec > MAX_REC) {
        fprintf(stderr, "edge_gen: %" PRIu32 " records, room for %u\n", n_rec, MAX_REC);
        return 1;
    }
    FILE *s = fopen(argv[1], "w");
    FILE *x = fopen(argv[2], "w");
    if (s == NULL || x == NULL) {
        fprintf(stderr, "edge_gen: cannot write %s / %s\n", argv[1], argv[2]);
        return 1;
    }
    fprintf(s, "/* Generated by edge_gen (tests/target/edge). Do not edit. */\n"
               "#include \"edge_stream.h\"\n\n");
    fprintf(s,
            "const rattle_edge_config_t es_config = {\n"
            "    .clock_hz = %" PRIu32 "u, .teeth = %uu, .gap = %uu, .cylinders = %uu,\n"
            "    .strokes = %uu, .speed_min = %" PRId32 ", .speed_max = %" PRId32 ",\n"
            "    .win_blocks = %uu, .settle_blocks = %uu, .learn_shift = %uu};\n\n",
            cfg.clock_hz, cfg.teeth, cfg.gap, cfg.cylinders, cfg.strokes, cfg.speed_min,
            cfg.speed_max, cfg.win_blocks, cfg.settle_blocks, cfg.learn_shift);
    fprintf(s, "const es_rec_t es_records[] = {\n");
    for (uint32_t i = 0; i < n_rec; i++) {
        fprintf(s, "    {%" PRIu32 "u, 0x%08" PRIx32 "u},\n", rec[i].kind, rec[i].v);
    }
    fprintf(s, "};\n\nconst uint32_t es_record_count = %" PRIu32 "u;\n", n_rec);
    const int bad = play(x);
    const int s_closed = fclose(s) == 0;
    const int x_closed = fclose(x) == 0;
    return (bad == 0 && s_closed && x_closed) ? 0 : 1;
}
