/* Lock-free SPSC receive ring (see can_hal.h). */
#include "can_hal.h"

void rattle_can_ring_init(rattle_can_ring_t *ring)
{
    atomic_store_explicit(&ring->head, 0u, memory_order_relaxed);
    atomic_store_explicit(&ring->tail, 0u, memory_order_relaxed);
    atomic_store_explicit(&ring->dropped, 0u, memory_order_relaxed);
}

bool rattle_can_ring_push(rattle_can_ring_t *ring, const rattle_can_rx_t *rx)
{
    const uint32_t head = atomic_load_explicit(&ring->head, memory_order_relaxed);
    /* acquire: the consumer has finished reading the slot it released */
    const uint32_t tail = atomic_load_explicit(&ring->tail, memory_order_acquire);
    if ((uint32_t)(head - tail) >= RATTLE_CAN_RING_SLOTS) {
        const uint32_t d = atomic_load_explicit(&ring->dropped, memory_order_relaxed);
        if (d != UINT32_MAX) {
            atomic_store_explicit(&ring->dropped, d + 1u, memory_order_relaxed);
        }
        return false;
    }
    ring->slot[head & (RATTLE_CAN_RING_SLOTS - 1u)] = *rx;
    /* release: the slot's contents are visible before the new head */
    atomic_store_explicit(&ring->head, head + 1u, memory_order_release);
    return true;
}

bool rattle_can_ring_pop(rattle_can_ring_t *ring, rattle_can_rx_t *rx)
{
    const uint32_t tail = atomic_load_explicit(&ring->tail, memory_order_relaxed);
    const uint32_t head = atomic_load_explicit(&ring->head, memory_order_acquire);
    if (head == tail) {
        return false;
    }
    *rx = ring->slot[tail & (RATTLE_CAN_RING_SLOTS - 1u)];
    atomic_store_explicit(&ring->tail, tail + 1u, memory_order_release);
    return true;
}

uint32_t rattle_can_ring_dropped(const rattle_can_ring_t *ring)
{
    return atomic_load_explicit(&ring->dropped, memory_order_relaxed);
}
