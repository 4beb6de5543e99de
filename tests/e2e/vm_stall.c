/* vm-stall: a heartbeat that measures how late this machine wakes a sleeping process, on its own,
 * independently of the program under test (the soak test runs it beside rattlemon in the VM).
 *
 * One thread per online CPU, pinned to it, at the default (SCHED_OTHER) priority like rattlemon:
 * each sleeps to an absolute CLOCK_MONOTONIC deadline every --period-us and measures its wake-up
 * lateness on CLOCK_MONOTONIC. A wake-up later than --min-us is a stall: the interval [due,
 * woke] during which a normal process on that CPU could not run (the emulated CPU was not
 * scheduled by the host, or the guest was busy). Stalls are kept in memory (no I/O while
 * measuring) and written on SIGTERM/SIGINT as JSON lines, with realtime stamps (the clock of
 * rattlemon's "t"):
 *   {"type":"stall","cpu":C,"due":S,"woke":S,"ms":MS}       (S: s since the epoch)
 *   {"type":"probe","cpu":C,"wakeups":N,"stalls":K,"lost":L,"late_max_ms":MS,"stalled_ms":MS,
 *    "period_us":P,"min_us":M}                                  (one per CPU; lost: not kept)
 * A missed beat is not made up: after a stall the next deadline is one period after the wake-up,
 * so one stall is one record of its whole length.
 * Usage: vm-stall --out FILE [--period-us 2000] [--min-us 5000] */
#define _GNU_SOURCE
#include <errno.h>
#include <inttypes.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAX_CPUS    16
#define MAX_RECORDS 65536

typedef struct stall {
    uint64_t due_real_ns, woke_real_ns;
} stall_t;

typedef struct beat {
    pthread_t th;
    int cpu;
    uint64_t wakeups, stalls, lost, late_max_ns, stalled_ns;
    unsigned n;
    stall_t rec[MAX_RECORDS];
} beat_t;

static beat_t g_beats[MAX_CPUS];
static uint64_t g_period_ns = 2000000u;
static uint64_t g_min_ns = 5000000u;
static volatile int g_stop;

static uint64_t now_ns(clockid_t c)
{
    struct timespec ts;
    clock_gettime(c, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void *run(void *arg)
{
    beat_t *b = arg;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)b->cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0) {
        fprintf(stderr, "vm-stall: cannot pin to CPU %d\n", b->cpu);
    }
    uint64_t next = now_ns(CLOCK_MONOTONIC) + g_period_ns;
    while (!__atomic_load_n(&g_stop, __ATOMIC_RELAXED)) {
        struct timespec ts = {.tv_sec = (time_t)(next / 1000000000u),
                              .tv_nsec = (long)(next % 1000000000u)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        }
        const uint64_t woke = now_ns(CLOCK_MONOTONIC);
        const uint64_t woke_real = now_ns(CLOCK_REALTIME);
        const uint64_t late = woke > next ? woke - next : 0u;
        b->wakeups++;
        if (late > b->late_max_ns) {
            b->late_max_ns = late;
        }
        if (late >= g_min_ns) {
            b->stalls++;
            b->stalled_ns += late;
            if (b->n < MAX_RECORDS) {
                b->rec[b->n].due_real_ns = woke_real - late;
                b->rec[b->n].woke_real_ns = woke_real;
                b->n++;
            } else {
                b->lost++;
            }
        }
        next = late > g_period_ns ? woke + g_period_ns : next + g_period_ns;
    }
    return NULL;
}

static int write_out(const char *path, int ncpu)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "vm-stall: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    for (int c = 0; c < ncpu; c++) {
        const beat_t *b = &g_beats[c];
        for (unsigned i = 0; i < b->n; i++) {
            const stall_t *s = &b->rec[i];
            fprintf(f,
                    "{\"type\":\"stall\",\"cpu\":%d,\"due\":%" PRIu64 ".%06" PRIu64
                    ",\"woke\":%" PRIu64 ".%06" PRIu64 ",\"ms\":%.3f}\n",
                    c, s->due_real_ns / 1000000000u, (s->due_real_ns % 1000000000u) / 1000u,
                    s->woke_real_ns / 1000000000u, (s->woke_real_ns % 1000000000u) / 1000u,
                    (double)(s->woke_real_ns - s->due_real_ns) * 1e-6);
        }
        fprintf(f,
                "{\"type\":\"probe\",\"cpu\":%d,\"wakeups\":%" PRIu64 ",\"stalls\":%" PRIu64
                ",\"lost\":%" PRIu64
                ",\"late_max_ms\":%.3f,\"stalled_ms\":%.3f,\"period_us\":%" PRIu64
                ",\"min_us\":%" PRIu64 "}\n",
                c, b->wakeups, b->stalls, b->lost, (double)b->late_max_ns * 1e-6,
                (double)b->stalled_ns * 1e-6, g_period_ns / 1000u, g_min_ns / 1000u);
    }
    if (fclose(f) != 0) {
        fprintf(stderr, "vm-stall: cannot write %s: %s\n", path, strerror(errno));
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--period-us") == 0 && i + 1 < argc) {
            g_period_ns = strtoull(argv[++i], NULL, 10) * 1000u;
        } else if (strcmp(argv[i], "--min-us") == 0 && i + 1 < argc) {
            g_min_ns = strtoull(argv[++i], NULL, 10) * 1000u;
        } else {
            fprintf(stderr, "usage: vm-stall --out FILE [--period-us 2000] [--min-us 5000]\n");
            return 2;
        }
    }
    if (out == NULL || g_period_ns < 100000u || g_min_ns < g_period_ns / 2u) {
        fprintf(stderr, "vm-stall: --out FILE is required; period >= 100 us, min >= period/2\n");
        return 2;
    }
    sigset_t mask;
    sigemptyset(&mask);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGINT);
    pthread_sigmask(SIG_BLOCK, &mask, NULL); /* the threads inherit it; main waits for it */
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    int ncpu = n < 1 ? 1 : n > MAX_CPUS ? MAX_CPUS : (int)n;
    for (int c = 0; c < ncpu; c++) {
        g_beats[c].cpu = c;
        if (pthread_create(&g_beats[c].th, NULL, run, &g_beats[c]) != 0) {
            fprintf(stderr, "vm-stall: cannot start thread %d\n", c);
            return 1;
        }
    }
    int sig = 0;
    sigwait(&mask, &sig);
    __atomic_store_n(&g_stop, 1, __ATOMIC_RELAXED);
    for (int c = 0; c < ncpu; c++) {
        pthread_join(g_beats[c].th, NULL);
    }
    return write_out(out, ncpu);
}
