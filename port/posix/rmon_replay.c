/* rattlemon replay: candump -L log reader and writer (see rmon_replay.h). */
#include "rmon_replay.h"

#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include <linux/can.h>

#include "canlog.h"

#define LINE_MAX_LEN 512u

int rmon_replay_open(rmon_replay_t *rp, const char *path, char *err, size_t errlen)
{
    memset(rp, 0, sizeof(*rp));
    rp->path = path;
    rp->f = strcmp(path, "-") == 0 ? stdin : fopen(path, "r");
    if (rp->f == NULL) {
        snprintf(err, errlen, "cannot read %s: %s", path, strerror(errno));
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

/* Classify what the canlog parser refuses: an error frame (8-digit ID with CAN_ERR_FLAG), a
 * remote or CAN FD frame (kept and counted, not a parse error), or really malformed (-1). */
static int classify_other(const char *p, rmon_replay_rec_t *rec)
{
    char *end = NULL;
    unsigned long id = strtoul(p, &end, 16);
    if (end == NULL || *end != '#') {
        return -1;
    }
    size_t nid = (size_t)(end - p);
    if (nid == 8u && (id & CAN_ERR_FLAG) != 0u) {
        rec->kind = RMON_CAN_RX_ERROR;
        rec->err_class = (uint32_t)id & CAN_ERR_MASK;
        return 0;
    }
    if ((nid == 3u || nid == 8u) && (end[1] == '#' || end[1] == 'R' || end[1] == 'r')) {
        rec->kind = RMON_CAN_RX_OTHER; /* CAN FD or remote frame */
        return 0;
    }
    return -1;
}

int rmon_replay_next(rmon_replay_t *rp, rmon_replay_rec_t *rec, char *err, size_t errlen)
{
    char line[LINE_MAX_LEN];
    for (;;) {
        if (fgets(line, sizeof(line), rp->f) == NULL) {
            return 0;
        }
        rp->line++;
        size_t n = strlen(line);
        if (n == sizeof(line) - 1u && line[n - 1u] != '\n') {
            int c;
            while ((c = fgetc(rp->f)) != EOF && c != '\n') {
            }
            snprintf(err, errlen, "%s:%u: line too long", rp->path, rp->line);
            return -1;
        }
        const char *p = line;
        while (isspace((unsigned char)*p)) {
            p++;
        }
        if (*p == '\0' || *p == '#') {
            continue;
        }
        memset(rec, 0, sizeof(*rec));
        rattle_canlog_rec_t lr;
        rattle_err_t e = rattle_canlog_parse(p, &lr);
        if (e == RATTLE_OK) {
            rec->t_ns = (uint64_t)lr.sec * 1000000000u + (uint64_t)lr.usec * 1000u;
            rec->frame = lr.frame;
            rec->kind = lr.extended ? RMON_CAN_RX_OTHER : RMON_CAN_RX_FRAME;
            return 1;
        }
        /* Not a classic data frame: find the time stamp and the frame text ourselves. */
        unsigned long long sec = 0, usec = 0;
        int off = 0;
        char ifn[32];
        if (sscanf(p, "(%llu.%llu) %31s %n", &sec, &usec, ifn, &off) < 3 || off <= 0) {
            snprintf(err, errlen, "%s:%u: expected \"(seconds.micro) iface frame\"", rp->path,
                     rp->line);
            return -1;
        }
        rec->t_ns = (uint64_t)sec * 1000000000u + (uint64_t)usec * 1000u;
        if (e == RATTLE_ERR_LENGTH) {
            rec->kind = RMON_CAN_RX_BADLEN;
            return 1;
        }
        if (classify_other(p + off, rec) != 0) {
            snprintf(err, errlen, "%s:%u: malformed frame (%s)", rp->path, rp->line,
                     rattle_err_str(e));
            return -1;
        }
        return 1;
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
