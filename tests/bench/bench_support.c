/* Support for callgrind bench drivers: the phase marker and a result sink. */
#include "bench_support.h"

static volatile uint64_t bench_sink;

__attribute__((noinline)) void rattle_bench_phase_end(void)
{
    __asm__ volatile("" ::: "memory");
}

__attribute__((noinline)) void rattle_bench_sink_u64(uint64_t v)
{
    bench_sink ^= v;
}
