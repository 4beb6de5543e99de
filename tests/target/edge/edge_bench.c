/* Instruction-count benchmark of the edge input on the target (tools/insn_count.py counts the
 * windows between rattle_mark_start() and rattle_mark_stop() under QEMU): the recorded edge
 * stream of the replay test (edge_stream.h: a 60-2 wheel at 800 rpm, 16 MHz timer) played into
 * the edge input, per edge through rattle_edge_push() (a window per edge: the mean is the
 * per-edge cost, the worst call closes a block of two revolutions), the capture interrupt's
 * entry, the ring's feed, the idle check and the getter. Prints the state sizes. Never fails on a
 * figure; exits non-zero if a front-door call failed. */
#include <stddef.h>
#include <stdint.h>

#include "bench_mark.h"
#include "edge_hal.h"
#include "edge_stream.h"
#include "semihost.h"

int main(void);

static rattle_edge_t edge;
static rattle_edge_ring_t ring;
static uint32_t failed;

static void check(rattle_err_t e)
{
    failed += (e != RATTLE_OK) ? 1u : 0u;
}

/* Pass ranges (1 ms each) of the stream's clean stretches: learning (no firing, from the first
 * settled blocks to 2.6 s) and firing with valid outputs (3.6 .. 4.9 s, before the first event). */
enum {
    P_LEARN = 400,
    P_LEARN_END = 2600,
    P_FIRE = 3600,
    P_CAPTURE = 4300,
    P_FEED = 4600,
    P_IDLE = 4900,
    P_END = 4950
};

static void edge_direct(uint32_t count, int measure)
{
    if (measure) {
        rattle_mark_start();
    }
    const rattle_err_t e = rattle_edge_push(&edge, &count, 1u);
    if (measure) {
        rattle_mark_stop();
    }
    check(e);
}

static void edge_via_ring(uint32_t count, int measure)
{
    if (measure) {
        rattle_mark_start();
    }
    const bool ok = rattle_edge_capture(&ring, count);
    if (measure) {
        rattle_mark_stop();
    }
    failed += ok ? 0u : 1u;
}

static void pass_end(uint32_t pass, uint32_t now)
{
    if (pass >= P_CAPTURE) {
        const uint32_t queued = atomic_load(&ring.head) - atomic_load(&ring.tail);
        const int measure = pass >= P_FEED && pass < P_IDLE && queued == 1u;
        if (measure) {
            rattle_mark_start();
        }
        const rattle_err_t e = rattle_edge_ring_feed(&ring, &edge, UINT32_MAX, NULL);
        if (measure) {
            rattle_mark_stop();
        }
        check(e);
    }
    const int measure = pass >= P_IDLE;
    if (measure) {
        rattle_mark_start();
    }
    const rattle_err_t e = rattle_edge_idle(&edge, now);
    if (measure) {
        rattle_mark_stop();
    }
    check(e);
}

static void next_phase(uint32_t pass)
{
    if (pass == P_LEARN) {
        rattle_bench_phase(1, "rattle_edge_push, 1 edge, learning on");
    } else if (pass == P_LEARN_END) {
        rattle_mark_phase(); /* not measured: the firing ramps up */
    } else if (pass == P_FIRE) {
        rattle_bench_phase(3, "rattle_edge_push, 1 edge, firing, VALID");
    } else if (pass == P_CAPTURE) {
        rattle_bench_phase(4, "rattle_edge_capture (capture ISR entry)");
    } else if (pass == P_FEED) {
        rattle_bench_phase(5, "rattle_edge_ring_feed, 1 edge in the ring");
    } else if (pass == P_IDLE) {
        rattle_bench_phase(6, "rattle_edge_idle, 1 pass");
    }
}

int main(void)
{
    rattle_bench_figure("sizeof(rattle_edge_t)", sizeof(rattle_edge_t), "B");
    rattle_bench_figure("sizeof(rattle_edge_ring_t)", sizeof(rattle_edge_ring_t), "B");
    rattle_semihost_puts("phase 0 empty window\n");
    for (int i = 0; i < 8; i++) {
        rattle_mark_start();
        rattle_mark_stop();
    }
    rattle_diag_t diag;
    if (rattle_edge_init(&edge, &es_config, &diag) != RATTLE_OK) {
        rattle_semihost_puts("edge configuration rejected\n");
        return 1;
    }
    rattle_edge_ring_init(&ring);
    uint32_t pass = 0u;
    for (uint32_t i = 0u; i < es_record_count && pass < (uint32_t)P_END; i++) {
        const es_rec_t *r = &es_records[i];
        if (r->kind == (uint32_t)ES_EDGE) {
            const int in_learn = pass >= P_LEARN && pass < P_LEARN_END;
            const int in_fire = pass >= P_FIRE && pass < P_CAPTURE;
            if (pass >= P_CAPTURE) {
                edge_via_ring(r->v, pass < P_FEED);
            } else {
                edge_direct(r->v, in_learn || in_fire);
            }
        } else if (r->kind == (uint32_t)ES_LEARN) {
            check(rattle_edge_learn(&edge, (uint8_t)r->v));
        } else {
            pass_end(pass, r->v);
            pass++;
            next_phase(pass);
        }
    }
    rattle_bench_phase(7, "rattle_edge_get");
    rattle_est_out_t out;
    rattle_err_t got = RATTLE_OK;
    for (int i = 0; i < 10; i++) {
        rattle_mark_start();
        got = rattle_edge_get(&edge, &out);
        rattle_mark_stop();
    }
    rattle_mark_phase();
    rattle_bench_figure("edge input valid at the end of the bench", got == RATTLE_OK, "(1 = yes)");
    rattle_bench_figure("edge omega_m (Q15.16)", (uint64_t)(uint32_t)out.omega_m, "");
    rattle_bench_figure("edge delta_omega (Q15.16)", (uint64_t)(uint32_t)out.delta_omega, "");
    rattle_bench_figure("window outputs in the bench", out.counters.outputs, "");
    rattle_bench_figure("failed front-door calls", failed, "");
    return (failed == 0u && got == RATTLE_OK) ? 0 : 1;
}
