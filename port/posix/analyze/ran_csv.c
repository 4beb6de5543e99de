/* rattle-analyze: recorded speed CSV reader (see ran_csv.h). */
#include "ran_csv.h"

#include "ran_text.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct cols {
    int t, speed, oil; /* column index, -1 if absent */
    unsigned n;        /* columns in the header */
} cols_t;

static int parse_header(ran_text_t *r, const char *speed_col, cols_t *c)
{
    int rc = ran_text_next(r);
    if (rc < 0) {
        return -1;
    }
    if (rc == 0) {
        return ran_text_fail(r, 0u, "empty file (no header line naming the columns t and %s)",
                             speed_col);
    }
    char *f[RAN_TEXT_MAX_COLS + 1u];
    unsigned n = ran_text_split(r->line, f);
    if (n > RAN_TEXT_MAX_COLS) {
        return ran_text_fail(r, r->lineno, "more than %u columns", RAN_TEXT_MAX_COLS);
    }
    c->n = n;
    const ran_text_col_t want[] = {
        {"t", "s", &c->t}, {speed_col, "rad/s", &c->speed}, {"oil_temp", "degC", &c->oil}};
    if (ran_text_find_cols(r, f, n, want, 3u) != 0) {
        return -1;
    }
    if (c->t < 0 || c->speed < 0) {
        char need[160];
        snprintf(need, sizeof(need), "the header needs t and %s", speed_col);
        return ran_text_no_column(r, f, n, c->t < 0 ? "t" : speed_col, need);
    }
    return 0;
}

static int range(ran_text_t *r, const char *col, double v, double lo, double hi, const char *unit)
{
    if (!(v >= lo && v <= hi)) {
        char msg[200];
        snprintf(msg, sizeof(msg),
                 "column %s: %g %s is outside %g .. %g %s (the bus signal's range)", col, v, unit,
                 lo, hi, unit);
        return ran_text_fail(r, r->lineno, "%s", msg);
    }
    return 0;
}

static int grow(ran_csv_t *c, size_t *cap, unsigned **lines)
{
    size_t nc = *cap == 0u ? 4096u : *cap * 2u;
    double *t = realloc(c->t, nc * sizeof(double));
    if (t != NULL) {
        c->t = t;
    }
    double *s = realloc(c->speed, nc * sizeof(double));
    if (s != NULL) {
        c->speed = s;
    }
    double *o = c->oil != NULL ? realloc(c->oil, nc * sizeof(double)) : NULL;
    if (o != NULL) {
        c->oil = o;
    }
    unsigned *l = realloc(*lines, nc * sizeof(unsigned));
    if (l != NULL) {
        *lines = l;
    }
    if (t == NULL || s == NULL || l == NULL || (c->oil != NULL && o == NULL)) {
        return -1;
    }
    *cap = nc;
    return 0;
}

