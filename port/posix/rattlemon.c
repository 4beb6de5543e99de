/* rattlemon: the SocketCAN daemon. Reads PinionSpeed and GearboxState from a CAN interface,
 * runs the rattle monitor, publishes RattleStatus_i / EstimatorStatus every 100 ms and
 * Diagnostics every 1000 ms. Or, with --replay, the same on a candump -L log, offline.
 * Usage: rattlemon --help; manual: port/posix/rattlemon.1; docs/daemon.md. */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include "can_socket.h"
#include "rmon_app.h"
#include "rmon_feed.h" /* the replay schedule (rattle-analyze runs the same) */
#include "rmon_log.h"
#include "rmon_opts.h"
#include "rmon_out.h"
#include "rmon_replay.h"

#define RX_BATCH      256u /* frames read per wake-up at most (keeps the cycle on time) */
#define TXQ_LEN       64u  /* transmit queue for ENOBUFS back-pressure */
#define REOPEN_MIN_MS 100u
#define REOPEN_MAX_MS 1000u
#define EXIT_DAMAGED  4 /* replay: malformed log lines (named, counted; the rest replayed) */

typedef struct txq {
    rattle_can_frame_t f[TXQ_LEN];
    unsigned head, n;
} txq_t;

typedef struct daemon {
    rmon_opts_t o;
    rmon_app_t *app;
    rmon_can_sock_t sock;
    rmon_log_t log;
    FILE *wlog;
    txq_t txq;
    bool link_down;     /* ENETDOWN seen and confirmed (counted) */
    bool down_pending;  /* ENETDOWN read, not yet classified: a removal also starts with it */
    bool have_rt_off;   /* rt_off_ns measured */
    uint64_t rt_off_ns; /* CLOCK_REALTIME - CLOCK_MONOTONIC, ns, whole us (receive stamps) */
    uint64_t t_rx_last; /* monotonic receive time of the last frame read, ns */
    bool gone;
    uint64_t next_reopen_ns;
    unsigned reopen_ms;
    bool out_failed;     /* an output could not be written: stop, exit 1 */
    int wlog_errno;      /* errno of the first failed write to -w */
    uint64_t t_log;      /* replay: the log time now, ns since the epoch (event log stamps) */
    const char *where;   /* replay: "file:line" of the record being fed */
    uint64_t dur_ns;     /* replay: log time to replay (--duration), UINT64_MAX: all */
    bool replay_started; /* replay: the start line is logged */
    bool nothing_read;   /* nothing could be read (no summary): replay, the log was refused before
                            its first record; live, the kernel has no SocketCAN */
} daemon_t;

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static uint64_t real_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* f (named what) after writes: on a write error, say so once and stop the run (exit 1).
 * saved: errno of an earlier failed write (0: unknown). */
static void check_file(daemon_t *d, FILE *f, const char *what, int saved)
{
    if (f == NULL || d->out_failed) {
        return;
    }
    errno = 0;
    if (fflush(f) != 0 || ferror(f) != 0) {
        int e = errno != 0 ? errno : saved;
        fprintf(stderr, "rattlemon: cannot write %s: %s\n", what,
                e != 0 ? strerror(e) : "write error");
        d->out_failed = true;
    }
}

