/* rattle monitor: one streaming estimator feeding every gear pair of a gearbox.
 *
 * The caller owns the monitor and an array of rattle_pair_t (one per gear pair). Samples go to
 * the estimator (rattle_monitor_push, the per-sample path); oil temperature and transmission
 * state are set when they arrive; rattle_monitor_update() computes one rattle_report_t per pair
 * (typically every 100 ms). No heap, no static state; one writer per monitor.
 *
 *   rattle_monitor_t mon; rattle_pair_t pairs[5]; rattle_report_t rep[5]; rattle_diag_t d;
 *   rattle_monitor_config_t cfg = { .calib = &calib };  // sealed image: rattle/calib.h
 *   if (rattle_monitor_init(&mon, &cfg, pairs, 5, &d) != RATTLE_OK) { report d.field, d.why }
 *   // every call returns rattle_err_t and is RATTLE_CHECKRETURN: test it (a (void) cast does
 *   // not silence the warning); the monitor starts in RATTLE_TRANS_INVALID, so set the state
 *   // before the first samples (a change out of INVALID restarts the settling)
 *   if (rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL) != RATTLE_OK) { ... }
 *   if (rattle_monitor_set_oil(&mon, 70 << 16, 1) != RATTLE_OK) { ... }
 *   if (rattle_monitor_push(&mon, samples, 3) != RATTLE_OK) { ... }   // per CAN frame
 *   rattle_err_t e = rattle_monitor_update(&mon, rep, 5);   // every 100 ms; RATTLE_OK: all valid
 *
 * Edge input (a toothed wheel on a timer-capture channel, rattle/edge.h): after init,
 * rattle_monitor_use_edges(&mon, &edge, &edge_cfg, &d) switches the monitor from speed samples to
 * edge timestamps; then rattle_monitor_push_edges() takes the timer counts instead of
 * rattle_monitor_push(), with the same states, quality, reports and resets.
 */
#ifndef RATTLE_MONITOR_H
#define RATTLE_MONITOR_H

#include <stdint.h>

#include "rattle/calib.h"
#include "rattle/edge.h"
#include "rattle/advanced/drag.h"
#include "rattle/error.h"
#include "rattle/advanced/estimator.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/params.h"
#include "rattle/advanced/report.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Transmission state as on the bus (GearboxState); values are stable. */
typedef enum rattle_trans_state {
    RATTLE_TRANS_NEUTRAL = 0,  /* idle in neutral: the free gears can rattle */
    RATTLE_TRANS_IN_GEAR = 1,  /* a gear engaged: the other pairs can still rattle */
    RATTLE_TRANS_SHIFTING = 2, /* transient: no report (S_STATE); the estimator runs on */
    RATTLE_TRANS_INVALID = 3   /* signal invalid or never set: no report (S_STATE); the
                                  estimator runs on and rattle_monitor_est shows its state */
} rattle_trans_state_t;

/* Monitor configuration. The coefficients come only from a sealed calibration image (built on
 * the host or at boot by rattle_calib_build, the one coefficient path), so that the
 * design-time computation stays out of an ECU image that flashes its calibration. */
typedef struct rattle_monitor_config {
    const rattle_calib_t *calib; /* calibration image, verified at init; must not be NULL */
} rattle_monitor_config_t;

/* Per-pair state, caller-allocated (one per gear pair). The monitor keeps a pointer to the
 * caller's array and writes it at every update: one array per monitor, owned by the caller for
 * the monitor's lifetime (two monitors on one array compute, silently, with the coefficients of
 * whichever was initialized last). */
typedef struct rattle_pair {
    rattle_gear_coef_t coef;  /* coefficients (from params or the calibration) */
    rattle_drag_cache_t drag; /* drag re-evaluation cache */
    uint32_t updates;         /* reports computed (saturating) */
    uint32_t invalid;         /* reports with any value invalid (saturating) */
    uint32_t errors;          /* reports with err != RATTLE_OK (saturating) */
    uint32_t zeta_q30;        /* zeta from coef (rattle_gear_zeta_q30), UQ2.30, set at init */
} rattle_pair_t;

