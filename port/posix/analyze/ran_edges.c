/* rattle-analyze: edge time reader (see ran_edges.h). */
#include "ran_edges.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ran_csv.h"
#include "ran_text.h"

typedef struct ecols {
    int t, count; /* column index, -1 if absent */
    unsigned n;   /* columns in the header */
} ecols_t;

static int header(ran_text_t *r, ecols_t *c)
{
    int rc = ran_text_next(r);
    if (rc < 0) {
        return -1;
    }
    if (rc == 0) {
        return ran_text_fail(r, 0u, "empty file (no header line naming the column t)");
    }
    char *f[RAN_TEXT_MAX_COLS + 1u];
    const unsigned n = ran_text_split(r->line, f);
    if (n > RAN_TEXT_MAX_COLS) {
        return ran_text_fail(r, r->lineno, "more than %u columns", RAN_TEXT_MAX_COLS);
    }
    c->n = n;
    const ran_text_col_t want[] = {{"t", "s", &c->t}, {"count", NULL, &c->count}};
    if (ran_text_find_cols(r, f, n, want, 2u) != 0) {
        return -1;
    }
    if (c->t < 0) {
        return ran_text_no_column(r, f, n, "t", "edge times in s; optional count");
    }
    return 0;
}

static int grow(ran_edges_t *e, size_t *cap, unsigned **lines)
{
    const size_t nc = *cap == 0u ? 4096u : *cap * 2u;
    double *t = realloc(e->t, nc * sizeof(double));
    if (t != NULL) {
        e->t = t;
    }
    uint32_t *k = realloc(e->count, nc * sizeof(uint32_t));
    if (k != NULL) {
        e->count = k;
    }
    unsigned *l = realloc(*lines, nc * sizeof(unsigned));
    if (l != NULL) {
        *lines = l;
    }
    if (t == NULL || k == NULL || l == NULL) {
        return -1;
    }
    *cap = nc;
    return 0;
}

/* The count field: an integer 0 .. 2^32 - 1. */
static int count_field(ran_text_t *r, const char *s, uint32_t *out)
{
    double v = 0.0;
    if (ran_text_number(r, s, "count", false, &v) != 0) {
        return -1;
    }
    if (!(v >= 0.0 && v <= 4294967295.0) || v != floor(v)) {
        return ran_text_fail(r, r->lineno,
                             "column count: '%.40s' is not a timer count (an integer 0 .. "
                             "4294967295)",
                             s);
    }
    *out = (uint32_t)v;
    return 0;
}

static int rows(ran_text_t *r, const ecols_t *c, double clock_hz, ran_edges_t *e, unsigned **lines)
{
    size_t cap = 0;
    char *f[RAN_TEXT_MAX_COLS + 1u];
    int rc;
    while ((rc = ran_text_next(r)) == 1) {
        const unsigned n = ran_text_split(r->line, f);
        if (n != c->n) {
            return ran_text_fail(r, r->lineno, "%u fields, the header has %u", n, c->n);
        }
        if (e->n == RAN_CSV_MAX_ROWS) {
            return ran_text_fail(r, r->lineno, "more than %u rows", RAN_CSV_MAX_ROWS);
        }
        if (e->n == cap && grow(e, &cap, lines) != 0) {
            return ran_text_fail(r, r->lineno, "out of memory");
        }
        double t = 0.0;
        uint32_t k = 0u;
        if (ran_text_number(r, f[c->t], "t", false, &t) != 0 ||
            (c->count >= 0 && count_field(r, f[c->count], &k) != 0)) {
            return -1;
        }
        if (e->n > 0u && !(t > e->t[e->n - 1u])) {
            return ran_text_fail(r, r->lineno, "time %s (t = %.9g s after %.9g s on line %u)",
                                 t < e->t[e->n - 1u] ? "goes backwards" : "does not advance", t,
                                 e->t[e->n - 1u], (*lines)[e->n - 1u]);
        }
        if (e->n > 0u && t - e->t[0] > 4.0e6) {
            return ran_text_fail(r, r->lineno, "more than 4e6 s after the first edge");
        }
        if (c->count < 0) {
            const double x = e->n == 0u ? 0.0 : round((t - e->t[0]) * clock_hz);
            k = (uint32_t)((uint64_t)x & 0xFFFFFFFFu);
        }
        e->t[e->n] = t;
        e->count[e->n] = k;
        (*lines)[e->n] = r->lineno;
        e->n++;
    }
    if (rc < 0) {
        return -1;
    }
    if (e->n < 2u) {
        return ran_text_fail(r, r->lineno, "%s",
                             e->n == 0u ? "no data rows after the header"
                                        : "one edge: a speed needs two");
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A count column and --clock must agree: the median over the intervals of count advance (modulo
 * 2^32) per second of t is the timer's clock as recorded. More than 1 % away from --clock means
 * the option is wrong (or t is not in seconds), and every speed would be off by that factor, so
 * the file is refused rather than analysed. The median leaves a few bad edges (duplicates,
 * backwards or 16-bit counts) to the edge input, which counts them. */
static int check_clock(const char *path, const ran_edges_t *e, double clock_hz, char *err,
                       size_t errlen)
{
    double *rate = malloc((e->n - 1u) * sizeof(double));
    if (rate == NULL) {
        (void)snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    for (size_t i = 1; i < e->n; i++) {
        rate[i - 1u] =
            (double)(uint32_t)(e->count[i] - e->count[i - 1u]) / (e->t[i] - e->t[i - 1u]);
    }
    qsort(rate, e->n - 1u, sizeof(double), cmp_double);
    const double med = rate[(e->n - 1u) / 2u];
    free(rate);
    if (fabs(med / clock_hz - 1.0) > 0.01) {
        (void)snprintf(err, errlen,
                       "%s: the count column advances %.6g counts per second of t, but --clock is "
                       "%.6g Hz: give the timer clock the counts were recorded at (or t is not in "
                       "seconds)",
                       path, med, clock_hz);
        return -1;
    }
    return 0;
}

int ran_edges_load(const char *path, double clock_hz, ran_edges_t *e, char *err, size_t errlen)
{
    memset(e, 0, sizeof(*e));
    ran_text_t r;
    if (ran_text_open(&r, path, err, errlen) != 0) {
        return -1;
    }
    ecols_t c;
    int rc = header(&r, &c);
    if (rc == 0) {
        rc = rows(&r, &c, clock_hz, e, &e->line);
    }
    ran_text_close(&r);
    if (rc != 0) {
        ran_edges_free(e);
        return -1;
    }
    e->has_count = c.count >= 0;
    e->clock_hz = clock_hz;
    if (e->has_count && check_clock(path, e, clock_hz, err, errlen) != 0) {
        ran_edges_free(e);
        return -1;
    }
    e->span_s = e->t[e->n - 1u] - e->t[0];
    e->pitch_min = INFINITY;
    e->pitch_max = 0.0;
    for (size_t i = 1; i < e->n; i++) {
        const double d = e->t[i] - e->t[i - 1u];
        e->pitch_min = d < e->pitch_min ? d : e->pitch_min;
        e->pitch_max = d > e->pitch_max ? d : e->pitch_max;
    }
    return 0;
}

void ran_edges_free(ran_edges_t *e)
{
    free(e->t);
    free(e->count);
    free(e->line);
    memset(e, 0, sizeof(*e));
}
