/* One text format for what the edge replay prints, shared by the host generator (its expected
 * output) and the target image (semihosted), so that the two are compared line for line. */
#ifndef RATTLE_EDGE_REPORT_H
#define RATTLE_EDGE_REPORT_H

#include <stddef.h>
#include <stdint.h>

#include "rattle/edge.h"

/* Longest line of edge_report_*, with its newline and NUL. */
#define EDGE_REPORT_LINE 1024u

/* Change detector: a line is due when the outputs, the resets or the last fault changed. */
typedef struct edge_report {
    uint32_t outputs;
    uint32_t resets;
    uint32_t faults; /* sum of the fault counters */
} edge_report_t;

/* Start with a zeroed detector. */
void edge_report_init(edge_report_t *r);

/* After pass `pass`: if something changed, write one line into buf (size EDGE_REPORT_LINE) and
 * return its length; else return 0. The line is "edge <pass> <state> w <omega_m> dw <delta_omega>
 * q <quality> h <harmonics> out <outputs> rst <resets> fault <last_fault>" (hex Q15.16 values;
 * quality Q0.16 and the harmonics ratio UQ4.12 or 65535 unmeasured, decimal). */
size_t edge_report_pass(edge_report_t *r, const rattle_edge_t *e, uint32_t pass, char *buf);

/* The final line(s): every counter and the learned pitch errors, into buf; returns the length. */
size_t edge_report_end(const rattle_edge_t *e, char *buf);

#endif /* RATTLE_EDGE_REPORT_H */
