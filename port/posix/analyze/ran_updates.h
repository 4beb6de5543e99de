/* rattle-analyze: the outputs of a run. Every published update (rmon_status_t, the values as
 * they went out on the bus, decoded back) becomes one row of updates.csv; every PinionSpeed
 * frame the monitor used gives three rows of speed.csv; both feed the summary statistics.
 * Per pair, updates.csv holds rattle (0/1), class, RMS (m/s^2), index, uncertain (1 = the
 * severity is flagged uncertain, 0 = not; empty, like the RMS, when the RMS is not available) and
 * why (the reason of a 1; RAN_WHY_UNMEASURED when the input did not measure the harmonics).
 * A value that was not available on the bus is an empty field, never a number. */
#ifndef RAN_UPDATES_H
#define RAN_UPDATES_H

#include <stdint.h>
#include <stdio.h>

#include "rmon_app.h"
#include "rmon_feed.h"
#include "rmon_out.h"

#define RAN_EST_STATES                                                                             \
    5u /* estimator states on the bus, RATTLE_CODEC_EST_SETTLING .. UNEXPLAINED */
#define RAN_REASONS RMON_REPORT_REASONS /* RATTLE_REPORT_S_* bits counted as reasons */

/* updates.csv <pair>_why: the input did not measure the harmonics of the firing order (the edge
 * input), so an uncertain 0 does not cover them; alone, or after the reason as "REASON+..." */
#define RAN_WHY_UNMEASURED "harmonics_unmeasured"
/* the summary's words for it: "; TEXT in N of M updates with a valid RMS: the uncertain count
 * does not cover them" */
#define RAN_UNMEASURED_TEXT "harmonics of the firing order not measured (edge input)"

/* Statistics of one gear pair over the updates where its value was valid. */
typedef struct ran_pair_stats {
    uint64_t n_status;                /* updates with a valid rattle flag and class */
    uint64_t n_rattle;                /* ... of which flagged rattling */
    uint64_t n_class[3];              /* ... per class none / single / double */
    uint64_t n_rms;                   /* updates with a valid RMS */
    uint64_t n_uncertain;             /* ... of which flagged uncertain (RattleStatus Uncertain) */
    uint64_t n_unmeasured;            /* ... of which the input did not measure the harmonics
                                         (rmon_status_t.harmonics_unmeasured: edge input) */
    uint64_t n_why[4];                /* ... of those per reason (uncertain_why, RATTLE_CODEC_WHY_*
                                         bits: 0 not known, irregular, harmonics, both) */
    double rms_sum, rms_min, rms_max; /* m/s^2 */
    uint64_t n_index;                 /* updates with a valid index */
    double index_sum;                 /* x ref */
    uint64_t n_invalid;               /* updates without a valid rattle flag and class */
    uint64_t n_reason[RAN_REASONS];   /* ... per RATTLE_REPORT_S_* bit of the library's report
                                         (SATURATED and NO_RATTLE are no reasons: never counted) */
    double oil_c;                     /* oil temperature sent with the last update counted under
                                         RATTLE_REPORT_S_OIL, degC; NAN: not valid on the bus */
} ran_pair_stats_t;

/* Writer and statistics; caller-allocated, ran_updates_init() first. */
typedef struct ran_updates {
    FILE *upd;                        /* updates.csv being written */
    FILE *spd;                        /* speed.csv being written */
    const rmon_app_t *app;            /* pair names and count */
    unsigned rate_hz;                 /* sample rate of the PinionSpeed samples, Hz (0: edges) */
    uint64_t t0_ns;                   /* log time of the output's t = 0 */
    uint64_t n;                       /* updates */
    uint64_t n_est;                   /* updates with valid omega_m and delta_omega */
    uint64_t n_state[RAN_EST_STATES]; /* updates per estimator state as sent (settling, valid,
                                         gap, implausible, unexplained: rattle_codec_est_state_t) */
    uint64_t n_stale;                 /* updates with an input stale (values sent invalid) */
    double om_sum, om_min, om_max;    /* rad/s */
    double dw_sum, dw_min, dw_max;    /* rad/s */
    double q_sum;                     /* quality, 1 */
    uint64_t n_samples;               /* speed samples written (missing ones included, empty) */
    ran_pair_stats_t pair[RATTLE_CODEC_PAIRS];
} ran_updates_t;

/* Start: write both header lines. */
void ran_updates_init(ran_updates_t *u, FILE *upd, FILE *spd, const rmon_app_t *app,
                      unsigned rate_hz, uint64_t t0_ns);

/* One row of speed.csv: t_ns log time, the speed (rad/s; NAN: an empty field, missing). */
void ran_updates_speed(ran_updates_t *u, uint64_t t_ns, double rad_s);

/* The feed's sink that writes through u (ctx = u). */
rmon_feed_sink_t ran_updates_sink(ran_updates_t *u);

/* The summary line of pair name (impact model model): "pair NAME (impact model M): ", the
 * rattle and class counts, the means of RMS and index, and how many of the updates with a valid
 * RMS were flagged uncertain, per reason (rattle_codec_uncertain_text(): "; TEXT in N of M
 * updates with a valid RMS" for each reason met, or "; uncertain in 0 of M ..." for none), then
 * "; RAN_UNMEASURED_TEXT in K of M updates with a valid RMS: the uncertain count does not cover
 * them" when the input did not measure the harmonics in
 * K of them (the uncertain counts then do not cover the harmonics), then a newline. scripts/demo.sh
 * reads this line from summary.txt. Without any valid update: "no valid update", then the most
 * frequent reason of the library's reports (": REASON (RATTLE_REPORT_S_X) in N of M updates";
 * with S_OIL and a valid oil temperature outside -20 .. 120 degC, the temperature). */
void ran_pair_summary(FILE *f, const char *name, const char *model, const ran_pair_stats_t *p);

#endif /* RAN_UPDATES_H */
