/* rattle-analyze: the line reader of the text inputs (see ran_text.h). */
#include "ran_text.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* err = "path:line: message" (line 0: "path: message"); returns -1. */
int ran_text_fail(ran_text_t *r, unsigned line, const char *fmt, ...)
{
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof(msg), fmt, ap);
    va_end(ap);
    if (line > 0u) {
        snprintf(r->err, r->errlen, "%s:%u: %s", r->path, line, msg);
    } else {
        snprintf(r->err, r->errlen, "%s: %s", r->path, msg);
    }
    return -1;
}

/* Next line that is not blank or a comment, without its line end. 1 = got one, 0 = end, -1 =
 * error (not text, too long, read error). */
int ran_text_next(ran_text_t *r)
{
    for (;;) {
        errno = 0;
        ssize_t n = getline(&r->line, &r->cap, r->f);
        if (n < 0) {
            if (ferror(r->f)) {
                return ran_text_fail(r, r->lineno + 1u, "read error: %s", strerror(errno));
            }
            return 0;
        }
        r->lineno++;
        if ((size_t)n > RAN_CSV_LINE_MAX) {
            return ran_text_fail(r, r->lineno, "line too long (more than %u bytes)",
                                 RAN_CSV_LINE_MAX);
        }
        size_t len = (size_t)n;
        for (size_t i = 0; i < len; i++) {
            unsigned char c = (unsigned char)r->line[i];
            if ((c < 0x20u && c != '\t' && c != '\r' && c != '\n') || c == 0x7Fu) {
                return ran_text_fail(r, r->lineno,
                                     "not a text CSV file (byte 0x%02x at column %zu)", c, i + 1u);
            }
        }
        while (len > 0u && (r->line[len - 1u] == '\n' || r->line[len - 1u] == '\r')) {
            r->line[--len] = '\0';
        }
        const char *p = r->line;
        if (r->lineno == 1u && (unsigned char)p[0] == 0xEFu && (unsigned char)p[1] == 0xBBu &&
            (unsigned char)p[2] == 0xBFu) {
            memmove(r->line, r->line + 3, len - 2u); /* UTF-8 byte order mark */
        }
        while (isspace((unsigned char)*p)) {
            p++;
        }
        if (*p != '\0' && *p != '#') {
            return 1;
        }
    }
}

/* Split line in place at commas; trims spaces and one pair of double quotes. Returns the count
 * (RAN_TEXT_MAX_COLS + 1 if there are more). */
unsigned ran_text_split(char *line, char **f)
{
    unsigned n = 0;
    char *p = line;
    for (;;) {
        char *end = strchr(p, ',');
        if (end != NULL) {
            *end = '\0';
        }
        if (n == RAN_TEXT_MAX_COLS) {
            return RAN_TEXT_MAX_COLS + 1u;
        }
        while (isspace((unsigned char)*p)) {
            p++;
        }
        size_t len = strlen(p);
        while (len > 0u && isspace((unsigned char)p[len - 1u])) {
            p[--len] = '\0';
        }
        if (len >= 2u && p[0] == '"' && p[len - 1u] == '"') {
            p[len - 1u] = '\0';
            p++;
        }
        f[n++] = p;
        if (end == NULL) {
            return n;
        }
        p = end + 1;
    }
}

/* 1 when field names col (any case, optionally "[unit]" after it), 0 when not, -1 (message)
 * when it names it with another unit. */
