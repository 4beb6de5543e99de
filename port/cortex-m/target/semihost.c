/* Arm semihosting calls (BKPT 0xAB on M-profile). See semihost.h. */
#include "semihost.h"

#include <stddef.h>

enum {
    SYS_WRITE0 = 0x04,
    SYS_EXIT = 0x18,
    SYS_EXIT_EXTENDED = 0x20,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026
};

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void rattle_semihost_puts(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

void rattle_semihost_put_u64(uint64_t v)
{
    char buf[24];
    size_t i = sizeof buf - 1u;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (char)(v % 10u));
        v /= 10u;
    } while (v != 0u && i > 0u);
    rattle_semihost_puts(&buf[i]);
}

void rattle_semihost_put_i64(int64_t v)
{
    if (v < 0) {
        rattle_semihost_puts("-");
        /* two's complement magnitude, correct for INT64_MIN too */
        rattle_semihost_put_u64(0u - (uint64_t)v);
    } else {
        rattle_semihost_put_u64((uint64_t)v);
    }
}

void rattle_semihost_put_hex(uint64_t v, unsigned digits)
{
    static const char hex[] = "0123456789abcdef";
    char buf[19];
    size_t n = 0u;
    if (digits < 1u) {
        digits = 1u;
    }
    if (digits > 16u) {
        digits = 16u;
    }
    buf[n++] = '0';
    buf[n++] = 'x';
    for (unsigned d = digits; d > 0u; d--) {
        buf[n++] = hex[(v >> (4u * (d - 1u))) & 0xFu];
    }
    buf[n] = '\0';
    rattle_semihost_puts(buf);
}

_Noreturn void rattle_semihost_exit(uint32_t status)
{
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, status};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    /* A debugger without SYS_EXIT_EXTENDED: fall back to SYS_EXIT, whose 32-bit form carries
     * only the reason; any reason other than ApplicationExit is reported as a failure. */
    (void)semihost_call(
        SYS_EXIT,
        (const void *)(uintptr_t)(status == 0u ? ADP_STOPPED_APPLICATION_EXIT : 0x20023u));
    for (;;) {
    }
}
