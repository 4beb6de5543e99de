/* Instruction-count benchmark image: each measured call sits between rattle_mark_start() and
 * rattle_mark_stop(); tools/insn_count.py counts the instructions under QEMU. Also prints the
 * state sizes of the library objects and the stack high-water mark of the measured calls
 * (stack painted before, scanned after). Never fails on a figure: it reports them. */
#include <stdint.h>

#include "bench_mark.h"
#include "bench_signal.h"
#include "rattle/estimator.h"
#include "semihost.h"

int main(void);

static void phase(unsigned n, const char *name)
{
    rattle_mark_phase();
    rattle_semihost_puts("phase ");
    rattle_semihost_put_u64(n);
    rattle_semihost_puts(" ");
    rattle_semihost_puts(name);
    rattle_semihost_puts("\n");
}

static void figure(const char *name, uint64_t v, const char *unit)
{
    rattle_semihost_puts(name);
    rattle_semihost_puts(" = ");
    rattle_semihost_put_u64(v);
    rattle_semihost_puts(" ");
    rattle_semihost_puts(unit);
    rattle_semihost_puts("\n");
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

int main(void)
{
    bench_signal_t sig;
    rattle_diag_t diag;
    figure("sizeof(rattle_est_t)", sizeof(rattle_est_t), "B");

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
    for (int i = 0; i < 400; i++) { /* settle to VALID first: not measured */
        const rattle_q16_t x = bench_signal_next(&sig);
        (void)rattle_est_push(&est, &x, 1u);
    }
    rattle_est_out_t out;
    figure("estimator valid after warm-up", rattle_est_get(&est, &out) == RATTLE_OK, "(1 = yes)");

    phase(1, "rattle_est_push, 1 sample per call");
    const uintptr_t sp0 = current_sp();
    const uintptr_t painted = stack_paint();
    for (int i = 0; i < 1000; i++) {
        const rattle_q16_t x = bench_signal_next(&sig);
        rattle_mark_start();
        (void)rattle_est_push(&est, &x, 1u);
        rattle_mark_stop();
    }
    figure("stack of rattle_est_push (measured, incl. call)", stack_used(painted, sp0), "B");

    phase(2, "rattle_est_push, 3 samples per call (1 frame)");
    for (int i = 0; i < 300; i++) {
        rattle_q16_t x[3];
        for (int k = 0; k < 3; k++) {
            x[k] = bench_signal_next(&sig);
        }
        rattle_mark_start();
        (void)rattle_est_push(&est, x, 3u);
        rattle_mark_stop();
    }

    phase(3, "rattle_est_get");
    for (int i = 0; i < 10; i++) {
        rattle_mark_start();
        (void)rattle_est_get(&est, &out);
        rattle_mark_stop();
    }
    figure("estimator omega_m (Q16.16)", (uint64_t)(uint32_t)out.omega_m, "");
    figure("estimator delta_omega (Q16.16)", (uint64_t)(uint32_t)out.delta_omega, "");
    rattle_mark_phase();
    return 0;
}
