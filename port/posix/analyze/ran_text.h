/* rattle-analyze: the line reader shared by the text inputs (ran_csv: speed samples, ran_edges:
 * edge times). Lines that are blank or start with '#' are skipped; a byte that is not text, a
 * line longer than RAN_CSV_LINE_MAX or a read error is an error "path:line: reason". Host code. */
#ifndef RAN_TEXT_H
#define RAN_TEXT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "ran_csv.h"

#define RAN_TEXT_MAX_COLS 256u /* columns per line */

/* A file being read; ran_text_open() first, ran_text_close() at the end. */
typedef struct ran_text {
    const char *path;
    FILE *f;
    char *line;      /* the current line (ran_text_next), without its line end */
    size_t cap;      /* bytes allocated for line */
    unsigned lineno; /* number of the current line, 1.. */
    char *err;       /* where messages go */
    size_t errlen;
} ran_text_t;

/* Open path for reading (a directory or a missing file is an error). 0 or -1 (message). */
int ran_text_open(ran_text_t *r, const char *path, char *err, size_t errlen);

/* Close and free. */
void ran_text_close(ran_text_t *r);

/* err = "path:line: message" (line 0: "path: message"); returns -1. */
int ran_text_fail(ran_text_t *r, unsigned line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Next line that is not blank or a comment. 1 = got one, 0 = end, -1 = error (message). */
int ran_text_next(ran_text_t *r);

/* Split line in place at commas; trims spaces and one pair of double quotes. Returns the count
 * (RAN_TEXT_MAX_COLS + 1 if there are more). */
unsigned ran_text_split(char *line, char **f);

/* A column a header line may name: name, its unit (NULL: none) and where its index goes. */
typedef struct ran_text_col {
    const char *name; /* e.g. "t" */
    const char *unit; /* e.g. "s"; NULL: the column has no unit */
    int *slot;        /* the field's index, -1 when the header does not name the column */
} ran_text_col_t;

/* Find cols[0 .. k-1] among the header fields f[0 .. n-1] of the current line: a field names a
 * column when it is the name, in any case, optionally followed by the column's unit in brackets
 * ("t [s]", "Speed [rad/s]", "OIL_TEMP [degC]"). 0, or -1 with "path:line: reason" (a column
 * named twice, or a bracketed unit other than the column's). */
int ran_text_find_cols(ran_text_t *r, char *const *f, unsigned n, const ran_text_col_t *cols,
                       unsigned k);

/* -1 with "path:line: no column 'name' in the header (need); found: A, B" for the header fields
 * f[0 .. n-1]; for a header of one field holding a ';' or a tab: the file is not comma
 * separated. */
int ran_text_no_column(ran_text_t *r, char *const *f, unsigned n, const char *name,
                       const char *need);

/* A number field of column col. *v = NAN for an empty / nan field when missing_ok. 0 or -1
 * ("column col: 'text' is not a number"). */
int ran_text_number(ran_text_t *r, const char *s, const char *col, bool missing_ok, double *v);

#endif /* RAN_TEXT_H */
