/* The rattle ECU application: the lib bus node (rattle/node.h) started from a calibration in
 * flash. Target-independent C11 (no OS, no heap, no I/O), so the SAME code runs in the Cortex-M4
 * image and in the host build that records the replay test's expected frames.
 *
 * The reference image's main loop (tests/target/ecu_main.c) is the port's scheduling glue:
 *   for (;;) { hal.poll(); while (ring_pop(&rx)) { rattle_node_run(&node, rx.time_us);
 *              rattle_node_on_frame(&node, &rx.frame, rx.time_us); }
 *              rattle_node_run(&node, hal.now_us()); }
 * The node's semantics are the host daemon's (port/posix/rmon_app.c, rattlemon --replay): both
 * are the same lib code, and the replay tests check that they send the same frames. */
#ifndef RATTLE_ECU_APP_H
#define RATTLE_ECU_APP_H

#include "rattle/calib.h"
#include "rattle/node.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Start the node from a calibration in flash (verified here: magic, version, CRC,
 * consistency) with the contract's periods and timeouts; frames go out through send.
 * Returns RATTLE_OK, or the verification / init error with *diag naming the field. */
rattle_err_t rattle_ecu_init(rattle_node_t *node, const rattle_calib_t *calib,
                             rattle_node_send_fn send, void *send_ctx, rattle_diag_t *diag);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_ECU_APP_H */