static void check_outputs_written(daemon_t *d)
{
    char err[512];
    if (d->o.json || d->o.text || d->o.readout != 0) {
        check_file(d, stdout, "stdout", 0);
    }
    if (d->wlog != NULL) {
        char what[300];
        snprintf(what, sizeof(what), "-w %s", d->o.write_log);
        check_file(d, d->wlog, what, d->wlog_errno);
    }
    if (!d->out_failed && rmon_log_check(&d->log, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattlemon: %s\n", err);
        d->out_failed = true;
    }
}

/* ---- output of one status update ------------------------------------------------------- */
static void write_frame_log(daemon_t *d, const rattle_can_frame_t *f, uint64_t t_real_ns)
{
    if (d->wlog == NULL) {
        return;
    }
    const char *ifn = d->o.iface != NULL ? d->o.iface : "replay";
    errno = 0;
    rmon_replay_write(d->wlog, t_real_ns, ifn, f);
    if (ferror(d->wlog) != 0 && d->wlog_errno == 0) {
        d->wlog_errno = errno != 0 ? errno : EIO;
    }
}

static void print_status(daemon_t *d, const rmon_status_t *st_in)
{
    rmon_status_t st = *st_in;
    if (d->o.replay == NULL) {
        st.t_ns = real_ns(); /* live: wall-clock time of the update (the logic runs monotonic) */
    }
    if (d->o.json) {
        rmon_json_status(stdout, &st, d->app);
    }
    if (d->o.text) {
        rmon_text_status(stdout, &st, d->app);
    }
    if (d->o.readout == 1) {
        static unsigned prev_lines;
        if (prev_lines != 0u) {
            printf("\033[%uA", prev_lines); /* back to the top of the previous readout */
        }
        prev_lines = rmon_readout(stdout, &st, d->app, true);
    } else if (d->o.readout == 2 && st.seq % 10u == 1u) {
        (void)rmon_readout(stdout, &st, d->app, false);
    }
    check_outputs_written(d);
}

/* ENETDOWN: the kernel reports it once per NETDEV_DOWN of the bound interface as the socket's
 * error, to whichever call comes first, a read or a send (the call clears it), also when the
 * interface is being removed (it is closed first, then unregistered); a send while down then
 * fails with ENETDOWN every time. One down is one event: classified at the next cycle (so a
 * removal counts only as link_gone), and not counted again until the link was seen up. */
static void note_down(daemon_t *d)
{
    d->down_pending = true;
}

static void classify_down(daemon_t *d)
{
    if (!d->down_pending) {
        return;
    }
    d->down_pending = false;
    if (d->link_down) {
        return; /* the same down, reported again */
    }
    if (d->gone || if_nametoindex(d->o.iface) != (unsigned)d->sock.ifindex) {
        return; /* a removal (the name is gone, or names a new interface): ENODEV follows */
    }
    d->link_down = true;
    d->app->c.link_down++;
    rmon_log(&d->log, "link", "%s is down (ENETDOWN): socket kept, waiting", d->o.iface);
}

/* Log what a frame did to the PinionSpeed sequence (lost frames, a resync), rate limited. */
static void log_sequence(daemon_t *d, const rmon_counters_t *before, const char *where)
{
    const rmon_counters_t *c = &d->app->c;
    char text[448]; /* where (< 300) and the longest message */
    if (c->lost_frames != before->lost_frames) {
        snprintf(text, sizeof(text), "%s%s%llu PinionSpeed frames lost", where != NULL ? where : "",
                 where != NULL ? ": " : "",
                 (unsigned long long)(c->lost_frames - before->lost_frames));
        rmon_log_limited(&d->log, "gap", text);
    }
    if (c->seq_resyncs != before->seq_resyncs) {
        snprintf(text, sizeof(text),
                 "%s%sPinionSpeed sequence resynchronised (frames lost there unknown)",
                 where != NULL ? where : "", where != NULL ? ": " : "");
        rmon_log_limited(&d->log, "gap", text);
    }
}

/* ---- transmit with back-pressure ------------------------------------------------------- */
static void tx_flush(daemon_t *d)
{
    while (d->txq.n > 0u && d->sock.fd >= 0) {
        const rattle_can_frame_t *f = &d->txq.f[d->txq.head];
        int rc = rmon_can_send(&d->sock, f);
        if (rc == -ENOBUFS || rc == -EAGAIN) {
            return; /* poll for POLLOUT */
        }
        if (rc == 0) {
            d->app->c.tx_frames++;
            write_frame_log(d, f, real_ns());
        } else {
            d->app->c.tx_errors++; /* every frame that could not be sent */
            if (rc == -ENETDOWN) {
                note_down(d); /* the down may surface here first (one event: classify_down) */
            }
        }
        d->txq.head = (d->txq.head + 1u) % TXQ_LEN;
        d->txq.n--;
    }
}

static void tx_frames(daemon_t *d, const rattle_can_frame_t *f, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        if (d->sock.fd < 0) {
            d->app->c.tx_errors++; /* interface gone: nothing to send on */
            continue;
        }
        if (d->txq.n == TXQ_LEN) { /* queue full: drop the oldest, count it */
            d->txq.head = (d->txq.head + 1u) % TXQ_LEN;
            d->txq.n--;
            d->app->c.tx_errors++;
        }
        d->txq.f[(d->txq.head + d->txq.n) % TXQ_LEN] = f[i];
        d->txq.n++;
    }
    tx_flush(d);
}

