/* rattle bus node: the monitor on the bus of can-dbc/rattle.dbc. Frames in, status frames out.
 *
 * One node for every port (the ECU image, rattlemon): frame routing (the input block 0x0C0 ..
 * 0x0CF), E2E and the PinionSpeed 8-bit sequence (rattle/advanced/speed_seq.h), input staleness,
 * the status task (monitor update, EstimatorStatus, one RattleStatus per pair, every 100 ms) and
 * the diagnostics task (Diagnostics, every 1 s), report -> message conversion. The contract's wire
 * rules (saturation -> not available, a non-rattling pair's levels) are the codec's
 * (rattle/codec.h). Every frame of the input block that is not used is counted under exactly one
 * reason; an input not refreshed within its timeout is stale and nothing derived from it is sent
 * as valid until it is fresh again.
 *
 * Time base: uint32_t microseconds of a free-running clock that wraps at 2^32 us (71.6 min).
 * Every comparison is of differences, wrap-safe for intervals below 2^31 us (35.8 min): the same
 * type as the PinionSpeed sequence tracker and a Cortex-M timer, exact at the 3 ms frame cycle
 * and cheap on a 32-bit core (no 64-bit arithmetic per frame). Call rattle_node_run() (or the
 * status task) at least once per 2^30 us; a port with a longer clock (rattlemon: 64-bit ns)
 * passes its time modulo 2^32 us.
 *
 * Scheduling: rattle_node_run(now) runs each task once per period boundary passed, anchored at
 * the first frame of the input block; a port with its own scheduler calls
 * rattle_node_status_task() / rattle_node_diag_task() directly instead.
 *
 * A clock that goes back: a time (of a frame of the input block, of edges, or of
 * rattle_node_run) more than one status period before the latest time seen means the clock was
 * rewound or restarted (a reset timer, a replay that starts over). The node then counts it in
 * clock_back, restarts as rattle_node_restart() does (one gap, every fresh input stale, sequence
 * and E2E receivers restarted) and re-anchors its schedule at that time: the inputs' ages start
 * again from their next frames and the status task keeps its period instead of falling silent
 * for the size of the jump. A time up to one status period back is jitter (a frame stamped just
 * before the last rattle_node_run(now)) and changes nothing.
 * No heap, no static mutable state, fixed point only; the caller owns rattle_node_t. */
#ifndef RATTLE_NODE_H
#define RATTLE_NODE_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/can.h"
#include "rattle/codec.h"
#include "rattle/error.h"
#include "rattle/monitor.h"
#include "rattle/advanced/report.h"
#include "rattle/advanced/speed_seq.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_NODE_STATUS_PERIOD_US 100000u  /* default status period, us (100 ms) */
#define RATTLE_NODE_DIAG_PERIOD_US   1000000u /* default diagnostics period, us (1000 ms) */
#define RATTLE_NODE_SPEED_TIMEOUT_US 50000u   /* default PinionSpeed timeout, us (50 ms) */
#define RATTLE_NODE_STATE_TIMEOUT_US 500000u  /* default GearboxState timeout, us (500 ms) */
/* No PinionSpeed used for this long (us, 1000 s) is beyond what the sequence can count: the next
 * frame restarts the sequence (counted in seq_resyncs). Below 2^30 us, the tracker's limit. */
#define RATTLE_NODE_SEQ_SILENCE_US 1000000000u
#define RATTLE_NODE_TX_MAX         (RATTLE_CODEC_PAIRS + 2u) /* frames one task run can send */
#define RATTLE_NODE_MAX_PAIRS      RATTLE_CODEC_PAIRS        /* gear pairs, 1 .. 8 */
/* The contract's input block 0x0C0 .. 0x0CF; other identifiers are other nodes' traffic. */
#define RATTLE_NODE_INPUT_BLOCK 0x0C0u
#define RATTLE_NODE_INPUT_MASK  0x7F0u

/* Sends one status frame at task time t_us; returns RATTLE_OK, or an error (counted in
 * tx_errors, the frame is dropped). */
typedef rattle_err_t (*rattle_node_send_fn)(void *ctx, const rattle_can_frame_t *frame,
                                            uint32_t t_us);

/* Configuration; rattle_node_default_config() fills the contract's periods and timeouts. */
typedef struct rattle_node_config {
    rattle_node_send_fn send;  /* status frames out; must not be NULL */
    void *send_ctx;            /* passed back to send unchanged */
    uint32_t status_period_us; /* status task period, us, 1 .. 2^30 (contract: 100 ms) */
    uint32_t diag_period_us;   /* diagnostics period, us, >= status period (contract: 1 s) */
    uint32_t speed_timeout_us; /* PinionSpeed older than this is stale, us, 1 .. 2^30 */
    uint32_t state_timeout_us; /* GearboxState older than this is stale, us, 1 .. 2^30 */
    bool publish; /* keep the messages as sent in est / status[] (a port that shows them:
                     rattlemon); false: only send them (an ECU: no decode-side rounding per task) */
} rattle_node_config_t;

