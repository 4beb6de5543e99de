/* rmon-gen: test frame generator for the rattlemon end-to-end tests and benchmarks.
 *
 * Sends PinionSpeed (3 ms) and GearboxState (100 ms) through the lib codec on a CAN interface, in
 * real time, with a prescribed pinion speed w(t) = omega + delta cos(n_o omega t). It injects
 * scripted faults (--fault T:KIND[:ARG]) and prints, at the end, one JSON object with exactly the
 * faults it injected, so a test can compare them with rattlemon's counters. Modes:
 *   (default)        real time for --duration seconds
 *   --fast N         N PinionSpeed frames as fast as the socket takes them (back-pressure by poll)
 *   --latency        real time; also listens for EstimatorStatus and prints the latency from the
 *                    last PinionSpeed frame before it (kernel receive timestamps of both)
 * Fault kinds (each at time T seconds after start):
 *   crc        an extra PinionSpeed with a corrupted CRC             -> rej_crc + 1
 *   repeat     the last PinionSpeed sent again                         -> rej_sequence + 1
 *   lost:S     S PinionSpeed frames not sent (sequence and time skip)  -> lost_frames + S, gaps + 1
 *   jump:S     the same (kept for old scripts; any S is counted exactly)  -> lost_frames + S, gaps
 * + 1 length     a PinionSpeed of 5 bytes                                -> rej_length + 1 unknown
 * a frame with ID 0x0C5 (in the input block, not defined) -> rej_unknown_id + 1 range      a
 * GearboxState with a valid CRC and oil at 200 degC     -> rej_range + 1 missing    one sample
 * 0xFFFF in the next PinionSpeed               -> missing_samples + 1 pause:MS   nothing sent for
 * MS ms (the sequence counts on)        -> lost_frames + MS / cycle, gaps + 1, stale
 */
#define _GNU_SOURCE
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "can_socket.h"
#include "rattle/codec.h"
#include "rattle/advanced/e2e.h"

#define MAX_FAULTS  2048
#define MAX_LATE    65536     /* --late-log episodes kept */
#define LATE_LOG_NS 20000000u /* an episode: a frame sent more than 20 ms behind schedule */

typedef enum {
    F_CRC,
    F_REPEAT,
    F_LOST,
    F_JUMP,
    F_LENGTH,
    F_UNKNOWN,
    F_RANGE,
    F_MISSING,
    F_PAUSE,
    F_ERRFRAME
} kind_t;

typedef struct fault {
    double t;
    kind_t kind;
    unsigned arg;
    bool done;
} fault_t;

typedef struct expect {
    uint64_t rej_crc, rej_sequence, rej_length, rej_unknown_id, rej_range;
    uint64_t lost_frames, gaps, missing_samples, pauses, seq_resyncs;
    uint64_t err_frames;
    uint64_t sent_speed, sent_state, sent_total, late;
    uint64_t unsent_down, unsent_gone, reopened;
    uint64_t max_late_ns;  /* worst lateness against the schedule */
    uint64_t late_skipped; /* --skip-late: cycles not sent because they were already late (also
                              in lost_frames and gaps) */
    uint64_t cycle;        /* frame cycles so far (the sequence unwrapped) */
    uint64_t first_cycle, last_cycle; /* cycles of the first and the last PinionSpeed sent */
} expect_t;

/* The generator encodes in-range values only (faults are made after encoding): a refusal is a
 * generator bug, never a frame to send. */
static void encoded(rattle_err_t e)
{
    if (e != RATTLE_OK) {
        fprintf(stderr, "rmon-gen: encoding failed: %s\n", rattle_err_str(e));
        exit(1);
    }
}

