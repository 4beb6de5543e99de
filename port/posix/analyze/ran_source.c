/* rattle-analyze: CSV samples as bus frames (see ran_source.h). */
#include "ran_source.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rattle/codec.h"

#define RAN_IDLE_PERIOD_NS 10000000u   /* the edge input's timeout check: every 10 ms (ECU task) */
#define RAN_IDLE_SPAN_NS   1000000000u /* ... for at most 1 s into a silence */

typedef struct src {
    const ran_csv_t *csv;
    const ran_source_opts_t *o;
    rmon_feed_t *fd;
    ran_source_stats_t *st;
    uint64_t grid;          /* grid samples so far */
    uint64_t next_state_ns; /* time of the next GearboxState */
    uint8_t speed_seq;      /* PinionSpeed sequence (E2E counter in its low nibble) */
    uint8_t state_ctr;      /* GearboxState E2E counter */
    rattle_q16_t buf[RATTLE_CODEC_SPEED_SAMPLES];
    unsigned nbuf;
    double oil; /* degC of the last row, NAN = invalid */
    char *err;
    size_t errlen;
} src_t;

static uint64_t grid_ns(const src_t *s, uint64_t g)
{
    const uint64_t rate = s->csv->rate_hz;
    return (g / rate) * 1000000000u + ((g % rate) * 1000000000u + rate / 2u) / rate;
}

static void feed(src_t *s, const rattle_can_frame_t *f, uint64_t t_ns)
{
    rmon_replay_rec_t r;
    memset(&r, 0, sizeof(r));
    r.t_ns = t_ns;
    r.kind = RMON_CAN_RX_FRAME;
    r.frame = *f;
    rmon_feed_record(s->fd, &r);
    s->st->end_ns = t_ns;
}

static int encode_fail(src_t *s, const char *what, rattle_err_t e)
{
    snprintf(s->err, s->errlen, "%s encode: %s", what, rattle_err_str(e));
    return -1;
}

static int states_until(src_t *s, uint64_t t_ns)
{
    while (s->next_state_ns <= t_ns) {
        rattle_msg_gearbox_state_t m;
        memset(&m, 0, sizeof(m));
        m.oil_temp_valid = !isnan(s->oil);
        m.oil_temp = m.oil_temp_valid ? (rattle_q16_t)llround(s->oil * 65536.0) : 0;
        m.trans_state = s->o->trans_state;
        m.clutch_engaged = true;
        m.idle = true;
        rattle_can_frame_t f;
        rattle_err_t e = rattle_codec_encode_gearbox_state(&m, s->state_ctr, &f, NULL);
        if (e != RATTLE_OK) {
            return encode_fail(s, "GearboxState", e);
        }
        s->state_ctr = (uint8_t)((s->state_ctr + 1u) % RATTLE_E2E_P2_COUNTER_MOD);
        feed(s, &f, s->next_state_ns);
        s->st->state_frames++;
        s->next_state_ns += RMON_STATUS_PERIOD_NS;
    }
    return 0;
}

/* One grid sample (rad/s, NAN = missing). */
static int sample(src_t *s, double v)
{
    const uint64_t t_ns = grid_ns(s, s->grid++);
    if (states_until(s, t_ns) != 0) {
        return -1;
    }
    s->buf[s->nbuf++] = isnan(v) ? RATTLE_SAMPLE_MISSING : (rattle_q16_t)llround(v * 65536.0);
    if (s->nbuf < RATTLE_CODEC_SPEED_SAMPLES) {
        return 0;
    }
    s->nbuf = 0;
    rattle_msg_pinion_speed_t m;
    m.seq = s->speed_seq++;
    memcpy(m.speed, s->buf, sizeof(m.speed));
    rattle_can_frame_t f;
    rattle_err_t e = rattle_codec_encode_pinion_speed(&m, &f, NULL);
    if (e != RATTLE_OK) {
        return encode_fail(s, "PinionSpeed", e);
    }
    feed(s, &f, t_ns);
    s->st->speed_frames++;
    return 0;
}

/* A source run's state: zeroed statistics, the options' oil temperature until a row gives one. */
static void src_init(src_t *s, const ran_source_opts_t *o, rmon_feed_t *fd, ran_source_stats_t *st,
                     char *err, size_t errlen)
{
    memset(s, 0, sizeof(*s));
    memset(st, 0, sizeof(*st));
    s->o = o;
    s->fd = fd;
    s->st = st;
    s->err = err;
    s->errlen = errlen;
    s->oil = o->oil_c;
}

/* The edge input's timeout checks a timer-driven ECU makes between edge i - 1 and the edge at
 * t_ns: every RAN_IDLE_PERIOD_NS of recording time, with the count the free-running timer had
 * then (the last edge's count plus the time since it at --clock), until the timeout has fired
 * or RAN_IDLE_SPAN_NS into a hole (longer than any timeout; a longer silence is the feed's time
 * jump, not a run of checks). */
static int idle_until(src_t *s, const ran_edges_t *ed, size_t i, uint64_t t_ns)
{
    const uint64_t t_prev = (uint64_t)llround((ed->t[i - 1u] - ed->t[0]) * 1e9);
    const uint32_t timeouts = s->fd->app->edge.counters.timeout;
    for (uint64_t t = (t_prev / RAN_IDLE_PERIOD_NS + 1u) * RAN_IDLE_PERIOD_NS;
         t < t_ns && t - t_prev <= RAN_IDLE_SPAN_NS; t += RAN_IDLE_PERIOD_NS) {
        if (states_until(s, t) != 0) {
            return -1;
        }
        const double ticks = (double)(t - t_prev) * 1e-9 * ed->clock_hz;
        rmon_feed_edge_idle(s->fd, t, ed->count[i - 1u] + (uint32_t)llround(ticks));
        if (s->fd->app->edge.counters.timeout != timeouts) {
            break;
        }
    }
    return 0;
}

int ran_source_feed_edges(const ran_edges_t *ed, const ran_source_opts_t *o, rmon_feed_t *fd,
                          ran_tooth_fn tooth, void *tooth_ctx, ran_source_stats_t *st, char *err,
                          size_t errlen)
{
    src_t s;
    src_init(&s, o, fd, st, err, errlen);
    for (size_t i = 0; i < ed->n; i++) {
        const uint64_t t_ns = (uint64_t)llround((ed->t[i] - ed->t[0]) * 1e9);
        if ((i > 0u && idle_until(&s, ed, i, t_ns) != 0) || states_until(&s, t_ns) != 0) {
            return -1;
        }
        rmon_feed_edges(fd, t_ns, &ed->count[i], 1u);
        st->edges++;
        st->end_ns = t_ns;
        if (tooth != NULL) {
            tooth(tooth_ctx, t_ns, (double)rattle_edge_tooth_speed(&fd->app->edge) / 65536.0);
        }
    }
    return 0;
}

int ran_source_feed(const ran_csv_t *csv, const ran_source_opts_t *o, rmon_feed_t *fd,
                    ran_source_stats_t *st, char *err, size_t errlen)
{
    src_t s;
    src_init(&s, o, fd, st, err, errlen);
    s.csv = csv;
    for (size_t i = 0; i < csv->n; i++) {
        for (uint32_t k = 0; k < csv->gap[i]; k++) {
            if (sample(&s, (double)NAN) != 0) {
                return -1;
            }
        }
        if (csv->oil != NULL) {
            s.oil = csv->oil[i];
        }
        if (sample(&s, csv->speed[i]) != 0) {
            return -1;
        }
    }
    st->tail_samples = s.nbuf;
    return 0;
}