/* One status update; diag: Diagnostics is due too. Every frame goes to the bus before stdout is
 * written (a slow stdout, e.g. a file on a busy network share, must not delay the bus). */
static void publish(daemon_t *d, uint64_t t_ns, bool diag)
{
    rattle_can_frame_t out[RMON_TX_MAX];
    rmon_status_t st;
    unsigned n = rmon_app_tick(d->app, t_ns, out, &st);
    tx_frames(d, out, n);
    if (diag) {
        rattle_can_frame_t df;
        unsigned nd = rmon_app_diag(d->app, &df);
        tx_frames(d, &df, nd);
    }
    print_status(d, &st);
}

/* ---- receive ----------------------------------------------------------------------------- */
/* CLOCK_REALTIME - CLOCK_MONOTONIC (the kernel stamps frames on the realtime clock, the logic runs
 * monotonic), from a monotonic-realtime-monotonic bracket no wider than 50 us, so a stall between
 * the reads (a descheduled VM) cannot skew it; whole microseconds, so every receive time keeps
 * its microsecond stamp exactly. Kept unless it moves by more than 1 ms (the realtime clock was
 * set). */
static void update_rt_offset(daemon_t *d)
{
    for (unsigned i = 0; i < 3u; i++) {
        const uint64_t m1 = mono_ns();
        const uint64_t r = real_ns();
        const uint64_t m2 = mono_ns();
        if (m2 - m1 > 50000u && (i < 2u || d->have_rt_off)) {
            continue;
        }
        const uint64_t off = ((r - (m1 + (m2 - m1) / 2u)) + 500u) / 1000u * 1000u;
        const uint64_t diff = off > d->rt_off_ns ? off - d->rt_off_ns : d->rt_off_ns - off;
        if (!d->have_rt_off || diff > 1000000u) {
            d->rt_off_ns = off;
            d->have_rt_off = true;
        }
        return;
    }
}

/* Monotonic receive time of a frame: its kernel stamp (so a late read is not mistaken for a late
 * frame), never after the present (*now is re-read when a stamp is after it: frames keep arriving
 * while a batch is read). */
static uint64_t rx_time(daemon_t *d, const rmon_can_rx_meta_t *m, uint64_t *now)
{
    if (m->t_ns == 0u || m->t_ns <= d->rt_off_ns) {
        *now = mono_ns();
        return *now;
    }
    const uint64_t t = m->t_ns - d->rt_off_ns;
    if (t > *now) {
        *now = mono_ns();
    }
    return t > *now ? *now : t;
}

