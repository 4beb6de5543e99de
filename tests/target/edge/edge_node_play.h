/* The edge-fed ECU's replay (target.edge.node): the recorded edge stream (edge_stream.h) played
 * into the ECU application of port/cortex-m/app/ecu_edges.h, the SAME code on the host
 * (edge_node_gen, the expected frames) and in the Cortex-M4 image (edge_node_main.c, under
 * QEMU). Per record: an edge goes to the capture callback (the image: the capture interrupt, the
 * host: rattle_edge_capture() directly), learning is switched, a pass advances the node's clock by
 * 1 ms, hands it a GearboxState frame every 100 ms (oil 70 degC, neutral, idle) and runs
 * rattle_ecu_edge_pass(). Every frame the node sends becomes one line
 *   "node <t_us> <ID>#<DATA>\n"
 * through the put callback, and the end a line of counters; ctest compares the two line for
 * line. */
#ifndef RATTLE_EDGE_NODE_PLAY_H
#define RATTLE_EDGE_NODE_PLAY_H

#include <stdint.h>

#include "ecu_edges.h"
#include "edge_stream.h"

/* Longest line put, bytes with the terminator. */
#define ENP_LINE 96u

typedef struct enp {
    rattle_node_t node;
    rattle_edge_t edge;
    rattle_edge_ring_t ring;
    void (*capture)(void *ctx, uint32_t count); /* one captured edge */
    void *capture_ctx;
    void (*put)(void *ctx, const char *line); /* one output line */
    void *put_ctx;
    uint32_t t_us;     /* the node's clock */
    uint32_t frames;   /* frames the node sent */
    uint32_t errors;   /* calls that failed */
    uint8_t state_ctr; /* GearboxState E2E counter */
    char line[ENP_LINE];
} enp_t;

/* Start the ECU application from calib with the stream's edge configuration; the callbacks must
 * be set before. RATTLE_OK or the error (diag names the field). */
rattle_err_t enp_init(enp_t *p, const rattle_calib_t *calib, rattle_diag_t *diag);

/* Play the n records; ends with the counters' line. Returns the number of failed calls. */
uint32_t enp_play(enp_t *p, const es_rec_t *rec, uint32_t n);

#endif /* RATTLE_EDGE_NODE_PLAY_H */