/* The monitor. */
typedef struct rattle_monitor {
    rattle_est_t est;        /* the estimator */
    rattle_oil_params_t oil; /* oil of the gearbox */
    rattle_pair_t *pairs;    /* caller array */
    uint8_t n_pairs;         /* 1 .. RATTLE_CALIB_MAX_PAIRS */
    uint8_t trans_state;     /* rattle_trans_state_t (INVALID until set) */
    uint8_t oil_valid;       /* 1 once a valid temperature was set */
    uint8_t initialized;     /* 1 after a successful init */
    uint8_t fed;             /* 1: a sample or edge was pushed since the last update */
    rattle_q16_t oil_temp;   /* degC Q15.16 */
    uint32_t half_order;     /* 2 n_o */
    uint32_t state_changes;  /* transmission state changes (saturating) */
    rattle_edge_t *edge;     /* NULL: speed samples (est); else the caller's edge input, which
                                replaces est (rattle_monitor_use_edges) */
} rattle_monitor_t;

/* Initialize from cfg->calib: verifies the image (rattle_calib_verify: alignment, CRC,
 * estimator, oil, every pair; diag->index = pair) and copies each pair's coefficients into
 * pairs[]. n_pairs 1 .. 8 and equal to calib->n_pairs (RATTLE_FIELD_PAIR_COUNT, ERR_CAPACITY);
 * cfg->calib NULL: RATTLE_ERR_NULL (RATTLE_FIELD_CALIBRATION). The image need not outlive the
 * call; pairs[] must (see rattle_pair_t). mon (if not NULL) is zeroed first and marked
 * initialized only on success: on error later calls return RATTLE_ERR_STATE. A monitor of
 * garbage contents that never went through init is undefined (its initialized byte is the only
 * guard); so is an edge input never passed to rattle_edge_init. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_init(rattle_monitor_t *mon,
                                                    const rattle_monitor_config_t *cfg,
                                                    rattle_pair_t *pairs, uint8_t n_pairs,
                                                    rattle_diag_t *diag);

/* Forward n samples (rad/s Q15.16, RATTLE_SAMPLE_MISSING allowed) to the estimator; n > 0
 * taken feeds the next update (staleness, rattle_monitor_update). Every sample lost on the way
 * must be reported (rattle_monitor_gap, or RATTLE_SAMPLE_MISSING in its place): a few samples
 * lost unreported can pass the estimator's quality gate and give valid, wrong outputs until the
 * window has moved past the splice. Returns RATTLE_OK (refused samples are counted in the
 * estimator's counters, not returned), RATTLE_ERR_NULL (mon NULL, or samples NULL with n > 0),
 * RATTLE_ERR_STATE (monitor not initialized, or on edge input). */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_push(rattle_monitor_t *mon,
                                                    const rattle_q16_t *samples, uint32_t n);

/* Switch an initialized monitor to edge input: edge (caller storage, kept until the monitor is
 * re-initialized) is initialized from cfg (rattle_edge_init) and from then on replaces the
 * estimator: rattle_monitor_push_edges / rattle_monitor_edge_idle feed it, rattle_monitor_push
 * returns RATTLE_ERR_STATE, gaps and state changes reset it, update and est read it. cfg's
 * cylinders and strokes must give the monitor's excitation order (RATTLE_FIELD_CYLINDERS,
 * RATTLE_ERR_INCONSISTENT). Returns RATTLE_OK, RATTLE_ERR_NULL, RATTLE_ERR_STATE (monitor not
 * initialized, or already on edges) or rattle_edge_init's error with *diag (may be NULL); on an
 * error the monitor keeps its speed-sample input. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_use_edges(rattle_monitor_t *mon, rattle_edge_t *edge,
                                                         const rattle_edge_config_t *cfg,
                                                         rattle_diag_t *diag);

/* Forward n edge timestamps (timer counts, rattle_edge_push) to the edge input. RATTLE_ERR_STATE
 * when the monitor takes speed samples. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_push_edges(rattle_monitor_t *mon,
                                                          const uint32_t *counts, uint32_t n);

/* The timer's count now for the edge input's timeout (rattle_edge_idle). RATTLE_ERR_STATE when
 * the monitor takes speed samples. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_edge_idle(rattle_monitor_t *mon, uint32_t now);

/* Report n_missing lost samples to the estimator (a gap; with edge input: a reset of it;
 * n_missing 0: nothing). Returns RATTLE_OK, RATTLE_ERR_NULL (mon NULL), RATTLE_ERR_STATE
 * (monitor not initialized). No input for staleness: a gap is no sample. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_gap(rattle_monitor_t *mon, uint32_t n_missing);

/* Oil temperature in degC Q15.16; valid = 0 marks it invalid (drag-model pairs then report
 * RATTLE_REPORT_S_OIL with RATTLE_ERR_NOT_READY). A valid temperature outside -20 .. 120 degC is
 * stored; drag-model pairs report it as RATTLE_REPORT_S_OIL with RATTLE_ERR_BELOW_MIN /
 * ABOVE_MAX in the report. Returns RATTLE_OK, RATTLE_ERR_NULL (mon NULL), RATTLE_ERR_STATE
 * (monitor not initialized). */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_set_oil(rattle_monitor_t *mon,
                                                       rattle_q16_t temp_c_q16, uint8_t valid);

