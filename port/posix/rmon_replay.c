/* rattlemon replay: candump -L log reader and writer (see rmon_replay.h). */
#include "rmon_replay.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include <linux/can.h>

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

static int hexval(int c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    c = tolower(c);
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* "(sec.usec)" -> ns; returns the position after ')' or NULL. */
static const char *parse_time(const char *p, uint64_t *t_ns)
{
    if (*p != '(') {
        return NULL;
    }
    p++;
    uint64_t sec = 0, frac = 0;
    unsigned nd = 0, nf = 0;
    while (isdigit((unsigned char)*p) && nd < 12u) {
        sec = sec * 10u + (uint64_t)(*p - '0');
        p++;
        nd++;
    }
    if (nd == 0u || *p != '.') {
        return NULL;
    }
    p++;
    while (isdigit((unsigned char)*p) && nf < 9u) {
        frac = frac * 10u + (uint64_t)(*p - '0');
        p++;
        nf++;
    }
    if (nf == 0u || *p != ')') {
        return NULL;
    }
    for (unsigned i = nf; i < 9u; i++) {
        frac *= 10u;
    }
    *t_ns = sec * 1000000000u + frac;
    return p + 1;
}

static int parse_frame(const char *p, rmon_replay_rec_t *rec)
{
    uint32_t id = 0;
    unsigned nid = 0;
    int h;
    while ((h = hexval((unsigned char)*p)) >= 0 && nid < 9u) {
        id = (id << 4) | (uint32_t)h;
        p++;
        nid++;
    }
    if ((nid != 3u && nid != 8u) || *p != '#') {
        return -1;
    }
    p++;
    if (nid == 8u) {
        if ((id & CAN_ERR_FLAG) != 0u) {
            rec->kind = RMON_CAN_RX_ERROR;
            rec->err_class = id & CAN_ERR_MASK;
        } else {
            rec->kind = RMON_CAN_RX_OTHER; /* extended frame */
        }
        return 0;
    }
    if (*p == '#' || *p == 'R' || *p == 'r') {
        rec->kind = RMON_CAN_RX_OTHER; /* CAN FD or remote frame */
        return 0;
    }
    unsigned len = 0;
    uint8_t data[64];
    while (*p != '\0' && *p != '_' && !isspace((unsigned char)*p)) {
        if (*p == '.') { /* optional separators "11.22.33" */
            p++;
            continue;
        }
        int hi = hexval((unsigned char)p[0]);
        int lo = hi >= 0 ? hexval((unsigned char)p[1]) : -1;
        if (lo < 0 || len >= sizeof(data)) {
            return -1;
        }
        data[len++] = (uint8_t)((hi << 4) | lo);
        p += 2;
    }
    if (len > CAN_MAX_DLEN) {
        rec->kind = RMON_CAN_RX_BADLEN;
        return 0;
    }
    rec->kind = RMON_CAN_RX_FRAME;
    rec->frame.id = id;
    rec->frame.len = (uint8_t)len;
    memcpy(rec->frame.data, data, len);
    return 0;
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
        p = parse_time(p, &rec->t_ns);
        if (p == NULL || !isspace((unsigned char)*p)) {
            snprintf(err, errlen, "%s:%u: expected \"(seconds.fraction) iface frame\"", rp->path,
                     rp->line);
            return -1;
        }
        while (isspace((unsigned char)*p)) {
            p++;
        }
        while (*p != '\0' && !isspace((unsigned char)*p)) {
            p++; /* interface name */
        }
        while (isspace((unsigned char)*p)) {
            p++;
        }
        if (parse_frame(p, rec) != 0) {
            snprintf(err, errlen, "%s:%u: malformed frame", rp->path, rp->line);
            return -1;
        }
        return 1;
    }
}

void rmon_replay_write(FILE *f, uint64_t t_ns, const char *ifname, const rattle_can_frame_t *fr)
{
    fprintf(f, "(%" PRIu64 ".%06" PRIu64 ") %s %03" PRIX32 "#", t_ns / 1000000000u,
            (t_ns % 1000000000u) / 1000u, ifname, fr->id);
    for (unsigned i = 0; i < fr->len && i < RATTLE_CAN_MAX_LEN; i++) {
        fprintf(f, "%02X", fr->data[i]);
    }
    fputc('\n', f);
}
