/* Gearbox INI loader: inih parses, this file validates every section, key and number.
 *
 * inih (as packaged) does not pass line numbers to the handler, so the file is fed through a
 * reader that counts lines and recognizes section headers itself; the handler then knows the
 * line of every key. Sections and keys are table-driven (gearbox_keys.c). */
#define _POSIX_C_SOURCE 200809L /* fileno, fstat */
#include "gearbox_internal.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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

/* Copy s into out (size n) with every byte outside printable ASCII as \xNN: file content in a
 * message never reaches the terminal raw. */
static const char *esc(const char *s, char *out, size_t n)
{
    size_t o = 0u;
    for (size_t i = 0u; s[i] != '\0' && o + 5u < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c >= 0x20u && c < 0x7Fu && c != '\\') {
            out[o++] = (char)c;
        } else {
            o += (size_t)snprintf(&out[o], n - o, "\\x%02X", c);
        }
    }
    out[o] = '\0';
    return out;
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
        char e1[160];
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "text after section header: '%s'",
                  esc(rest, e1, sizeof(e1)));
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
            char e1[160];
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[pair %s]: name longer than %u characters",
                      esc(pname, e1, sizeof(e1)), RATTLE_CONF_NAME_LEN - 1u);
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
        char e1[160];
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line,
                  "[%s]: unknown section (expected gearbox, engine, oil, sensor, pair NAME)",
                  esc(name, e1, sizeof(e1)));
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

/* One line into str (capacity num >= 2), NUL-terminated, with its '\n'. Returns its length,
 * or -1 at the end of the file. A control byte (NUL, binary data) or an over-long line is an
 * error of this line (cp->err): reading stops there. */
static int read_line(conf_parse_t *cp, char *str, int num)
{
    int n = 0;
    int c = 0;
    while (n < num - 1 && (c = fgetc(cp->file)) != EOF) {
        unsigned char b = (unsigned char)c;
        if (n == 0 && cp->line == 0u && b == 0xEFu) {
            /* a UTF-8 byte order mark is text too */
        } else if ((b < 0x20u && b != '\t' && b != '\r' && b != '\n') || b == 0x7Fu) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line + 1u,
                      "byte 0x%02X (%s) at column %d: not a text file", b,
                      b == 0u ? "NUL" : "control character", n + 1);
            return -1;
        }
        str[n++] = (char)c;
        if (c == '\n') {
            break;
        }
    }
    str[n] = '\0';
    if (n == 0 && c == EOF) {
        return -1;
    }
    if (n == num - 1 && str[n - 1] != '\n') {
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line + 1u, "line longer than %d characters", num - 2);
        return -1;
    }
    return n;
}

/* inih reader: one line per call; counts lines, handles section headers itself. Stops at the
 * first error (inih as packaged would read on to the end of the file). */
