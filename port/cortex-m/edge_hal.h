/* Input-capture HAL of the rattle ECU port: tooth edges of a Hall or VR sensor over a toothed
 * wheel, captured by a timer channel, into lib's edge input (rattle/edge.h). A board's timer
 * driver (STM32 TIMx input capture, S32K FTM, TriCore GTM TIM, ...) implements the interrupt;
 * lib is never touched. docs/porting.md says how to wire a channel.
 *
 * Producer: the capture interrupt reads the captured count of one edge (a free-running 32-bit
 * timer count at the configured clock, wrapping) and calls rattle_edge_capture() (single
 * producer: one interrupt per ring). Consumer: the main loop drains the ring into the edge input
 * with rattle_edge_ring_feed() (single consumer). Lock-free as the CAN ring (can_hal.h): the
 * producer writes only `head`, the counters and its own `pending`, the consumer only `tail`; each
 * index is one aligned 32-bit word with C11 acquire/release atomics, so no interrupt masking is
 * needed on a single core.
 *
 * Overflow is never silent: an edge that finds the ring full is dropped and counted in
 * `dropped` (an edge the hardware lost, in `overcapture`), and the next edge that enters carries
 * a mark (`hole`); the feed turns the mark into rattle_edge_lost() before that edge, so the edge
 * input never measures an interval across the missing edges (a LOST fault, state GAP, a new
 * acquisition).
 *
 * Target-independent C11, so the replay tests build the same code on the host. */
#ifndef RATTLE_PORT_EDGE_HAL_H
#define RATTLE_PORT_EDGE_HAL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "rattle/edge.h"
#include "rattle/error.h"
#include "rattle/node.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Capture ring capacity, edges; a power of two. 64 edges = 3.2 ms at 20 kHz (a 200-tooth wheel
 * at 630 rad/s, 6000 rpm), 83 ms at idle on a 60-2 wheel (84 rad/s, 775 edges/s): several
 * 1 ms main-loop periods either way. RAM: 64 * 5 B + 20 B. */
#ifndef RATTLE_EDGE_RING_SLOTS
#define RATTLE_EDGE_RING_SLOTS 64u
#endif
#if (RATTLE_EDGE_RING_SLOTS & (RATTLE_EDGE_RING_SLOTS - 1u)) != 0u || RATTLE_EDGE_RING_SLOTS < 2u
#error "RATTLE_EDGE_RING_SLOTS must be a power of two >= 2"
#endif

/* Edges handed to rattle_edge_push() per call by rattle_edge_ring_feed() (stack: 4 B each). */
#define RATTLE_EDGE_FEED_BATCH 16u

/* Single-producer / single-consumer ring of captured timer counts; caller-allocated, init with
 * rattle_edge_ring_init(). head and tail count edges since init (free-running, wrap at 2^32). */
typedef struct rattle_edge_ring {
    _Atomic uint32_t head;    /* edges pushed; written by the producer (ISR) only */
    _Atomic uint32_t tail;    /* edges popped; written by the consumer (main loop) only */
    _Atomic uint32_t dropped; /* edges lost to a full ring since init, saturating; producer only */
    _Atomic uint32_t overcapture; /* edges the capture hardware lost (rattle_edge_capture_lost()),
                                     saturating; producer only */
    uint32_t pending; /* producer only: 1 if edges were lost since the last one entered */
    uint32_t count[RATTLE_EDGE_RING_SLOTS]; /* captured timer counts, 1 / clock_hz each */
    uint8_t hole[RATTLE_EDGE_RING_SLOTS];   /* 1: edges were dropped just before this one */
} rattle_edge_ring_t;

/* Empty the ring and zero its counters. Call before the capture interrupt is enabled. */
void rattle_edge_ring_init(rattle_edge_ring_t *ring);

/* Producer side, the capture interrupt's entry: one edge's captured timer count (32-bit,
 * wrapping, at the edge input's clock_hz). Returns false, and counts the edge in `dropped`, if
 * the ring is full; the next edge that enters is marked as following a hole. */
bool rattle_edge_capture(rattle_edge_ring_t *ring, uint32_t count);

/* Producer side: the capture hardware lost an edge (an over-capture flag: an edge was captured
 * before the ISR read the previous one). Counted in `overcapture`; the next edge that enters is
 * marked as following a hole, as after a full ring. */
void rattle_edge_capture_lost(rattle_edge_ring_t *ring);

/* Edges the capture hardware reported lost since init (saturates at UINT32_MAX). */
uint32_t rattle_edge_ring_overcapture(const rattle_edge_ring_t *ring);

/* Consumer side: copy the oldest edge out; *hole = true if edges were dropped just before it.
 * Returns false if the ring is empty. */
bool rattle_edge_ring_pop(rattle_edge_ring_t *ring, uint32_t *count, bool *hole);

/* Edges lost to a full ring since init (saturates at UINT32_MAX). */
uint32_t rattle_edge_ring_dropped(const rattle_edge_ring_t *ring);

/* Consumer side, once per main-loop pass: move up to max edges from the ring into the edge
 * input (rattle_edge_push() in batches of RATTLE_EDGE_FEED_BATCH; a hole becomes
 * rattle_edge_lost() before the edge after it). *fed (may be NULL) = edges moved. Returns
 * RATTLE_OK, RATTLE_ERR_NULL, or the edge input's error (its object not initialised). max bounds
 * the pass's time when the interrupt delivers faster than the loop drains: the rest stays in the
 * ring for the next pass. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_ring_feed(rattle_edge_ring_t *ring, rattle_edge_t *e,
                                                      uint32_t max, uint32_t *fed);

/* Consumer side for an ECU whose node takes its speed from edges (rattle_node_use_edges(node, e,
 * ...)): as rattle_edge_ring_feed(), but the edges go through rattle_node_on_edges(node, ..., t_us)
 * (t_us: the node's time now, us), which also keeps the node's speed input fresh; a hole becomes
 * rattle_edge_lost(e). Call rattle_node_run(node, t_us) before it. Returns RATTLE_OK,
 * RATTLE_ERR_NULL or the node's error. */
RATTLE_CHECKRETURN rattle_err_t rattle_edge_ring_feed_node(rattle_edge_ring_t *ring,
                                                           rattle_node_t *node, rattle_edge_t *e,
                                                           uint32_t t_us, uint32_t max,
                                                           uint32_t *fed);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_PORT_EDGE_HAL_H */