static void on_rx(daemon_t *d, const rattle_can_frame_t *f, const rmon_can_rx_meta_t *m,
                  uint64_t *now)
{
    rmon_app_t *app = d->app;
    if (m->new_drops != 0u) {
        app->c.kernel_drops += m->new_drops;
        rmon_log(&d->log, "drop", "kernel dropped %u frames (receive queue full)",
                 (unsigned)m->new_drops);
    }
    switch (m->kind) {
    case RMON_CAN_RX_FRAME: {
        const uint64_t t = rx_time(d, m, now);
        d->t_rx_last = t;
        rmon_counters_t before = app->c;
        rmon_app_on_frame(app, f, t);
        if (app->c.rx_used == before.rx_used) {
            rmon_log_reject(&d->log, &before, &app->c, f, NULL);
        }
        log_sequence(d, &before, NULL);
        break;
    }
    case RMON_CAN_RX_ERROR:
        rmon_app_on_error_frame(app, m->err_class);
        rmon_log(&d->log, "errframe", "error frame class 0x%03" PRIx32, m->err_class);
        break;
    case RMON_CAN_RX_BADLEN:
        app->c.rx_frames++;
        app->c.rej_length++;
        rmon_log(&d->log, "reject", "read of a wrong size");
        break;
    case RMON_CAN_RX_OTHER:
    default:
        app->c.rx_frames++;
        app->c.rej_unknown_id++;
        rmon_log(&d->log, "reject", "extended or remote frame");
        break;
    }
    /* (a frame read after an ENETDOWN says nothing about the link: it may have been queued
     * before the interface went down; the cycle classifies the ENETDOWN) */
}

static void sock_gone(daemon_t *d)
{
    rmon_can_close(&d->sock);
    d->down_pending = false;
    d->link_down = false;
    if (!d->gone) {
        d->gone = true;
        d->app->c.link_gone++;
        rmon_log(&d->log, "link", "%s was removed (ENODEV): waiting for it to return", d->o.iface);
    }
    d->txq.n = 0;
    d->reopen_ms = REOPEN_MIN_MS;
    d->next_reopen_ns = mono_ns() + (uint64_t)d->reopen_ms * 1000000u;
}

/* Read at most RX_BATCH frames. Returns true if the queue was read empty (or the socket is
 * gone), false if frames may still wait (a batch cut short). ENODEV comes before the frames
 * queued ahead of it (a read returns the socket error first): those are read to the end before
 * the socket is closed, so nothing received before a removal is lost. */
static bool rx_drain(daemon_t *d)
{
    uint64_t now = mono_ns();
    bool unregistered = false;
    update_rt_offset(d);
    for (unsigned i = 0; (i < RX_BATCH || unregistered) && d->sock.fd >= 0; i++) {
        rattle_can_frame_t f;
        rmon_can_rx_meta_t m;
        int rc = rmon_can_recv(&d->sock, &f, &m);
        if (rc == 0) {
            if (unregistered) {
                sock_gone(d);
            }
            return true;
        }
        if (rc > 0) {
            on_rx(d, &f, &m, &now);
            if (d->o.on_update && rmon_app_has_new_output(d->app)) {
                publish(d, mono_ns(), false);
            }
            continue;
        }
        if (rc == -ENETDOWN) {
            note_down(d);
            continue;
        }
        if (rc == -ENODEV) {
            unregistered = true; /* read what was queued before it, then close */
            continue;
        }
        rmon_log(&d->log, "error", "recv: %s", strerror(-rc));
        if (unregistered) {
            sock_gone(d);
        }
        return true;
    }
    return d->sock.fd < 0;
}

/* IFF_UP of the interface (for logging the link coming back while no frame arrives). */
static bool iface_up(const daemon_t *d)
{
    struct ifreq ifr;
    memset(&ifr, 0, sizeof(ifr));
    snprintf(ifr.ifr_name, sizeof(ifr.ifr_name), "%s", d->o.iface);
    if (d->sock.fd < 0 || ioctl(d->sock.fd, SIOCGIFFLAGS, &ifr) != 0) {
        return false;
    }
    return (ifr.ifr_flags & IFF_UP) != 0;
}

