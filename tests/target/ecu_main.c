/* The rattle ECU image for QEMU mps2-an386: the main loop of a CAN node, fed by the replay HAL.
 *
 *   for (;;) { hal.poll(); while (ring_pop) { rattle_node_run(t); rattle_node_on_frame(); }
 *              rattle_node_run(now); }
 *
 * Every status frame sent is compared with what the host build of the same application sent for
 * the same recording (replay_expected[], generated at build time), and printed in candump -L
 * format when RATTLE_ECU_PRINT is 1. Exit status 0 only if every frame matched and the counts
 * agree. On a real ECU, the HAL is the board's CAN driver and the loop never ends. */
#include <stdint.h>

#include "can_hal.h"
#include "ecu_app.h"
#include "replay_hal.h"
#include "replay_table.h"
#include "semihost.h"

#ifndef RATTLE_ECU_PRINT
#define RATTLE_ECU_PRINT 0
#endif

int main(void);

typedef struct check {
    uint32_t sent;       /* frames sent so far */
    uint32_t mismatches; /* frames that differ from the host build's */
} check_t;

static rattle_node_t ecu;
static rattle_can_ring_t ring;
static replay_hal_t replay;
static check_t check;

static void put_frame(uint32_t t_us, const rattle_can_frame_t *f)
{
    static const char hex[] = "0123456789ABCDEF";
    char buf[40];
    unsigned n = 0;
    buf[n++] = (char)hex[(f->id >> 8) & 0xFu];
    buf[n++] = (char)hex[(f->id >> 4) & 0xFu];
    buf[n++] = (char)hex[f->id & 0xFu];
    buf[n++] = '#';
    for (unsigned i = 0; i < f->len && i < 8u; i++) {
        buf[n++] = (char)hex[f->data[i] >> 4];
        buf[n++] = (char)hex[f->data[i] & 0xFu];
    }
    buf[n++] = '\n';
    buf[n] = '\0';
    rattle_semihost_puts("(");
    rattle_semihost_put_u64(t_us / 1000000u);
    rattle_semihost_puts(".");
    char us[7];
    uint32_t v = t_us % 1000000u;
    for (int i = 5; i >= 0; i--) {
        us[i] = (char)('0' + (char)(v % 10u));
        v /= 10u;
    }
    us[6] = '\0';
    rattle_semihost_puts(us);
    rattle_semihost_puts(") ecu ");
    rattle_semihost_puts(buf);
}

static rattle_err_t sink(void *ctx, uint32_t now_us, const rattle_can_frame_t *f)
{
    check_t *c = ctx;
    const uint32_t k = c->sent++;
    int same = k < replay_expected_count && f->id == replay_expected[k].id &&
               f->len == replay_expected[k].len;
    for (unsigned i = 0; same && i < f->len && i < 8u; i++) {
        same = f->data[i] == replay_expected[k].data[i];
    }
    if (!same) {
        if (c->mismatches++ < 5u) {
            rattle_semihost_puts("MISMATCH frame ");
            rattle_semihost_put_u64(k);
            rattle_semihost_puts(": target ");
            put_frame(now_us, f);
            if (k < replay_expected_count) {
                rattle_semihost_puts("                host ");
                put_frame(now_us, &replay_expected[k]);
            }
        }
    } else if (RATTLE_ECU_PRINT) {
        put_frame(now_us, f);
    }
    return RATTLE_OK;
}

static void line(const char *label, uint64_t v)
{
    rattle_semihost_puts(label);
    rattle_semihost_put_u64(v);
    rattle_semihost_puts("\n");
}

int main(void)
{
    rattle_can_hal_t hal;
    replay_hal_init(&replay, replay_input, replay_input_count, &ring, &hal);
    replay.sink = sink;
    replay.sink_ctx = &check;
    rattle_diag_t diag;
    /* the calibration is verified (magic, version, CRC, consistency) before anything runs */
    const rattle_err_t e = rattle_ecu_init(&ecu, &replay_calib, hal.send, hal.ctx, &diag);
    if (e != RATTLE_OK) {
        rattle_semihost_puts("calibration rejected: ");
        rattle_semihost_puts(rattle_err_str(e));
        rattle_semihost_puts(" field ");
        rattle_semihost_puts(rattle_field_str(diag.field));
        rattle_semihost_puts("\n");
        return 2;
    }
    rattle_semihost_puts("rattle ECU on mps2-an386, replaying ");
    rattle_semihost_puts(replay_name);
    rattle_semihost_puts("\n");

    /* the main loop; bounded here because the recording ends */
    for (uint32_t pass = 0; pass < 100000000u; pass++) {
        hal.poll(hal.ctx, hal.rx);
        rattle_can_rx_t rx;
        while (rattle_can_ring_pop(hal.rx, &rx)) {
            rattle_node_run(&ecu, rx.time_us); /* the tasks due before this frame */
            rattle_node_on_frame(&ecu, &rx.frame, rx.time_us);
        }
        if (replay_hal_done(&replay)) {
            break; /* the recording ends with its last frame, like the host replay */
        }
        rattle_node_run(&ecu, hal.now_us(hal.ctx));
    }

    line("frames of the input block: ", ecu.c.rx_frames);
    line("foreign frames ignored: ", ecu.c.rx_foreign);
    line("frames used: ", ecu.c.rx_used);
    line("rejected, length: ", ecu.c.rej_length);
    line("  unknown id: ", ecu.c.rej_unknown_id);
    line("  crc: ", ecu.c.rej_crc);
    line("  sequence: ", ecu.c.rej_sequence);
    line("  range: ", ecu.c.rej_range);
    line("lost frames: ", ecu.c.lost_frames);
    line("gap events: ", ecu.c.gaps);
    line("missing samples: ", ecu.c.missing_samples);
    line("stale events: ", ecu.c.stale_speed + ecu.c.stale_state);
    line("status task runs: ", ecu.c.status_runs);
    line("receive ring drops: ", rattle_can_ring_dropped(&ring));
    line("status frames sent by the target: ", check.sent);
    line("status frames sent by the host build: ", replay_expected_count);
    line("frames that differ: ", check.mismatches);
    const int ok = check.mismatches == 0u && check.sent == replay_expected_count &&
                   replay_expected_count > 0u && rattle_can_ring_dropped(&ring) == 0u;
    rattle_semihost_puts(ok ? "REPLAY PASS: every status frame equals the host build's\n"
                            : "REPLAY FAIL\n");
    return ok ? 0 : 1;
}
