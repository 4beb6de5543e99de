/* rattle-analyze: a loaded CSV as the bus would carry it. The samples go out as PinionSpeed
 * frames (three per frame, quantized to the contract's 0.01 rad/s, E2E protected by the
 * library codec), GearboxState every 100 ms, each stamped with its time on the sample grid, and
 * every frame goes through rmon_feed_record(): the daemon's codec, E2E checks and monitor.
 * Gap samples travel as "missing" (0xFFFF), as a sensor would send them. */
#ifndef RAN_SOURCE_H
#define RAN_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#include "ran_csv.h"
#include "ran_edges.h"
#include "rmon_feed.h"

/* What the GearboxState frames carry. */
typedef struct ran_source_opts {
    double oil_c;        /* oil temperature when the CSV has no oil_temp column, degC */
    uint8_t trans_state; /* rattle_codec_trans_t, 0 .. 3 */
} ran_source_opts_t;

/* Counts of one run. */
typedef struct ran_source_stats {
    size_t speed_frames; /* PinionSpeed frames fed (CSV) */
    size_t edges;        /* edges fed (edge file) */
    size_t state_frames; /* GearboxState frames fed */
    size_t tail_samples; /* samples after the last whole frame (0 .. 2), not fed */
    uint64_t end_ns;     /* time of the last frame, ns after the first sample */
} ran_source_stats_t;

/* Feed csv to fd (log time 0 = the first sample). Returns 0, or -1 with err filled (an encoder
 * refused a value: not expected after ran_csv_load's range checks). */
int ran_source_feed(const ran_csv_t *csv, const ran_source_opts_t *o, rmon_feed_t *fd,
                    ran_source_stats_t *st, char *err, size_t errlen);

/* After each edge: its log time (ns after the first edge) and the edge input's tooth speed,
 * rad/s (0 before its first interval). */
typedef void (*ran_tooth_fn)(void *ctx, uint64_t t_ns, double rad_s);

/* Feed the edges of ed to fd (log time 0 = the first edge; rmon_app_use_edges done), one at its
 * time, with GearboxState every 100 ms as for a CSV, and between edges the edge input's timeout
 * check every 10 ms of recording time (as a timer-driven ECU task; a hole in the edge stream
 * longer than the timeout is a TIMEOUT fault); tooth (may be NULL) sees every edge. Returns
 * 0, or -1 with err filled (an encoder refused a value). */
int ran_source_feed_edges(const ran_edges_t *ed, const ran_source_opts_t *o, rmon_feed_t *fd,
                          ran_tooth_fn tooth, void *tooth_ctx, ran_source_stats_t *st, char *err,
                          size_t errlen);

#endif /* RAN_SOURCE_H */
