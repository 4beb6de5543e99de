/* The rattle ECU application: bus frames in, status frames out. Target-independent C11 (no OS,
 * no heap, no I/O; time is passed in), so the SAME code runs in the Cortex-M4 image and in the
 * host build that records the replay test's expected frames.
 *
 * Tasks (docs/porting.md):
 *   - every received frame: rattle_ecu_on_frame() (PinionSpeed samples go to the estimator: the
 *     per-sample work of a 1 kHz sensor, 3 samples per frame every 3 ms; GearboxState sets oil
 *     temperature and transmission state);
 *   - rattle_ecu_run(now): the 10 Hz status task (monitor update, EstimatorStatus and one
 *     RattleStatus per pair) and the 1 Hz Diagnostics task, each run once per period boundary
 *     passed, on a schedule anchored at the first received frame.
 * Semantics are the host daemon's (port/posix/rmon_app.c, rattlemon --replay), so that both send
 * the same frames for the same input (tested: target.replay.daemon): every frame of the input
 * block that is not used is counted under exactly one reason; an input not refreshed within its
 * timeout is stale and nothing derived from it is sent as valid until it is fresh again. */
#ifndef RATTLE_ECU_APP_H
#define RATTLE_ECU_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/calib.h"
#include "rattle/can.h"
#include "rattle/codec.h"
#include "rattle/speed_seq.h"
#include "rattle/monitor.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_ECU_STATUS_PERIOD_US 100000u  /* RattleStatus / EstimatorStatus, 100 ms */
#define RATTLE_ECU_DIAG_PERIOD_US   1000000u /* Diagnostics, 1000 ms */
#define RATTLE_ECU_SPEED_TIMEOUT_US 50000u   /* PinionSpeed older than this: stale */
#define RATTLE_ECU_STATE_TIMEOUT_US 500000u  /* GearboxState older than this: stale */
#define RATTLE_ECU_TX_MAX           (RATTLE_CODEC_PAIRS + 2u) /* frames one task run can send */
/* The contract's input block 0x0C0 .. 0x0CF: frames outside it are other nodes' traffic (a
 * hardware acceptance filter drops them; rattle_ecu_on_frame ignores them too). */
#define RATTLE_ECU_INPUT_BLOCK 0x0C0u
#define RATTLE_ECU_INPUT_MASK  0x7F0u

/* Sends one frame; returns RATTLE_OK or an error (counted in tx_errors, frame dropped). */
typedef rattle_err_t (*rattle_ecu_send_fn)(void *ctx, const rattle_can_frame_t *frame);

/* Event counters since init; each saturates at UINT32_MAX. */
typedef struct rattle_ecu_counters {
    uint32_t rx_foreign;      /* frames outside the input block, ignored */
    uint32_t rx_frames;       /* frames of the input block handed to rattle_ecu_on_frame() */
    uint32_t rx_used;         /* frames used */
    uint32_t rej_length;      /* rejected: length != 8 */
    uint32_t rej_unknown_id;  /* rejected: not an input of the bus contract */
    uint32_t rej_crc;         /* rejected: E2E CRC */
    uint32_t rej_sequence;    /* rejected: E2E repeated / wrong sequence */
    uint32_t rej_range;       /* rejected: a signal outside its DBC range */
    uint32_t lost_frames;     /* PinionSpeed frames lost: 8-bit sequence against receive time */
    uint32_t seq_resyncs;     /* PinionSpeed stream restarts (frames lost there unknown) */
    uint32_t gaps;            /* gap events: lost frames, resyncs, runs of missing samples */
    uint32_t missing_samples; /* 0xFFFF samples in used frames */
    uint32_t stale;           /* transitions of an input to stale (speed plus state) */
    uint32_t tx_frames;       /* frames sent */
    uint32_t tx_errors;       /* frames the HAL refused (dropped) */
    uint32_t status_runs;     /* 10 Hz task runs */
} rattle_ecu_counters_t;

/* Application state; caller-allocated (static in the image). */
typedef struct rattle_ecu {
    rattle_monitor_t mon;
    rattle_pair_t pairs[RATTLE_CALIB_MAX_PAIRS];
    rattle_report_t reports[RATTLE_CALIB_MAX_PAIRS];
    rattle_codec_rx_t rx;
    rattle_speed_seq_t seq; /* PinionSpeed 8-bit sequence (rattle/speed_seq.h) */
    bool prev_missing;      /* the last sample received was missing (a gap run is open) */
    uint8_t n_pairs;
    uint8_t tx_counter[RATTLE_CODEC_SLOT_COUNT]; /* E2E alive counter per sent message */
    bool started;         /* a frame was received: the schedule is anchored */
    bool have_speed;      /* a PinionSpeed frame was used */
    bool have_state;      /* a GearboxState frame was used */
    bool speed_stale;     /* no PinionSpeed within its timeout */
    bool state_stale;     /* no GearboxState within its timeout */
    uint8_t last_seq;     /* 8-bit frame sequence of the last used PinionSpeed */
    uint32_t t_speed;     /* us, last used PinionSpeed */
    uint32_t t_state;     /* us, last used GearboxState */
    uint32_t t_task;      /* us, scheduled time of the task running now (for the send hook) */
    uint32_t next_status; /* us, next 10 Hz task */
    uint32_t next_diag;   /* us, next 1 Hz task */
    rattle_ecu_counters_t c;
    rattle_ecu_send_fn send;
    void *send_ctx;
} rattle_ecu_t;

/* Initialise from a calibration in flash (verified here: magic, version, CRC, consistency).
 * Returns RATTLE_OK, or the verification error with *diag naming the field. */
rattle_err_t rattle_ecu_init(rattle_ecu_t *ecu, const rattle_calib_t *calib,
                             rattle_ecu_send_fn send, void *send_ctx, rattle_diag_t *diag);

/* Handle one received frame with its receive time (us, free-running). Runs the periodic tasks
 * that fell due before t_us first. Never fails: unused frames are counted. */
void rattle_ecu_on_frame(rattle_ecu_t *ecu, const rattle_can_frame_t *frame, uint32_t t_us);

/* Run every periodic task due at or before now_us (call from the main loop or a timer). */
void rattle_ecu_run(rattle_ecu_t *ecu, uint32_t now_us);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_ECU_APP_H */