static int read_rows(ran_text_t *r, const cols_t *cols, const char *speed_col, ran_csv_t *c,
                     unsigned **lines)
{
    size_t cap = 0;
    char *f[RAN_TEXT_MAX_COLS + 1u];
    if (cols->oil >= 0) {
        c->oil = malloc(sizeof(double)); /* marks the column present; grown below */
        if (c->oil == NULL) {
            return ran_text_fail(r, 0u, "out of memory");
        }
    }
    int rc;
    while ((rc = ran_text_next(r)) == 1) {
        unsigned n = ran_text_split(r->line, f);
        if (n != cols->n) {
            char msg[120];
            snprintf(msg, sizeof(msg), "%u fields, the header has %u", n, cols->n);
            return ran_text_fail(r, r->lineno, "%s", msg);
        }
        if (c->n == RAN_CSV_MAX_ROWS) {
            return ran_text_fail(r, r->lineno, "more than %u rows", RAN_CSV_MAX_ROWS);
        }
        if (c->n == cap && grow(c, &cap, lines) != 0) {
            return ran_text_fail(r, r->lineno, "out of memory");
        }
        double t = 0.0, s = (double)NAN, o = (double)NAN;
        if (ran_text_number(r, f[cols->t], "t", false, &t) != 0 ||
            ran_text_number(r, f[cols->speed], speed_col, true, &s) != 0 ||
            (cols->oil >= 0 && ran_text_number(r, f[cols->oil], "oil_temp", true, &o) != 0)) {
            return -1;
        }
        if (!isnan(s) && range(r, speed_col, s, 0.0, 655.34, "rad/s") != 0) {
            return -1;
        }
        if (!isnan(o) && range(r, "oil_temp", o, -40.0, 150.0, "degC") != 0) {
            return -1;
        }
        if (c->n > 0u && !(t > c->t[c->n - 1u])) {
            char msg[200];
            snprintf(msg, sizeof(msg), "time %s (t = %.9g s after %.9g s on line %u)",
                     t < c->t[c->n - 1u] ? "goes backwards" : "does not advance", t,
                     c->t[c->n - 1u], (*lines)[c->n - 1u]);
            return ran_text_fail(r, r->lineno, "%s", msg);
        }
        c->t[c->n] = t;
        c->speed[c->n] = s;
        if (c->oil != NULL) {
            c->oil[c->n] = o;
        }
        (*lines)[c->n] = r->lineno;
        c->n_missing += isnan(s) ? 1u : 0u;
        c->n++;
    }
    if (rc < 0) {
        return -1;
    }
    if (c->n < 2u) {
        return ran_text_fail(r, r->lineno, "%s",
                             c->n == 0u ? "no data rows after the header"
                                        : "one data row: a sample rate needs two");
    }
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Nominal interval (median), whole-Hz rate over the span, gaps and jitter per interval. */
static int check_sampling(ran_text_t *r, ran_csv_t *c, const unsigned *lines)
{
    size_t ni = c->n - 1u;
    double *dt = malloc(ni * sizeof(double));
    c->gap = calloc(c->n, sizeof(uint32_t));
    if (dt == NULL || c->gap == NULL) {
        free(dt);
        return ran_text_fail(r, 0u, "out of memory");
    }
    for (size_t i = 0; i < ni; i++) {
        dt[i] = c->t[i + 1u] - c->t[i];
    }
    qsort(dt, ni, sizeof(double), cmp_double);
    const double nominal = dt[ni / 2u];
    free(dt);
    double steps = 0.0;
    for (size_t i = 1; i < c->n; i++) {
        double k = (c->t[i] - c->t[i - 1u]) / nominal;
        double m = floor(k + 0.5);
        double dev = fabs(k - m);
        if (m < 1.0 || dev > RAN_CSV_JITTER || m > 4294967295.0) {
            r->lineno = lines[i];
            char msg[240];
            snprintf(msg, sizeof(msg),
                     "sample interval %.9g s is not a whole multiple of the nominal %.9g s "
                     "(within %.0f %%): irregular sampling is not resampled",
                     c->t[i] - c->t[i - 1u], nominal, RAN_CSV_JITTER * 100.0);
            return ran_text_fail(r, lines[i], "%s", msg);
        }
        if (dev > c->jitter_max) {
            c->jitter_max = dev;
            c->jitter_row = i;
        }
        if (m > 1.0) {
            c->gap[i] = (uint32_t)(m - 1.0);
            c->n_gaps++;
            c->n_gap_samp += c->gap[i];
        }
        steps += m;
    }
    c->span_s = c->t[c->n - 1u] - c->t[0];
    const double rate = steps / c->span_s;
    const double whole = floor(rate + 0.5);
    if (!(fabs(rate - whole) <= RAN_CSV_RATE_TOL * rate) || whole < 1.0 || whole > 1e6) {
        char msg[200];
        snprintf(msg, sizeof(msg),
                 "sample rate %.6f Hz (%.0f intervals over %.9g s) is not a whole number of Hz "
                 "(the estimator's sample_rate_hz)",
                 rate, steps, c->span_s);
        return ran_text_fail(r, 0u, "%s", msg);
    }
    c->rate_hz = (unsigned)whole;
    return 0;
}

int ran_csv_load(const char *path, const char *speed_col, ran_csv_t *csv, char *err, size_t errlen)
{
    memset(csv, 0, sizeof(*csv));
    if (speed_col == NULL) {
        speed_col = "speed";
    }
    ran_text_t r;
    if (ran_text_open(&r, path, err, errlen) != 0) {
        return -1;
    }
    cols_t cols;
    unsigned *lines = NULL;
    int rc = parse_header(&r, speed_col, &cols);
    if (rc == 0) {
        rc = read_rows(&r, &cols, speed_col, csv, &lines);
    }
    if (rc == 0) {
        rc = check_sampling(&r, csv, lines);
    }
    free(lines);
    ran_text_close(&r);
    if (rc != 0) {
        ran_csv_free(csv);
    }
    return rc;
}

void ran_csv_free(ran_csv_t *csv)
{
    free(csv->t);
    free(csv->speed);
    free(csv->oil);
    free(csv->gap);
    memset(csv, 0, sizeof(*csv));
}
