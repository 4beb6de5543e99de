/* rattle-analyze: the rattle monitor over recorded data (docs/analyze.md).
 *
 *   rattle-analyze -c GEARBOX.ini --csv FILE [--out DIR]
 *   rattle-analyze -c GEARBOX.ini --log FILE [--out DIR]
 *   rattle-analyze -c GEARBOX.ini --edges FILE --teeth N --gap G [--clock HZ] [--out DIR]
 *
 * Both inputs run through rattlemon's own application logic (rmon_app: codec, E2E checks, the
 * fixed-point monitor) on rattlemon --replay's schedule (rmon_feed): a CSV becomes the bus
 * frames a sensor would send (ran_source), a candump -L log is read by rattlemon's reader, the
 * edge times of a toothed wheel go to the node's edge input (rattle_node_on_edges). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ran_csv.h"
#include "ran_edges.h"
#include "ran_source.h"
#include "ran_updates.h"
#include "rmon_app.h"
#include "rmon_feed.h"
#include "rmon_out.h"
#include "rattle/advanced/impact.h"
#include "rmon_replay.h"

#define RAN_VERSION      "0.1.0"
#define RAN_PATH_MAX     4096u
#define RAN_REPORT_LINES 10u /* malformed log lines reported one by one, then counted only */

enum {
    EXIT_INPUT = 1,   /* the input cannot be analysed: nothing written */
    EXIT_USAGE = 2,   /* usage or configuration error: nothing written */
    EXIT_DAMAGED = 3, /* log lines that could not be read: outputs complete for the rest */
    EXIT_NO_PLOT = 4, /* updates.csv etc. written, analysis.png could not be made */
    EXIT_NO_VALID = 5 /* edges: outputs written, but no valid update (likely causes printed) */
};

static const char k_usage[] =
    "Usage: rattle-analyze -c GEARBOX.ini --csv FILE [options]\n"
    "       rattle-analyze -c GEARBOX.ini --log FILE [options]\n"
    "       rattle-analyze -c GEARBOX.ini --edges FILE --teeth N --gap G\n"
    "                      [--clock HZ] [options]\n"
    "\n"
    "The rattle monitor of rattlemon and the ECU (same codec, E2E checks and\n"
    "fixed-point monitor) over recorded data: a CSV of the measured shaft speed, a\n"
    "candump -L log of the bus, or the edge times of a toothed wheel (the ECU's\n"
    "edge input). Prints a summary and writes DIR/updates.csv (one row per 100 ms\n"
    "status update), DIR/speed.csv (the samples the monitor used), DIR/summary.txt\n"
    "and DIR/analysis.png.\n"
    "\n"
    "Options:\n"
    "  -c, --config FILE      gearbox description (INI, docs/gearbox-ini.md)\n"
    "      --csv FILE         header line with columns t (s) and speed (rad/s),\n"
    "                         optional oil_temp (degC); a constant, whole-Hz sample\n"
    "                         rate (its own, the INI's [sensor] sample_rate is\n"
    "                         replaced); gaps of whole samples are marked missing,\n"
    "                         other irregular intervals are refused\n"
    "      --log FILE         candump -L log (vcan0 0C0#..., PinionSpeed and\n"
    "                         GearboxState)\n"
    "      --edges FILE       header line with a column t (s, edge times,\n"
    "                         increasing), optional count (the timer's count,\n"
    "                         wrapping at 2^32); rattle-sim's edges.csv\n"
    "      --teeth N          edges: tooth positions per revolution, missing ones\n"
    "                         included (8 .. 200)\n"
    "      --gap G            edges: missing teeth of the reference gap, 0 .. 2\n"
    "                         (required: 0 for a wheel without a gap; rattle-sim's\n"
    "                         default wheel is 60-2)\n"
    "      --clock HZ         edges: timer clock, 1e6 .. 8e7 Hz (default 1e6); the\n"
    "                         counts are t * HZ when the file has no count column\n"
    "  -o, --out DIR          output folder (default ./analysis; created if needed)\n"
    "      --speed-col NAME   CSV: the speed column's name (default speed)\n"
    "      --oil-temp DEGC    CSV without oil_temp, edges: the oil temperature sent\n"
    "                         (default: the INI's [oil] temp)\n"
    "      --state STATE      CSV, edges: transmission state sent, neutral or\n"
    "                         in_gear (default neutral)\n"
    "      --no-plot          do not make analysis.png\n"
    "  -h, --help             this text\n"
    "  -V, --version          version\n"
    "\n"
    "Environment: RATTLE_PYTHON, a python3 with matplotlib for the plot (default:\n"
    "the one found at build time, /usr/bin/python3 first).\n"
    "\n"
    "Exit status: 0 done; 1 input that cannot be analysed (file:line and reason,\n"
    "nothing written); 2 usage or configuration error; 3 a log with lines that\n"
    "could not be read (counted and named, outputs complete for the rest);\n"
    "4 outputs written but the plot could not be made (reason printed); 5 edges:\n"
    "outputs written but no valid update (the likely causes printed from the edge\n"
    "input's counters).\n";

