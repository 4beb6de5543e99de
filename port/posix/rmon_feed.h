/* rattlemon offline driver: the log-time schedule of rattlemon --replay, shared by rattlemon and
 * rattle-analyze (one behaviour, one place).
 *
 * Records (frames with their log time, in order) go to rmon_app_on_frame(); before each record,
 * every status cycle (100 ms of log time, the first one 100 ms after the first record) that has
 * passed is computed with rmon_app_tick(), and every tenth with rmon_app_diag() as well. The
 * frames a cycle produces and the published update go to the caller's sink. No I/O here. */
#ifndef RMON_FEED_H
#define RMON_FEED_H

#include <stdbool.h>
#include <stdint.h>

#include "rmon_app.h"
#include "rmon_replay.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Replay time rules (rattlemon --replay and rattle-analyze): log time forward by more than
 * RMON_JUMP_FWD_NS or back by more than RMON_JUMP_BACK_NS (two logs concatenated) is a time jump:
 * the updates up to the point where every input is stale are published, then the inputs restart
 * (rmon_app_time_jump); work stays bounded whatever the time stamps. */
#define RMON_JUMP_FWD_NS  10000000000ull /* 10 s */
#define RMON_JUMP_BACK_NS 1000000000ull  /* 1 s */

/* Where the results go, and the caller's hooks; any callback may be NULL. ctx is passed back
 * unchanged. Order per record: time rules (a jump: its cycles, then jump), at, the cycles due,
 * the record (used, handled), an on_update publish. */
typedef struct rmon_feed_sink {
    void *ctx;
    /* n frames published at log time t_ns (status frames of a cycle, or the Diagnostics frame) */
    void (*frames)(void *ctx, const rattle_can_frame_t *f, unsigned n, uint64_t t_ns);
    /* one published update (every status cycle, and with on_update after each new output) */
    void (*status)(void *ctx, const rmon_status_t *st);
    /* a data frame that passed every check and was used, at log time t_ns */
    void (*used)(void *ctx, const rattle_can_frame_t *f, uint64_t t_ns);
    /* any record, just after the app took it at logic time t_ns; before = the counters before
     * it (what changed says what happened: a reject, a gap, ...) */
    void (*handled)(void *ctx, const rmon_replay_rec_t *r, const rmon_counters_t *before,
                    uint64_t t_ns);
    /* a time jump of the log (forward > 0, backward < 0 ns): the inputs restart at logic time
     * t_ns */
    void (*jump)(void *ctx, int64_t by_ns, uint64_t t_ns);
    /* a record at logic time t_ns (the first record's: t_first_ns), before the cycles due up to
     * it; false ends the run there (nothing more of this record is done) */
    bool (*at)(void *ctx, uint64_t t_ns, uint64_t t_first_ns);
} rmon_feed_sink_t;

/* Driver state; caller-allocated. */
typedef struct rmon_feed {
    rmon_app_t *app;
    rmon_feed_sink_t sink;
    bool on_update;     /* also publish as soon as the estimator has a new output */
    bool started;       /* a record was seen */
    uint64_t t_first;   /* logic time of the first record, ns */
    uint64_t next_tick; /* log time of the next status cycle, ns */
    uint64_t t_last;    /* logic time of the last record, ns (time never steps back) */
    uint64_t off;       /* added to the log time after backward jumps, ns */
    unsigned diag_div;  /* status cycles since the last Diagnostics frame, 0 .. 9 */
} rmon_feed_t;

/* Start a run on app (already initialized). sink may be NULL (nothing reported). */
void rmon_feed_init(rmon_feed_t *fd, rmon_app_t *app, bool on_update, const rmon_feed_sink_t *sink);

/* One record of the log (any kind): runs the cycles due before it, then hands it to the app. A
 * record slightly older than the previous one is taken at the previous one's time; a time jump
 * (RMON_JUMP_*) is a gap. Returns false if the at hook ended the run (record not taken). */
bool rmon_feed_record(rmon_feed_t *fd, const rmon_replay_rec_t *r);

/* n edge timestamps captured up to log time t_ns (rmon_app_use_edges first): the same time rules
 * and cycles as a record, then rmon_app_on_edges. Returns false if the at hook ended the run. */
bool rmon_feed_edges(rmon_feed_t *fd, uint64_t t_ns, const uint32_t *counts, unsigned n);

/* The edge input's timeout check at log time t_ns, between edges, with the timer's count then
 * (rmon_app_edge_idle): the same time rules and cycles as a record. Returns false if the at hook
 * ended the run. */
bool rmon_feed_edge_idle(rmon_feed_t *fd, uint64_t t_ns, uint32_t count_now);

/* A line that is not a frame: counted as a malformed line (malformed_lines), never fatal. */
void rmon_feed_malformed(rmon_feed_t *fd);

#ifdef __cplusplus
}
#endif

#endif /* RMON_FEED_H */
