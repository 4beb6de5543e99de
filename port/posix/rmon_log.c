/* rattlemon event log (see rmon_log.h). */
#define _GNU_SOURCE
#include "rmon_log.h"

#include <errno.h>
#include <stdbool.h>
#include <stdarg.h>
#include <string.h>
#include <time.h>

#include "rmon_out.h"

int rmon_log_open(rmon_log_t *log, const char *path, char *err, size_t errlen)
{
    memset(log, 0, sizeof(*log));
    if (path == NULL) {
        return 0;
    }
    log->f = fopen(path, "a");
    if (log->f == NULL) {
        snprintf(err, errlen, "cannot open log %s: %s", path, strerror(errno));
        return -1;
    }
    setvbuf(log->f, NULL, _IOLBF, 0);
    log->path = path;
    return 0;
}

void rmon_log_set_time(rmon_log_t *log, const uint64_t *t_ns)
{
    log->t_src = t_ns;
}

int rmon_log_check(rmon_log_t *log, char *err, size_t errlen)
{
    if (log->f == NULL) {
        return 0;
    }
    if (fflush(log->f) != 0 || ferror(log->f) != 0) {
        snprintf(err, errlen, "cannot write log %s: %s", log->path,
                 errno != 0 ? strerror(errno) : "write error");
        return -1;
    }
    return 0;
}

static void now_of(const rmon_log_t *log, struct timespec *ts)
{
    if (log->t_src != NULL) {
        ts->tv_sec = (time_t)(*log->t_src / 1000000000u);
        ts->tv_nsec = (long)(*log->t_src % 1000000000u);
    } else {
        clock_gettime(CLOCK_REALTIME, ts);
    }
}

static void stamp(const rmon_log_t *log, FILE *f)
{
    struct timespec ts;
    struct tm tm;
    now_of(log, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    char buf[32];
    strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
    fprintf(f, "%s.%06ldZ ", buf, ts.tv_nsec / 1000L);
}

void rmon_log(rmon_log_t *log, const char *tag, const char *fmt, ...)
{
    if (log->f == NULL) {
        return;
    }
    stamp(log, log->f);
    fprintf(log->f, "%-8s ", tag);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(log->f, fmt, ap);
    va_end(ap);
    fputc('\n', log->f);
}

static const char *reject_reason(const rmon_counters_t *b, const rmon_counters_t *a)
{
    if (a->rej_length != b->rej_length) {
        return "wrong length";
    }
    if (a->rej_unknown_id != b->rej_unknown_id) {
        return "unknown id";
    }
    if (a->rej_crc != b->rej_crc) {
        return "E2E CRC";
    }
    if (a->rej_sequence != b->rej_sequence) {
        return "E2E sequence";
    }
    if (a->rej_range != b->rej_range) {
        return "out of range";
    }
    return "not used";
}

/* Rate limit: true if one more reject line may be written in this second. */
static bool reject_window(rmon_log_t *log)
{
    struct timespec ts;
    if (log->t_src != NULL) {
        now_of(log, &ts);
    } else {
        clock_gettime(CLOCK_MONOTONIC, &ts);
    }
    uint64_t s = (uint64_t)ts.tv_sec;
    if (s != log->window_s) {
        if (log->suppressed != 0u) {
            rmon_log(log, "reject", "... %llu more rejected frames or lines not logged",
                     (unsigned long long)log->suppressed);
        }
        log->window_s = s;
        log->in_window = 0;
        log->suppressed = 0;
    }
    if (log->in_window >= RMON_LOG_BURST) {
        log->suppressed++;
        return false;
    }
    log->in_window++;
    return true;
}

void rmon_log_limited(rmon_log_t *log, const char *tag, const char *text)
{
    if (log->f != NULL && reject_window(log)) {
        rmon_log(log, tag, "%s", text);
    }
}

void rmon_log_reject(rmon_log_t *log, const rmon_counters_t *before, const rmon_counters_t *after,
                     const rattle_can_frame_t *f, const char *what)
{
    if (log->f == NULL || !reject_window(log)) {
        return;
    }
    char hex[2 * RATTLE_CAN_MAX_LEN + 1];
    unsigned n = f->len <= RATTLE_CAN_MAX_LEN ? f->len : RATTLE_CAN_MAX_LEN;
    for (unsigned i = 0; i < n; i++) {
        snprintf(&hex[2u * i], 3, "%02X", f->data[i]);
    }
    hex[2u * n] = '\0';
    rmon_log(log, "reject", "%s%s%s: %03X#%s", reject_reason(before, after),
             what != NULL ? ": " : "", what != NULL ? what : "", (unsigned)f->id, hex);
}

void rmon_log_summary(rmon_log_t *log, const rmon_counters_t *c)
{
    if (log->f == NULL) {
        return;
    }
    if (log->suppressed != 0u) {
        rmon_log(log, "reject", "... %llu more rejected frames or lines not logged",
                 (unsigned long long)log->suppressed);
        log->suppressed = 0;
    }
    size_t n;
    const rmon_counter_desc_t *t = rmon_counter_table(&n);
    for (size_t i = 0; i < n; i++) {
        rmon_log(log, "summary", "%s %llu", t[i].name,
                 (unsigned long long)rmon_counter_value(c, &t[i]));
    }
}

int rmon_log_close(rmon_log_t *log, char *err, size_t errlen)
{
    if (log->f == NULL) {
        return 0;
    }
    int rc = rmon_log_check(log, err, errlen);
    if (fclose(log->f) != 0 && rc == 0) {
        snprintf(err, errlen, "cannot write log %s: %s", log->path, strerror(errno));
        rc = -1;
    }
    log->f = NULL;
    return rc;
}