static void try_reopen(daemon_t *d, uint64_t now)
{
    if (!d->gone || now < d->next_reopen_ns) {
        return;
    }
    if (rmon_can_iface_exists(d->o.iface)) {
        int rc = rmon_can_reopen(&d->sock);
        if (rc == 0) {
            d->gone = false;
            d->link_down = !iface_up(d);
            d->app->c.reopened++;
            rmon_log(&d->log, "link", "%s is back: socket re-created%s", d->o.iface,
                     d->link_down ? " (interface still down)" : "");
            return;
        }
        rmon_log(&d->log, "link", "re-creating the socket on %s failed: %s", d->o.iface,
                 strerror(-rc));
    }
    d->reopen_ms = d->reopen_ms * 2u > REOPEN_MAX_MS ? REOPEN_MAX_MS : d->reopen_ms * 2u;
    d->next_reopen_ns = now + (uint64_t)d->reopen_ms * 1000000u;
}

/* ---- live loop --------------------------------------------------------------------------- */
static int run_live(daemon_t *d)
{
    rmon_can_config_t cc;
    memset(&cc, 0, sizeof(cc));
    snprintf(cc.ifname, sizeof(cc.ifname), "%s", d->o.iface);
    /* The contract's input block 0x0C0..0x0CF: IDs in it that the contract does not define are
     * counted as unknown; traffic outside it belongs to other nodes and is filtered by the
     * kernel. */
    cc.filters[0].id = RATTLE_CAN_ID_PINION_SPEED & 0x7F0u;
    cc.filters[0].mask = 0x7F0u;
    cc.n_filters = 1;
    cc.err_mask = CAN_ERR_MASK;
    cc.rcvbuf_bytes = d->o.rcvbuf;
    int rc = rmon_can_open(&d->sock, &cc);
    if (rc == -EAFNOSUPPORT || rc == -EPROTONOSUPPORT) {
        fprintf(stderr,
                "rattlemon: this kernel has no SocketCAN (socket(PF_CAN): %s); "
                "see tests/vm/canvm.sh for a VM with one\n",
                strerror(-rc));
        d->nothing_read = true; /* no summary, no counter table (docs/daemon.md) */
        return 3;
    }
    if (rc == -ENODEV) {
        fprintf(stderr, "rattlemon: interface %s does not exist yet: waiting for it\n", d->o.iface);
        d->sock.cfg = cc;
        d->sock.fd = -1;
        d->gone = true;
        d->reopen_ms = REOPEN_MIN_MS;
        d->next_reopen_ns = mono_ns();
    } else if (rc != 0) {
        fprintf(stderr, "rattlemon: cannot open CAN socket on %s: %s\n", d->o.iface, strerror(-rc));
        return 1;
    } else {
        d->link_down = !iface_up(d); /* a state at start, not a counted event */
    }

    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigprocmask(SIG_BLOCK, &mask, NULL);
    signal(SIGPIPE, SIG_IGN);
    int sfd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
    int tfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
    if (sfd < 0 || tfd < 0) {
        fprintf(stderr, "rattlemon: signalfd/timerfd: %s\n", strerror(errno));
        return 1;
    }
    struct itimerspec its;
    memset(&its, 0, sizeof(its));
    its.it_interval.tv_nsec = (long)RMON_STATUS_PERIOD_NS;
    its.it_value.tv_nsec = (long)RMON_STATUS_PERIOD_NS;
    timerfd_settime(tfd, 0, &its, NULL);

    const uint64_t t_start = mono_ns();
    const uint64_t t_end =
        d->o.duration_s > 0.0 ? t_start + (uint64_t)(d->o.duration_s * 1e9) : UINT64_MAX;
    unsigned diag_div = 0;
    int exit_code = 0;
    uint64_t due = t_start; /* when the update being handled was due */
    rmon_log(&d->log, "start", "rattlemon %s on %s, %u gear pair(s)", RMON_VERSION, d->o.iface,
             (unsigned)d->app->n_pairs);
    for (;;) {
        struct pollfd p[3];
        p[0].fd = sfd;
        p[0].events = POLLIN;
        p[1].fd = tfd;
        p[1].events = POLLIN;
        p[2].fd = d->sock.fd; /* -1 while the interface is gone: ignored by poll */
        p[2].events = (short)(POLLIN | (d->txq.n > 0u ? POLLOUT : 0));
        p[0].revents = p[1].revents = p[2].revents = 0;
        int n = poll(p, 3, -1);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            fprintf(stderr, "rattlemon: poll: %s\n", strerror(errno));
            exit_code = 1;
            break;
        }
        if ((p[0].revents & POLLIN) != 0) {
            struct signalfd_siginfo si;
            if (read(sfd, &si, sizeof(si)) == (ssize_t)sizeof(si)) {
                rmon_log(&d->log, "stop", "signal %u", (unsigned)si.ssi_signo);
            }
            break;
        }
        if (d->sock.fd >= 0 && (p[2].revents & (POLLIN | POLLERR)) != 0) {
            (void)rx_drain(d);
        }
        if (d->sock.fd >= 0 && (p[2].revents & POLLOUT) != 0) {
            tx_flush(d);
        }
        if ((p[1].revents & POLLIN) != 0) {
            uint64_t exp = 0;
            if (read(tfd, &exp, sizeof(exp)) != (ssize_t)sizeof(exp)) {
                continue;
            }
            if (exp > 1u) {
                d->app->c.tick_overruns += exp - 1u;
            }
            uint64_t now = mono_ns();
            due += exp * RMON_STATUS_PERIOD_NS;
            if (now > due + RMON_STATUS_PERIOD_NS) {
                d->app->c.late_updates++;
            }
            (void)rx_drain(d); /* an ENODEV may be queued behind the ENETDOWN */
            classify_down(d);
            try_reopen(d, now);
            if (d->link_down && !d->gone && iface_up(d)) {
                d->link_down = false;
                rmon_log(&d->log, "link", "%s is up again", d->o.iface);
            }
            /* Publish what has arrived, not an older picture. Staleness is judged at the time up
             * to which every frame has been read: now, or, if frames still wait (a batch cut
             * short after a stall), the receive time of the last frame read (the frames behind
             * it are judged by their own receive times when they are read). */
            const bool empty = rx_drain(d);
            /* count timer periods, not wake-ups: a late loop must not stretch the 1 s cycle */
            diag_div += (unsigned)(exp > 10u ? 10u : exp);
            const bool diag = diag_div >= RMON_DIAG_PERIOD_NS / RMON_STATUS_PERIOD_NS;
            if (diag) {
                diag_div -= (unsigned)(RMON_DIAG_PERIOD_NS / RMON_STATUS_PERIOD_NS);
            }
            publish(d, empty || d->t_rx_last > now ? now : d->t_rx_last, diag);
            if (now >= t_end) {
                rmon_log(&d->log, "stop", "duration reached");
                break;
            }
            if (d->out_failed) {
                exit_code = 1;
                break;
            }
        }
    }
    rmon_can_close(&d->sock);
    close(sfd);
    close(tfd);
    return exit_code;
}

