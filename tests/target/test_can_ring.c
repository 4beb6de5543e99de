/* The CAN receive ring on the target: order, capacity, drop counting, index wrap-around, and a
 * producer running in a real interrupt (PendSV, triggered from the consumer loop) racing the
 * consumer. */
#include <stdint.h>

#include "can_hal.h"
#include "startup.h"
#include "target_test.h"

int main(void);

static rattle_can_ring_t ring;

static rattle_can_rx_t make(uint32_t n)
{
    rattle_can_rx_t rx = {{0}, 0u};
    rx.frame.id = 0x0C0u;
    rx.frame.len = 8u;
    for (uint32_t i = 0; i < 8u; i++) {
        rx.frame.data[i] = (uint8_t)(n >> (8u * (i & 3u)));
    }
    rx.time_us = n;
    return rx;
}

static void test_fifo_order_and_capacity(void)
{
    rattle_can_ring_init(&ring);
    rattle_can_rx_t out;
    TT_CHECK(!rattle_can_ring_pop(&ring, &out));
    for (uint32_t i = 0; i < RATTLE_CAN_RING_SLOTS; i++) {
        const rattle_can_rx_t in = make(i);
        TT_CHECK(rattle_can_ring_push(&ring, &in));
    }
    const rattle_can_rx_t extra = make(999u);
    TT_CHECK(!rattle_can_ring_push(&ring, &extra)); /* full: lost and counted */
    TT_EQ(rattle_can_ring_dropped(&ring), 1);
    for (uint32_t i = 0; i < RATTLE_CAN_RING_SLOTS; i++) {
        TT_CHECK(rattle_can_ring_pop(&ring, &out));
        TT_EQ(out.time_us, i);
        TT_EQ(out.frame.data[0], (uint8_t)i);
    }
    TT_CHECK(!rattle_can_ring_pop(&ring, &out));
}

static void test_index_wraparound(void)
{
    rattle_can_ring_init(&ring);
    /* start just below the 32-bit wrap of the free-running indices */
    atomic_store(&ring.head, UINT32_MAX - 3u);
    atomic_store(&ring.tail, UINT32_MAX - 3u);
    rattle_can_rx_t out;
    for (uint32_t i = 0; i < 3u * RATTLE_CAN_RING_SLOTS; i++) {
        const rattle_can_rx_t in = make(i);
        TT_CHECK(rattle_can_ring_push(&ring, &in));
        TT_CHECK(rattle_can_ring_pop(&ring, &out));
        TT_EQ(out.time_us, i);
    }
    TT_EQ(rattle_can_ring_dropped(&ring), 0);
}

/* --- producer in an interrupt: PendSV pushes a burst of frames with consecutive numbers ---- */
static volatile uint32_t isr_next;  /* next number the ISR pushes */
static volatile uint32_t isr_burst; /* frames per interrupt */

/* overrides the weak PendSV vector of startup.c */
void rattle_pendsv_handler(void)
{
    for (uint32_t i = 0; i < isr_burst; i++) {
        const rattle_can_rx_t in = make(isr_next);
        if (rattle_can_ring_push(&ring, &in)) {
            isr_next = isr_next + 1u;
        }
    }
}

static void test_isr_producer(void)
{
    rattle_can_ring_init(&ring);
    isr_next = 0u;
    isr_burst = 5u;
    uint32_t expect = 0u;
    uint32_t popped = 0u;
    uint32_t order_errors = 0u;
    rattle_can_rx_t out;
    for (uint32_t round = 0; round < 2000u; round++) {
        rattle_pendsv_trigger();
        /* drain only part of the ring so that it fills up and the ISR sees it full too */
        for (uint32_t k = 0; k < 4u && rattle_can_ring_pop(&ring, &out); k++) {
            order_errors += (out.time_us != expect) ? 1u : 0u;
            expect = out.time_us + 1u;
            popped++;
        }
    }
    while (rattle_can_ring_pop(&ring, &out)) {
        order_errors += (out.time_us != expect) ? 1u : 0u;
        expect = out.time_us + 1u;
        popped++;
    }
    tt_note("frames through the ring from PendSV", popped);
    tt_note("pushes refused while full", rattle_can_ring_dropped(&ring));
    TT_EQ(order_errors, 0);
    TT_EQ(popped, isr_next);                       /* nothing lost that was accepted */
    TT_CHECK(rattle_can_ring_dropped(&ring) > 0u); /* the full path was exercised */
    TT_CHECK(popped > 7000u);
}

static const tt_case_t cases[] = {TT_CASE(test_fifo_order_and_capacity),
                                  TT_CASE(test_index_wraparound), TT_CASE(test_isr_producer)};

int main(void)
{
    return tt_run("can-ring", cases, sizeof cases / sizeof cases[0]);
}