typedef struct opts {
    const char *config, *csv, *log, *edges, *out, *speed_col;
    double oil_c, clock_hz;
    bool oil_given, no_plot;
    uint8_t trans;
    long teeth, gap; /* --teeth, --gap (-1: not given) */
} opts_t;

/* An integer option in lo .. hi; -1 (message) if not. */
static long int_opt(const char *name, const char *v, long lo, long hi)
{
    char *end = NULL;
    errno = 0;
    const long x = strtol(v, &end, 10);
    if (end == v || *end != '\0' || errno != 0 || x < lo || x > hi) {
        fprintf(stderr, "rattle-analyze: %s: '%s' is not an integer %ld .. %ld\n", name, v, lo, hi);
        return -1;
    }
    return x;
}

static int parse_args(int argc, char **argv, opts_t *o)
{
    enum {
        O_CSV = 256,
        O_LOG,
        O_SPEED_COL,
        O_OIL,
        O_STATE,
        O_NO_PLOT,
        O_EDGES,
        O_TEETH,
        O_GAP,
        O_CLOCK
    };
    static const struct option lo[] = {
        {"config", required_argument, NULL, 'c'},
        {"csv", required_argument, NULL, O_CSV},
        {"log", required_argument, NULL, O_LOG},
        {"edges", required_argument, NULL, O_EDGES},
        {"teeth", required_argument, NULL, O_TEETH},
        {"gap", required_argument, NULL, O_GAP},
        {"clock", required_argument, NULL, O_CLOCK},
        {"out", required_argument, NULL, 'o'},
        {"speed-col", required_argument, NULL, O_SPEED_COL},
        {"oil-temp", required_argument, NULL, O_OIL},
        {"state", required_argument, NULL, O_STATE},
        {"no-plot", no_argument, NULL, O_NO_PLOT},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof(*o));
    o->out = "analysis";
    o->speed_col = "speed";
    o->trans = RATTLE_CODEC_TRANS_NEUTRAL;
    o->teeth = -1;
    o->gap = -1;
    o->clock_hz = 1e6;
    int c;
    while ((c = getopt_long(argc, argv, "c:o:hV", lo, NULL)) != -1) {
        char *end = NULL;
        switch (c) {
        case 'c':
            o->config = optarg;
            break;
        case O_CSV:
            o->csv = optarg;
            break;
        case O_LOG:
            o->log = optarg;
            break;
        case O_EDGES:
            o->edges = optarg;
            break;
        case O_TEETH:
            if ((o->teeth = int_opt("--teeth", optarg, RATTLE_EDGE_TEETH_MIN,
                                    RATTLE_EDGE_TEETH_MAX)) < 0) {
                return -1;
            }
            break;
        case O_GAP:
            if ((o->gap = int_opt("--gap", optarg, 0, RATTLE_EDGE_GAP_MAX)) < 0) {
                return -1;
            }
            break;
        case O_CLOCK:
            o->clock_hz = strtod(optarg, &end);
            if (end == optarg || *end != '\0' ||
                !(o->clock_hz >= RATTLE_EDGE_CLOCK_MIN && o->clock_hz <= RATTLE_EDGE_CLOCK_MAX) ||
                o->clock_hz != floor(o->clock_hz)) {
                fprintf(stderr, "rattle-analyze: --clock: '%s' is not a whole 1e6 .. 8e7 Hz\n",
                        optarg);
                return -1;
            }
            break;
        case 'o':
            o->out = optarg;
            break;
        case O_SPEED_COL:
            o->speed_col = optarg;
            break;
        case O_OIL:
            o->oil_c = strtod(optarg, &end);
            if (end == optarg || *end != '\0' || !(o->oil_c >= -40.0 && o->oil_c <= 150.0)) {
                fprintf(stderr, "rattle-analyze: --oil-temp: '%s' is not -40 .. 150 degC\n",
                        optarg);
                return -1;
            }
            o->oil_given = true;
            break;
        case O_STATE:
            if (strcmp(optarg, "neutral") == 0) {
                o->trans = RATTLE_CODEC_TRANS_NEUTRAL;
            } else if (strcmp(optarg, "in_gear") == 0) {
                o->trans = RATTLE_CODEC_TRANS_IN_GEAR;
            } else {
                fprintf(stderr, "rattle-analyze: --state %s: use neutral or in_gear\n", optarg);
                return -1;
            }
            break;
        case O_NO_PLOT:
            o->no_plot = true;
            break;
        case 'h':
            fputs(k_usage, stdout);
            exit(0);
        case 'V':
            printf("rattle-analyze %s\n", RAN_VERSION);
            exit(0);
        default:
            fputs(k_usage, stderr);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "rattle-analyze: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (o->config == NULL) {
        fprintf(stderr, "rattle-analyze: -c GEARBOX.ini is required (see --help)\n");
        return -1;
    }
    if ((o->csv != NULL) + (o->log != NULL) + (o->edges != NULL) != 1) {
        fprintf(stderr,
                "rattle-analyze: give exactly one of --csv FILE, --log FILE and --edges FILE\n");
        return -1;
    }
    if ((o->edges != NULL) != (o->teeth >= 0)) {
        fprintf(stderr,
                "rattle-analyze: --teeth N goes with --edges FILE (and is required there)\n");
        return -1;
    }
    if (o->edges != NULL && o->gap < 0) {
        fprintf(stderr, "rattle-analyze: --gap G is required with --edges FILE: the missing teeth "
                        "of the wheel's reference gap, 0 for a wheel without one (rattle-sim's "
                        "default wheel is 60-2: --teeth 60 --gap 2; a wrong gap gives a fault "
                        "every revolution)\n");
        return -1;
    }
    if (o->edges == NULL && (o->gap >= 0 || o->clock_hz != 1e6)) {
        fprintf(stderr, "rattle-analyze: --gap and --clock go with --edges FILE\n");
        return -1;
    }
    if (strlen(o->out) > RAN_PATH_MAX - 64u) {
        fprintf(stderr, "rattle-analyze: --out: path too long\n");
        return -1;
    }
    return 0;
}

/* ---- output files: written under a temporary name, renamed when complete ------------------ */
typedef struct outf {
    char tmp[RAN_PATH_MAX], final[RAN_PATH_MAX];
    FILE *f;
} outf_t;

static int out_open(outf_t *o, const char *dir, const char *name)
{
    snprintf(o->final, sizeof(o->final), "%s/%s", dir, name);
    snprintf(o->tmp, sizeof(o->tmp), "%s/.%s.%ld.tmp", dir, name, (long)getpid());
    o->f = fopen(o->tmp, "w");
    if (o->f == NULL) {
        fprintf(stderr, "rattle-analyze: cannot write %s: %s\n", o->tmp, strerror(errno));
        return -1;
    }
    return 0;
}

/* Close and rename (commit) or close and remove (discard). Returns 0 or -1 (message). */
static int out_close(outf_t *o, bool commit)
{
    if (o->f == NULL) {
        return 0;
    }
    bool bad = ferror(o->f) != 0;
    bad = fclose(o->f) != 0 || bad;
    o->f = NULL;
    if (commit && bad) {
        fprintf(stderr, "rattle-analyze: writing %s failed: %s\n", o->tmp, strerror(errno));
    }
    if (!commit || bad) {
        unlink(o->tmp);
        return bad ? -1 : 0;
    }
    if (rename(o->tmp, o->final) != 0) {
        fprintf(stderr, "rattle-analyze: cannot rename %s to %s: %s\n", o->tmp, o->final,
                strerror(errno));
        unlink(o->tmp);
        return -1;
    }
    return 0;
}

static int make_dirs(const char *dir)
{
    char p[RAN_PATH_MAX];
    snprintf(p, sizeof(p), "%s", dir);
    for (char *s = p + 1; *s != '\0'; s++) {
        if (*s == '/') {
            *s = '\0';
            if (mkdir(p, 0777) != 0 && errno != EEXIST) {
                return -1;
            }
            *s = '/';
        }
    }
    if (mkdir(p, 0777) != 0 && errno != EEXIST) {
        return -1;
    }
    struct stat sb;
    return stat(p, &sb) == 0 && S_ISDIR(sb.st_mode) ? 0 : -1;
}

/* ---- the run ------------------------------------------------------------------------------- */
typedef struct run {
    opts_t o;
    rattle_conf_gearbox_t conf;
    rmon_app_t app;
    ran_csv_t csv;
    ran_edges_t edges;
    ran_source_stats_t src;
    ran_updates_t upd;
    unsigned log_lines, log_bad, log_back; /* --log: lines read, malformed, time steps back */
    uint64_t log_t0_ns, log_end_ns;
    size_t edge_i;                   /* --edges: the next edge's index */
    uint32_t edge_faults, edge_told; /* --edges: faults counted so far, and named */
} run_t;

/* --log: rattlemon's reader. The first record must be a candump -L line (else this is not such
 * a log); later malformed lines are counted as rattlemon counts them, and named. */
static int run_log(run_t *r, rmon_feed_t *fd)
{
    rmon_replay_t rp;
    char err[512];
    struct stat sb;
    if (stat(r->o.log, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        fprintf(stderr, "rattle-analyze: %s: is a directory, not a candump -L log\n", r->o.log);
        return -1;
    }
    if (rmon_replay_open(&rp, r->o.log, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattle-analyze: %s\n", err);
        return -1;
    }
    bool any = false;
    uint64_t t_prev = 0;
    for (;;) {
        rmon_replay_rec_t rec;
        int rc = rmon_replay_next(&rp, &rec, err, sizeof(err));
        r->log_lines = rp.line;
        if (rc == 0) {
            break;
        }
        if (rc < 0 && !any) {
            /* the reader says why and which format it expects (not a candump -L log, an
             * empty one, a time stamp past 2106), once */
            fprintf(stderr, "rattle-analyze: %s\n", err);
            rmon_replay_close(&rp);
            return -1;
        }
        if (rc < 0) {
            if (++r->log_bad <= RAN_REPORT_LINES) {
                fprintf(stderr, "rattle-analyze: %s (counted as a malformed line)\n", err);
            }
            rmon_feed_malformed(fd);
            continue;
        }
        if (!any) {
            r->upd.t0_ns = r->log_t0_ns = rec.t_ns;
        } else if (rec.t_ns < t_prev && ++r->log_back <= RAN_REPORT_LINES) {
            fprintf(stderr,
                    "rattle-analyze: %s:%u: time goes backwards (taken at the previous "
                    "frame's time, as rattlemon --replay does)\n",
                    r->o.log, rp.line);
        }
        any = true;
        t_prev = rec.t_ns > t_prev ? rec.t_ns : t_prev;
        r->log_end_ns = t_prev;
        rmon_feed_record(fd, &rec);
    }
    rmon_replay_close(&rp);
    if (!any) {
        fprintf(stderr, "rattle-analyze: %s: empty (no frames)\n", r->o.log);
        return -1;
    }
    if (r->log_bad > RAN_REPORT_LINES || r->log_back > RAN_REPORT_LINES) {
        fprintf(stderr, "rattle-analyze: %s: %u malformed lines, %u steps back in time in all\n",
                r->o.log, r->log_bad, r->log_back);
    }
    return 0;
}

/* The input file's name. */
static const char *input_path(const run_t *r)
{
    return r->o.csv != NULL ? r->o.csv : (r->o.log != NULL ? r->o.log : r->o.edges);
}

/* rattle_edge_fault_t as a word (docs/tooth-wheel.md, bad edge streams). */
static const char *fault_name(uint8_t f)
{
    static const char *const names[] = {"none", "duplicate",   "backwards", "stopped", "extra",
                                        "lost", "gap missing", "low",       "high",    "timeout"};
    return f < sizeof(names) / sizeof(names[0]) ? names[f] : "?";
}

/* The oil temperature the GearboxState frames carried when no CSV column gave it: its value and
 * where it came from. */
static void oil_text(const run_t *r, char *b, size_t n)
{
    snprintf(b, n, "constant %.1f degC from %s", r->o.oil_given ? r->o.oil_c : r->conf.oil_temp,
             r->o.oil_given ? "--oil-temp" : "the INI's [oil] temp");
}

static void summary_edges(FILE *f, const run_t *r)
{
    const ran_edges_t *e = &r->edges;
    const rattle_edge_counters_t k = r->app.edge.counters;
    fprintf(f,
            "input: %s (edges): %zu edges, %.6g s, intervals %.6g .. %.6g ms; timer counts %s; "
            "wheel %ld teeth, gap %ld, timer %.6g Hz\n",
            r->o.edges, e->n, e->span_s, e->pitch_min * 1e3, e->pitch_max * 1e3,
            e->has_count ? "from the count column" : "t x clock", r->o.teeth,
            r->o.gap < 0 ? 0L : r->o.gap, r->o.clock_hz);
    fprintf(f,
            "edge input: %u edges accepted; faults: duplicate %u, backwards %u, stopped %u, extra "
            "%u, lost %u, gap missing %u, low %u, high %u, timeout %u (the last fault: %s); "
            "resets %u, syncs %u, blocks %u, outputs %u, refused %u\n",
            k.edges, k.duplicate, k.backwards, k.stopped, k.extra, k.lost, k.gap_missing, k.low,
            k.high, k.timeout, fault_name(k.last_fault), k.resets, k.syncs, k.blocks, k.outputs,
            k.unexplained);
    char oil[96];
    oil_text(r, oil, sizeof(oil));
    fprintf(f, "  with %zu GearboxState frames (oil %s, state %s)\n", r->src.state_frames, oil,
            rmon_trans_name(r->o.trans));
}

/* Edges without a valid update: the likely causes, from the edge input's counters. */
static void no_valid_hint(FILE *f, const run_t *r)
{
    const rattle_edge_counters_t k = r->app.edge.counters;
    const rattle_edge_t *e = &r->app.edge;
    const unsigned need = 2u + e->settle_blocks + e->win_blocks; /* docs/tooth-wheel.md */
    const double revs = (double)k.edges / (double)(e->teeth - e->gap);
    uint32_t cmax = 0u;
    for (size_t i = 0; i < r->edges.n; i++) {
        cmax = r->edges.count[i] > cmax ? r->edges.count[i] : cmax;
    }
    unsigned hints = 0u;
    fprintf(f, "rattle-analyze: %s: no valid estimator update from the edges; likely causes:\n",
            r->o.edges);
    if (e->gap == 0u && k.lost > 0u && (double)k.lost >= 0.5 * revs / 2.0) {
        fprintf(f,
                "  - %u lost-edge faults over about %.0f revolutions: a wheel with a reference "
                "gap read as one without (--gap 0); try --gap 2 or --gap 1 (rattle-sim's "
                "default wheel is 60-2)\n",
                k.lost, revs);
        hints++;
    }
    if (e->gap != 0u && (k.gap_missing > 0u || k.syncs == 0u)) {
        fprintf(f,
                "  - --gap %u, but the gap was %s (gap missing %u, syncs %u): a wheel without "
                "a reference gap (--gap 0) or with another one, or a wrong --teeth\n",
                (unsigned)e->gap, k.syncs == 0u ? "never found" : "not where it belongs",
                k.gap_missing, k.syncs);
        hints++;
    }
    if (r->edges.has_count && k.backwards > 0u && cmax < 65536u) {
        fprintf(f,
                "  - %u backwards timestamps and no count above %u: counts of a 16-bit timer, "
                "which wrap at 65536; the edge input needs a free-running 32-bit count "
                "(extend the capture in the ISR)\n",
                k.backwards, cmax);
        hints++;
    }
    if (k.low + k.high > 0u) {
        fprintf(f,
                "  - %u intervals outside the plausible speeds (low %u, high %u): a wrong "
                "--teeth or --clock\n",
                k.low + k.high, k.low, k.high);
        hints++;
    }
    if (k.unexplained > 0u) {
        fprintf(f,
                "  - %u windows refused for their quality: a speed not periodic with the "
                "engine (a wrong --teeth, or the gearbox INI's engine)\n",
                k.unexplained);
        hints++;
    }
    if (k.blocks < need + 1u) {
        fprintf(f,
                "  - %u blocks (2 revolutions each) closed, the first valid output needs %u "
                "after a sync (about %u revolutions): the run is too short, or restarted "
                "by the faults above (resets %u)\n",
                k.blocks, need, 2u * need, k.resets);
        hints++;
    }
    if (hints == 0u) {
        fprintf(f, "  - none recognised: see the edge input's counters above "
                   "(docs/tooth-wheel.md, bad edge streams)\n");
    }
}

static void summary(FILE *f, const run_t *r)
{
    const rmon_counters_t *c = &r->app.c;
    fprintf(f, "rattle-analyze: gearbox %s (%s), %u gear pair(s)\n", r->conf.name, r->conf.path,
            r->conf.n_pairs);
    if (r->o.csv != NULL) {
        const ran_csv_t *v = &r->csv;
        fprintf(f,
                "input: %s (CSV): %zu rows, %u Hz, %.6g s; %zu rows with an empty (or nan) "
                "speed, %zu time gaps (%zu samples inserted as missing), largest jitter %.1f %% "
                "of the interval; %zu trailing samples not sent (a frame holds 3)\n",
                r->o.csv, v->n, v->rate_hz, v->span_s, v->n_missing, v->n_gaps, v->n_gap_samp,
                v->jitter_max * 100.0, r->src.tail_samples);
        char oil[96] = "from the oil_temp column";
        if (v->oil == NULL) {
            oil_text(r, oil, sizeof(oil));
        }
        fprintf(f, "  sent as %zu PinionSpeed and %zu GearboxState frames (oil %s, state %s)\n",
                r->src.speed_frames, r->src.state_frames, oil, rmon_trans_name(r->o.trans));
    } else if (r->o.edges != NULL) {
        summary_edges(f, r);
    } else {
        fprintf(f,
                "input: %s (candump -L): %u lines, %.6g s; %u malformed, %u steps back in time\n",
                r->o.log, r->log_lines, (double)(r->log_end_ns - r->log_t0_ns) * 1e-9, r->log_bad,
                r->log_back);
    }
    fprintf(f,
            "bus: %llu PinionSpeed and %llu GearboxState frames used, %llu other frames ignored; "
            "rejected: length %llu, unknown id %llu, CRC %llu, sequence %llu, range %llu; lost "
            "%llu, gap events to the estimator %llu, missing samples %llu, stale (inputs timed "
            "out) speed "
            "%llu, state "
            "%llu\n",
            (unsigned long long)c->rx_speed, (unsigned long long)c->rx_state,
            (unsigned long long)c->rx_foreign, (unsigned long long)c->rej_length,
            (unsigned long long)c->rej_unknown_id, (unsigned long long)c->rej_crc,
            (unsigned long long)c->rej_sequence, (unsigned long long)c->rej_range,
            (unsigned long long)c->lost_frames, (unsigned long long)c->gaps,
            (unsigned long long)c->missing_samples, (unsigned long long)c->stale_speed,
            (unsigned long long)c->stale_state);
    const ran_updates_t *u = &r->upd;
    fprintf(f, "estimator: %llu updates, %llu valid", (unsigned long long)u->n,
            (unsigned long long)u->n_est);
    fputs(" (state:", f);
    for (uint8_t k = 0; k < RAN_EST_STATES; k++) {
        fprintf(f, "%s %s %llu", k != 0u ? "," : "", rmon_est_state_name(k),
                (unsigned long long)u->n_state[k]);
    }
    fprintf(f, "; an input stale in %llu)", (unsigned long long)u->n_stale);
    if (u->n_est > 0u) {
        const double n = (double)u->n_est;
        fprintf(f,
                "; omega_m %.3f rad/s (%.3f .. %.3f), delta_omega %.3f rad/s (%.3f .. %.3f), "
                "quality %.3f (means over the valid updates)",
                u->om_sum / n, u->om_min, u->om_max, u->dw_sum / n, u->dw_min, u->dw_max,
                u->q_sum / n);
    }
    fputc('\n', f);
    for (unsigned i = 0; i < r->app.n_pairs; i++) {
        ran_pair_summary(f, r->app.pair_name[i],
                         rattle_impact_model_name((uint8_t)r->conf.pairs[i].impact_model),
                         &u->pair[i]);
    }
}

/* Run the plot script; 0 = analysis.png written. */
static int plot(const run_t *r)
{
    const char *py = getenv("RATTLE_PYTHON");
    if (py == NULL || *py == '\0') {
        py = RATTLE_ANALYZE_PYTHON;
    }
    char out[RAN_PATH_MAX], final[RAN_PATH_MAX], pairs[RATTLE_CODEC_PAIRS][80], why[4][160];
    snprintf(out, sizeof(out), "%s/.analysis.png.%ld.tmp", r->o.out, (long)getpid());
    snprintf(final, sizeof(final), "%s/analysis.png", r->o.out);
    const char *argv[24 + 2 * RATTLE_CODEC_PAIRS];
    unsigned n = 0;
    argv[n++] = py;
    argv[n++] = RATTLE_ANALYZE_PLOT;
    argv[n++] = "--dir";
    argv[n++] = r->o.out;
    argv[n++] = "--png";
    argv[n++] = out;
    argv[n++] = "--gearbox";
    argv[n++] = r->conf.name;
    argv[n++] = "--input";
    argv[n++] = input_path(r);
    argv[n++] = "--kind";
    argv[n++] = r->o.edges != NULL ? "edges" : "samples";
    /* the readouts' wording of the flag, one per reason updates.csv's <pair>_why names */
    for (uint8_t w = 0u; w < 4u; w++) {
        snprintf(why[w], sizeof(why[w]), "%s=%s", rattle_codec_uncertain_reason(w),
                 rattle_codec_uncertain_text(w));
        argv[n++] = "--uncertain-label";
        argv[n++] = why[w];
    }
    argv[n++] = "--unmeasured-label"; /* the summary's words for harmonics_unmeasured */
    argv[n++] = RAN_UNMEASURED_TEXT;
    for (unsigned i = 0; i < r->app.n_pairs; i++) {
        snprintf(pairs[i], sizeof(pairs[i]), "%s=%s", r->app.pair_name[i],
                 rattle_impact_model_name((uint8_t)r->conf.pairs[i].impact_model));
        argv[n++] = "--pair";
        argv[n++] = pairs[i];
    }
    argv[n] = NULL;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid == 0) {
        execv(py, (char *const *)argv);
        fprintf(stderr, "rattle-analyze: cannot run %s: %s\n", py, strerror(errno));
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0) {
        unlink(out);
        fprintf(stderr,
                "rattle-analyze: %s not made (%s %s failed, status %d; set RATTLE_PYTHON to a "
                "python3 with matplotlib, Debian python3-matplotlib); the other outputs are "
                "complete\n",
                final, py, RATTLE_ANALYZE_PLOT, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return -1;
    }
    if (rename(out, final) != 0) {
        fprintf(stderr, "rattle-analyze: cannot rename %s: %s\n", out, strerror(errno));
        unlink(out);
        return -1;
    }
    return 0;
}

/* The edge input from the gearbox's engine and plausible speeds, and the wheel options. */
static int edge_config(run_t *r, rattle_edge_config_t *ec)
{
    rattle_est_config_t est;
    rattle_diag_t dg;
    memset(&dg, 0, sizeof(dg));
    if (rattle_conf_to_est_config(&r->conf, &est, &dg) != RATTLE_OK) {
        char b[256];
        fprintf(stderr, "rattle-analyze: %s\n", rattle_conf_diag_str(&r->conf, &dg, b, sizeof(b)));
        return -1;
    }
    memset(ec, 0, sizeof(*ec));
    ec->clock_hz = (uint32_t)r->o.clock_hz;
    ec->teeth = (uint8_t)r->o.teeth;
    ec->gap = (uint8_t)(r->o.gap < 0 ? 0 : r->o.gap);
    ec->cylinders = est.cylinders;
    ec->strokes = est.strokes;
    ec->speed_min = est.speed_min;
    ec->speed_max = est.speed_max;
    ec->win_blocks = 2u; /* docs/tooth-wheel.md: the defaults */
    ec->settle_blocks = 3u;
    ec->learn_shift = 0u; /* no learning: a recording does not say when the engine does not fire */
    return 0;
}

/* Faults the edge input counted (all kinds). */
static uint32_t edge_fault_sum(const rattle_edge_counters_t *k)
{
    return k->duplicate + k->backwards + k->stopped + k->extra + k->lost + k->gap_missing + k->low +
           k->high + k->timeout;
}

/* After each edge: its tooth speed goes to the updates, and the faults the edge input counted
 * since the edge before (at this edge, or a timeout in the hole before it) are named with the
 * file line, the first RAN_REPORT_LINES times (as --log names its malformed lines). */
static void tooth_row(void *ctx, uint64_t t_ns, double rad_s)
{
    run_t *r = ctx;
    ran_updates_speed(&r->upd, t_ns, rad_s > 0.0 ? rad_s : (double)NAN);
    const rattle_edge_counters_t *k = &r->app.edge.counters;
    const uint32_t n = edge_fault_sum(k);
    const size_t i = r->edge_i++;
    if (n == r->edge_faults) {
        return;
    }
    if (r->edge_told < RAN_REPORT_LINES) {
        char what[64];
        if (n - r->edge_faults > 1u) {
            snprintf(what, sizeof(what), "%u faults, the last: %s", n - r->edge_faults,
                     fault_name(k->last_fault));
        } else {
            snprintf(what, sizeof(what), "%s", fault_name(k->last_fault));
        }
        fprintf(stderr,
                "rattle-analyze: %s:%u: edge at t = %.9g s: %s%s (counted by the edge input)\n",
                r->o.edges, r->edges.line[i], r->edges.t[i], what,
                k->last_fault == RATTLE_EDGE_FAULT_TIMEOUT ? " in the hole before it" : "");
        r->edge_told++;
    }
    r->edge_faults = n;
}

/* --oil-temp outside the drag model's -20 .. 120 degC, used (a CSV without oil_temp, or edges)
 * with a drag-model pair: said once, before the run (those pairs report RATTLE_REPORT_S_OIL). */
static void oil_warning(const run_t *r)
{
    const bool used = r->o.edges != NULL || (r->o.csv != NULL && r->csv.oil == NULL);
    if (!r->o.oil_given || !used || (r->o.oil_c >= -20.0 && r->o.oil_c <= 120.0)) {
        return;
    }
    unsigned n = 0;
    for (unsigned i = 0; i < r->conf.n_pairs; i++) {
        n += r->conf.pairs[i].drag_mode == (int)RATTLE_DRAG_MODEL ? 1u : 0u;
    }
    if (n > 0u) {
        fprintf(stderr,
                "rattle-analyze: warning: --oil-temp %.1f degC is outside the drag model's -20 .. "
                "120 degC: %u pair(s) with drag = model will have no valid update "
                "(RATTLE_REPORT_S_OIL)\n",
                r->o.oil_c, n);
    }
}

static int analyse(run_t *r)
{
    char err[1024];
    if (rattle_conf_load(r->o.config, &r->conf, err, sizeof(err)) != RATTLE_OK) {
        fprintf(stderr, "rattle-analyze: %s\n", err);
        return EXIT_USAGE;
    }
    rmon_app_options_t ao;
    rmon_app_default_options(&ao);
    unsigned rate = (unsigned)r->conf.sample_rate;
    if (r->o.csv != NULL) {
        if (ran_csv_load(r->o.csv, r->o.speed_col, &r->csv, err, sizeof(err)) != 0) {
            fprintf(stderr, "rattle-analyze: %s\n", err);
            return EXIT_INPUT;
        }
        rate = r->csv.rate_hz;
        const double ini_rate = r->conf.sample_rate;
        r->conf.sample_rate = (double)rate;
        rattle_est_config_t ec;
        rattle_diag_t dg;
        memset(&dg, 0, sizeof(dg));
        if (rattle_conf_to_est_config(&r->conf, &ec, &dg) != RATTLE_OK) {
            if (dg.field == RATTLE_FIELD_SAMPLE_RATE) {
                /* the file's own rate, not the INI's: the INI's sample_rate is not used */
                fprintf(stderr,
                        "rattle-analyze: %s: sample rate %u Hz from column t is outside the "
                        "estimator's 500 .. 5000 Hz%s\n",
                        r->o.csv, rate, rate < 500u ? " (is t in seconds?)" : "");
            } else {
                char b[256];
                fprintf(stderr, "rattle-analyze: %s: the estimator cannot run at its %u Hz: %s\n",
                        r->o.csv, rate, rattle_conf_diag_str(&r->conf, &dg, b, sizeof(b)));
            }
            return EXIT_INPUT;
        }
        if ((double)rate != ini_rate) {
            printf("rattle-analyze: %s is sampled at %u Hz: the estimator runs at that rate "
                   "(%s says %g Hz)\n",
                   r->o.csv, rate, r->o.config, ini_rate);
        }
        /* A PinionSpeed frame every 3 samples: stale only after 4 frames are missing. */
        uint64_t frame_ns = 3000000000ull / rate;
        if (4u * frame_ns > ao.speed_timeout_ns) {
            ao.speed_timeout_ns = 4u * frame_ns;
        }
    }
    if (r->o.edges != NULL &&
        ran_edges_load(r->o.edges, r->o.clock_hz, &r->edges, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattle-analyze: %s\n", err);
        return EXIT_INPUT;
    }
    if (rmon_app_init(&r->app, &r->conf, &ao, err, sizeof(err)) != 0) {
        fprintf(stderr, "rattle-analyze: %s\n", err);
        return EXIT_USAGE;
    }
    if (r->o.edges != NULL) {
        rattle_edge_config_t ec;
        if (edge_config(r, &ec) != 0) {
            return EXIT_USAGE;
        }
        if (rmon_app_use_edges(&r->app, &ec, err, sizeof(err)) != 0) {
            fprintf(stderr, "rattle-analyze: --teeth %ld --gap %u --clock %.6g with %s: %s\n",
                    r->o.teeth, ec.gap, r->o.clock_hz, r->o.config, err);
            return EXIT_USAGE;
        }
    }
    oil_warning(r);
    if (make_dirs(r->o.out) != 0) {
        fprintf(stderr, "rattle-analyze: cannot create the folder %s: %s\n", r->o.out,
                strerror(errno));
        return EXIT_USAGE;
    }
    outf_t fu, fs;
    memset(&fs, 0, sizeof(fs));
    if (out_open(&fu, r->o.out, "updates.csv") != 0 || out_open(&fs, r->o.out, "speed.csv") != 0) {
        out_close(&fu, false);
        return EXIT_USAGE;
    }
    ran_updates_init(&r->upd, fu.f, fs.f, &r->app, r->o.edges != NULL ? 0u : rate, 0u);
    const rmon_feed_sink_t sink = ran_updates_sink(&r->upd);
    rmon_feed_t fd;
    rmon_feed_init(&fd, &r->app, false, &sink);
    int rc = 0;
    if (r->o.csv != NULL) {
        const ran_source_opts_t so = {r->o.oil_given ? r->o.oil_c : r->conf.oil_temp, r->o.trans};
        r->upd.t0_ns = 0u;
        rc = ran_source_feed(&r->csv, &so, &fd, &r->src, err, sizeof(err));
        if (rc != 0) {
            fprintf(stderr, "rattle-analyze: %s: %s\n", r->o.csv, err);
        }
    } else if (r->o.edges != NULL) {
        const ran_source_opts_t so = {r->o.oil_given ? r->o.oil_c : r->conf.oil_temp, r->o.trans};
        rc = ran_source_feed_edges(&r->edges, &so, &fd, tooth_row, r, &r->src, err, sizeof(err));
        if (rc != 0) {
            fprintf(stderr, "rattle-analyze: %s: %s\n", r->o.edges, err);
        }
        if (r->edge_faults > r->edge_told) {
            fprintf(stderr, "rattle-analyze: %s: %u edge faults in all (the first %u named)\n",
                    r->o.edges, r->edge_faults, r->edge_told);
        }
    } else {
        rc = run_log(r, &fd);
    }
    if (rc == 0 && r->o.edges != NULL && r->app.edge.counters.edges == 0u) {
        fprintf(stderr, "rattle-analyze: %s: no edge accepted by the edge input\n", r->o.edges);
        rc = -1;
    } else if (rc == 0 && r->o.edges == NULL && r->app.c.rx_speed == 0u) {
        fprintf(stderr,
                "rattle-analyze: %s: no usable PinionSpeed frame (%llu frames read, %llu "
                "rejected)\n",
                input_path(r), (unsigned long long)r->app.c.rx_frames,
                (unsigned long long)(r->app.c.rx_frames - r->app.c.rx_used));
        rc = -1;
    }
    if (rc != 0) {
        out_close(&fu, false);
        out_close(&fs, false);
        fprintf(stderr, "rattle-analyze: nothing written\n");
        return EXIT_INPUT;
    }
    int w = out_close(&fu, true);
    w |= out_close(&fs, true);
    outf_t fm;
    if (w == 0 && out_open(&fm, r->o.out, "summary.txt") == 0) {
        summary(fm.f, r);
        w |= out_close(&fm, true);
    } else {
        w = -1;
    }
    if (w != 0) {
        return EXIT_INPUT;
    }
    summary(stdout, r);
    printf("outputs: %s/updates.csv (%llu rows), %s/speed.csv (%llu %s), %s/summary.txt\n",
           r->o.out, (unsigned long long)r->upd.n, r->o.out, (unsigned long long)r->upd.n_samples,
           r->o.edges != NULL ? "tooth speeds" : "samples", r->o.out);
    char png[RAN_PATH_MAX];
    snprintf(png, sizeof(png), "%s/analysis.png", r->o.out);
    unlink(png); /* never leave a plot of an earlier run beside these outputs */
    int status = r->log_bad > 0u || r->log_back > 0u ? EXIT_DAMAGED : 0;
    if (status == EXIT_DAMAGED) {
        fprintf(stderr,
                "rattle-analyze: %s: %u malformed lines and %u steps back in time (named above); "
                "the outputs are complete for the rest of the log\n",
                r->o.log, r->log_bad, r->log_back);
    }
    if (r->o.edges != NULL && r->upd.n_est == 0u) {
        no_valid_hint(stderr, r);
        status = EXIT_NO_VALID;
    }
    if (r->o.no_plot) {
        printf("plot: not made (--no-plot)\n");
        return status;
    }
    if (plot(r) != 0) {
        return status != 0 ? status : EXIT_NO_PLOT;
    }
    printf("plot: %s\n", png);
    return status;
}

int main(int argc, char **argv)
{
    static run_t r; /* large (monitor state, gearbox description): not on the stack */
    if (parse_args(argc, argv, &r.o) != 0) {
        return EXIT_USAGE;
    }
    int rc = analyse(&r);
    ran_csv_free(&r.csv);
    ran_edges_free(&r.edges);
    return rc;
}
