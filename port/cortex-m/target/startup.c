/* Cortex-M4 startup for the rattle ECU image: vector table, reset handler (copy .data, zero .bss,
 * call main), and fault handlers that report over semihosting and exit non-zero, so a fault in an
 * on-target test fails ctest instead of hanging QEMU. */
#include <stdint.h>

#include "semihost.h"
#include "startup.h"

extern uint32_t __data_start__[];
extern uint32_t __data_end__[];
extern const uint32_t __data_load__[];
extern uint32_t __bss_start__[];
extern uint32_t __bss_end__[];
extern uint32_t __stack_top__[];

int main(void);

void rattle_reset_handler(void)
{
    const uint32_t *src = __data_load__;
    for (uint32_t *dst = __data_start__; dst < __data_end__; dst++) {
        *dst = *src++;
    }
    for (uint32_t *dst = __bss_start__; dst < __bss_end__; dst++) {
        *dst = 0u;
    }
    const int rc = main();
    rattle_semihost_exit((uint32_t)rc & 0xFFu);
}

static _Noreturn void fault(const char *what)
{
    volatile const uint32_t *const cfsr = (volatile const uint32_t *)0xE000ED28u;
    volatile const uint32_t *const hfsr = (volatile const uint32_t *)0xE000ED2Cu;
    rattle_semihost_puts("FATAL: ");
    rattle_semihost_puts(what);
    rattle_semihost_puts(" CFSR=");
    rattle_semihost_put_hex(*cfsr, 8u);
    rattle_semihost_puts(" HFSR=");
    rattle_semihost_put_hex(*hfsr, 8u);
    rattle_semihost_puts("\n");
    rattle_semihost_exit(RATTLE_EXIT_FAULT);
}

static void nmi_handler(void)
{
    fault("NMI");
}
static void hardfault_handler(void)
{
    fault("HardFault");
}
static void memmanage_handler(void)
{
    fault("MemManage");
}
static void busfault_handler(void)
{
    fault("BusFault");
}
static void usagefault_handler(void)
{
    fault("UsageFault");
}
static void unexpected_handler(void)
{
    fault("unexpected interrupt");
}

/* Weak hooks a board or test overrides (a real ECU adds its CAN RX interrupt handler to the
 * external-interrupt part of the table, see docs/porting.md). */
void rattle_pendsv_handler(void) __attribute__((weak, alias("unexpected_handler")));
void rattle_systick_handler(void) __attribute__((weak, alias("unexpected_handler")));

typedef void (*rattle_vector_t)(void);

/* Cortex-M4 core exceptions, then the first 32 external interrupts of the MPS2 AN386
 * (CAN-less board; a real ECU adds its CAN RX interrupt here, see docs/porting.md). */
__attribute__((section(".isr_vector"), used)) static const rattle_vector_t vectors[16 + 32] = {
    (rattle_vector_t)(uintptr_t)__stack_top__,
    rattle_reset_handler,
    nmi_handler,
    hardfault_handler,
    memmanage_handler,
    busfault_handler,
    usagefault_handler,
    unexpected_handler, /* 7..10 reserved */
    unexpected_handler,
    unexpected_handler,
    unexpected_handler,
    unexpected_handler, /* SVCall */
    unexpected_handler, /* DebugMonitor */
    unexpected_handler, /* reserved */
    rattle_pendsv_handler,
    rattle_systick_handler,
    [16 ... 47] = unexpected_handler,
};

void rattle_pendsv_trigger(void)
{
    volatile uint32_t *const icsr = (volatile uint32_t *)0xE000ED04u;
    *icsr = 1u << 28; /* ICSR.PENDSVSET: taken at once (interrupts are enabled) */
    __asm__ volatile("dsb\n isb" ::: "memory");
}
