/* rattlemon's command line (rmon_opts.h). */
#define _GNU_SOURCE
#include "rmon_opts.h"

#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "can_socket.h"

static const char k_usage[] =
    "Usage: rattlemon -i IFACE -c GEARBOX.ini [options]\n"
    "       rattlemon -r LOG -c GEARBOX.ini [options]\n"
    "\n"
    "Gear rattle monitor on SocketCAN. Reads PinionSpeed (0x0C0) and GearboxState (0x0C1)\n"
    "from IFACE, estimates the rattle severity of every gear pair of GEARBOX.ini and publishes\n"
    "RattleStatus_i (0x3C0+i) and EstimatorStatus (0x3B0) every 100 ms and Diagnostics (0x3B1)\n"
    "every 1000 ms (can-dbc/rattle.dbc). Every rejected frame is counted by reason; SIGINT or\n"
    "SIGTERM ends it with a summary of all counters on stderr.\n"
    "\n"
    "Options:\n"
    "  -i, --interface IFACE    CAN interface (e.g. vcan0)\n"
    "  -c, --config FILE        gearbox description (INI, docs/gearbox-ini.md)\n"
    "  -r, --replay LOG         offline: read frames from a candump -L log instead of IFACE\n"
    "  -w, --write LOG          write the status frames sent as a candump -L log\n"
    "      --json               one JSON object per status update on stdout (docs/daemon.md)\n"
    "      --text               a readable status block per update on stdout\n"
    "                           (--json, --text and --readout exclude each other)\n"
    "      --readout[=auto|tty|lines]  live readout per gear pair: redrawn in place on a\n"
    "                           terminal, or one block per second (auto: by isatty)\n"
    "      --log FILE           event log (link changes, rejected frames, rate limited)\n"
    "      --on-update          also publish as soon as the estimator has a new output\n"
    "      --speed-timeout MS   PinionSpeed older than MS is stale (default 50)\n"
    "      --state-timeout MS   GearboxState older than MS is stale (default 500)\n"
    "      --duration SEC       stop after SEC seconds (as if SIGTERM; replay: of log time)\n"
    "      --rcvbuf BYTES       socket receive buffer (default 4194304)\n"
    "  -q, --quiet              no summary on exit\n"
    "  -h, --help               this text\n"
    "  -V, --version            version\n"
    "\n"
    "Exit status: 0 on a clean stop, 1 on a runtime error (an output that cannot be written),\n"
    "2 on a usage, configuration or input-log error, 3 if this kernel has no SocketCAN,\n"
    "4 replay: the log had malformed lines (the first named, all counted; the rest replayed).\n";

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    if (s[0] == '\0' || s[strspn(s, "0123456789.eE+-")] != '\0') {
        return -1; /* decimal only: no hex, inf or nan */
    }
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

