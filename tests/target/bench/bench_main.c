/* Instruction-count benchmark image: each measured call sits between rattle_mark_start() and
 * rattle_mark_stop(); tools/insn_count.py counts the instructions under QEMU. Also prints the
 * state sizes of the library objects and the stack high-water mark of the measured calls
 * (stack painted before, scanned after). Never fails on a figure: it reports them. */
#include <stdint.h>

#include "../../drag/drag_table1.h"
#include "bench_mark.h"
#include "bench_signal.h"
#include "rattle/codec.h"
#include "rattle/advanced/estimator.h"
#include "semihost.h"

#include "ecu_app.h"
#include "rattle/monitor.h"

int main(void);

/* Front-door calls whose result the bench does not branch on: a failure is counted and printed
 * (the figures of a run with failed calls are not to be trusted). */
static uint32_t bench_call_errors;
static void check(rattle_err_t e)
{
    if (e != RATTLE_OK) {
        bench_call_errors++;
    }
}

/* --- stack high-water mark: paint below the current SP, run, find the lowest touched word --- */
enum { PAINT_WORDS = 1024 }; /* 4 KiB below the caller's frame */
static const uint32_t paint = 0xC0FFEE11u;

static __attribute__((noinline)) uintptr_t stack_paint(void)
{
    volatile uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    volatile uint32_t *p = sp - 64; /* leave this function's own frame alone */
    for (uint32_t i = 0; i < PAINT_WORDS; i++) {
        p[-(int32_t)i] = paint;
    }
    return (uintptr_t)sp;
}

static __attribute__((noinline)) uint32_t stack_used(uintptr_t sp_at_paint, uintptr_t sp_caller)
{
    volatile const uint32_t *p = (volatile const uint32_t *)sp_at_paint - 64 - (PAINT_WORDS - 1);
    uint32_t i = 0;
    while (i < PAINT_WORDS && p[i] == paint) {
        i++;
    }
    const uintptr_t lowest = (uintptr_t)(p + i);
    return (uint32_t)(sp_caller - lowest);
}

