/* rattlemon application logic: frames in, status frames out. No sockets, no clocks, no I/O.
 * The bus node is lib's (rattle/node.h, the one the ECU image runs); this adds the daemon's side:
 * options, 64-bit counters, error frames, pair names and the published update.
 *
 * The daemon (rattlemon.c) and the replay mode feed every received frame to rmon_app_on_frame()
 * with its time, and call rmon_app_tick() at the status cycle (100 ms) and rmon_app_diag() at the
 * diagnostics cycle (1000 ms). A fuzz target can drive rmon_app_on_frame() with arbitrary bytes.
 *
 * Fault semantics (docs/daemon.md): every frame that is not used is counted under exactly one
 * reason and never aborts anything; an input that was not refreshed within its timeout makes the
 * status invalid (stale) and no value derived from it is published as valid. */
#ifndef RMON_APP_H
#define RMON_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/can.h"
#include "rattle/codec.h"
#include "rattle/monitor.h"
#include "rattle/node.h"
#include "rattle_conf/gearbox.h"
#include "rattle/advanced/speed_seq.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RMON_STATUS_PERIOD_NS 100000000ull       /* RattleStatus / EstimatorStatus cycle, 100 ms */
#define RMON_DIAG_PERIOD_NS   1000000000ull      /* Diagnostics cycle, 1000 ms */
#define RMON_TX_MAX           RATTLE_NODE_TX_MAX /* frames one tick can produce */

/* Every counter of the daemon. All count events since start; none wraps in practice (64 bit). */
typedef struct rmon_counters {
    /* received */
    uint64_t rx_frames;  /* everything read: data, error and malformed frames */
    uint64_t rx_used;    /* frames that passed every check and were used */
    uint64_t rx_speed;   /* PinionSpeed frames used */
    uint64_t rx_state;   /* GearboxState frames used */
    uint64_t rx_foreign; /* frames outside the input block 0x0C0..0x0CF (replay only: the
                            live kernel filter drops them); ignored, not faults */
    /* rejected, one reason per frame */
    uint64_t rej_length;     /* wrong length (DLC != 8, or a read of a wrong size) */
    uint64_t rej_unknown_id; /* ID not an input of the bus contract (or an extended/remote frame) */
    uint64_t rej_crc;        /* E2E CRC mismatch */
    uint64_t rej_sequence;   /* E2E counter repeated or out of sequence */
    uint64_t rej_range;      /* a signal outside its DBC range */
    /* input quality */
    uint64_t lost_frames;     /* PinionSpeed frames lost, exactly: 8-bit SpeedSeq:Counter
                                 sequence against the receive time (rattle/advanced/speed_seq.h) */
    uint64_t seq_resyncs;     /* PinionSpeed stream restarts: a silence too long to count
                                 (> 366 s at 3 ms), a sender restart, or a replay time jump;
                                 how many frames were lost there is unknown */
    uint64_t gaps;            /* gap events reported to the estimator: lost frames, resyncs,
                                 and runs of missing samples */
    uint64_t missing_samples; /* speed samples 0xFFFF (missing) in used frames */
    uint64_t speed_low;       /* speed samples the estimator refused below speed_min */
    uint64_t speed_high;      /* ... above speed_max */
    uint64_t speed_steps;     /* ... for a jump > speed_step_max from the previous sample */
    uint64_t stale_speed;     /* PinionSpeed timeouts (transitions to stale) */
    uint64_t stale_state;     /* GearboxState timeouts (transitions to stale) */
    /* bus and link (filled by the daemon loop) */
    uint64_t err_frames;    /* error frames received */
    uint64_t err_busoff;    /* ... with CAN_ERR_BUSOFF */
    uint64_t err_ctrl;      /* ... with CAN_ERR_CRTL (controller problems, e.g. RX overflow) */
    uint64_t err_restarted; /* ... with CAN_ERR_RESTARTED */
    uint64_t err_other;     /* ... with any other class bit only */
    uint64_t kernel_drops;  /* frames the kernel dropped on our receive queue (SO_RXQ_OVFL) */
    uint64_t link_down;     /* ENETDOWN events (interface set down) */
    uint64_t link_gone;     /* ENODEV events (interface removed) */
    uint64_t reopened;      /* sockets re-created after the interface came back */
    /* transmitted */
    uint64_t tx_frames;     /* status frames sent */
    uint64_t tx_errors;     /* status frames that could not be sent (dropped, counted) */
    uint64_t ticks;         /* status updates computed */
    uint64_t tick_overruns; /* status cycles missed (the loop was late by >= one cycle) */
    uint64_t late_updates;  /* status updates published more than one cycle after due */
    /* replay only */
    uint64_t malformed_lines; /* log lines that are not a frame (bad hex, missing field,
                                 > 8 data bytes, bad time stamp): file:line in the event log */
    uint64_t time_jumps;      /* log time jumped (> 10 s forward, > 1 s back): a gap */
} rmon_counters_t;

/* Options of the application logic (command line). */
typedef struct rmon_app_options {
    uint64_t speed_timeout_ns; /* PinionSpeed older than this -> stale (default 50 ms) */
    uint64_t state_timeout_ns; /* GearboxState older than this -> stale (default 500 ms) */
} rmon_app_options_t;

/* One status update, as published: the node's messages as sent (rattle_node_t est / status[],
 * the values a receiver decodes), so what is printed is exactly what is on the bus. */
