/* rattle-analyze: reader of a recorded speed CSV (docs/analyze.md).
 *
 * The file has one header line naming its columns (comma separated; spaces and double quotes
 * around a name are ignored) and one row per sample. Required: `t` (s, strictly increasing) and
 * the speed column (default `speed`, rad/s of the measured shaft, 0 .. 655.34); optional
 * `oil_temp` (degC, -40 .. 150). An empty field or `nan` in speed or oil_temp marks that sample
 * missing; any other text is an error. Blank lines and lines starting with '#' are skipped.
 *
 * Sampling: the rate is the number of sample intervals over the time span, and must be a whole
 * number of Hz (within 0.01 %). Every interval must be a whole multiple m of the nominal one
 * within 25 % of it: m = 1 is a sample (its jitter is not corrected, the sample is taken on the
 * grid), m > 1 a gap of m - 1 samples, marked missing. Anything else is refused with the line.
 * The whole file is read and checked before anything is analysed. Host code (heap, double). */
#ifndef RAN_CSV_H
#define RAN_CSV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define RAN_CSV_MAX_ROWS 50000000u /* rows per file (about 14 h at 1 kHz) */
#define RAN_CSV_LINE_MAX 65536u    /* bytes per line */
#define RAN_CSV_JITTER   0.25      /* tolerated |interval / nominal - m|, 1 */
#define RAN_CSV_RATE_TOL 1e-4      /* tolerated |rate - whole Hz| / rate, 1 */

/* A loaded CSV: rows in file order, plus what the sampling check found. */
typedef struct ran_csv {
    size_t n;          /* data rows */
    double *t;         /* time of row i, s */
    double *speed;     /* speed of row i, rad/s; NAN = missing */
    double *oil;       /* oil temperature of row i, degC; NAN = missing; NULL: no column */
    uint32_t *gap;     /* missing grid samples before row i (0 for a regular interval) */
    unsigned rate_hz;  /* sample rate, Hz */
    double span_s;     /* t[n-1] - t[0], s */
    size_t n_missing;  /* rows with an empty / nan speed */
    size_t n_gaps;     /* intervals longer than one sample */
    size_t n_gap_samp; /* grid samples inserted as missing for them */
    double jitter_max; /* largest |interval / nominal - m| of any interval, 1 */
    size_t jitter_row; /* row (0-based) where it occurs */
} ran_csv_t;

/* Read and check path. speed_col names the speed column (NULL: "speed"). Returns 0, or -1 with
 * "path:line: reason" (or "path: reason") in err; *csv is then empty. */
int ran_csv_load(const char *path, const char *speed_col, ran_csv_t *csv, char *err, size_t errlen);

/* Free the rows. */
void ran_csv_free(ran_csv_t *csv);

#endif /* RAN_CSV_H */