static int col_match(ran_text_t *r, const char *field, const ran_text_col_t *col)
{
    const size_t len = strlen(col->name);
    if (strncasecmp(field, col->name, len) != 0) {
        return 0;
    }
    const char *p = field + len;
    while (isspace((unsigned char)*p)) {
        p++;
    }
    if (*p == '\0') {
        return 1;
    }
    const size_t ul = strlen(p);
    if (*p != '[' || ul < 2u || p[ul - 1u] != ']') {
        return 0; /* another column ("t2", "speed_meas", "t s") */
    }
    const char *u = p + 1;
    size_t un = ul - 2u;
    while (un > 0u && isspace((unsigned char)*u)) {
        u++;
        un--;
    }
    while (un > 0u && isspace((unsigned char)u[un - 1u])) {
        un--;
    }
    if (col->unit != NULL && strlen(col->unit) == un && strncasecmp(u, col->unit, un) == 0) {
        return 1;
    }
    char msg[200];
    if (col->unit != NULL) {
        snprintf(msg, sizeof(msg), "column '%.60s': the unit of %s must be %s (or none)", field,
                 col->name, col->unit);
    } else {
        snprintf(msg, sizeof(msg), "column '%.60s': %s has no unit", field, col->name);
    }
    return ran_text_fail(r, r->lineno, "%s", msg);
}

int ran_text_find_cols(ran_text_t *r, char *const *f, unsigned n, const ran_text_col_t *cols,
                       unsigned k)
{
    for (unsigned j = 0; j < k; j++) {
        *cols[j].slot = -1;
    }
    for (unsigned i = 0; i < n; i++) {
        for (unsigned j = 0; j < k; j++) {
            const int m = col_match(r, f[i], &cols[j]);
            if (m < 0) {
                return -1;
            }
            if (m == 0) {
                continue;
            }
            if (*cols[j].slot >= 0) {
                return ran_text_fail(r, r->lineno, "column '%s' appears twice in the header",
                                     cols[j].name);
            }
            *cols[j].slot = (int)i;
            break;
        }
    }
    return 0;
}

int ran_text_no_column(ran_text_t *r, char *const *f, unsigned n, const char *name,
                       const char *need)
{
    if (n == 1u && strpbrk(f[0], ";\t") != NULL) {
        return ran_text_fail(r, r->lineno,
                             "the header '%.60s' has no comma but a '%s': the file is not comma "
                             "separated (rattle-analyze reads ',' only)",
                             f[0], strchr(f[0], ';') != NULL ? ";" : "tab");
    }
    char found[200] = "";
    size_t used = 0;
    for (unsigned i = 0; i < n && used < sizeof(found); i++) {
        const int w =
            snprintf(found + used, sizeof(found) - used, "%s'%s'", i > 0u ? ", " : "", f[i]);
        used += w > 0 ? (size_t)w : 0u;
    }
    return ran_text_fail(r, r->lineno, "no column '%s' in the header (%s); found: %s", name, need,
                         found);
}

/* A number field. *v = NAN for an empty / nan field when missing_ok. 0 or -1 (message). */
int ran_text_number(ran_text_t *r, const char *s, const char *col, bool missing_ok, double *v)
{
    if (missing_ok && (*s == '\0' || strcasecmp(s, "nan") == 0)) {
        *v = (double)NAN;
        return 0;
    }
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (*s == '\0' || end == s || *end != '\0' || errno == ERANGE || !isfinite(x) ||
        strncasecmp(s, "nan", 3) == 0) {
        char msg[160];
        snprintf(msg, sizeof(msg), "column %s: '%.40s' is not a number", col, s);
        return ran_text_fail(r, r->lineno, "%s", msg);
    }
    *v = x;
    return 0;
}

int ran_text_open(ran_text_t *r, const char *path, char *err, size_t errlen)
{
    memset(r, 0, sizeof(*r));
    r->path = path;
    r->err = err;
    r->errlen = errlen;
    struct stat sb;
    if (stat(path, &sb) != 0) {
        return ran_text_fail(r, 0u, "cannot read: %s", strerror(errno));
    }
    if (S_ISDIR(sb.st_mode)) {
        return ran_text_fail(r, 0u, "is a directory, not a CSV file");
    }
    r->f = fopen(path, "r");
    if (r->f == NULL) {
        return ran_text_fail(r, 0u, "cannot read: %s", strerror(errno));
    }
    return 0;
}

void ran_text_close(ran_text_t *r)
{
    free(r->line);
    r->line = NULL;
    if (r->f != NULL) {
        fclose(r->f);
        r->f = NULL;
    }
}
