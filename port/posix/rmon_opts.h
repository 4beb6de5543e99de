/* rattlemon's command line: the options, their checks, and the outputs refused before anything
 * is opened for writing (an output that is an input or another output). */
#ifndef RMON_OPTS_H
#define RMON_OPTS_H

#include <stdbool.h>

#include "rmon_app.h"

#define RMON_VERSION "0.1.0"

/* What the command line asked for; pointers into argv. */
typedef struct rmon_opts {
    const char *iface;  /* -i: CAN interface, or NULL */
    const char *config; /* -c: gearbox INI (required) */
    const char *replay; /* -r: candump -L log to replay, or NULL (exactly one of iface, replay) */
    const char *write_log; /* -w: status frames sent, as a candump -L log, or NULL */
    const char *log;       /* --log: event log, or NULL */
    bool json;             /* --json */
    bool text;             /* --text */
    int readout;       /* --readout: 0 off, 1 redraw in place (terminal), 2 one block per second */
    bool on_update;    /* --on-update */
    bool quiet;        /* -q */
    double duration_s; /* --duration, s (0: until stopped) */
    int rcvbuf;        /* --rcvbuf, bytes, 0 .. 1 GiB */
    rmon_app_options_t app; /* --speed-timeout, --state-timeout */
} rmon_opts_t;

/* Parse argv into *o (defaults first). -h and -V print and exit(0); 0, or -1 with the message on
 * stderr. */
int rmon_parse_args(int argc, char **argv, rmon_opts_t *o);

/* Refuse an output (-w, --log, stdout) that is an input (-r, -c) or another output, also through a
 * link: 0, or -1 with the message on stderr. */
int rmon_check_outputs(const rmon_opts_t *o);

#endif /* RMON_OPTS_H */