typedef struct gen {
    rmon_can_sock_t s;
    double omega, delta, order, fs, oil;
    uint64_t period_ns; /* PinionSpeed cycle: 3 samples / fs (3 ms at 1 kHz) */
    double duration;
    uint8_t speed_seq; /* 8-bit PinionSpeed sequence */
    uint8_t state_ctr; /* GearboxState counter */
    uint64_t sample;   /* next sample index */
    rattle_can_frame_t last_speed;
    bool have_last;
    bool next_missing;
    fault_t faults[MAX_FAULTS];
    unsigned n_faults;
    expect_t x;
    bool gone; /* interface removed: wait for SIGUSR1, then re-open */
    /* --late-log: episodes behind schedule by more than LATE_LOG_NS (realtime of the first and
     * the last late send, worst lateness in the episode) */
    uint64_t late_t_ns[MAX_LATE], late_end_ns[MAX_LATE], late_max_ns[MAX_LATE];
    unsigned n_late;
    uint64_t late_dropped; /* episodes beyond MAX_LATE (reported, never silently) */
    uint64_t late_prev_ns; /* monotonic time of the previous late iteration */
} gen_t;

static volatile sig_atomic_t g_resume;
static volatile sig_atomic_t g_stop;

static void on_stop(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void on_usr1(int sig)
{
    (void)sig;
    g_resume = 1;
}

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void sleep_until(uint64_t t_ns)
{
    struct timespec ts = {.tv_sec = (time_t)(t_ns / 1000000000u),
                          .tv_nsec = (long)(t_ns % 1000000000u)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
    }
}

/* Send with back-pressure: on ENOBUFS wait for POLLOUT (never spin). A frame that cannot be
 * sent (link down, interface removed) is counted and reported as not sent. */
static int send_frame(gen_t *g, const rattle_can_frame_t *f)
{
    if (g->gone) {
        g->x.unsent_gone++;
        return -ENODEV;
    }
    for (int tries = 0; tries < 1000; tries++) {
        int rc = rmon_can_send(&g->s, f);
        if (rc == 0) {
            g->x.sent_total++;
            return 0;
        }
        if (rc == -ENETDOWN) {
            g->x.unsent_down++;
            return rc;
        }
        if (rc == -ENODEV || rc == -ENXIO) {
            g->gone = true;
            rmon_can_close(&g->s);
            g->x.unsent_gone++;
            return rc;
        }
        if (rc != -ENOBUFS && rc != -EAGAIN) {
            return rc;
        }
        struct pollfd p = {.fd = g->s.fd, .events = POLLOUT};
        (void)poll(&p, 1, 100);
    }
    return -ENOBUFS;
}

static double speed_at(const gen_t *g, uint64_t k)
{
    double t = (double)k / g->fs;
    return g->omega + g->delta * cos(g->order * g->omega * t);
}

/* missing: mark one sample missing (0xFFFF), else a complete frame */
static void make_speed(gen_t *g, rattle_can_frame_t *f, bool missing)
{
    rattle_msg_pinion_speed_t m;
    m.seq = g->speed_seq;
    for (unsigned i = 0; i < RATTLE_CODEC_SPEED_SAMPLES; i++) {
        m.speed[i] = (rattle_q16_t)lround(speed_at(g, g->sample + i) * 65536.0);
    }
    if (missing) {
        m.speed[1] = RATTLE_SAMPLE_MISSING;
    }
    encoded(rattle_codec_encode_pinion_speed(&m, f, NULL));
}

static void send_speed(gen_t *g)
{
    rattle_can_frame_t f;
    const bool missing = g->next_missing;
    make_speed(g, &f, missing);
    g->sample += RATTLE_CODEC_SPEED_SAMPLES;
    if (send_frame(g, &f) == 0) {
        if (g->x.sent_speed == 0u) {
            g->x.first_cycle = g->x.cycle;
        }
        g->x.last_cycle = g->x.cycle;
        g->x.sent_speed++;
        g->last_speed = f;
        g->have_last = true;
        if (missing) { /* injected once it is on the bus (not while the link is down) */
            g->next_missing = false;
            g->x.missing_samples++;
            g->x.gaps++; /* a run of missing samples is one gap event */
        }
    }
    g->speed_seq++; /* the sequence counts frame cycles (the contract): a frame that could not
                       be sent is a lost frame for the receiver */
    g->x.cycle++;
}

static void make_state(gen_t *g, rattle_can_frame_t *f, double oil)
{
    rattle_msg_gearbox_state_t m;
    memset(&m, 0, sizeof(m));
    m.oil_temp = (rattle_q16_t)lround(oil * 65536.0);
    m.oil_temp_valid = true;
    m.trans_state = RATTLE_CODEC_TRANS_NEUTRAL;
    m.clutch_engaged = true;
    m.idle = true;
    encoded(rattle_codec_encode_gearbox_state(&m, g->state_ctr, f, NULL));
}

static void send_state(gen_t *g)
{
    rattle_can_frame_t f;
    make_state(g, &f, g->oil);
    if (send_frame(g, &f) == 0) {
        g->x.sent_state++;
        g->state_ctr = (uint8_t)((g->state_ctr + 1u) % 16u);
    }
}

/* --late-log: the PinionSpeed frame due at next was sent (send() returned) at sent, both
 * CLOCK_MONOTONIC: measured after the send, so a stall inside the iteration counts too. */
static void note_late(gen_t *g, uint64_t sent, uint64_t next)
{
    if (sent <= next + LATE_LOG_NS) {
        return;
    }
    struct timespec rt; /* one episode while it stays behind */
    clock_gettime(CLOCK_REALTIME, &rt);
    const uint64_t r = (uint64_t)rt.tv_sec * 1000000000u + (uint64_t)rt.tv_nsec;
    if (g->n_late > 0u && sent - g->late_prev_ns < 100000000u) {
        g->late_end_ns[g->n_late - 1u] = r;
        if (sent - next > g->late_max_ns[g->n_late - 1u]) {
            g->late_max_ns[g->n_late - 1u] = sent - next;
        }
    } else if (g->n_late >= MAX_LATE) {
        g->late_dropped++;
    } else {
        g->late_t_ns[g->n_late] = g->late_end_ns[g->n_late] = r;
        g->late_max_ns[g->n_late++] = sent - next;
    }
    g->late_prev_ns = sent;
}

/* Returns the pause length in ns (0 for other faults). */
static uint64_t inject(gen_t *g, fault_t *ft)
{
    rattle_can_frame_t f;
    ft->done = true;
    switch (ft->kind) {
    case F_CRC:
        make_speed(g, &f, false);
        f.data[0] ^= 0x5Au;
        if (send_frame(g, &f) == 0) {
            g->x.rej_crc++;
        }
        break;
    case F_REPEAT:
        if (g->have_last && send_frame(g, &g->last_speed) == 0) {
            g->x.rej_sequence++;
        }
        break;
    case F_LOST:
    case F_JUMP:
        /* arg frames not sent: their sequence numbers and their time slots are skipped, as on
         * a bus that lost them; rattlemon counts them from the 8-bit sequence and the time */
        g->speed_seq = (uint8_t)(g->speed_seq + ft->arg);
        g->x.cycle += ft->arg;
        g->sample += (uint64_t)ft->arg * RATTLE_CODEC_SPEED_SAMPLES;
        g->x.lost_frames += ft->arg;
        g->x.gaps++;
        return (uint64_t)ft->arg * g->period_ns;
    case F_LENGTH:
        make_speed(g, &f, false);
        f.len = 5;
        if (send_frame(g, &f) == 0) {
            g->x.rej_length++;
        }
        break;
    case F_UNKNOWN:
        memset(&f, 0, sizeof(f));
        f.id = ft->arg != 0u ? ft->arg : 0x0C5u;
        f.len = 8;
        if (send_frame(g, &f) == 0) {
            g->x.rej_unknown_id++;
        }
        break;
    case F_RANGE: {
        /* Valid E2E (CRC and the next counter), OilTemp (bits 16..31, int16, 0.1 degC) 200 degC:
         * outside the DBC range -40 .. 150. */
        uint8_t ctr = g->state_ctr;
        make_state(g, &f, g->oil);
        f.data[2] = (uint8_t)(2000 & 0xFF);
        f.data[3] = (uint8_t)(2000 >> 8);
        (void)rattle_e2e_p2_protect(rattle_codec_e2e_config(RATTLE_CODEC_SLOT_GEARBOX_STATE), ctr,
                                    f.data, f.len);
        if (send_frame(g, &f) == 0) {
            g->x.rej_range++;
            g->state_ctr = (uint8_t)((ctr + 1u) % 16u); /* the counter was valid: consumed */
        }
        break;
    }
    case F_MISSING:
        g->next_missing = true;
        break;
    case F_PAUSE: {
        /* the sender sends nothing for arg ms (a whole number of cycles); its sequence goes on
         * counting cycles, so the receiver counts exactly these frames as lost */
        uint64_t slots = ((uint64_t)ft->arg * 1000000u) / g->period_ns;
        g->x.pauses++;
        g->speed_seq = (uint8_t)(g->speed_seq + slots);
        g->x.cycle += slots;
        g->sample += slots * RATTLE_CODEC_SPEED_SAMPLES;
        g->x.lost_frames += slots;
        g->x.gaps++;
        return slots * g->period_ns;
    }
    case F_ERRFRAME: {
        /* An error frame as a controller reports it (CAN_ERR_CRTL, RX buffer overflow). */
        struct can_frame ef;
        memset(&ef, 0, sizeof(ef));
        ef.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
        ef.len = CAN_ERR_DLC;
        ef.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
        if (!g->gone && write(g->s.fd, &ef, sizeof(ef)) == (ssize_t)sizeof(ef)) {
            g->x.err_frames++;
            g->x.sent_total++;
        }
        break;
    }
    }
    return 0;
}

static int parse_fault(const char *spec, fault_t *ft)
{
    char kind[32];
    double t;
    unsigned arg = 0;
    int n = sscanf(spec, "%lf:%31[a-z]:%u", &t, kind, &arg);
    if (n < 2 || t < 0.0) {
        return -1;
    }
    static const struct {
        const char *name;
        kind_t k;
        unsigned lo, hi; /* argument range (0, 0: none) */
    } tab[] = {{"crc", F_CRC, 0, 0},          {"repeat", F_REPEAT, 0, 0},
               {"lost", F_LOST, 1, 100000},   {"jump", F_JUMP, 1, 100000},
               {"length", F_LENGTH, 0, 0},    {"unknown", F_UNKNOWN, 0, 0},
               {"range", F_RANGE, 0, 0},      {"missing", F_MISSING, 0, 0},
               {"pause", F_PAUSE, 1, 600000}, {"errframe", F_ERRFRAME, 0, 0}};
    for (unsigned i = 0; i < sizeof(tab) / sizeof(tab[0]); i++) {
        if (strcmp(kind, tab[i].name) == 0) {
            if (tab[i].hi != 0u && (n < 3 || arg < tab[i].lo || arg > tab[i].hi)) {
                return -1;
            }
            ft->t = t;
            ft->kind = tab[i].k;
            ft->arg = arg;
            ft->done = false;
            return 0;
        }
    }
    return -1;
}

static void print_expect(const gen_t *g, FILE *f)
{
    const expect_t *x = &g->x;
    fprintf(f,
            "{\"type\":\"expect\",\"rej_crc\":%" PRIu64 ",\"rej_sequence\":%" PRIu64
            ",\"rej_length\":%" PRIu64 ",\"rej_unknown_id\":%" PRIu64 ",\"rej_range\":%" PRIu64
            ",\"lost_frames\":%" PRIu64 ",\"gaps\":%" PRIu64 ",\"missing_samples\":%" PRIu64
            ",\"pauses\":%" PRIu64 ",\"seq_resyncs\":%" PRIu64 ",\"err_frames\":%" PRIu64
            ",\"sent_speed\":%" PRIu64 ",\"sent_state\":%" PRIu64 ",\"sent_total\":%" PRIu64
            ",\"late\":%" PRIu64 ",\"unsent_down\":%" PRIu64 ",\"unsent_gone\":%" PRIu64
            ",\"reopened\":%" PRIu64 ",\"max_late_ms\":%.1f,\"late_skipped\":%" PRIu64
            ",\"first_cycle\":%" PRIu64 ",\"last_cycle\":%" PRIu64 "}\n",
            x->rej_crc, x->rej_sequence, x->rej_length, x->rej_unknown_id, x->rej_range,
            x->lost_frames, x->gaps, x->missing_samples, x->pauses, x->seq_resyncs, x->err_frames,
            x->sent_speed, x->sent_state, x->sent_total, x->late, x->unsent_down, x->unsent_gone,
            x->reopened, (double)x->max_late_ns * 1e-6, x->late_skipped, x->first_cycle,
            x->last_cycle);
}

/* ---- latency listener ----------------------------------------------------------------------- */
typedef struct lat {
    int fd;
    uint64_t t_last_speed; /* kernel timestamp of the last PinionSpeed seen, ns */
    double *v;             /* latencies, us */
    size_t n, cap;
} lat_t;

static int lat_open(lat_t *l, const char *ifname)
{
    rmon_can_config_t c;
    memset(&c, 0, sizeof(c));
    snprintf(c.ifname, sizeof(c.ifname), "%s", ifname);
    c.filters[0].id = RATTLE_CAN_ID_PINION_SPEED;
    c.filters[0].mask = 0x7FFu;
    c.filters[1].id = RATTLE_CAN_ID_ESTIMATOR_STATUS;
    c.filters[1].mask = 0x7FFu;
    c.n_filters = 2;
    c.rcvbuf_bytes = 1 << 22;
    rmon_can_sock_t s;
    int rc = rmon_can_open(&s, &c);
    l->fd = s.fd;
    l->cap = 1u << 16;
    l->v = calloc(l->cap, sizeof(double));
    return rc;
}

static void lat_drain(lat_t *l)
{
    rmon_can_sock_t s;
    memset(&s, 0, sizeof(s));
    s.fd = l->fd;
    for (;;) {
        rattle_can_frame_t f;
        rmon_can_rx_meta_t m;
        if (rmon_can_recv(&s, &f, &m) <= 0) {
            return;
        }
        if (m.kind != RMON_CAN_RX_FRAME) {
            continue;
        }
        if (f.id == RATTLE_CAN_ID_PINION_SPEED) {
            l->t_last_speed = m.t_ns;
        } else if (l->t_last_speed != 0u && m.t_ns >= l->t_last_speed && l->n < l->cap) {
            l->v[l->n++] = (double)(m.t_ns - l->t_last_speed) / 1000.0;
        }
    }
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void lat_report(lat_t *l)
{
    if (l->n == 0u) {
        printf("{\"type\":\"latency\",\"n\":0}\n");
        return;
    }
    qsort(l->v, l->n, sizeof(double), cmp_d);
    size_t i50 = (l->n - 1u) / 2u, i99 = (size_t)((double)(l->n - 1u) * 0.99);
    printf("{\"type\":\"latency\",\"n\":%zu,\"p50_us\":%.1f,\"p99_us\":%.1f,\"max_us\":%.1f}\n",
           l->n, l->v[i50], l->v[i99], l->v[l->n - 1u]);
}

/* ---- recorder: what a receiver on the bus was delivered, across link changes ---------------- */
/* Unlike candump it survives ENETDOWN (keeps reading) and ENODEV (re-opens once the interface
 * exists again, polled every 20 ms), so one recording covers a whole link test. */
static int record(const char *ifname, const char *path)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return 1;
    }
    rmon_can_config_t c;
    memset(&c, 0, sizeof(c));
    snprintf(c.ifname, sizeof(c.ifname), "%s", ifname);
    c.filters[0].id = RATTLE_CAN_ID_PINION_SPEED & 0x7F0u;
    c.filters[0].mask = 0x7F0u;
    c.n_filters = 1;
    c.rcvbuf_bytes = 1 << 25;
    rmon_can_sock_t s;
    if (rmon_can_open(&s, &c) != 0) {
        fclose(f);
        return 1;
    }
    signal(SIGTERM, on_stop);
    signal(SIGINT, on_stop);
    uint64_t drops = 0;
    while (!g_stop) {
        if (s.fd < 0) {
            usleep(20000);
            if (rmon_can_iface_exists(ifname) && rmon_can_reopen(&s) == 0) {
                fprintf(stderr, "rmon-gen: recorder re-opened %s\n", ifname);
            }
            continue;
        }
        struct pollfd p = {.fd = s.fd, .events = POLLIN};
        if (poll(&p, 1, 100) <= 0) {
            continue;
        }
        bool unregistered = false;
        for (;;) {
            rattle_can_frame_t fr;
            rmon_can_rx_meta_t m;
            int rc = rmon_can_recv(&s, &fr, &m);
            if (rc == 0) {
                if (unregistered) { /* every frame queued before the ENODEV has been read */
                    rmon_can_close(&s);
                }
                break;
            }
            if (rc == -ENODEV) {
                unregistered = true;
                continue;
            }
            if (rc < 0) {
                continue; /* ENETDOWN: the socket stays bound */
            }
            drops += m.new_drops;
            if (m.kind != RMON_CAN_RX_FRAME) {
                continue;
            }
            fprintf(f, "(%" PRIu64 ".%06" PRIu64 ") %s %03" PRIX32 "#", m.t_ns / 1000000000u,
                    (m.t_ns % 1000000000u) / 1000u, ifname, fr.id);
            for (unsigned i = 0; i < fr.len; i++) {
                fprintf(f, "%02X", fr.data[i]);
            }
            fputc('\n', f);
        }
    }
    fprintf(stderr, "rmon-gen: recorder: %" PRIu64 " frames dropped by the kernel\n",
            drops + s.drops_total);
    fclose(f);
    return drops + s.drops_total == 0u ? 0 : 1;
}