/* ---- replay (offline): rmon_feed's schedule, the daemon's logging as its hooks ---------- */
static void replay_frames(void *ctx, const rattle_can_frame_t *f, unsigned n, uint64_t t)
{
    daemon_t *d = ctx;
    d->t_log = t;
    for (unsigned i = 0; i < n; i++) {
        write_frame_log(d, &f[i], t);
    }
}

static void replay_status(void *ctx, const rmon_status_t *st)
{
    daemon_t *d = ctx;
    d->t_log = st->t_ns;
    print_status(d, st);
}

/* A time jump (rmon_feed applies the rule): logged, the inputs restart. */
static void replay_jump(void *ctx, int64_t by_ns, uint64_t t)
{
    daemon_t *d = ctx;
    d->t_log = t;
    if (by_ns < 0) {
        rmon_log(&d->log, "jump", "%s: log time steps back by %.3f s: a gap, inputs restart",
                 d->where, (double)-by_ns * 1e-9);
    } else {
        rmon_log(&d->log, "jump", "%s: log time jumps forward by %.3f s: a gap, inputs restart",
                 d->where, (double)by_ns * 1e-9);
    }
}

/* The start line at the first record; the run ends at --duration or when output failed. */
static bool replay_at(void *ctx, uint64_t t, uint64_t t_first)
{
    daemon_t *d = ctx;
    d->t_log = t;
    if (!d->replay_started) {
        d->replay_started = true;
        rmon_log(&d->log, "start", "rattlemon %s replaying %s, %u gear pair(s)", RMON_VERSION,
                 d->o.replay, (unsigned)d->app->n_pairs);
    }
    if (t - t_first >= d->dur_ns) {
        rmon_log(&d->log, "stop", "duration reached at %s", d->where);
        return false;
    }
    return !d->out_failed;
}

