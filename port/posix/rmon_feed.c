/* rattlemon offline driver (see rmon_feed.h). */
#include "rmon_feed.h"

#include <string.h>

void rmon_feed_init(rmon_feed_t *fd, rmon_app_t *app, bool on_update, const rmon_feed_sink_t *sink)
{
    memset(fd, 0, sizeof(*fd));
    fd->app = app;
    fd->on_update = on_update;
    if (sink != NULL) {
        fd->sink = *sink;
    }
}

/* Frames produced at t_ns: counted as sent, then handed to the sink. */
static void emit(rmon_feed_t *fd, const rattle_can_frame_t *f, unsigned n, uint64_t t_ns)
{
    fd->app->c.tx_frames += n;
    if (n > 0u && fd->sink.frames != NULL) {
        fd->sink.frames(fd->sink.ctx, f, n, t_ns);
    }
}

static void publish(rmon_feed_t *fd, uint64_t t_ns)
{
    rattle_can_frame_t out[RMON_TX_MAX];
    rmon_status_t st;
    unsigned n = rmon_app_tick(fd->app, t_ns, out, &st);
    emit(fd, out, n, t_ns);
    if (fd->sink.status != NULL) {
        fd->sink.status(fd->sink.ctx, &st);
    }
}

static void run_cycles(rmon_feed_t *fd, uint64_t t_ns)
{
    while (t_ns >= fd->next_tick) {
        publish(fd, fd->next_tick);
        if (++fd->diag_div >= RMON_DIAG_PERIOD_NS / RMON_STATUS_PERIOD_NS) {
            fd->diag_div = 0;
            rattle_can_frame_t df;
            unsigned nd = rmon_app_diag(fd->app, &df);
            emit(fd, &df, nd, fd->next_tick);
        }
        fd->next_tick += RMON_STATUS_PERIOD_NS;
    }
}

/* Log time -> logic time by the jump rules (RMON_JUMP_*), running a forward jump's cycles. */
static uint64_t logic_time(rmon_feed_t *fd, uint64_t t_log)
{
    uint64_t t = t_log + fd->off;
    rmon_app_t *app = fd->app;
    if (!fd->started) {
        fd->started = true;
        fd->next_tick = t + RMON_STATUS_PERIOD_NS;
        fd->t_first = t;
        fd->t_last = t;
    }
    if (t + RMON_JUMP_BACK_NS < fd->t_last) {
        const uint64_t back = fd->t_last - t;
        fd->off += back;
        t = fd->t_last;
        rmon_app_time_jump(app);
        if (fd->sink.jump != NULL) {
            fd->sink.jump(fd->sink.ctx, -(int64_t)back, t);
        }
    } else if (t > fd->t_last + RMON_JUMP_FWD_NS) {
        /* publish until every input is stale, then restart the clock at the new time */
        const uint64_t to = app->opt.speed_timeout_ns > app->opt.state_timeout_ns
                                ? app->opt.speed_timeout_ns
                                : app->opt.state_timeout_ns;
        run_cycles(fd, fd->t_last + to + RMON_STATUS_PERIOD_NS);
        rmon_app_time_jump(app);
        if (fd->sink.jump != NULL) {
            fd->sink.jump(fd->sink.ctx, (int64_t)(t - fd->t_last), t);
        }
        fd->next_tick = t + RMON_STATUS_PERIOD_NS;
    } else if (t < fd->t_last) {
        t = fd->t_last; /* a small step back (reordered frames): same time */
    } else {
        /* in order */
    }
    fd->t_last = t;
    return t;
}

/* An input at log time t_log: its logic time in *t, the at hook, the cycles due before it.
 * false: the hook ended the run. */
static bool input_at(rmon_feed_t *fd, uint64_t t_log, uint64_t *t)
{
    *t = logic_time(fd, t_log);
    if (fd->sink.at != NULL && !fd->sink.at(fd->sink.ctx, *t, fd->t_first)) {
        return false;
    }
    run_cycles(fd, *t);
    return true;
}

bool rmon_feed_edges(rmon_feed_t *fd, uint64_t t_ns, const uint32_t *counts, unsigned n)
{
    uint64_t t;
    if (!input_at(fd, t_ns, &t)) {
        return false;
    }
    rmon_app_on_edges(fd->app, counts, n, t);
    return true;
}

bool rmon_feed_edge_idle(rmon_feed_t *fd, uint64_t t_ns, uint32_t count_now)
{
    uint64_t t;
    if (!input_at(fd, t_ns, &t)) {
        return false;
    }
    rmon_app_edge_idle(fd->app, count_now);
    return true;
}

bool rmon_feed_record(rmon_feed_t *fd, const rmon_replay_rec_t *r)
{
    rmon_app_t *app = fd->app;
    uint64_t t;
    if (!input_at(fd, r->t_ns, &t)) {
        return false;
    }
    const rmon_counters_t before = app->c;
    switch (r->kind) {
    case RMON_CAN_RX_FRAME:
        rmon_app_on_frame(app, &r->frame, t);
        if (app->c.rx_used != before.rx_used && fd->sink.used != NULL) {
            fd->sink.used(fd->sink.ctx, &r->frame, t);
        }
        break;
    case RMON_CAN_RX_ERROR:
        rmon_app_on_error_frame(app, r->err_class);
        break;
    case RMON_CAN_RX_BADLEN:
        app->c.rx_frames++;
        app->c.rej_length++;
        break;
    case RMON_CAN_RX_OTHER:
    default:
        app->c.rx_frames++;
        app->c.rej_unknown_id++; /* not a classic data frame: not an input of the contract */
        break;
    }
    if (fd->sink.handled != NULL) {
        fd->sink.handled(fd->sink.ctx, r, &before, t);
    }
    if (r->kind == RMON_CAN_RX_FRAME && fd->on_update && rmon_app_has_new_output(app)) {
        publish(fd, t);
    }
    return true;
}

void rmon_feed_malformed(rmon_feed_t *fd)
{
    fd->app->c.malformed_lines++;
}
