/* Synthetic pinion speed (see bench_signal.h). */
#include "bench_signal.h"

void bench_signal_init(bench_signal_t *s)
{
    s->phase = 0u;
    s->dphi = 171798692u; /* 0.04 turn: 40 Hz excitation at 1 kHz */
    s->omega_m = 5490606; /* 83.78 rad/s */
    s->delta = 823788;    /* 12.57 rad/s */
}

rattle_q16_t bench_signal_next(bench_signal_t *s)
{
    rattle_q31_t c = 0;
    rattle_sincos_q31(s->phase, 0, &c);
    s->phase += s->dphi;
    return s->omega_m + (rattle_q16_t)(((int64_t)s->delta * c) >> 31);
}
