/* The edge-fed ECU image for QEMU mps2-an386 (target.edge.node): the ECU application of
 * port/cortex-m/app/ecu_edges.h started from the Table 1 calibration in flash, its speed from
 * the recorded edge stream through the input-capture HAL (the capture interrupt, here PendSV: QEMU
 * models no timer-capture channel, calls rattle_edge_capture()) -> the SPSC ring ->
 * rattle_node_on_edges(), GearboxState frames every 100 ms (edge_node_play.c, the same code as
 * the host's edge_node_gen). Prints every frame the node sends; ctest compares the lines with the
 * host build's. Exits non-zero if a call failed or an edge went missing between the interrupt and
 * the ring. */
#include <stdint.h>

#include "edge_node_play.h"
#include "replay_table.h"
#include "semihost.h"
#include "startup.h"

int main(void);

static enp_t play;
static volatile uint32_t isr_count; /* the "capture register" the interrupt reads */
static volatile uint32_t isr_edges; /* edges the interrupt handled */
static uint32_t edges_in;

/* overrides the weak PendSV vector of startup.c: the capture interrupt */
void rattle_pendsv_handler(void)
{
    (void)rattle_edge_capture(&play.ring, isr_count); /* a full ring counts it in dropped */
    isr_edges = isr_edges + 1u;
}

static void capture(void *ctx, uint32_t count)
{
    (void)ctx;
    isr_count = count;
    edges_in++;
    rattle_pendsv_trigger();
}

static void put(void *ctx, const char *line)
{
    (void)ctx;
    rattle_semihost_puts(line);
}

int main(void)
{
    play.capture = capture;
    play.put = put;
    rattle_diag_t diag;
    const rattle_err_t e = enp_init(&play, &replay_calib, &diag);
    if (e != RATTLE_OK) {
        rattle_semihost_puts("ECU init rejected: ");
        rattle_semihost_puts(rattle_err_str(e));
        rattle_semihost_puts(" field ");
        rattle_semihost_puts(rattle_field_str(diag.field));
        rattle_semihost_puts("\n");
        return 2;
    }
    const uint32_t errors = enp_play(&play, es_records, es_record_count);
    rattle_semihost_puts("target: edges captured ");
    rattle_semihost_put_u64(isr_edges);
    rattle_semihost_puts(" of ");
    rattle_semihost_put_u64(edges_in);
    rattle_semihost_puts(", failed calls ");
    rattle_semihost_put_u64(errors);
    rattle_semihost_puts("\n");
    return (errors == 0u && isr_edges == edges_in) ? 0 : 1;
}