static char *conf_reader(char *str, int num, void *stream)
{
    conf_parse_t *cp = stream;
    if (cp->err != RATTLE_OK) {
        return NULL;
    }
    int len = read_line(cp, str, num);
    if (len < 0) {
        return NULL;
    }
    cp->line++;
    size_t n = (size_t)len;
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

/* The one number syntax (docs/gearbox-ini.md): [+|-] digits [. digits] [e|E [+|-] digits], at
 * least one digit before the exponent; magnitude 0 or 1e-300 .. 1e300. No hex, inf, nan,
 * separators or trailing text. Returns NULL and *out, or a reason. */
#define REAL_MAG_MIN 1e-300
#define REAL_MAG_MAX 1e300
static const char *parse_real(const char *v, double *out)
{
    const char *p = v;
    if (*p == '+' || *p == '-') {
        p++;
    }
    size_t digits = strspn(p, "0123456789");
    p += digits;
    if (*p == '.') {
        size_t frac = strspn(p + 1, "0123456789");
        digits += frac;
        p += 1u + frac;
    }
    if (digits == 0u) {
        return *v == '\0' ? "empty value" : "not a decimal number";
    }
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        if (*q == '+' || *q == '-') {
            q++;
        }
        size_t ed = strspn(q, "0123456789");
        if (ed == 0u) {
            return "exponent without digits";
        }
        p = q + ed;
    }
    if (*p != '\0') {
        const char *h = (*v == '+' || *v == '-') ? v + 1 : v;
        return (h[0] == '0' && (h[1] == 'x' || h[1] == 'X'))
                   ? "hexadecimal is not accepted: write a decimal number"
                   : "text after the number";
    }
    errno = 0;
    double d = strtod(v, NULL);
    double m = fabs(d);
    if (m > REAL_MAG_MAX || !isfinite(d)) {
        return "magnitude above 1e300";
    }
    if (m != 0.0 && m < REAL_MAG_MIN) {
        return "magnitude below 1e-300 (write 0 for zero)";
    }
    *out = d;
    return NULL;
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
    char ev[160];  /* escaped value or name for messages */
    (void)section; /* our reader tracks sections; inih's copy is empty */
    if (cp->sec == CONF_SEC_NONE) {
        if (cp->err == RATTLE_OK) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "key '%s' outside of any section",
                      esc(name, ev, sizeof(ev)));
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
        conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: unknown key", label,
                  esc(name, ev, sizeof(ev)));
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
    case CONF_T_REAL: {
        const char *why = parse_real(value, (double *)dst);
        if (why != NULL) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not a number: %s (%s)",
                      label, name, esc(value, ev, sizeof(ev)), why, k->unit);
            return 0;
        }
        break;
    }
    case CONF_T_UINT:
        if (!parse_uint(value, (unsigned *)dst)) {
            conf_fail(cp, RATTLE_ERR_PARSE, cp->line, "[%s] %s: '%s' is not a non-negative integer",
                      label, name, esc(value, ev, sizeof(ev)));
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
                      esc(value, ev, sizeof(ev)), k->words[0], k->words[1]);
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
            (void)snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        }
        return RATTLE_ERR_IO;
    }
    struct stat st;
    if (fstat(fileno(cp.file), &st) != 0 || !S_ISREG(st.st_mode) ||
        (long long)st.st_size > (long long)RATTLE_CONF_MAX_BYTES) {
        if (err != NULL && errlen > 0u) {
            (void)snprintf(err, errlen, "%s: %s", path,
                           S_ISDIR(st.st_mode) ? "is a directory, not a gearbox file"
                           : !S_ISREG(st.st_mode)
                               ? "not a regular file (device, pipe or socket)"
                               : "larger than 65536 bytes (RATTLE_CONF_MAX_BYTES)");
        }
        (void)fclose(cp.file);
        return S_ISREG(st.st_mode) ? RATTLE_ERR_CAPACITY : RATTLE_ERR_IO;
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

/* Every global section present with its required keys; RATTLE_OK or the first error. */
static rattle_err_t conf_check_required(conf_parse_t *cp)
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
    return RATTLE_OK;
}

/* After parsing: required sections and keys, alternatives, derived values. */
static rattle_err_t conf_finish(conf_parse_t *cp)
{
    rattle_conf_gearbox_t *g = cp->out;
    double order = 1.0; /* excitation order 2 cylinders / strokes */
    if (conf_check_required(cp) != RATTLE_OK) {
        return cp->err;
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
    /* Cross-field checks; a value outside its own range is left to the conversion's message. */
    char why[200];
    const rattle_conf_speed_t sp =
        rattle_conf_check_speed(g, g->idle_speed, "[engine] idle_speed", why, sizeof(why));
    if (sp != RATTLE_CONF_SPEED_OK) {
        conf_fail(cp, RATTLE_ERR_INCONSISTENT,
                  g->line[sp == RATTLE_CONF_SPEED_RANGE ? CONF_G_IDLE_SPEED : CONF_G_SAMPLE_RATE],
                  "%s", why);
        return cp->err;
    }
    order = 2.0 * (double)g->cylinders / (double)(g->strokes != 0u ? g->strokes : 1u);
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
        /* Drag and inertia together: a constant drag that decelerates the free wheel faster
         * than the largest pinion acceleration at idle (order * idle_speed^2, the fluctuation
         * as large as the mean speed) can never let it rattle: a unit slip (N mm, g m^2). An
         * engine outside its own range (cylinders 0: no order) is left to its own message. */
        const double a_drag = p->drag_torque / p->inertia_w;
        const double a_max = order * g->idle_speed * g->idle_speed;
        if (p->drag_mode == (int)RATTLE_DRAG_CONSTANT && p->inertia_w > 0.0 && a_max > 0.0 &&
            a_drag > a_max) {
            conf_fail(cp, RATTLE_ERR_INCONSISTENT, p->line[RATTLE_CONF_K_DRAG_TORQUE],
                      "[pair %s] drag_torque %g N m / inertia_w %g kg m^2 = %.4g rad/s^2 exceeds "
                      "the largest pinion acceleration at idle (%.4g rad/s^2): implausible "
                      "together (units?)",
                      p->name, p->drag_torque, p->inertia_w, a_drag, a_max);
            return cp->err;
        }
    }
    return RATTLE_OK;
}
