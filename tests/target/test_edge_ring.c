/* The capture ring on the target: order, capacity, drop counting and the hole mark on the next
 * edge, index wrap-around, a producer running in a real interrupt (PendSV, triggered from the
 * consumer loop) racing the consumer, and the feed into the edge input (batches, the bound per
 * pass, a hole turned into a LOST fault with no interval measured across it). */
#include <stdint.h>

#include "edge_hal.h"
#include "startup.h"
#include "target_test.h"

int main(void);

static rattle_edge_ring_t ring;
static rattle_edge_t edge;

static void test_fifo_order_capacity_hole(void)
{
    rattle_edge_ring_init(&ring);
    uint32_t c;
    bool hole;
    TT_CHECK(!rattle_edge_ring_pop(&ring, &c, &hole));
    for (uint32_t i = 0; i < RATTLE_EDGE_RING_SLOTS; i++) {
        TT_CHECK(rattle_edge_capture(&ring, 1000u * i));
    }
    TT_CHECK(!rattle_edge_capture(&ring, 7u)); /* full: lost and counted */
    TT_CHECK(!rattle_edge_capture(&ring, 8u));
    TT_EQ(rattle_edge_ring_dropped(&ring), 2);
    for (uint32_t i = 0; i < RATTLE_EDGE_RING_SLOTS; i++) {
        TT_CHECK(rattle_edge_ring_pop(&ring, &c, &hole));
        TT_EQ(c, 1000u * i);
        TT_CHECK(!hole);
    }
    TT_CHECK(rattle_edge_capture(&ring, 9u)); /* the first edge after the hole carries it */
    TT_CHECK(rattle_edge_capture(&ring, 10u));
    TT_CHECK(rattle_edge_ring_pop(&ring, &c, &hole));
    TT_EQ(c, 9u);
    TT_CHECK(hole);
    TT_CHECK(rattle_edge_ring_pop(&ring, &c, &hole));
    TT_EQ(c, 10u);
    TT_CHECK(!hole);
    TT_CHECK(!rattle_edge_ring_pop(&ring, &c, &hole));
    TT_EQ(rattle_edge_ring_dropped(&ring), 2);
    /* an edge the capture hardware lost (over-capture): counted apart, the next edge marked */
    rattle_edge_capture_lost(&ring);
    TT_CHECK(rattle_edge_capture(&ring, 11u));
    TT_CHECK(rattle_edge_ring_pop(&ring, &c, &hole));
    TT_EQ(c, 11u);
    TT_CHECK(hole);
    TT_EQ(rattle_edge_ring_overcapture(&ring), 1);
    TT_EQ(rattle_edge_ring_dropped(&ring), 2);
}

static void test_index_wraparound_and_saturation(void)
{
    rattle_edge_ring_init(&ring);
    atomic_store(&ring.head, UINT32_MAX - 3u);
    atomic_store(&ring.tail, UINT32_MAX - 3u);
    uint32_t c;
    bool hole;
    for (uint32_t i = 0; i < 3u * RATTLE_EDGE_RING_SLOTS; i++) {
        TT_CHECK(rattle_edge_capture(&ring, i));
        TT_CHECK(rattle_edge_ring_pop(&ring, &c, &hole));
        TT_EQ(c, i);
    }
    TT_EQ(rattle_edge_ring_dropped(&ring), 0);
    /* the drop counter saturates */
    atomic_store(&ring.dropped, UINT32_MAX);
    for (uint32_t i = 0; i < RATTLE_EDGE_RING_SLOTS; i++) {
        TT_CHECK(rattle_edge_capture(&ring, i));
    }
    TT_CHECK(!rattle_edge_capture(&ring, 0u));
    TT_EQ_U(rattle_edge_ring_dropped(&ring), UINT32_MAX);
    atomic_store(&ring.overcapture, UINT32_MAX);
    rattle_edge_capture_lost(&ring);
    TT_EQ_U(rattle_edge_ring_overcapture(&ring), UINT32_MAX);
}

/* --- producer in an interrupt: PendSV captures a burst of edges with consecutive counts ---- */
static volatile uint32_t isr_next;
static volatile uint32_t isr_burst;
static volatile uint32_t isr_refused;

void rattle_pendsv_handler(void)
{
    for (uint32_t i = 0; i < isr_burst; i++) {
        if (rattle_edge_capture(&ring, isr_next)) {
            isr_next = isr_next + 1u;
        } else {
            isr_refused = isr_refused + 1u;
        }
    }
}

