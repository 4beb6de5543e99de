/* Gearbox INI loader: inih parses, this file validates every section, key and number.
 *
 * inih (as packaged) does not pass line numbers to the handler, so the file is fed through a
 * reader that counts lines and recognizes section headers itself; the handler then knows the
 * line of every key. Sections and keys are table-driven (gearbox_keys.c). */
#include "gearbox_internal.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct conf_parse {
    rattle_conf_gearbox_t *out;
    FILE *file;
    unsigned line;                     /* line just read */
    conf_section_t sec;                /* section of the current line */
    int pair;                          /* current pair index, -1 outside pairs */
    unsigned sec_line[CONF_SEC_COUNT]; /* header line of each singleton section, 0 = absent */
    rattle_err_t err;                  /* first error */
    unsigned err_line;                 /* line of the first error */
    char *msg;
    size_t msglen;
} conf_parse_t;

static void conf_fail(conf_parse_t *cp, rattle_err_t err, unsigned line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void conf_fail(conf_parse_t *cp, rattle_err_t err, unsigned line, const char *fmt, ...)
{
    if (cp->err != RATTLE_OK) {
        return; /* keep the first error */
    }
    cp->err = err;
    cp->err_line = line;
    if (cp->msg != NULL && cp->msglen > 0u) {
        int n = snprintf(cp->msg, cp->msglen, "%s:%u: ", cp->out->path, line);
        if (n >= 0 && (size_t)n < cp->msglen) {
            va_list ap;
            va_start(ap, fmt);
            (void)vsnprintf(cp->msg + n, cp->msglen - (size_t)n, fmt, ap);
            va_end(ap);
        }
    }
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0u &&
           (s[n - 1u] == ' ' || s[n - 1u] == '\t' || s[n - 1u] == '\r' || s[n - 1u] == '\n')) {
        s[--n] = '\0';
    }
    return s;
}

/* A section header line: "[name]" or "[pair NAME]". */
static void conf_section(conf_parse_t *cp, char *hdr)
{
    char *end = strchr(hdr, ']');
    if (end == NULL) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "section header without ']'");
        cp->sec = CONF_SEC_NONE;
        return;
    }
    char *rest = trim(end + 1);
    if (*rest != '\0' && *rest != ';' && *rest != '#') {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "text after section header: '%s'", rest);
    }
    *end = '\0';
    char *name = trim(hdr + 1);
    cp->pair = -1;
    if (strncmp(name, "pair", 4) == 0 && (name[4] == ' ' || name[4] == '\t' || name[4] == 0)) {
        char *pname = trim(name + 4);
        cp->sec = CONF_SEC_PAIR;
        if (*pname == '\0') {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[pair] needs a name: [pair NAME]");
            cp->sec = CONF_SEC_NONE;
            return;
        }
        if (strlen(pname) >= RATTLE_CONF_NAME_LEN) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[pair %s]: name longer than %u characters",
                      pname, RATTLE_CONF_NAME_LEN - 1u);
            cp->sec = CONF_SEC_NONE;
            return;
        }
        rattle_conf_gearbox_t *g = cp->out;
        for (unsigned i = 0u; i < g->n_pairs; i++) {
            if (strcmp(g->pairs[i].name, pname) == 0) {
                conf_fail(cp, RATTLE_ERR_PARSE, cp->line,
                          "[pair %s]: duplicate section (first at line %u)", pname,
                          g->pairs[i].section_line);
                cp->sec = CONF_SEC_NONE;
                return;
            }
        }
        if (g->n_pairs >= RATTLE_CONF_MAX_PAIRS) {
            conf_fail(cp, RATTLE_ERR_CAPACITY, cp->line, "[pair %s]: more than %u gear pairs",
                      pname, RATTLE_CONF_MAX_PAIRS);
            cp->sec = CONF_SEC_NONE;
            return;
        }
        rattle_conf_pair_t *p = &g->pairs[g->n_pairs];
        conf_pair_defaults(p);
        memcpy(p->name, pname, strlen(pname) + 1u);
        p->section_line = cp->line;
        cp->pair = (int)g->n_pairs;
        g->n_pairs++;
        return;
    }
    conf_section_t s = conf_section_find(name);
    if (s == CONF_SEC_NONE) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line,
                  "[%s]: unknown section (expected gearbox, engine, oil, sensor, pair NAME)", name);
        cp->sec = CONF_SEC_NONE;
        return;
    }
    if (cp->sec_line[s] != 0u) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s]: duplicate section (first at line %u)",
                  name, cp->sec_line[s]);
        cp->sec = CONF_SEC_NONE;
        return;
    }
    cp->sec_line[s] = cp->line;
    cp->sec = s;
}

