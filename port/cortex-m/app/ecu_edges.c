/* The rattle ECU application fed from a toothed wheel (see ecu_edges.h). */
#include "ecu_edges.h"

#include <stddef.h>

#include "ecu_app.h"

rattle_err_t rattle_ecu_init_edges(rattle_node_t *node, const rattle_calib_t *calib,
                                   rattle_node_send_fn send, void *send_ctx, rattle_edge_t *edge,
                                   const rattle_edge_config_t *edge_cfg, rattle_diag_t *diag)
{
    const rattle_err_t e = rattle_ecu_init(node, calib, send, send_ctx, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    return rattle_node_use_edges(node, edge, edge_cfg, diag);
}

rattle_err_t rattle_ecu_edge_pass(rattle_node_t *node, rattle_edge_ring_t *ring,
                                  rattle_edge_t *edge, uint32_t now_count, uint32_t t_us)
{
    if ((node == NULL) || (ring == NULL) || (edge == NULL)) {
        return RATTLE_ERR_NULL;
    }
    rattle_node_run(node, t_us);
    const rattle_err_t e =
        rattle_edge_ring_feed_node(ring, node, edge, t_us, RATTLE_EDGE_RING_SLOTS, NULL);
    if (e != RATTLE_OK) {
        return e;
    }
    return rattle_edge_idle(edge, now_count);
}