static const char k_usage[] =
    "Usage: rmon-gen -i IFACE [--duration S] [--omega W] [--delta D] [--order N] [--fs HZ]\n"
    "                [--oil C] [--fault T:KIND[:ARG]]... [--done-file F] [--fast N] [--latency]\n"
    "                [--late-log F] [--skip-late MS]\n"
    "SIGINT/SIGTERM stop it (the expected counters are printed); --done-file F is created once\n"
    "every scripted fault has been sent (after a pause: once sending has resumed); --late-log F\n"
    "gets one JSON line per episode of frames sent > 20 ms behind schedule (start, end, worst);\n"
    "--skip-late MS: a cycle more than MS late is not sent (lost, counted in late_skipped).\n"
    "       rmon-gen -i IFACE --record FILE   (record 0x0C0..0x0CF across link changes)\n";

int main(int argc, char **argv)
{
    static gen_t g;
    const char *ifname = NULL;
    long fast = 0;
    bool latency = false;
    const char *done_file = NULL;
    const char *record_file = NULL;
    const char *late_file = NULL;
    uint64_t skip_late_ns = 0;
    g.omega = 83.78;
    g.delta = 12.57;
    g.order = 3.0;
    g.fs = 1000.0;
    g.oil = 70.0;
    g.duration = 5.0;
    enum {
        O_DUR = 256,
        O_OMEGA,
        O_DELTA,
        O_ORDER,
        O_FS,
        O_OIL,
        O_FAULT,
        O_FAST,
        O_LAT,
        O_DONE,
        O_REC,
        O_LATE,
        O_SKIP
    };
    static const struct option lo[] = {{"interface", required_argument, NULL, 'i'},
                                       {"duration", required_argument, NULL, O_DUR},
                                       {"omega", required_argument, NULL, O_OMEGA},
                                       {"delta", required_argument, NULL, O_DELTA},
                                       {"order", required_argument, NULL, O_ORDER},
                                       {"fs", required_argument, NULL, O_FS},
                                       {"oil", required_argument, NULL, O_OIL},
                                       {"fault", required_argument, NULL, O_FAULT},
                                       {"fast", required_argument, NULL, O_FAST},
                                       {"latency", no_argument, NULL, O_LAT},
                                       {"done-file", required_argument, NULL, O_DONE},
                                       {"record", required_argument, NULL, O_REC},
                                       {"late-log", required_argument, NULL, O_LATE},
                                       {"skip-late", required_argument, NULL, O_SKIP},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "i:h", lo, NULL)) != -1) {
        switch (c) {
        case 'i':
            ifname = optarg;
            break;
        case O_DUR:
            g.duration = atof(optarg);
            break;
        case O_OMEGA:
            g.omega = atof(optarg);
            break;
        case O_DELTA:
            g.delta = atof(optarg);
            break;
        case O_ORDER:
            g.order = atof(optarg);
            break;
        case O_FS:
            g.fs = atof(optarg);
            break;
        case O_OIL:
            g.oil = atof(optarg);
            break;
        case O_FAULT:
            if (g.n_faults >= MAX_FAULTS || parse_fault(optarg, &g.faults[g.n_faults]) != 0) {
                fprintf(stderr, "rmon-gen: bad --fault '%s'\n", optarg);
                return 2;
            }
            g.n_faults++;
            break;
        case O_FAST:
            fast = atol(optarg);
            break;
        case O_LAT:
            latency = true;
            break;
        case O_DONE:
            done_file = optarg;
            break;
        case O_REC:
            record_file = optarg;
            break;
        case O_LATE:
            late_file = optarg;
            break;
        case O_SKIP:
            skip_late_ns = (uint64_t)(atof(optarg) * 1e6);
            break;
        case 'h':
            fputs(k_usage, stdout);
            return 0;
        default:
            fputs(k_usage, stderr);
            return 2;
        }
    }
    if (ifname == NULL) {
        fputs(k_usage, stderr);
        return 2;
    }
    if (record_file != NULL) {
        return record(ifname, record_file);
    }
    rmon_can_config_t cc;
    memset(&cc, 0, sizeof(cc));
    snprintf(cc.ifname, sizeof(cc.ifname), "%s", ifname);
    cc.filters[0].id = 0x7FFu; /* receive (almost) nothing: this socket only sends */
    cc.filters[0].mask = 0x7FFu;
    cc.n_filters = 1;
    int rc = rmon_can_open(&g.s, &cc);
    if (rc != 0) {
        fprintf(stderr, "rmon-gen: cannot open %s: %s\n", ifname, strerror(-rc));
        return 1;
    }
    int sndbuf = 1 << 20;
    (void)setsockopt(g.s.fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof(sndbuf));

    if (fast > 0) {
        uint64_t t0 = mono_ns();
        for (long i = 0; i < fast; i++) {
            send_speed(&g);
            if (i % 33 == 0) {
                send_state(&g);
            }
        }
        double s = (double)(mono_ns() - t0) * 1e-9;
        fprintf(stderr, "rmon-gen: %" PRIu64 " frames in %.3f s (%.0f frames/s)\n", g.x.sent_total,
                s, (double)g.x.sent_total / s);
        print_expect(&g, stdout);
        return 0;
    }

    lat_t lat;
    memset(&lat, 0, sizeof(lat));
    if (latency && lat_open(&lat, ifname) != 0) {
        fprintf(stderr, "rmon-gen: cannot open the latency listener\n");
        return 1;
    }
    g.period_ns = (uint64_t)llround(RATTLE_CODEC_SPEED_SAMPLES * 1e9 / g.fs);
    const uint64_t period = g.period_ns; /* 3 ms per PinionSpeed at 1 kHz: 3 samples */
    const uint64_t t0 = mono_ns();
    uint64_t next = t0, next_state = t0;
    const uint64_t t_end = t0 + (uint64_t)(g.duration * 1e9);
    signal(SIGUSR1, on_usr1);
    signal(SIGTERM, on_stop);
    signal(SIGINT, on_stop);
    bool done_written = false;
    while (next < t_end && !g_stop) {
        sleep_until(next);
        if (done_file != NULL && !done_written) {
            bool all = true;
            for (unsigned i = 0; i < g.n_faults; i++) {
                all = all && g.faults[i].done;
            }
            if (all) { /* every scripted fault is on the bus: the test may stop the receiver */
                FILE *df = fopen(done_file, "w");
                if (df != NULL) {
                    fclose(df);
                }
                done_written = true;
            }
        }
        if (g.gone && g_resume) { /* the test re-created the interface and says go on */
            if (rmon_can_reopen(&g.s) == 0) {
                g.gone = false;
                g.x.reopened++;
                g_resume = 0;
            }
        }
        uint64_t now = mono_ns();
        if (now > next + 10000000u) {
            g.x.late++; /* more than 10 ms behind schedule (a descheduled VM) */
        }
        if (now > next && now - next > g.x.max_late_ns) {
            g.x.max_late_ns = now - next;
        }
        if (skip_late_ns != 0u && now > next + skip_late_ns) {
            /* A real-time sender does not send its backlog late: the cycles it slept through
             * are lost frames for the receiver (the sequence counts cycles, docs/bus.md). */
            const uint64_t n = (now - next) / period;
            g.speed_seq = (uint8_t)(g.speed_seq + n);
            g.x.cycle += n;
            g.sample += n * RATTLE_CODEC_SPEED_SAMPLES;
            g.x.late_skipped += n;
            g.x.lost_frames += n; /* lost frames for the receiver: one gap event */
            g.x.gaps++;
            next += n * period;
            if (next_state + 100000000u <= next) {
                next_state = next; /* one GearboxState now, then every 100 ms again */
            }
        }
        double t = (double)(next - t0) * 1e-9;
        uint64_t pause = 0;
        for (unsigned i = 0; i < g.n_faults; i++) {
            if (!g.faults[i].done && g.faults[i].t <= t) {
                pause += inject(&g, &g.faults[i]);
            }
        }
        if (pause != 0u) {
            next += pause;
            next_state += pause;
            continue;
        }
        if (next >= next_state) {
            send_state(&g);
            next_state += 100000000u;
        }
        send_speed(&g);
        note_late(&g, mono_ns(), next);
        if (latency) {
            lat_drain(&lat);
        }
        next += period;
    }
    if (latency) {
        usleep(20000);
        lat_drain(&lat);
        lat_report(&lat);
    }
    print_expect(&g, stdout);
    if (late_file != NULL) {
        FILE *lf = fopen(late_file, "w");
        for (unsigned i = 0; lf != NULL && i < g.n_late; i++) {
            fprintf(lf,
                    "{\"type\":\"gen_late\",\"t\":%" PRIu64 ".%06" PRIu64 ",\"end\":%" PRIu64
                    ".%06" PRIu64 ",\"ms\":%.1f}\n",
                    g.late_t_ns[i] / 1000000000u, (g.late_t_ns[i] % 1000000000u) / 1000u,
                    g.late_end_ns[i] / 1000000000u, (g.late_end_ns[i] % 1000000000u) / 1000u,
                    (double)g.late_max_ns[i] * 1e-6);
        }
        if (lf != NULL) {
            fprintf(lf, "{\"type\":\"gen_late_summary\",\"episodes\":%u,\"dropped\":%" PRIu64 "}\n",
                    g.n_late, g.late_dropped);
        }
        if (lf == NULL || fclose(lf) != 0) {
            fprintf(stderr, "rmon-gen: cannot write %s\n", late_file);
            return 1;
        }
    }
    return 0;
}
