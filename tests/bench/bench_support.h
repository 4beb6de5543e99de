/* Support for callgrind bench drivers (see RattleBench.cmake). */
#ifndef RATTLE_BENCH_SUPPORT_H
#define RATTLE_BENCH_SUPPORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Call once between the fixed-point phase and the reference phase of a driver run with a
 * BASELINE: callgrind dumps its counters when this function returns. Never inlined. */
void rattle_bench_phase_end(void);

/* Consume a result so the compiler cannot drop the measured call. */
void rattle_bench_sink_u64(uint64_t v);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_BENCH_SUPPORT_H */