int rmon_parse_args(int argc, char **argv, rmon_opts_t *o)
{
    enum {
        O_JSON = 256,
        O_TEXT,
        O_LOG,
        O_ON_UPDATE,
        O_SPEED_TO,
        O_STATE_TO,
        O_DURATION,
        O_RCVBUF,
        O_READOUT
    };
    static const struct option lo[] = {
        {"interface", required_argument, NULL, 'i'},
        {"config", required_argument, NULL, 'c'},
        {"replay", required_argument, NULL, 'r'},
        {"write", required_argument, NULL, 'w'},
        {"json", no_argument, NULL, O_JSON},
        {"text", no_argument, NULL, O_TEXT},
        {"log", required_argument, NULL, O_LOG},
        {"on-update", no_argument, NULL, O_ON_UPDATE},
        {"speed-timeout", required_argument, NULL, O_SPEED_TO},
        {"state-timeout", required_argument, NULL, O_STATE_TO},
        {"duration", required_argument, NULL, O_DURATION},
        {"rcvbuf", required_argument, NULL, O_RCVBUF},
        {"readout", optional_argument, NULL, O_READOUT},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof(*o));
    o->rcvbuf = 4 * 1024 * 1024;
    rmon_app_default_options(&o->app);
    int c;
    double v;
    while ((c = getopt_long(argc, argv, "i:c:r:w:qhV", lo, NULL)) != -1) {
        switch (c) {
        case 'i':
            o->iface = optarg;
            break;
        case 'c':
            o->config = optarg;
            break;
        case 'r':
            o->replay = optarg;
            break;
        case 'w':
            o->write_log = optarg;
            break;
        case O_JSON:
            o->json = true;
            break;
        case O_TEXT:
            o->text = true;
            break;
        case O_LOG:
            o->log = optarg;
            break;
        case O_ON_UPDATE:
            o->on_update = true;
            break;
        case O_SPEED_TO:
        case O_STATE_TO:
            if (parse_num(optarg, 1.0, 600000.0, &v) != 0) {
                fprintf(stderr, "rattlemon: --%s: '%s' is not a time 1 .. 600000 ms\n",
                        c == O_SPEED_TO ? "speed-timeout" : "state-timeout", optarg);
                return -1;
            }
            if (c == O_SPEED_TO) {
                o->app.speed_timeout_ns = (uint64_t)(v * 1e6);
            } else {
                o->app.state_timeout_ns = (uint64_t)(v * 1e6);
            }
            break;
        case O_DURATION:
            if (parse_num(optarg, 0.001, 1e7, &o->duration_s) != 0) {
                fprintf(stderr, "rattlemon: --duration: '%s' is not a time in seconds\n", optarg);
                return -1;
            }
            break;
        case O_RCVBUF:
            if (parse_num(optarg, 0.0, 1073741824.0, &v) != 0) {
                fprintf(stderr, "rattlemon: --rcvbuf: '%s' is not a size 0 .. 1 GiB\n", optarg);
                return -1;
            }
            o->rcvbuf = (int)v;
            break;
        case O_READOUT:
            if (optarg == NULL || strcmp(optarg, "auto") == 0) {
                o->readout = isatty(STDOUT_FILENO) ? 1 : 2;
            } else if (strcmp(optarg, "tty") == 0) {
                o->readout = 1;
            } else if (strcmp(optarg, "lines") == 0) {
                o->readout = 2;
            } else {
                fprintf(stderr, "rattlemon: --readout=%s: use auto, tty or lines\n", optarg);
                return -1;
            }
            break;
        case 'q':
            o->quiet = true;
            break;
        case 'h':
            fputs(k_usage, stdout);
            exit(0);
        case 'V':
            printf("rattlemon %s\n", RMON_VERSION);
            exit(0);
        default:
            fputs(k_usage, stderr);
            return -1;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "rattlemon: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (o->config == NULL) {
        fprintf(stderr, "rattlemon: -c GEARBOX.ini is required (see --help)\n");
        return -1;
    }
    if ((o->iface == NULL) == (o->replay == NULL)) {
        fprintf(stderr, "rattlemon: give exactly one of -i IFACE and -r LOG (see --help)\n");
        return -1;
    }
    if ((o->json ? 1 : 0) + (o->text ? 1 : 0) + (o->readout != 0 ? 1 : 0) > 1) {
        fprintf(stderr, "rattlemon: --json, --text and --readout all write stdout: give one\n");
        return -1;
    }
    if (o->iface != NULL && strlen(o->iface) >= RMON_CAN_IFNAME_MAX) {
        fprintf(stderr, "rattlemon: interface name '%s' is too long\n", o->iface);
        return -1;
    }
    return 0;
}

/* ---- files: no output over an input, every write checked ------------------------------- */
/* st_dev/st_ino of path (following links); false if it does not exist. */
static bool file_id(const char *path, struct stat *st)
{
    return path != NULL && strcmp(path, "-") != 0 && stat(path, st) == 0;
}

static bool same_file(const struct stat *a, const struct stat *b)
{
    return a->st_dev == b->st_dev && a->st_ino == b->st_ino;
}

int rmon_check_outputs(const rmon_opts_t *o)
{
    const char *in_name[2] = {"-r", "-c"};
    const char *in[2] = {o->replay, o->config};
    const char *out_name[2] = {"-w", "--log"};
    const char *out[2] = {o->write_log, o->log};
    struct stat so, si;
    for (unsigned i = 0; i < 2u; i++) {
        if (!file_id(out[i], &so)) {
            continue;
        }
        for (unsigned j = 0; j < 2u; j++) {
            if (file_id(in[j], &si) && same_file(&so, &si)) {
                fprintf(stderr,
                        "rattlemon: %s %s is the input %s %s: refused (it would be overwritten)\n",
                        out_name[i], out[i], in_name[j], in[j]);
                return -1;
            }
        }
        if (i == 0u && file_id(out[1], &si) && same_file(&so, &si)) {
            fprintf(stderr, "rattlemon: -w %s and --log %s are the same file: refused\n", out[0],
                    out[1]);
            return -1;
        }
    }
    if ((o->json || o->text || o->readout != 0) && fstat(STDOUT_FILENO, &so) == 0 &&
        S_ISREG(so.st_mode)) {
        for (unsigned j = 0; j < 2u; j++) {
            if (file_id(in[j], &si) && same_file(&so, &si)) {
                fprintf(stderr, "rattlemon: stdout is the input %s %s: refused\n", in_name[j],
                        in[j]);
                return -1;
            }
        }
    }
    return 0;
}
