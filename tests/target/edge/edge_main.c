/* The edge replay image for QEMU mps2-an386: the recorded edge stream (edge_stream.h) played
 * through the input-capture HAL as on an ECU. For each recorded edge the capture interrupt
 * (here PendSV, a real exception: QEMU models no timer-capture channel) calls
 * rattle_edge_capture() with the captured count; at each recorded main-loop pass the loop drains
 * the ring into the edge input (rattle_edge_ring_feed()), calls rattle_edge_idle() with the
 * timer's count now, and prints a line whenever the output, the resets or the faults changed
 * (edge_report.c, the format of the host generator's edge_expected.txt, which ctest compares
 * with this output line for line). Exits non-zero if a call failed, the ring dropped an edge or
 * an edge went missing between the interrupt and the edge input. */
#include <stdint.h>

#include "edge_hal.h"
#include "edge_report.h"
#include "edge_stream.h"
#include "semihost.h"
#include "startup.h"

int main(void);

static rattle_edge_t edge;
static rattle_edge_ring_t ring;
static volatile uint32_t isr_count; /* the "capture register" the interrupt reads */
static volatile uint32_t isr_edges; /* edges the interrupt handled */

/* overrides the weak PendSV vector of startup.c: the capture interrupt */
void rattle_pendsv_handler(void)
{
    (void)rattle_edge_capture(&ring, isr_count); /* a full ring counts the edge in dropped */
    isr_edges = isr_edges + 1u;
}

static void capture_irq(uint32_t count)
{
    isr_count = count;
    rattle_pendsv_trigger();
}

int main(void)
{
    rattle_diag_t diag;
    if (rattle_edge_init(&edge, &es_config, &diag) != RATTLE_OK) {
        rattle_semihost_puts("edge configuration rejected\n");
        return 1;
    }
    rattle_edge_ring_init(&ring);
    edge_report_t rep;
    edge_report_init(&rep);
    static char line[EDGE_REPORT_LINE];
    uint32_t pass = 0u;
    uint32_t edges_in = 0u;
    uint32_t fed_total = 0u;
    uint32_t errors = 0u;
    for (uint32_t i = 0u; i < es_record_count; i++) {
        const es_rec_t *r = &es_records[i];
        if (r->kind == (uint32_t)ES_EDGE) {
            capture_irq(r->v);
            edges_in++;
        } else if (r->kind == (uint32_t)ES_LEARN) {
            errors += (rattle_edge_learn(&edge, (uint8_t)r->v) != RATTLE_OK) ? 1u : 0u;
        } else {
            uint32_t fed = 0u;
            errors +=
                (rattle_edge_ring_feed(&ring, &edge, UINT32_MAX, &fed) != RATTLE_OK) ? 1u : 0u;
            fed_total += fed;
            errors += (rattle_edge_idle(&edge, r->v) != RATTLE_OK) ? 1u : 0u;
            if (edge_report_pass(&rep, &edge, pass, line) > 0u) {
                rattle_semihost_puts(line);
            }
            pass++;
        }
    }
    (void)edge_report_end(&edge, line);
    rattle_semihost_puts(line);
    rattle_semihost_puts("target: edges captured ");
    rattle_semihost_put_u64(isr_edges);
    rattle_semihost_puts(", fed ");
    rattle_semihost_put_u64(fed_total);
    rattle_semihost_puts(", dropped ");
    rattle_semihost_put_u64(rattle_edge_ring_dropped(&ring));
    rattle_semihost_puts(", failed calls ");
    rattle_semihost_put_u64(errors);
    rattle_semihost_puts("\n");
    const int ok = errors == 0u && isr_edges == edges_in && fed_total == edges_in &&
                   rattle_edge_ring_dropped(&ring) == 0u;
    return ok ? 0 : 1;
}
