/* rattle-analyze: reader of recorded tooth-wheel edge times (docs/analyze.md, --edges).
 *
 * The file has one header line naming its columns (as the speed CSV: comma separated, spaces and
 * double quotes around a name ignored, blank and '#' lines skipped) and one row per captured
 * edge. Required: `t`, the edge time in s, strictly increasing (it is the log time of the
 * edge). Optional: `count`, the timer count the capture unit latched (an integer 0 .. 2^32 - 1,
 * wrapping); without it the counts are t * clock rounded, modulo 2^32. Other columns (rattle-sim
 * writes `tooth` and `t_true`) are ignored. The edge stream itself (lost, extra, duplicate
 * counts, a missing reference gap) is the edge input's to judge (rattle/edge.h): it counts them
 * and reports no value across them. Host code (heap, double). */
#ifndef RAN_EDGES_H
#define RAN_EDGES_H

#include <stddef.h>
#include <stdint.h>

/* A loaded edge file, rows in file order. */
typedef struct ran_edges {
    size_t n;         /* edges */
    double *t;        /* time of edge i, s */
    uint32_t *count;  /* timer count of edge i (from the count column, or t * clock) */
    unsigned *line;   /* file line (1 = the header's first line) of edge i */
    int has_count;    /* 1: the file has a count column */
    double clock_hz;  /* the timer clock the counts run at (--clock), Hz */
    double span_s;    /* t[n-1] - t[0], s */
    double pitch_min; /* shortest interval t[i] - t[i-1], s */
    double pitch_max; /* longest interval, s */
} ran_edges_t;

/* Read and check path; clock_hz gives the counts when there is no count column. Returns 0, or
 * -1 with "path:line: reason" (or "path: reason") in err; *e is then empty. */
int ran_edges_load(const char *path, double clock_hz, ran_edges_t *e, char *err, size_t errlen);

/* Free the rows. */
void ran_edges_free(ran_edges_t *e);

#endif /* RAN_EDGES_H */
