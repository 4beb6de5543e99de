/* Synthetic idle pinion speed for the on-target benchmarks and sizes: omega_m + delta_omega *
 * cos(phase), with the phase advancing by one excitation period every `period_samples`. */
#ifndef RATTLE_BENCH_SIGNAL_H
#define RATTLE_BENCH_SIGNAL_H

#include <stdint.h>

#include "rattle/advanced/fix.h"

typedef struct bench_signal {
    rattle_angle_t phase; /* excitation phase, full turn = 2^32 */
    uint32_t dphi;        /* phase step per sample */
    rattle_q16_t omega_m; /* rad/s Q15.16 */
    rattle_q16_t delta;   /* rad/s Q15.16 */
} bench_signal_t;

/* Table 1 idle: 83.78 rad/s mean, 12.57 rad/s amplitude, 40 Hz order at 1 kHz sampling. */
void bench_signal_init(bench_signal_t *s);

/* Next sample, rad/s Q15.16. */
rattle_q16_t bench_signal_next(bench_signal_t *s);

#endif /* RATTLE_BENCH_SIGNAL_H */