/* inih reader: one line per call; counts lines, handles section headers itself. */
static char *conf_reader(char *str, int num, void *stream)
{
    conf_parse_t *cp = stream;
    if (fgets(str, num, cp->file) == NULL) {
        return NULL;
    }
    cp->line++;
    size_t n = strlen(str);
    if (n == (size_t)num - 1u && str[n - 1u] != '\n' && !feof(cp->file)) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "line longer than %d characters", num - 2);
        /* skip the rest of the line so the count stays right */
        int c;
        do {
            c = fgetc(cp->file);
        } while (c != '\n' && c != EOF);
        str[0] = '\0';
        return str;
    }
    /* Leading blanks are indentation, not inih's multi-line continuation (which would silently
     * glue an indented key onto the previous one): drop them. */
    size_t lead = 0u;
    while (str[lead] == ' ' || str[lead] == '\t') {
        lead++;
    }
    if (lead > 0u) {
        memmove(str, str + lead, n - lead + 1u);
        n -= lead;
    }
    char tmp[512];
    size_t copy = n < sizeof(tmp) - 1u ? n : sizeof(tmp) - 1u;
    memcpy(tmp, str, copy);
    tmp[copy] = '\0';
    char *t = trim(tmp);
    if (*t == '[') {
        conf_section(cp, t);
        str[0] = '\0'; /* inih sees an empty line; it never needs the section name */
    }
    return str;
}

/* Strict number parsing: the whole value, finite. */
static int parse_real(const char *v, double *out)
{
    if (*v == '\0') {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    double d = strtod(v, &end);
    if (end == v || *end != '\0' || errno == ERANGE || !isfinite(d)) {
        return 0;
    }
    *out = d;
    return 1;
}

static int parse_uint(const char *v, unsigned *out)
{
    if (*v < '0' || *v > '9') {
        return 0;
    }
    char *end = NULL;
    errno = 0;
    unsigned long u = strtoul(v, &end, 10);
    if (*end != '\0' || errno == ERANGE || u > 1000000ul) {
        return 0;
    }
    *out = (unsigned)u;
    return 1;
}

static int conf_handler(void *user, const char *section, const char *name, const char *value)
{
    conf_parse_t *cp = user;
    (void)section; /* our reader tracks sections; inih's copy is empty */
    if (cp->sec == CONF_SEC_NONE) {
        if (cp->err == RATTLE_OK) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "key '%s' outside of any section", name);
        }
        return 0;
    }
    const conf_key_t *k = conf_key_find(cp->sec, name);
    const char *sname = conf_section_name(cp->sec);
    char label[RATTLE_CONF_NAME_LEN + 8];
    if (cp->sec == CONF_SEC_PAIR) {
        (void)snprintf(label, sizeof(label), "pair %s", cp->out->pairs[cp->pair].name);
    } else {
        (void)snprintf(label, sizeof(label), "%s", sname);
    }
    if (k == NULL) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: unknown key", label, name);
        return 0;
    }
    unsigned *line = conf_key_line(cp->out, cp->pair, k);
    if (*line != 0u) {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: duplicate key (first at line %u)",
                  label, name, *line);
        return 0;
    }
    *line = cp->line;
    void *dst = conf_key_dst(cp->out, cp->pair, k);
    switch (k->type) {
    case CONF_T_REAL:
        if (!parse_real(value, (double *)dst)) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not a finite number (%s)",
                      label, name, value, k->unit);
            return 0;
        }
        break;
    case CONF_T_UINT:
        if (!parse_uint(value, (unsigned *)dst)) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not a non-negative integer",
                      label, name, value);
            return 0;
        }
        break;
    case CONF_T_TEXT:
        if (strlen(value) >= RATTLE_CONF_NAME_LEN || value[0] == '\0') {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: needs 1 .. %u characters", label,
                      name, RATTLE_CONF_NAME_LEN - 1u);
            return 0;
        }
        memcpy(dst, value, strlen(value) + 1u);
        break;
    case CONF_T_ENUM: {
        int found = -1;
        for (int i = 0; i < 3; i++) {
            if (k->words[i] != NULL && strcmp(value, k->words[i]) == 0) {
                found = i;
            }
        }
        if (found < 0 && k->words[2] != NULL) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not %s, %s or %s", label,
                      name, value, k->words[0], k->words[1], k->words[2]);
            return 0;
        }
        if (found < 0) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not %s or %s", label, name,
                      value, k->words[0], k->words[1]);
            return 0;
        }
        *(int *)dst = found;
        break;
    }
    default:
        return 0;
    }
    return 1;
}

static rattle_err_t conf_finish(conf_parse_t *cp);