/* Event counters since init. 32-bit, each wraps modulo 2^32 (a receiver takes differences:
 * rattlemon sums them into 64-bit totals; the Diagnostics frame carries their low bits). */
typedef struct rattle_node_counters {
    uint32_t rx_foreign;      /* frames outside the input block, ignored */
    uint32_t rx_frames;       /* frames of the input block handed to rattle_node_on_frame() */
    uint32_t rx_used;         /* frames used */
    uint32_t rej_length;      /* rejected: length != 8 */
    uint32_t rej_unknown_id;  /* rejected: not an input of the bus contract */
    uint32_t rej_crc;         /* rejected: E2E CRC */
    uint32_t rej_sequence;    /* rejected: E2E repeated / wrong sequence */
    uint32_t rej_range;       /* rejected: a signal outside its DBC range */
    uint32_t lost_frames;     /* PinionSpeed frames lost: 8-bit sequence against receive time */
    uint32_t seq_resyncs;     /* PinionSpeed stream restarts (frames lost there unknown) */
    uint32_t gaps;            /* gap events: lost frames, resyncs, runs of missing samples,
                                 input breaks */
    uint32_t missing_samples; /* 0xFFFF samples in used frames */
    uint32_t stale_speed;     /* PinionSpeed transitions to stale */
    uint32_t stale_state;     /* GearboxState transitions to stale */
    uint32_t tx_frames;       /* frames sent (send returned RATTLE_OK) */
    uint32_t tx_errors;       /* frames not sent: encode error or send refused */
    uint32_t status_runs;     /* status task runs */
    uint32_t clock_back;      /* times t_us went back by more than a status period (clock
                                 rewound or restarted): each a restart (rattle_node_restart) with
                                 the schedule re-anchored at that time */
} rattle_node_counters_t;

/* Node state; caller-owned (static in an image). Read-only for the caller: the fields below
 * "published" hold what the node last sent. */
typedef struct rattle_node {
    rattle_node_config_t cfg;
    rattle_monitor_t mon;
    rattle_pair_t pairs[RATTLE_NODE_MAX_PAIRS];
    rattle_report_t reports[RATTLE_NODE_MAX_PAIRS]; /* last status task's reports */
    rattle_codec_rx_t rx;                           /* E2E receivers (GearboxState) */
    bool initialized;       /* rattle_node_init succeeded: until then every call does nothing */
    rattle_speed_seq_t seq; /* PinionSpeed 8-bit sequence */
    uint8_t n_pairs;        /* 1 .. RATTLE_NODE_MAX_PAIRS */
    uint8_t tx_counter[RATTLE_CODEC_SLOT_COUNT]; /* E2E alive counter per sent message */
    bool started;         /* a frame of the input block was received: the schedule is anchored */
    bool prev_missing;    /* the last sample received was missing (a gap run is open) */
    bool have_speed;      /* a PinionSpeed frame was used */
    bool have_state;      /* a GearboxState frame was used */
    bool speed_stale;     /* no PinionSpeed within its timeout */
    bool state_stale;     /* no GearboxState within its timeout */
    bool seq_silent;      /* no PinionSpeed used for RATTLE_NODE_SEQ_SILENCE_US: resync next */
    uint32_t t_speed;     /* us, last used PinionSpeed */
    uint32_t t_state;     /* us, last used GearboxState */
    uint32_t next_status; /* us, next status task (rattle_node_run) */
    uint32_t next_diag;   /* us, next diagnostics task (rattle_node_run) */
    uint32_t t_last;      /* us, latest time seen (frames, edges, rattle_node_run) */
    /* published (cfg.publish) */
    rattle_msg_gearbox_state_t gearbox; /* last used GearboxState; oil_temp_valid false and
                                           trans_state INVALID while stale or never received */
    rattle_msg_estimator_status_t est;  /* EstimatorStatus as last sent (as decoded) */
    rattle_msg_rattle_status_t status[RATTLE_NODE_MAX_PAIRS]; /* RattleStatus_i as last sent */
    rattle_node_counters_t c;
} rattle_node_t;

/* The contract's periods and timeouts, publish true; send and send_ctx NULL. */
void rattle_node_default_config(rattle_node_config_t *cfg);

