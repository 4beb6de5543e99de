/* rattlemon replay: candump -L log reader and writer (see rmon_replay.h). */
#include "rmon_replay.h"

#include <ctype.h>
#include <stdbool.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <linux/can.h>

#include "canlog.h"

#define LINE_MAX_LEN         512u
#define RMON_REPLAY_SKIP_MAX 65536ul /* bytes of one over-long line skipped at most */

int rmon_replay_open(rmon_replay_t *rp, const char *path, char *err, size_t errlen)
{
    memset(rp, 0, sizeof(*rp));
    rp->path = path;
    rp->f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (rp->f == NULL) {
        snprintf(err, errlen, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    struct stat st;
    if (fstat(fileno(rp->f), &st) == 0 && S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s: is a directory (expected a candump -L log file)", path);
        rmon_replay_close(rp);
        return -1;
    }
    if (rp->f != stdin && (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))) {
        snprintf(err, errlen, "%s: is a device (expected a candump -L log file, or - for stdin)",
                 path);
        rmon_replay_close(rp);
        return -1;
    }
    return 0;
}

void rmon_replay_close(rmon_replay_t *rp)
{
    if (rp->f != NULL && rp->f != stdin) {
        fclose(rp->f);
    }
    rp->f = NULL;
}

/* One line (with its '\n') into line: 1 read, 2 read but it holds a NUL byte (the rest of the
 * line is skipped), 3 as 2 but no line end within RMON_REPLAY_SKIP_MAX bytes, 0 end of file.
 * *n: bytes stored. */
static int read_line(rmon_replay_t *rp, char *line, size_t size, size_t *n)
{
    bool nul = false;
    int c = EOF;
    *n = 0;
    while (*n + 1u < size && (c = fgetc(rp->f)) != EOF) {
        if (c == 0) {
            nul = true;
            break;
        }
        line[(*n)++] = (char)c;
        if (c == '\n') {
            break;
        }
    }
    line[*n] = '\0';
    if (nul) {
        unsigned long skipped = 0;
        while (skipped < RMON_REPLAY_SKIP_MAX && (c = fgetc(rp->f)) != EOF && c != '\n') {
            skipped++;
        }
        return skipped >= RMON_REPLAY_SKIP_MAX ? 3 : 2;
    }
    return (*n == 0u && c == EOF) ? 0 : 1;
}

#define FORMAT   "\"(seconds.micro) iface ID#DATA\""
#define EXPECTED "expected candump -L lines " FORMAT

/* Classify what the canlog parser refuses: an error frame (8-digit ID with CAN_ERR_FLAG), a
 * remote or CAN FD frame (kept, counted and named, not a parse error), or malformed: *why. */
static int classify_other(const char *p, rmon_replay_rec_t *rec, const char **why)
{
    size_t nid = strspn(p, "0123456789abcdefABCDEF");
    if (nid == 0u || p[nid] == '\0' || isspace((unsigned char)p[nid])) {
        *why = "missing frame (expected ID#DATA)";
        return -1;
    }
    if (p[nid] != '#') {
        *why = "bad hex in the CAN ID";
        return -1;
    }
    if (nid != 3u && nid != 8u) {
        *why = "CAN ID must have 3 or 8 hex digits";
        return -1;
    }
    unsigned long id = strtoul(p, NULL, 16);
    if (nid == 8u && (id & CAN_ERR_FLAG) != 0u) {
        rec->kind = RMON_CAN_RX_ERROR;
        rec->err_class = (uint32_t)id & CAN_ERR_MASK;
        return 0;
    }
    if (nid == 3u && id > CAN_SFF_MASK) {
        *why = "11-bit CAN ID above 7FF";
        return -1;
    }
    if (p[nid + 1u] == '#') {
        rec->kind = RMON_CAN_RX_OTHER;
        rec->what = "CAN FD frame";
        return 0;
    }
    if (p[nid + 1u] == 'R' || p[nid + 1u] == 'r') {
        rec->kind = RMON_CAN_RX_OTHER;
        rec->what = "remote frame";
        return 0;
    }
    const char *d = &p[nid + 1u];
    d += strspn(d, "0123456789abcdefABCDEF.");
    if (isspace((unsigned char)*d)) {
        d += strspn(d, " \t\r\n");
        if (*d != '\0') {
            *why = "unexpected text after the frame's data (only candump -x's R or T may follow)";
            return -1;
        }
    }
    *why = "bad hex in the data (2 hex digits per byte, optionally '.'-separated)";
    return -1;
}

/* "  vcan0  0C0   [8]  01 02 ..." (candump without -L, with or without a time stamp). */
static bool looks_plain_candump(const char *p)
{
    char ifn[32], id[16];
    unsigned n = 0;
    if (*p == '(') {
        p = strchr(p, ')');
        if (p == NULL) {
            return false;
        }
        p++;
    }
    return sscanf(p, " %31s %15[0-9A-Fa-f] [%u]", ifn, id, &n) == 3;
}

static void escape_start(const char *p, char *out, size_t outlen)
{
    size_t o = 0;
    for (size_t i = 0; p[i] != '\0' && p[i] != '\n' && i < 24u && o + 5u < outlen; i++) {
        unsigned char c = (unsigned char)p[i];
        if (c >= 0x20u && c < 0x7Fu && c != '\\') {
            out[o++] = (char)c;
        } else {
            o += (size_t)snprintf(&out[o], outlen - o, "\\x%02X", c);
        }
    }
    out[o] = '\0';
}

int rmon_replay_next(rmon_replay_t *rp, rmon_replay_rec_t *rec, char *err, size_t errlen)
{
    char line[LINE_MAX_LEN];
    for (;;) {
        size_t n = 0;
        int rl = read_line(rp, line, sizeof(line), &n);
        if (rl == 0) {
            if (ferror(rp->f)) {
                snprintf(err, errlen, "%s:%u: read error: %s", rp->path, rp->line + 1u,
                         strerror(errno));
                return -2;
            }
            if (rp->records == 0u) {
                snprintf(err, errlen, "%s: no frames (%s)", rp->path,
                         rp->line == 0u ? "empty file; " EXPECTED : EXPECTED);
                return -2;
            }
            return 0;
        }
        rp->line++;
        if (rl >= 2) {
            snprintf(err, errlen, "%s:%u: NUL byte in the line%s: not a text log%s", rp->path,
                     rp->line, rl == 3 ? " and no line end within 64 KiB" : "",
                     rp->records == 0u ? " (not a candump -L log; " EXPECTED ")" : "");
            return (rp->records == 0u || rl == 3) ? -2 : -1;
        }
        if (n == sizeof(line) - 1u && line[n - 1u] != '\n') {
            /* skip the rest of the line, but not forever (a device or binary file) */
            int c = 0;
            unsigned long skipped = 0;
            while (skipped < RMON_REPLAY_SKIP_MAX && (c = fgetc(rp->f)) != EOF && c != '\n') {
                skipped++;
            }
            if (skipped >= RMON_REPLAY_SKIP_MAX) {
                snprintf(err, errlen, "%s:%u: line longer than %lu bytes: not a text log", rp->path,
                         rp->line, (unsigned long)RMON_REPLAY_SKIP_MAX);
                return -2;
            }
            snprintf(err, errlen, "%s:%u: line too long (more than %u characters)", rp->path,
                     rp->line, LINE_MAX_LEN - 2u);
            return rp->records == 0u ? -2 : -1;
        }
        const char *p = line;
        while (isspace((unsigned char)*p)) {
            p++;
        }
        if (*p == '\0' || *p == '#') {
            continue;
        }
        memset(rec, 0, sizeof(*rec));
        const char *why = NULL;
        const char *hint = ""; /* the format, for a later line (the first one gets EXPECTED) */
        unsigned long long sec = 0;
        unsigned usec = 0;
        int off = 0;
        char ifn[32];
        if (sscanf(p, "(%llu.%6u) %31s %n", &sec, &usec, ifn, &off) < 3 || off <= 0 ||
            p[1] == '-' || p[1] == '+') {
            why = "missing field or bad time stamp";
            hint = " (expected " FORMAT ")";
        } else if (sec > RMON_REPLAY_SEC_MAX) {
            snprintf(err, errlen, "%s:%u: time stamp %llu s is past %llu s (year 2106)", rp->path,
                     rp->line, sec, RMON_REPLAY_SEC_MAX);
            return -2;
        } else {
            rec->t_ns = (uint64_t)sec * 1000000000u + (uint64_t)usec * 1000u;
            rattle_canlog_rec_t lr;
            rattle_err_t e = rattle_canlog_parse(p, &lr);
            if (e == RATTLE_OK) {
                rec->frame = lr.frame;
                rec->kind = lr.extended ? RMON_CAN_RX_OTHER : RMON_CAN_RX_FRAME;
                rec->what = lr.extended ? "extended frame" : NULL;
                rp->records++;
                return 1;
            }
            if (e == RATTLE_ERR_LENGTH) {
                why = "more than 8 data bytes";
            } else if (classify_other(p + off, rec, &why) == 0) {
                rp->records++;
                return 1;
            }
        }
        if (rp->records == 0u && looks_plain_candump(p)) {
            snprintf(err, errlen,
                     "%s:%u: plain candump output (candump without -L) cannot be replayed: "
                     "record with 'candump -L' (%s)",
                     rp->path, rp->line, EXPECTED);
            return -2;
        }
        if (rp->records == 0u) {
            char esc[128];
            escape_start(p, esc, sizeof(esc));
            snprintf(err, errlen, "%s:%u: not a candump -L log (starts \"%s\"): %s; %s", rp->path,
                     rp->line, esc, why, EXPECTED);
            return -2;
        }
        snprintf(err, errlen, "%s:%u: %s%s", rp->path, rp->line, why, hint);
        return -1;
    }
}

void rmon_replay_write(FILE *f, uint64_t t_ns, const char *ifname, const rattle_can_frame_t *fr)
{
    rattle_canlog_rec_t r;
    memset(&r, 0, sizeof(r));
    r.sec = (int64_t)(t_ns / 1000000000u);
    r.usec = (uint32_t)((t_ns % 1000000000u) / 1000u);
    snprintf(r.iface, sizeof(r.iface), "%s", ifname);
    r.frame = *fr;
    char line[RATTLE_CANLOG_LINE_MAX];
    if (rattle_canlog_format(&r, line, sizeof(line)) > 0) {
        fputs(line, f);
    }
}
