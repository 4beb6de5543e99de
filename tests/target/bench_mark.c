/* Marker functions of bench_mark.h. The asm statement keeps each one a distinct, non-empty,
 * never-merged function (identical-code folding would otherwise give them one address). */
#include "bench_mark.h"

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