/* What the app did with a record: rejects and sequence events to the event log. */
static void replay_handled(void *ctx, const rmon_replay_rec_t *r, const rmon_counters_t *before,
                           uint64_t t)
{
    daemon_t *d = ctx;
    const rmon_counters_t *c = &d->app->c;
    d->t_log = t;
    if (r->kind == RMON_CAN_RX_FRAME) {
        if (c->rx_used == before->rx_used && c->rx_foreign == before->rx_foreign) {
            rmon_log_reject(&d->log, before, c, &r->frame, d->where);
        }
        log_sequence(d, before, d->where);
    } else if (r->kind == RMON_CAN_RX_ERROR) {
        rmon_log(&d->log, "errframe", "%s: error frame class 0x%03" PRIx32, d->where, r->err_class);
    } else {
        char text[448]; /* where (< 300), what and the message */
        snprintf(text, sizeof(text), "unknown id: %s: %s (not a classic CAN data frame)", d->where,
                 r->what != NULL ? r->what : "frame");
        rmon_log_limited(&d->log, "reject", text);
    }
}

static int run_replay(daemon_t *d)
{
    rmon_replay_t rp;
    char err[512];
    if (rmon_replay_open(&rp, d->o.replay, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattlemon: %s\n", err);
        d->nothing_read = true;
        return 2;
    }
    rmon_log_set_time(&d->log, &d->t_log);
    d->dur_ns = d->o.duration_s > 0.0 ? (uint64_t)(d->o.duration_s * 1e9) : UINT64_MAX;
    const rmon_feed_sink_t sink = {.ctx = d,
                                   .frames = replay_frames,
                                   .status = replay_status,
                                   .used = NULL,
                                   .handled = replay_handled,
                                   .jump = replay_jump,
                                   .at = replay_at};
    rmon_feed_t fd;
    rmon_feed_init(&fd, d->app, d->o.on_update, &sink);
    int rc_exit = 0;
    while (!d->out_failed) {
        rmon_replay_rec_t r;
        int rc = rmon_replay_next(&rp, &r, err, sizeof(err));
        if (rc == -2) {
            fprintf(stderr, "rattlemon: %s\n", err);
            rmon_log(&d->log, "error", "%s", err);
            d->nothing_read = rp.records == 0u;
            rc_exit = 2;
            break;
        }
        if (rc < 0) {
            if (d->app->c.malformed_lines == 0u) {
                fprintf(stderr,
                        "rattlemon: %s (the first malformed line; all are counted in "
                        "malformed_lines, the rest of the log is replayed)\n",
                        err);
            }
            rmon_feed_malformed(&fd); /* not a frame: its own counter, never fatal */
            char text[600];
            snprintf(text, sizeof(text), "malformed line: %s", err);
            rmon_log_limited(&d->log, "reject", text);
            continue;
        }
        if (rc == 0) {
            rmon_log(&d->log, "stop", "end of log %s", d->o.replay);
            break;
        }
        char where[300];
        snprintf(where, sizeof(where), "%s:%u", d->o.replay, rp.line);
        d->where = where;
        const bool go_on = rmon_feed_record(&fd, &r);
        d->where = NULL;
        if (!go_on) {
            break;
        }
    }
    rmon_replay_close(&rp);
    if (d->out_failed) {
        return 1;
    }
    if (rc_exit == 0 && d->app->c.malformed_lines > 0u) {
        fprintf(stderr, "rattlemon: %s: %llu malformed line(s), the first named above: exit %d\n",
                d->o.replay, (unsigned long long)d->app->c.malformed_lines, EXIT_DAMAGED);
        rc_exit = EXIT_DAMAGED;
    }
    return rc_exit;
}

/* a - b of two getrusage times, s. */
static double tv_diff_s(const struct timeval *a, const struct timeval *b)
{
    return (double)(a->tv_sec - b->tv_sec) + (double)(a->tv_usec - b->tv_usec) * 1e-6;
}

int main(int argc, char **argv)
{
    static daemon_t d; /* large (monitor state): not on the stack */
    static rmon_app_t app;
    static rattle_conf_gearbox_t conf;
    if (rmon_parse_args(argc, argv, &d.o) != 0) {
        return 2;
    }
    char err[512];
    rattle_err_t e = rattle_conf_load(d.o.config, &conf, err, sizeof(err));
    if (e != RATTLE_OK) {
        fprintf(stderr, "rattlemon: %s\n", err);
        return 2;
    }
    if (rmon_app_init(&app, &conf, &d.o.app, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattlemon: %s\n", err);
        return 2;
    }
    d.app = &app;
    d.sock.fd = -1;
    if (rmon_check_outputs(&d.o) != 0) {
        return 2;
    }
    if (rmon_log_open(&d.log, d.o.log, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattlemon: %s\n", err);
        return 2;
    }
    if (d.o.write_log != NULL) {
        d.wlog = fopen(d.o.write_log, "w");
        if (d.wlog == NULL) {
            fprintf(stderr, "rattlemon: cannot write %s: %s\n", d.o.write_log, strerror(errno));
            return 2;
        }
        setvbuf(d.wlog, NULL, _IOLBF, 0);
    }
    struct rusage ru0, ru;
    getrusage(RUSAGE_SELF, &ru0); /* the run's interval: start-up is in neither figure */
    const uint64_t t0 = mono_ns();
    int rc = d.o.replay != NULL ? run_replay(&d) : run_live(&d);
    getrusage(RUSAGE_SELF, &ru);
    rmon_usage_t use;
    use.wall_s = (double)(mono_ns() - t0) * 1e-9;
    use.cpu_user_s = tv_diff_s(&ru.ru_utime, &ru0.ru_utime);
    use.cpu_sys_s = tv_diff_s(&ru.ru_stime, &ru0.ru_stime);
    rmon_app_sync_counters(&app);
    if (d.nothing_read) {
        /* the message said why; an all-zero table would only hide it */
        (void)rmon_log_close(&d.log, err, sizeof(err));
        if (d.wlog != NULL) {
            (void)fclose(d.wlog);
        }
        return rc;
    }
    if (d.o.json && !d.out_failed) {
        rmon_json_summary(stdout, &app.c, &use);
    }
    check_outputs_written(&d);
    if (d.wlog != NULL && fclose(d.wlog) != 0 && !d.out_failed) {
        fprintf(stderr, "rattlemon: cannot write -w %s: %s\n", d.o.write_log, strerror(errno));
        d.out_failed = true;
    }
    if (!d.o.quiet) {
        rmon_text_summary(stderr, &app.c, &use);
    }
    rmon_log_summary(&d.log, &app.c);
    if (rmon_log_close(&d.log, err, sizeof(err)) != 0 && !d.out_failed) {
        fprintf(stderr, "rattlemon: %s\n", err);
        d.out_failed = true;
    }
    if (d.out_failed && rc == 0) {
        rc = 1;
    }
    return rc;
}