static uintptr_t current_sp(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

static rattle_est_t est;

/* Samples of one harmonics interval of the bench signal (RATTLE_EST_HARM_PERIODS excitation
 * periods of 25 samples: 40 Hz at 1 kHz): phases 1 and 2 each span one, so that their means hold
 * the one engine cycle in it that the estimator's slower harmonics loop measures
 * (docs/estimator.md, harmonics) beside the hot path's periods. */
#define EST_INTERVAL_SAMPLES (RATTLE_EST_HARM_PERIODS * 25u)

static const rattle_est_config_t est_cfg = {
    .sample_rate_hz = 1000u,
    .cylinders = 6u,
    .strokes = 4u,
    .speed_min = 10 * 65536,
    .speed_max = 300 * 65536,
    .step_max = 50 * 65536,
    .avg_periods = 4u,
    .settle_periods = 2u,
};

/* The paper's Table 1 pair with the drag of examples/table1.ini (units of params.h). */
static const rattle_gear_params_t table1 = {
    .inertia_w = 1160000u,
    .stiffness = 240000000u,
    .zeta = 60000u,
    .half_backlash = 50000u,
    .rb_pinion = 46985u,
    .rb_wheel = 46985u,
    .pinion_ratio = 65536u,
    .rms_ref = 1000000u,
    .impact_model = RATTLE_IMPACT_REBOUND,
    .rms_model = RATTLE_RMS_APPROX,
    .drag = RATTLE_TEST_TABLE1_DRAG,
};
static rattle_gear_params_t params8[RATTLE_CALIB_MAX_PAIRS];
static rattle_calib_t bench_calib; /* built on the target: rattle_calib_build */
static rattle_monitor_t mon;
static rattle_pair_t pairs[RATTLE_CALIB_MAX_PAIRS];
static rattle_report_t reports[RATTLE_CALIB_MAX_PAIRS];

static rattle_calib_t calib;
static rattle_node_t ecu;

static rattle_err_t drop_frame(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    (void)ctx;
    (void)t_us;
    (void)frame;
    return RATTLE_OK;
}

/* The whole application per received frame: decode + E2E + 3 samples into the estimator, and,
 * on every 33rd or 34th frame, the 10 Hz status task (1 pair) run before it. */
static int bench_ecu(bench_signal_t *sig)
{
    rattle_diag_t diag;
    calib.n_pairs = 1u;
    calib.est = est_cfg;
    calib.oil.nu40 = 100000u;
    calib.oil.nu100 = 15000u;
    if (rattle_gear_coef_init(&table1, &calib.pair[0], &diag) != RATTLE_OK ||
        rattle_calib_seal(&calib) != RATTLE_OK ||
        rattle_ecu_init(&ecu, &calib, drop_frame, NULL, &diag) != RATTLE_OK) {
        rattle_semihost_puts("ECU calibration rejected\n");
        return 1;
    }
    uint32_t t_us = 0u;
    uint8_t seq = 0u;
    const rattle_msg_gearbox_state_t gs = {.oil_temp = 70 << 16,
                                           .oil_temp_valid = true,
                                           .trans_state = RATTLE_CODEC_TRANS_NEUTRAL,
                                           .clutch_engaged = true,
                                           .idle = true};
    uint8_t gs_counter = 0u;
    for (int i = 0; i < 600; i++) {
        rattle_can_frame_t f;
        if (i % 33 == 0) {
            check(rattle_codec_encode_gearbox_state(&gs, gs_counter, &f, NULL));
            gs_counter = (uint8_t)((gs_counter + 1u) & 15u);
            rattle_node_run(&ecu, t_us);
            rattle_node_on_frame(&ecu, &f, t_us);
        }
        rattle_msg_pinion_speed_t m = {.seq = seq++};
        for (int k = 0; k < 3; k++) {
            m.speed[k] = bench_signal_next(sig);
        }
        check(rattle_codec_encode_pinion_speed(&m, &f, NULL));
        t_us += 3000u;
        if (i == 300) {
            rattle_bench_phase(
                8, "rattle_node_run + _on_frame, 1 PinionSpeed frame (+ 10 Hz task when due)");
        }
        if (i >= 300) {
            rattle_mark_start();
        }
        rattle_node_run(&ecu, t_us); /* the 10 Hz task when due, then the frame */
        rattle_node_on_frame(&ecu, &f, t_us);
        if (i >= 300) {
            rattle_mark_stop();
        }
    }
    rattle_bench_figure("ECU status frames sent in the bench", ecu.c.tx_frames, "");
    return 0;
}

static int bench_monitor(bench_signal_t *sig)
{
    rattle_diag_t diag;
    for (unsigned p = 0; p < RATTLE_CALIB_MAX_PAIRS; p++) {
        params8[p] = table1;
    }
    const rattle_oil_params_t oil = RATTLE_TEST_TABLE1_OIL;
    if (rattle_calib_build(&est_cfg, &oil, params8, RATTLE_CALIB_MAX_PAIRS, &bench_calib, &diag) !=
        RATTLE_OK) {
        rattle_semihost_puts("calibration rejected\n");
        return 1;
    }
    const rattle_monitor_config_t cfg = {.calib = &bench_calib};
    if (rattle_monitor_init(&mon, &cfg, pairs, RATTLE_CALIB_MAX_PAIRS, &diag) != RATTLE_OK) {
        rattle_semihost_puts("monitor config rejected\n");
        return 1;
    }
    check(rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL));
    check(rattle_monitor_set_oil(&mon, 70 << 16, 1u));
    for (int i = 0; i < 600; i++) {
        const rattle_q16_t x = bench_signal_next(sig);
        check(rattle_monitor_push(&mon, &x, 1u));
    }
    rattle_bench_phase(5, "rattle_monitor_push, 1 sample per call");
    for (int i = 0; i < 1000; i++) {
        const rattle_q16_t x = bench_signal_next(sig);
        rattle_mark_start();
        check(rattle_monitor_push(&mon, &x, 1u));
        rattle_mark_stop();
    }
    rattle_bench_phase(6, "rattle_monitor_update, 1 pair (full update)");
    const uintptr_t sp0 = current_sp();
    const uintptr_t painted = stack_paint();
    rattle_err_t e = RATTLE_OK;
    for (int i = 0; i < 20; i++) {
        for (int k = 0; k < 100; k++) { /* 100 ms of samples between updates */
            const rattle_q16_t x = bench_signal_next(sig);
            check(rattle_monitor_push(&mon, &x, 1u));
        }
        rattle_mark_start();
        e = rattle_monitor_update(&mon, reports, 1u);
        rattle_mark_stop();
    }
    rattle_bench_figure("stack of rattle_monitor_update (measured, incl. call)",
                        stack_used(painted, sp0), "B");
    rattle_bench_figure("rattle_monitor_update result (0 = RATTLE_OK)", (uint64_t)(uint32_t)-e, "");
    rattle_bench_figure("report valid bits of pair 0", reports[0].valid, "");
    rattle_bench_phase(7, "rattle_monitor_update, 8 pairs");
    for (int i = 0; i < 10; i++) {
        for (int k = 0; k < 100; k++) { /* samples between updates: else the update is stale */
            const rattle_q16_t x = bench_signal_next(sig);
            check(rattle_monitor_push(&mon, &x, 1u));
        }
        rattle_mark_start();
        check(rattle_monitor_update(&mon, reports, RATTLE_CALIB_MAX_PAIRS));
        rattle_mark_stop();
    }
    return bench_ecu(sig);
}