rattle_err_t rattle_conf_load(const char *path, rattle_conf_gearbox_t *out, char *err,
                              size_t errlen)
{
    if (err != NULL && errlen > 0u) {
        err[0] = '\0';
    }
    if (path == NULL || out == NULL) {
        if (err != NULL && errlen > 0u) {
            (void)snprintf(err, errlen, "rattle_conf_load: NULL argument");
        }
        return RATTLE_ERR_NULL;
    }
    memset(out, 0, sizeof(*out));
    conf_gearbox_defaults(out);
    (void)snprintf(out->path, sizeof(out->path), "%s", path);
    conf_parse_t cp;
    memset(&cp, 0, sizeof(cp));
    cp.out = out;
    cp.pair = -1;
    cp.sec = CONF_SEC_NONE;
    cp.msg = err;
    cp.msglen = errlen;
    cp.file = fopen(path, "r");
    if (cp.file == NULL) {
        if (err != NULL && errlen > 0u) {
            (void)snprintf(err, errlen, "%s:0: cannot open: %s", path, strerror(errno));
        }
        return RATTLE_ERR_IO;
    }
    int rc = ini_parse_stream(conf_reader, &cp, conf_handler, &cp);
    int read_error = ferror(cp.file);
    (void)fclose(cp.file);
    if (read_error != 0) {
        conf_fail(&cp, RATTLE_ERR_IO, cp.line, "read error");
    }
    if (rc > 0 && (cp.err == RATTLE_OK || (unsigned)rc < cp.err_line)) {
        /* inih rejected a line before any error of ours: a syntax error */
        cp.err = RATTLE_OK;
        conf_fail(&cp, RATTLE_ERR_PARSE, (unsigned)rc,
                  "syntax error: expected 'key = value', '[section]' or a comment");
    } else if (rc < 0 && cp.err == RATTLE_OK) {
        conf_fail(&cp, RATTLE_ERR_IO, 0u, "inih could not allocate or read (%d)", rc);
    }
    if (cp.err != RATTLE_OK) {
        return cp.err;
    }
    return conf_finish(&cp);
}

/* After parsing: required sections and keys, alternatives, derived values. */
static rattle_err_t conf_finish(conf_parse_t *cp)
{
    rattle_conf_gearbox_t *g = cp->out;
    for (int s = 0; s < (int)CONF_SEC_COUNT; s++) {
        if (s == (int)CONF_SEC_NONE || s == (int)CONF_SEC_PAIR) {
            continue;
        }
        const char *sname = conf_section_name((conf_section_t)s);
        if (cp->sec_line[s] == 0u) {
            conf_fail(cp, RATTLE_ERR_PARSE, 0u, "[%s]: missing section", sname);
            return cp->err;
        }
        const conf_key_t *keys;
        unsigned nk = conf_keys((conf_section_t)s, &keys);
        for (unsigned i = 0u; i < nk; i++) {
            if (keys[i].required && *conf_key_line(g, -1, &keys[i]) == 0u) {
                conf_fail(cp, RATTLE_ERR_PARSE, cp->sec_line[s],
                          "[%s] %s: missing required key (%s)", sname, keys[i].name, keys[i].unit);
                return cp->err;
            }
        }
    }
    if (floor(g->sample_rate) != g->sample_rate) {
        conf_fail(cp, RATTLE_ERR_PARSE, g->line[CONF_G_SAMPLE_RATE],
                  "[sensor] sample_rate: '%g' is not a whole number of Hz", g->sample_rate);
        return cp->err;
    }
    if (!(g->idle_speed > 0.0 && g->idle_speed <= 1000.0)) {
        conf_fail(cp, g->idle_speed > 0.0 ? RATTLE_ERR_ABOVE_MAX : RATTLE_ERR_BELOW_MIN,
                  g->line[CONF_G_IDLE_SPEED], "[engine] idle_speed: outside 0 .. 1000 rad/s");
        return cp->err;
    }
    if (!(g->idle_delta >= 0.0 && g->idle_delta < g->idle_speed)) {
        conf_fail(cp, g->idle_delta >= 0.0 ? RATTLE_ERR_ABOVE_MAX : RATTLE_ERR_BELOW_MIN,
                  g->line[CONF_G_IDLE_DELTA],
                  "[engine] idle_delta: outside 0 .. < idle_speed rad/s");
        return cp->err;
    }
    if (!(g->oil_temp >= -20.0 && g->oil_temp <= 120.0)) {
        conf_fail(cp, g->oil_temp >= -20.0 ? RATTLE_ERR_ABOVE_MAX : RATTLE_ERR_BELOW_MIN,
                  g->line[CONF_G_OIL_TEMP], "[oil] temp: outside -20 .. 120 degC");
        return cp->err;
    }
    if (g->n_pairs == 0u) {
        conf_fail(cp, RATTLE_ERR_PARSE, 0u, "[pair NAME]: at least one gear pair is required");
        return cp->err;
    }
    const conf_key_t *keys;
    unsigned nk = conf_keys(CONF_SEC_PAIR, &keys);
    for (unsigned i = 0u; i < g->n_pairs; i++) {
        rattle_conf_pair_t *p = &g->pairs[i];
        for (unsigned k = 0u; k < nk; k++) {
            if (keys[k].required && p->line[keys[k].index] == 0u) {
                conf_fail(cp, RATTLE_ERR_PARSE, p->section_line,
                          "[pair %s] %s: missing required key (%s)", p->name, keys[k].name,
                          keys[k].unit);
                return cp->err;
            }
        }
        rattle_err_t e = conf_pair_finish(g, p, cp->msg, cp->msglen);
        if (e != RATTLE_OK) {
            return e;
        }
    }
    return RATTLE_OK;
}
