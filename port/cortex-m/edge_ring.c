/* Lock-free SPSC capture ring and its feed into the edge input (see edge_hal.h). */
#include "edge_hal.h"

#include <stddef.h>

void rattle_edge_ring_init(rattle_edge_ring_t *ring)
{
    atomic_store_explicit(&ring->head, 0u, memory_order_relaxed);
    atomic_store_explicit(&ring->tail, 0u, memory_order_relaxed);
    atomic_store_explicit(&ring->dropped, 0u, memory_order_relaxed);
    atomic_store_explicit(&ring->overcapture, 0u, memory_order_relaxed);
    ring->pending = 0u;
}

/* Saturating increment of a producer-owned counter. */
static void count_up(_Atomic uint32_t *c)
{
    const uint32_t v = atomic_load_explicit(c, memory_order_relaxed);
    if (v != UINT32_MAX) {
        atomic_store_explicit(c, v + 1u, memory_order_relaxed);
    }
}

bool rattle_edge_capture(rattle_edge_ring_t *ring, uint32_t count)
{
    const uint32_t head = atomic_load_explicit(&ring->head, memory_order_relaxed);
    /* acquire: the consumer has finished reading the slot it released */
    const uint32_t tail = atomic_load_explicit(&ring->tail, memory_order_acquire);
    if ((uint32_t)(head - tail) >= RATTLE_EDGE_RING_SLOTS) {
        count_up(&ring->dropped);
        ring->pending = 1u;
        return false;
    }
    const uint32_t i = head & (RATTLE_EDGE_RING_SLOTS - 1u);
    ring->count[i] = count;
    ring->hole[i] = (uint8_t)ring->pending;
    ring->pending = 0u;
    /* release: the slot's contents are visible before the new head */
    atomic_store_explicit(&ring->head, head + 1u, memory_order_release);
    return true;
}

void rattle_edge_capture_lost(rattle_edge_ring_t *ring)
{
    count_up(&ring->overcapture);
    ring->pending = 1u;
}

bool rattle_edge_ring_pop(rattle_edge_ring_t *ring, uint32_t *count, bool *hole)
{
    const uint32_t tail = atomic_load_explicit(&ring->tail, memory_order_relaxed);
    const uint32_t head = atomic_load_explicit(&ring->head, memory_order_acquire);
    if (head == tail) {
        return false;
    }
    const uint32_t i = tail & (RATTLE_EDGE_RING_SLOTS - 1u);
    *count = ring->count[i];
    *hole = ring->hole[i] != 0u;
    atomic_store_explicit(&ring->tail, tail + 1u, memory_order_release);
    return true;
}

uint32_t rattle_edge_ring_dropped(const rattle_edge_ring_t *ring)
{
    return atomic_load_explicit(&ring->dropped, memory_order_relaxed);
}

uint32_t rattle_edge_ring_overcapture(const rattle_edge_ring_t *ring)
{
    return atomic_load_explicit(&ring->overcapture, memory_order_relaxed);
}

/* n edges to the edge input e, or through the node (node != NULL: rattle_node_on_edges at t_us,
 * which also refreshes the speed input). */
static rattle_err_t edge_ring_push(rattle_edge_t *e, rattle_node_t *node, const uint32_t *buf,
                                   uint32_t n, uint32_t t_us)
{
    if (node != NULL) {
        return (n > 0u) ? rattle_node_on_edges(node, buf, n, t_us) : RATTLE_OK;
    }
    return rattle_edge_push(e, buf, n);
}

/* The drain of rattle_edge_ring_feed() and rattle_edge_ring_feed_node(). */
static rattle_err_t edge_ring_drain(rattle_edge_ring_t *ring, rattle_edge_t *e, rattle_node_t *node,
                                    uint32_t t_us, uint32_t max, uint32_t *fed)
{
    uint32_t buf[RATTLE_EDGE_FEED_BATCH];
    uint32_t n = 0u;
    uint32_t moved = 0u;
    rattle_err_t err = RATTLE_OK;
    uint32_t count;
    bool hole;
    while ((err == RATTLE_OK) && (moved < max) && rattle_edge_ring_pop(ring, &count, &hole)) {
        moved++;
        if (hole) {
            /* the edges before the hole first, then the hole, then this edge */
            err = edge_ring_push(e, node, buf, n, t_us);
            n = 0u;
            if (err == RATTLE_OK) {
                err = rattle_edge_lost(e);
            }
        }
        buf[n] = count;
        n++;
        if ((n == RATTLE_EDGE_FEED_BATCH) && (err == RATTLE_OK)) {
            err = edge_ring_push(e, node, buf, n, t_us);
            n = 0u;
        }
    }
    if ((n > 0u) && (err == RATTLE_OK)) {
        err = edge_ring_push(e, node, buf, n, t_us);
    }
    if (fed != NULL) {
        *fed = moved;
    }
    return err;
}

rattle_err_t rattle_edge_ring_feed(rattle_edge_ring_t *ring, rattle_edge_t *e, uint32_t max,
                                   uint32_t *fed)
{
    if ((ring == NULL) || (e == NULL)) {
        return RATTLE_ERR_NULL;
    }
    return edge_ring_drain(ring, e, NULL, 0u, max, fed);
}

rattle_err_t rattle_edge_ring_feed_node(rattle_edge_ring_t *ring, rattle_node_t *node,
                                        rattle_edge_t *e, uint32_t t_us, uint32_t max,
                                        uint32_t *fed)
{
    if ((ring == NULL) || (node == NULL) || (e == NULL)) {
        return RATTLE_ERR_NULL;
    }
    return edge_ring_drain(ring, e, node, t_us, max, fed);
}