static void test_isr_producer(void)
{
    rattle_edge_ring_init(&ring);
    isr_next = 0u;
    isr_burst = 7u;
    isr_refused = 0u;
    uint32_t expect = 0u, popped = 0u, order_errors = 0u, holes = 0u;
    uint32_t c;
    bool hole;
    for (uint32_t round = 0; round < 3000u; round++) {
        rattle_pendsv_trigger();
        for (uint32_t k = 0; k < 6u && rattle_edge_ring_pop(&ring, &c, &hole); k++) {
            order_errors += (c != expect) ? 1u : 0u;
            holes += hole ? 1u : 0u;
            expect = c + 1u;
            popped++;
        }
    }
    while (rattle_edge_ring_pop(&ring, &c, &hole)) {
        order_errors += (c != expect) ? 1u : 0u;
        holes += hole ? 1u : 0u;
        expect = c + 1u;
        popped++;
    }
    tt_note("edges through the ring from PendSV", popped);
    tt_note("captures refused while full", rattle_edge_ring_dropped(&ring));
    tt_note("edges marked as following a hole", holes);
    TT_EQ(order_errors, 0);
    TT_EQ(popped, isr_next);                             /* nothing lost that was accepted */
    TT_EQ(rattle_edge_ring_dropped(&ring), isr_refused); /* every refusal counted */
    TT_CHECK(rattle_edge_ring_dropped(&ring) > 0u);      /* the full path was exercised */
    TT_CHECK(holes > 0u);
    TT_CHECK(popped > 15000u);
}

/* --- the feed into the edge input ----------------------------------------------------------- */
static const rattle_edge_config_t cfg = {
    .clock_hz = 8000000u,
    .teeth = 60u,
    .gap = 0u,
    .cylinders = 6u,
    .strokes = 4u,
    .speed_min = 20 << 16,
    .speed_max = 400 << 16,
    .win_blocks = 2u,
    .settle_blocks = 3u,
    .learn_shift = 0u,
};
#define PITCH 10000u /* counts: 83.8 rad/s on 60 teeth at 8 MHz */

static void test_feed(void)
{
    rattle_edge_counters_t k;
    uint32_t fed = 99u;
    TT_EQ(rattle_edge_ring_feed(NULL, &edge, 1u, &fed), RATTLE_ERR_NULL);
    TT_EQ(rattle_edge_ring_feed(&ring, NULL, 1u, &fed), RATTLE_ERR_NULL);
    rattle_edge_ring_init(&ring);
    TT_EQ(rattle_edge_init(&edge, &cfg, NULL), RATTLE_OK);
    uint32_t t = 0xFFFF0000u; /* the timer wraps during the test */
    for (uint32_t i = 0; i < 40u; i++) {
        TT_CHECK(rattle_edge_capture(&ring, t));
        t += PITCH;
    }
    /* the bound: 20 now (one full batch and a partial one), the rest next pass */
    TT_EQ(rattle_edge_ring_feed(&ring, &edge, 20u, &fed), RATTLE_OK);
    TT_EQ(fed, 20);
    TT_EQ(rattle_edge_counters(&edge, &k), RATTLE_OK);
    TT_EQ(k.edges, 20);
    TT_EQ(rattle_edge_ring_feed(&ring, &edge, UINT32_MAX, NULL), RATTLE_OK);
    TT_EQ(rattle_edge_counters(&edge, &k), RATTLE_OK);
    TT_EQ(k.edges, 40);
    TT_EQ(k.lost, 0);
    /* overflow: fill the ring, lose 2 edges, then go on: the feed reports a LOST fault before
     * the edge after the hole, and that edge starts anew (the interval across the hole, 3
     * pitches, is never measured) */
    for (uint32_t i = 0; i < RATTLE_EDGE_RING_SLOTS; i++) {
        TT_CHECK(rattle_edge_capture(&ring, t));
        t += PITCH;
    }
    for (uint32_t i = 0; i < 2u; i++) {
        TT_CHECK(!rattle_edge_capture(&ring, t));
        t += PITCH;
    }
    TT_EQ(rattle_edge_ring_feed(&ring, &edge, UINT32_MAX, &fed), RATTLE_OK);
    TT_EQ(fed, RATTLE_EDGE_RING_SLOTS);
    for (uint32_t i = 0; i < 10u; i++) {
        TT_CHECK(rattle_edge_capture(&ring, t));
        t += PITCH;
    }
    TT_EQ(rattle_edge_ring_feed(&ring, &edge, UINT32_MAX, &fed), RATTLE_OK);
    TT_EQ(fed, 10);
    TT_EQ(rattle_edge_counters(&edge, &k), RATTLE_OK);
    TT_EQ(k.lost, 1);
    TT_EQ(k.last_fault, RATTLE_EDGE_FAULT_LOST);
    TT_EQ(k.edges, 40u + RATTLE_EDGE_RING_SLOTS + 10u);
    TT_EQ(k.resets, 1);
    rattle_est_out_t o;
    TT_EQ(rattle_edge_get(&edge, &o), RATTLE_ERR_NOT_READY);
    TT_EQ(o.state, RATTLE_EST_GAP);
    TT_EQ(rattle_edge_ring_dropped(&ring), 2);
    /* an edge input that is not initialised: its error comes back */
    static rattle_edge_t blank;
    TT_CHECK(rattle_edge_capture(&ring, t));
    TT_EQ(rattle_edge_ring_feed(&ring, &blank, UINT32_MAX, &fed), RATTLE_ERR_STATE);
    TT_EQ(fed, 1);
}

static const tt_case_t cases[] = {TT_CASE(test_fifo_order_capacity_hole),
                                  TT_CASE(test_index_wraparound_and_saturation),
                                  TT_CASE(test_isr_producer), TT_CASE(test_feed)};

int main(void)
{
    return tt_run("edge-ring", cases, sizeof cases / sizeof cases[0]);
}
