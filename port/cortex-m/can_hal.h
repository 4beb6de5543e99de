/* CAN hardware abstraction of the rattle ECU port. A board's CAN driver (STM32 bxCAN/FDCAN,
 * S32K FlexCAN, TriCore MultiCAN, ...) implements this interface; lib is never touched.
 *
 * Receive: the driver's RX interrupt copies each accepted frame, with its timestamp, into a
 * rattle_can_ring_t with rattle_can_ring_push() (single producer). The application's main loop
 * drains it with rattle_can_ring_pop() (single consumer). Lock-free: the producer writes only
 * `head` (and `dropped`), the consumer only `tail`; each index is one aligned 32-bit word, read
 * and written with C11 acquire/release atomics, so no interrupt masking is needed on a single
 * core. A driver that polls instead of using an interrupt calls push from its poll function.
 *
 * Transmit: rattle_can_hal_t.send queues one frame without blocking.
 *
 * Everything here is free of target specifics, so the application loop built on it also
 * compiles for the host (the replay test compares the two builds). */
#ifndef RATTLE_PORT_CAN_HAL_H
#define RATTLE_PORT_CAN_HAL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>

#include "rattle/can.h"
#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Receive ring capacity, frames; a power of two. 32 frames = 96 ms of PinionSpeed frames at the
 * nominal 3 ms cycle, far more than one 10 ms main-loop period. RAM: 32 * 20 B (rattle_can_rx_t)
 * + 12 B = 652 B. */
#ifndef RATTLE_CAN_RING_SLOTS
#define RATTLE_CAN_RING_SLOTS 32u
#endif
#if (RATTLE_CAN_RING_SLOTS & (RATTLE_CAN_RING_SLOTS - 1u)) != 0u || RATTLE_CAN_RING_SLOTS < 2u
#error "RATTLE_CAN_RING_SLOTS must be a power of two >= 2"
#endif

/* One received frame with its receive time. */
typedef struct rattle_can_rx {
    rattle_can_frame_t frame; /* id, len, data as on the bus */
    uint32_t time_us;         /* receive timestamp, microseconds, free-running (wraps at 2^32) */
} rattle_can_rx_t;

/* Single-producer / single-consumer receive ring; caller-allocated, init with
 * rattle_can_ring_init(). head and tail count frames since init (free-running, wrap at 2^32). */
typedef struct rattle_can_ring {
    _Atomic uint32_t head;    /* frames pushed; written by the producer (ISR) only */
    _Atomic uint32_t tail;    /* frames popped; written by the consumer (main loop) only */
    _Atomic uint32_t dropped; /* frames lost because the ring was full; producer only */
    rattle_can_rx_t slot[RATTLE_CAN_RING_SLOTS];
} rattle_can_ring_t;

/* Empty the ring and zero its drop counter. Call before the RX interrupt is enabled. */
void rattle_can_ring_init(rattle_can_ring_t *ring);

/* Producer side (RX interrupt): copy one frame in. Returns false, and counts it in `dropped`,
 * if the ring is full (the frame is lost; the E2E counter of the next frame shows the loss). */
bool rattle_can_ring_push(rattle_can_ring_t *ring, const rattle_can_rx_t *rx);

/* Consumer side (main loop): copy the oldest frame out. Returns false if the ring is empty. */
bool rattle_can_ring_pop(rattle_can_ring_t *ring, rattle_can_rx_t *rx);

/* Frames lost to a full ring since init (saturates at UINT32_MAX). */
uint32_t rattle_can_ring_dropped(const rattle_can_ring_t *ring);

/* What a board provides to the application loop. */
typedef struct rattle_can_hal {
    void *ctx; /* the driver's own state, passed back to every callback */
    /* Queue one frame for transmission without blocking. Returns RATTLE_OK, or
     * RATTLE_ERR_CAPACITY when no transmit mailbox is free (the application counts the frame
     * as not sent and goes on), or RATTLE_ERR_IO on a controller error (e.g. bus-off). */
    rattle_err_t (*send)(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us);
    /* (t_us: the sending task's time; the node's rattle_node_send_fn, so the node sends
     * through the HAL directly) */
    /* Optional (may be NULL): called once per main-loop pass before the ring is drained. A
     * polled driver, or the replay HAL, pushes received frames into `rx` here; an
     * interrupt-driven driver leaves it NULL. */
    void (*poll)(void *ctx, rattle_can_ring_t *rx);
    /* Current time, microseconds, same clock as rattle_can_rx_t.time_us. */
    uint32_t (*now_us)(void *ctx);
    rattle_can_ring_t *rx; /* the receive ring the driver fills */
} rattle_can_hal_t;

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_PORT_CAN_HAL_H */