/* Transmission state (rattle_trans_state_t; values > 3 are stored as INVALID and return
 * RATTLE_ERR_ABOVE_MAX). A change into or out of SHIFTING / INVALID restarts the estimator's
 * settling (rattle_est_reset); the monitor starts in INVALID, so the first state set restarts it
 * (set the state before the first samples). */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_set_state(rattle_monitor_t *mon,
                                                         uint8_t trans_state);

/* Compute the reports of the first n pairs (n <= n_pairs, else RATTLE_ERR_CAPACITY) into
 * reports[0 .. n-1].
 *
 * Staleness (the monitor has no clock): an update with no sample (rattle_monitor_push) or edge
 * (rattle_monitor_push_edges) taken since the previous update, or since init, finds the estimate
 * stale: every report carries RATTLE_REPORT_S_STALE and RATTLE_REPORT_S_EST_NOT_VALID and no
 * valid value, and the update returns RATTLE_ERR_STALE. So call it no more often than samples
 * arrive (typically 10 Hz against a 1 kHz sensor); a sensor that stops is then seen at the next
 * update. rattle_monitor_edge_idle is no input (it only times the edge input out).
 *
 * Returns, the first that applies (the reports' status bits, rattle/advanced/report.h, say which
 * input is missing; the reports are written unless the error is NULL, STATE or CAPACITY):
 *   RATTLE_ERR_NULL      mon or reports NULL;
 *   RATTLE_ERR_STATE     monitor not initialized (rattle_monitor_init failed or never called);
 *   RATTLE_ERR_CAPACITY  n > n_pairs;
 *   RATTLE_ERR_STALE     no sample or edge since the previous update (S_STALE, S_EST_NOT_VALID);
 *   RATTLE_ERR_NOT_READY the estimator (or edge input) not VALID (S_EST_NOT_VALID; with
 *                        S_STATE too when the transmission state is SHIFTING / INVALID);
 *   RATTLE_OK            every report fully valid;
 *   else the first report's error (rattle_report_update): RATTLE_ERR_STATE with S_STATE (the
 *   transmission state is SHIFTING, INVALID or was never set), RATTLE_ERR_NOT_READY with S_OIL
 *   (a drag-model pair without a valid oil temperature), RATTLE_ERR_BELOW_MIN / ABOVE_MAX with
 *   S_OIL (oil outside -20 .. 120 degC) or S_SPEED_RANGE, or the drag / impact error with
 *   S_DRAG_ERR / S_IMPACT_ERR. The codes repeat across rows (STATE, NOT_READY): test the status
 *   bits of reports[i] to tell the input that is missing. */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_update(rattle_monitor_t *mon,
                                                      rattle_report_t *reports, uint8_t n);

/* The estimator's (or edge input's) current output (for the EstimatorStatus frame), whatever
 * the transmission state (the reports gate on it, not the estimator). Returns RATTLE_OK
 * (out->state VALID), RATTLE_ERR_NOT_READY (not VALID: settling, tracking, unexplained; *out is
 * still written, omega_m and delta_omega 0), RATTLE_ERR_NULL (mon or out NULL), RATTLE_ERR_STATE
 * (monitor not initialized: *out not written). No staleness here: rattle_monitor_update decides it.
 */
RATTLE_CHECKRETURN rattle_err_t rattle_monitor_est(const rattle_monitor_t *mon,
                                                   rattle_est_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_MONITOR_H */
