/* The rattle ECU application fed from a toothed wheel: the bus node of ecu_app.h whose speed
 * input is lib's edge input (rattle_node_use_edges()) instead of PinionSpeed frames, fed by the
 * input-capture HAL (edge_hal.h: capture interrupt -> SPSC ring -> the node). An integrator
 * selects it by calling rattle_ecu_init_edges() instead of rattle_ecu_init() and
 * rattle_ecu_edge_pass() in the main loop (docs/porting.md 3a):
 *   for (;;) { hal.poll(); while (ring_pop(&rx)) { rattle_node_run(&node, rx.time_us);
 *              rattle_node_on_frame(&node, &rx.frame, rx.time_us); }   (GearboxState)
 *              rattle_ecu_edge_pass(&node, &edges, &edge, timer_now(), now_us); }
 * Target-independent C11, so the host build that records the replay test's expected frames runs
 * the same code. */
#ifndef RATTLE_ECU_EDGES_H
#define RATTLE_ECU_EDGES_H

#include <stdint.h>

#include "edge_hal.h"
#include "rattle/calib.h"
#include "rattle/edge.h"
#include "rattle/node.h"

#ifdef __cplusplus
extern "C" {
#endif

/* rattle_ecu_init() (calibration verified, the contract's periods), then the node takes its
 * speed from the caller's edge input configured by edge_cfg (its cylinders and strokes must give
 * the calibration's excitation order). Returns RATTLE_OK or the first error, *diag naming the
 * field. */
RATTLE_CHECKRETURN rattle_err_t rattle_ecu_init_edges(
    rattle_node_t *node, const rattle_calib_t *calib, rattle_node_send_fn send, void *send_ctx,
    rattle_edge_t *edge, const rattle_edge_config_t *edge_cfg, rattle_diag_t *diag);

/* One main-loop pass of the edge-fed ECU at t_us (the node's clock, us) with now_count the
 * capture timer's count now: the node's tasks due, then at most a ring's worth
 * (RATTLE_EDGE_RING_SLOTS) of captured edges through rattle_node_on_edges() (a hole:
 * rattle_edge_lost()), then rattle_edge_idle(now_count) (the shaft stopped or the sensor lost:
 * TIMEOUT). Returns RATTLE_OK, RATTLE_ERR_NULL or the node's / edge input's error. */
RATTLE_CHECKRETURN rattle_err_t rattle_ecu_edge_pass(rattle_node_t *node, rattle_edge_ring_t *ring,
                                                     rattle_edge_t *edge, uint32_t now_count,
                                                     uint32_t t_us);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_ECU_EDGES_H */