typedef struct rmon_status {
    uint64_t seq;                       /* update number, 1.. */
    uint64_t t_ns;                      /* time of the update (the daemon's clock) */
    bool speed_stale;                   /* no usable PinionSpeed within the timeout */
    bool state_stale;                   /* no usable GearboxState within the timeout */
    rattle_msg_gearbox_state_t gearbox; /* last usable GearboxState (oil_temp_valid false and
                                           trans_state INVALID when stale or never received) */
    rattle_msg_estimator_status_t est;  /* as sent (0x3B0) */
    uint8_t n_pairs;
    rattle_msg_rattle_status_t pairs[RATTLE_CODEC_PAIRS]; /* as sent (0x3C0 + i) */
    bool speed_seen;    /* a usable PinionSpeed was ever received (stale = timed out or never) */
    bool state_seen;    /* a usable GearboxState was ever received */
    bool est_was_valid; /* an earlier update carried a valid estimate (omega_m, delta_omega,
                           quality): an invalid one now is an estimate lost, not one not yet
                           reached */
    bool harmonics_unmeasured; /* the estimate is valid but its input does not measure the
                                  harmonics of the firing order (the edge input on a wheel of
                                  fewer than 36 teeth or with 3 n_o >= teeth / 2,
                                  RATTLE_EST_HARMONICS_UNMEASURED): an Uncertain 0 then does
                                  not cover them (docs/tooth-wheel.md, harmonics ratio) */
} rmon_status_t;

/* Application state; caller-allocated. The bus node itself is lib's (rattle/node.h); this adds
 * the daemon's 64-bit counters, pair names and the published update. */
typedef struct rmon_app {
    rmon_app_options_t opt;
    uint8_t n_pairs;
    char pair_name[RATTLE_CODEC_PAIRS][RATTLE_CONF_NAME_LEN];
    rattle_node_t node;          /* frames in, status frames out */
    rattle_node_counters_t seen; /* node counters already summed into c (they wrap at 2^32) */
    rattle_can_frame_t *tx;      /* frames of the running task go here ... */
    unsigned tx_n;               /* ... this many so far (<= RMON_TX_MAX) */
    uint32_t last_outputs;       /* estimator output sequence at the last tick */
    rmon_status_t last;          /* last published update */
    bool est_ever_valid;         /* some update so far carried a valid estimate */
    rmon_counters_t c;
    rattle_edge_t edge; /* the node's speed input after rmon_app_use_edges */
    uint64_t rx_edges;  /* edge timestamps fed (rmon_app_on_edges) */
} rmon_app_t;

/* Defaults for options. */
void rmon_app_default_options(rmon_app_options_t *opt);

/* Build the monitor from a loaded gearbox description. Returns 0, or -1 with a message in err
 * ("path:line: [section] key: reason") when a value is rejected by the library. */
int rmon_app_init(rmon_app_t *app, const rattle_conf_gearbox_t *conf, const rmon_app_options_t *opt,
                  char *err, size_t errlen);

/* Take the speed from a toothed wheel's edge timestamps instead of PinionSpeed frames
 * (rattle_node_use_edges). Returns 0, or -1 with the library's reason in err. */
int rmon_app_use_edges(rmon_app_t *app, const rattle_edge_config_t *cfg, char *err, size_t errlen);

/* n edge timestamps (timer counts) captured up to t_ns: fed to the node's edge input. */
void rmon_app_on_edges(rmon_app_t *app, const uint32_t *counts, unsigned n, uint64_t t_ns);

/* The edge input's timeout check with the timer's count now (rattle_monitor_edge_idle), as a
 * timer-driven ECU task calls it between edges: no edge for longer than the timeout is a
 * TIMEOUT fault (counted in the edge input's timeout counter). */
void rmon_app_edge_idle(rmon_app_t *app, uint32_t count_now);

/* Handle one received data frame (any id, any len 0..8) at time t_ns. Never fails: a frame that
 * is not used is counted in exactly one rej_* counter. */
void rmon_app_on_frame(rmon_app_t *app, const rattle_can_frame_t *frame, uint64_t t_ns);

/* The input stream broke (a replay time jump): count it, make every input stale and restart
 * the sequence tracker, so nothing is computed across the break. */
void rmon_app_time_jump(rmon_app_t *app);

/* Sum the node's counters into app->c (64-bit) and copy the estimator's own counters
 * (speed_low/high/steps). Every rmon_app_* call does it; for callers that read the node. */
void rmon_app_sync_counters(rmon_app_t *app);

/* Count a received error frame by class (CAN_ERR_* bits of its identifier). */
void rmon_app_on_error_frame(rmon_app_t *app, uint32_t err_class);

/* Check input freshness at t_ns (rattle_node_check_stale; rmon_app_tick does it too). */
void rmon_app_check_stale(rmon_app_t *app, uint64_t t_ns);

/* Status cycle: update the monitor, encode EstimatorStatus and one RattleStatus per pair into
 * out[] (capacity RMON_TX_MAX), fill *st with the published values. Returns the frame count. */
unsigned rmon_app_tick(rmon_app_t *app, uint64_t t_ns, rattle_can_frame_t *out, rmon_status_t *st);

/* Diagnostics cycle: encode the Diagnostics frame into *out. Returns 1 (frames produced). */
unsigned rmon_app_diag(rmon_app_t *app, rattle_can_frame_t *out);

/* true when the estimator produced a new output since the last tick (for --on-update). */
bool rmon_app_has_new_output(const rmon_app_t *app);

#ifdef __cplusplus
}
#endif

#endif /* RMON_APP_H */
