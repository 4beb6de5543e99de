/* can-utils log and compact frame text: parse and format (see canlog.h). */
#include "canlog.h"

#include <stdio.h>
#include <string.h>

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* Parse ID#DATA in [s, end). */
static rattle_err_t parse_frame_span(const char *s, const char *end, rattle_can_frame_t *frame,
                                     bool *extended)
{
    const char *hash = memchr(s, '#', (size_t)(end - s));
    if (hash == NULL) {
        return RATTLE_ERR_PARSE;
    }
    size_t nid = (size_t)(hash - s);
    if (nid != 3u && nid != 8u) {
        return RATTLE_ERR_PARSE;
    }
    uint32_t id = 0u;
    for (size_t i = 0; i < nid; i++) {
        int v = hexval(s[i]);
        if (v < 0) {
            return RATTLE_ERR_PARSE;
        }
        id = (id << 4) | (uint32_t)v;
    }
    bool ext = nid == 8u;
    if ((!ext && id > RATTLE_CAN_SFF_MASK) || (ext && id > RATTLE_CANLOG_EFF_MASK)) {
        return RATTLE_ERR_PARSE;
    }
    const char *p = hash + 1;
    uint8_t len = 0u;
    uint8_t data[RATTLE_CAN_MAX_LEN] = {0};
    while (p < end) {
        if (*p == '.' && len > 0u && p + 1 < end) {
            p++;
            continue;
        }
        if (p + 1 >= end) {
            return RATTLE_ERR_PARSE; /* odd number of digits, 'R', '#' (FD) ... */
        }
        int hi = hexval(p[0]), lo = hexval(p[1]);
        if (hi < 0 || lo < 0) {
            return RATTLE_ERR_PARSE;
        }
        if (len >= RATTLE_CAN_MAX_LEN) {
            return RATTLE_ERR_LENGTH;
        }
        data[len++] = (uint8_t)((hi << 4) | lo);
        p += 2;
    }
    frame->id = id;
    frame->len = len;
    memcpy(frame->data, data, sizeof data);
    if (extended != NULL) {
        *extended = ext;
    }
    return RATTLE_OK;
}

rattle_err_t rattle_canlog_parse_frame(const char *text, rattle_can_frame_t *frame, bool *extended)
{
    if (text == NULL || frame == NULL) {
        return RATTLE_ERR_NULL;
    }
    return parse_frame_span(text, text + strlen(text), frame, extended);
}

rattle_err_t rattle_canlog_parse(const char *line, rattle_canlog_rec_t *rec)
{
    if (line == NULL || rec == NULL) {
        return RATTLE_ERR_NULL;
    }
    memset(rec, 0, sizeof *rec);
    const char *end = line + strlen(line);
    if (end > line && end[-1] == '\n') {
        end--;
    }
    if (end > line && end[-1] == '\r') {
        end--;
    }
    const char *p = line;
    if (p >= end || *p != '(') {
        return RATTLE_ERR_PARSE;
    }
    p++;
    int64_t sec = 0;
    int nd = 0;
    while (p < end && *p >= '0' && *p <= '9') {
        if (nd >= 18) {
            return RATTLE_ERR_PARSE;
        }
        sec = sec * 10 + (*p - '0');
        nd++;
        p++;
    }
    if (nd == 0 || p >= end || *p != '.') {
        return RATTLE_ERR_PARSE;
    }
    p++;
    uint32_t usec = 0u;
    for (int i = 0; i < 6; i++) {
        if (p >= end || *p < '0' || *p > '9') {
            return RATTLE_ERR_PARSE;
        }
        usec = usec * 10u + (uint32_t)(*p - '0');
        p++;
    }
    if (p + 1 >= end || p[0] != ')' || p[1] != ' ') {
        return RATTLE_ERR_PARSE;
    }
    p += 2;
    const char *ifs = p;
    while (p < end && *p != ' ') {
        p++;
    }
    size_t nif = (size_t)(p - ifs);
    if (nif == 0u || nif >= RATTLE_CANLOG_IFNAME_MAX || p >= end) {
        return RATTLE_ERR_PARSE;
    }
    p++;
    const char *fs = p;
    while (p < end && *p != ' ') {
        p++;
    }
    const char *fe = p;
    if (p < end) { /* optional direction flag */
        if (end - p != 2 || (p[1] != 'R' && p[1] != 'T')) {
            return RATTLE_ERR_PARSE;
        }
    }
    rattle_canlog_rec_t r;
    memset(&r, 0, sizeof r);
    rattle_err_t e = parse_frame_span(fs, fe, &r.frame, &r.extended);
    if (e != RATTLE_OK) {
        return e;
    }
    r.sec = sec;
    r.usec = usec;
    memcpy(r.iface, ifs, nif);
    r.iface[nif] = '\0';
    *rec = r;
    return RATTLE_OK;
}

int rattle_canlog_format_frame(const rattle_can_frame_t *frame, bool extended, char *buf,
                               size_t size)
{
    if (frame == NULL || buf == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (frame->len > RATTLE_CAN_MAX_LEN) {
        return RATTLE_ERR_LENGTH;
    }
    if ((!extended && frame->id > RATTLE_CAN_SFF_MASK) ||
        (extended && frame->id > RATTLE_CANLOG_EFF_MASK)) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    char tmp[32];
    int n = extended ? snprintf(tmp, sizeof tmp, "%08X#", (unsigned)frame->id)
                     : snprintf(tmp, sizeof tmp, "%03X#", (unsigned)frame->id);
    for (unsigned i = 0; i < frame->len; i++) {
        n += snprintf(tmp + n, sizeof tmp - (size_t)n, "%02X", frame->data[i]);
    }
    if ((size_t)n >= size) {
        return RATTLE_ERR_CAPACITY;
    }
    memcpy(buf, tmp, (size_t)n + 1u);
    return n;
}

int rattle_canlog_format(const rattle_canlog_rec_t *rec, char *buf, size_t size)
{
    if (rec == NULL || buf == NULL) {
        return RATTLE_ERR_NULL;
    }
    const char *nul = memchr(rec->iface, '\0', RATTLE_CANLOG_IFNAME_MAX);
    size_t nif = nul != NULL ? (size_t)(nul - rec->iface) : RATTLE_CANLOG_IFNAME_MAX;
    if (nif == 0u || nif >= RATTLE_CANLOG_IFNAME_MAX || memchr(rec->iface, ' ', nif) != NULL) {
        return RATTLE_ERR_PARSE;
    }
    if (rec->sec < 0 || rec->usec > 999999u) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    char fr[32];
    int nf = rattle_canlog_format_frame(&rec->frame, rec->extended, fr, sizeof fr);
    if (nf < 0) {
        return nf;
    }
    char tmp[RATTLE_CANLOG_LINE_MAX];
    int n = snprintf(tmp, sizeof tmp, "(%lld.%06u) %s %s\n", (long long)rec->sec,
                     (unsigned)rec->usec, rec->iface, fr);
    if (n < 0 || (size_t)n >= size) {
        return RATTLE_ERR_CAPACITY;
    }
    memcpy(buf, tmp, (size_t)n + 1u);
    return n;
}