static void bench_codec(void)
{
    rattle_codec_rx_t rx;
    check(rattle_codec_rx_init(&rx));
    rattle_bench_phase(4, "rattle_codec_decode, 1 PinionSpeed frame (E2E check + 3 samples)");
    for (unsigned i = 0; i < 50u; i++) {
        const rattle_msg_pinion_speed_t m = {.seq = (uint8_t)i,
                                             .speed = {80 << 16, 81 << 16, 82 << 16}};
        rattle_can_frame_t f;
        check(rattle_codec_encode_pinion_speed(&m, &f, NULL));
        rattle_codec_msg_t msg;
        rattle_mark_start();
        check(rattle_codec_decode(&rx, &f, &msg));
        rattle_mark_stop();
    }
}

int main(void)
{
    bench_signal_t sig;
    rattle_diag_t diag;
    rattle_bench_figure("sizeof(rattle_est_t)", sizeof(rattle_est_t), "B");
    rattle_bench_figure("sizeof(rattle_pair_t)", sizeof(rattle_pair_t), "B");
    rattle_bench_figure("sizeof(rattle_monitor_t)", sizeof(rattle_monitor_t), "B");
    rattle_bench_figure("sizeof(rattle_report_t)", sizeof(rattle_report_t), "B");
    rattle_bench_figure("sizeof(rattle_node_t) (whole application, 8 pairs)", sizeof(rattle_node_t),
                        "B");
    rattle_bench_figure("sizeof(rattle_codec_rx_t)", sizeof(rattle_codec_rx_t), "B");

    /* phase 0: empty windows (the fixed cost of the markers, subtracted by insn_count.py) */
    rattle_semihost_puts("phase 0 empty window\n");
    for (int i = 0; i < 8; i++) {
        rattle_mark_start();
        rattle_mark_stop();
    }

    if (rattle_est_init(&est, &est_cfg, &diag) != RATTLE_OK) {
        rattle_semihost_puts("estimator config rejected\n");
        return 1;
    }
    bench_signal_init(&sig);
    for (int i = 0; i < 1200; i++) { /* settle to VALID first (5.2 cycles): not measured */
        const rattle_q16_t x = bench_signal_next(&sig);
        (void)rattle_est_push(&est, &x, 1u);
    }
    rattle_est_out_t out;
    rattle_bench_figure("estimator valid after warm-up", rattle_est_get(&est, &out) == RATTLE_OK,
                        "(1 = yes)");

    rattle_bench_phase(1, "rattle_est_push, 1 sample per call");
    const uintptr_t sp0 = current_sp();
    const uintptr_t painted = stack_paint();
    for (unsigned i = 0u; i < EST_INTERVAL_SAMPLES; i++) {
        const rattle_q16_t x = bench_signal_next(&sig);
        rattle_mark_start();
        (void)rattle_est_push(&est, &x, 1u);
        rattle_mark_stop();
    }
    rattle_bench_figure("stack of rattle_est_push (measured, incl. call)", stack_used(painted, sp0),
                        "B");

    rattle_bench_phase(2, "rattle_est_push, 3 samples per call (1 frame)");
    for (unsigned i = 0u; i < ((EST_INTERVAL_SAMPLES + 2u) / 3u); i++) {
        rattle_q16_t x[3];
        for (int k = 0; k < 3; k++) {
            x[k] = bench_signal_next(&sig);
        }
        rattle_mark_start();
        (void)rattle_est_push(&est, x, 3u);
        rattle_mark_stop();
    }

    rattle_bench_phase(3, "rattle_est_get");
    for (int i = 0; i < 10; i++) {
        rattle_mark_start();
        (void)rattle_est_get(&est, &out);
        rattle_mark_stop();
    }
    rattle_bench_figure("estimator omega_m (Q15.16)", (uint64_t)(uint32_t)out.omega_m, "");
    rattle_bench_figure("estimator delta_omega (Q15.16)", (uint64_t)(uint32_t)out.delta_omega, "");
    bench_codec();
    if (bench_monitor(&sig) != 0) {
        return 1;
    }
    rattle_mark_phase();
    rattle_bench_figure("failed front-door calls", bench_call_errors, "");
    return (bench_call_errors == 0u) ? 0 : 1;
}
