/* rattlemon event log (--log FILE): one timestamped line per event, rejected frames rate limited
 * (the first RMON_LOG_BURST per second are written, the rest counted as suppressed). */
#ifndef RMON_LOG_H
#define RMON_LOG_H

#include <stdint.h>
#include <stdio.h>

#include "rattle/can.h"
#include "rmon_app.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RMON_LOG_BURST 20u /* reject lines per second before suppression */

typedef struct rmon_log {
    FILE *f;               /* NULL: logging off */
    uint64_t window_s;     /* current one-second window (CLOCK_MONOTONIC seconds) */
    unsigned in_window;    /* reject lines written in the window */
    uint64_t suppressed;   /* reject lines not written in the window */
    const uint64_t *t_src; /* NULL: stamps are wall-clock time; else *t_src, ns since the epoch
                              (replay: the log's own time) */
    const char *path;      /* for error messages */
} rmon_log_t;

/* Open path for appending (path NULL: logging off). Returns 0 or -1 with err filled. */
int rmon_log_open(rmon_log_t *log, const char *path, char *err, size_t errlen);

/* Stamp lines with *t_ns (ns since the epoch) instead of the wall clock; the rate limit of
 * reject lines then runs on that time too. t_ns NULL: wall clock again. */
void rmon_log_set_time(rmon_log_t *log, const uint64_t *t_ns);

/* 0 while every line was written; -1 after a write error (err: "log PATH: reason"). */
int rmon_log_check(rmon_log_t *log, char *err, size_t errlen);

/* "2026-12-13T08:00:00.123456Z tag message" */
void rmon_log(rmon_log_t *log, const char *tag, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Log why a frame was rejected, from the counter that changed between before and after:
 * "REASON: WHAT: ID#DATA". what: where the frame came from (replay: "LOG:LINE") or NULL. Rate
 * limited. */
void rmon_log_reject(rmon_log_t *log, const rmon_counters_t *before, const rmon_counters_t *after,
                     const rattle_can_frame_t *f, const char *what);

/* A rejected line or frame with its own text (rate limited like rmon_log_reject). */
void rmon_log_limited(rmon_log_t *log, const char *tag, const char *text);

/* Every counter, one line each. */
void rmon_log_summary(rmon_log_t *log, const rmon_counters_t *c);

/* Close; 0, or -1 if the last lines could not be written (err filled). */
int rmon_log_close(rmon_log_t *log, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* RMON_LOG_H */