/* Start a node: monitor from mc (rattle/monitor.h: its sealed calibration image, mc->calib) with
 * n_pairs pairs (1 .. RATTLE_NODE_MAX_PAIRS, else the monitor's RATTLE_ERR_CAPACITY). Returns
 * RATTLE_OK, RATTLE_ERR_NULL (node, cfg, mc or cfg->send NULL), RATTLE_ERR_BELOW_MIN / ABOVE_MAX
 * (a period or timeout outside 1 .. 2^30 us), RATTLE_ERR_INCONSISTENT (diagnostics period below
 * the status period) or the monitor's error with *diag naming the field (diag may be NULL).
 * The node (if not NULL) is zeroed first and marked initialized only on RATTLE_OK: on any error
 * every later call on it does nothing (the void functions return at once and send nothing;
 * rattle_node_on_edges / _use_edges return RATTLE_ERR_STATE). Preconditions of every other
 * function: node is NULL (ignored), zeroed, or was passed to rattle_node_init; a node of garbage
 * contents that never went through init is undefined (its initialized flag is the only guard). */
RATTLE_CHECKRETURN rattle_err_t rattle_node_init(rattle_node_t *node,
                                                 const rattle_node_config_t *cfg,
                                                 const rattle_monitor_config_t *mc, uint8_t n_pairs,
                                                 rattle_diag_t *diag);

/* One received frame (any id, len 0..8) with its receive time t_us. Has no result: a frame of
 * the input block that is not used is counted in exactly one rej_* counter; node or frame NULL, or
 * a node not initialized: nothing happens (not counted). Runs no task: call
 * rattle_node_run(node, t_us) first for the tasks due before it. */
void rattle_node_on_frame(rattle_node_t *node, const rattle_can_frame_t *frame, uint32_t t_us);

/* Take the speed input from a toothed wheel instead of PinionSpeed frames: the monitor's edge
 * input (rattle_monitor_use_edges: edge in caller storage, cfg, its errors and *diag). From then on
 * rattle_node_on_edges() feeds it and refreshes the speed input; a PinionSpeed frame is not an
 * input of this node (counted in rej_unknown_id). */
RATTLE_CHECKRETURN rattle_err_t rattle_node_use_edges(rattle_node_t *node, rattle_edge_t *edge,
                                                      const rattle_edge_config_t *cfg,
                                                      rattle_diag_t *diag);

/* n edge timestamps (timer counts, rattle_edge_push) captured up to the time t_us: fed to the
 * edge input, and the speed input is fresh at t_us (as a used PinionSpeed frame; it anchors the
 * schedule like a frame of the input block). Runs no task: call rattle_node_run first. Returns
 * the monitor's result (RATTLE_ERR_STATE without rattle_node_use_edges, RATTLE_ERR_NULL); the
 * edge input counts bad edges itself (rattle_edge_counters_t). */
RATTLE_CHECKRETURN rattle_err_t rattle_node_on_edges(rattle_node_t *node, const uint32_t *counts,
                                                     uint32_t n, uint32_t t_us);

/* Run every task due at or before now_us on the node's schedule (the first status task one
 * status period after the first frame of the input block). Bounded: at most 1000 status runs
 * per call; a longer silence skips the missed runs. Does nothing for NULL or a node not
 * initialized. Call it before each frame (rattle_node_on_frame): a status task run with no
 * frame since the previous one finds the monitor's estimate stale (rattle_monitor_update). */
void rattle_node_run(rattle_node_t *node, uint32_t now_us);

/* The status task at t_us: staleness, monitor update, EstimatorStatus and RattleStatus_0 ..
 * n_pairs-1 sent (published in est / status[]). Does nothing for NULL or a node not initialized. */
void rattle_node_status_task(rattle_node_t *node, uint32_t t_us);

/* The diagnostics task at t_us: Diagnostics sent (the counters' low bits, rattle/codec.h). Does
 * nothing for NULL or a node not initialized. */
void rattle_node_diag_task(rattle_node_t *node, uint32_t t_us);

/* Input staleness at t_us (the status task and every frame check it first): an input silent
 * past its timeout turns stale, counted once; nothing derived from it stays valid (the estimator
 * re-settles; oil and transmission state become invalid). Does nothing for NULL or a node not
 * initialized. */
void rattle_node_check_stale(rattle_node_t *node, uint32_t t_us);

/* The input stream broke (a port knows: a replay time jump): one gap; every fresh input turns
 * stale (counted), the sequence tracker and the E2E receivers restart. Does nothing for NULL or a
 * node not initialized. */
/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_node_restart(rattle_node_t *node);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_NODE_H */
