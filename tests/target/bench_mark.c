/* Marker functions of bench_mark.h. The asm statement keeps each one a distinct, non-empty,
 * never-merged function (identical-code folding would otherwise give them one address). */
#include "bench_mark.h"

#include "semihost.h"

__attribute__((noinline)) void rattle_mark_start(void)
{
    __asm__ volatile("nop" ::: "memory");
}

__attribute__((noinline)) void rattle_mark_stop(void)
{
    __asm__ volatile("nop\n nop" ::: "memory");
}

__attribute__((noinline)) void rattle_mark_phase(void)
{
    __asm__ volatile("nop\n nop\n nop" ::: "memory");
}

void rattle_bench_phase(unsigned n, const char *name)
{
    rattle_mark_phase();
    rattle_semihost_puts("phase ");
    rattle_semihost_put_u64(n);
    rattle_semihost_puts(" ");
    rattle_semihost_puts(name);
    rattle_semihost_puts("\n");
}

void rattle_bench_figure(const char *name, uint64_t v, const char *unit)
{
    rattle_semihost_puts(name);
    rattle_semihost_puts(" = ");
    rattle_semihost_put_u64(v);
    rattle_semihost_puts(" ");
    rattle_semihost_puts(unit);
    rattle_semihost_puts("\n");
}
