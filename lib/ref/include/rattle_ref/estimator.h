/* Double-precision twin of the fixed-point estimator (rattle/estimator.h): the same algorithm
 * (same uint32 phase accumulator, tracker, least-squares fit per period, averaging, faults) with
 * double arithmetic and direct sums instead of closed forms. Demodulation uses the same 12-bit
 * phase bins as the fixed-point table by default (exact trigonometry on request).
 * Host only; used as the reference in tests/estimator and the baseline in tests/bench-estimator. */
#ifndef RATTLE_REF_ESTIMATOR_H
#define RATTLE_REF_ESTIMATOR_H

#include <stdint.h>

#include "rattle/estimator.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reference estimator state (caller-allocated). Units: rad/s, angles as in rattle_est_t. */
typedef struct rattle_ref_est {
    double k_phase;   /* angle per sample per rad/s */
    double speed_min; /* rad/s */
    double speed_max; /* rad/s */
    double step_max;  /* rad/s */
    unsigned avg_periods;
    unsigned settle_periods;
    uint8_t state;      /* rattle_est_state_t */
    uint8_t last_fault; /* rattle_est_fault_t */
    uint8_t has_prev;
    uint8_t initialized;
    uint8_t exact_trig; /* 0: demodulate at the 12-bit phase bin centre, as the fixed-point
                           table does (the default); 1: exact cos/sin of the 32-bit phase */
    /* block sums: data and basis */
    double sx, sxc, sxs, sxx, sc, ss, sc2, ss2;
    double skx, skc, sks; /* sums of k x_k, k cos, k sin; k = 0 .. n-1 within the block */
    double base;          /* baseline at the next sample, rad/s */
    double base0_ref;     /* baseline at the block's first sample, rad/s */
    double base_step;     /* per sample, rad/s */
    uint32_t phase, dphi, phase0, n;
    double prev;
    unsigned blocks, win_count;
    double mean1, mean2;
    uint32_t n1, n2, periods;
    double slope; /* smoothed mean-speed slope, rad/s per sample */
    double win_amp, win_mean, win_quality;
    double out_omega, out_delta_omega, out_quality;
    rattle_est_counters_t counters;
} rattle_ref_est_t;

/* Output of rattle_ref_est_get(); values 0 unless state == RATTLE_EST_VALID. */
typedef struct rattle_ref_est_out {
    double omega_m;     /* rad/s */
    double delta_omega; /* rad/s */
    double quality;     /* 0 .. 1 (the fixed-point quality / 65536) */
    uint8_t state;
    uint8_t last_fault;
    uint32_t periods;
    rattle_est_counters_t counters;
} rattle_ref_est_out_t;

/* Same checks as rattle_est_check(); on error est is zeroed. */
rattle_err_t rattle_ref_est_init(rattle_ref_est_t *est, const rattle_est_config_t *cfg,
                                 rattle_diag_t *diag);

/* Choose the demodulation phase: exact != 0 uses cos/sin of the full 32-bit phase instead of
 * the fixed-point table's 12-bit bin centres (to measure what the table costs). */
void rattle_ref_est_set_exact_trig(rattle_ref_est_t *est, int exact);

/* Feed n samples in rad/s; a NaN marks a missing sample (RATTLE_SAMPLE_MISSING). */
rattle_err_t rattle_ref_est_push(rattle_ref_est_t *est, const double *samples, uint32_t n);

/* As rattle_est_gap() / rattle_est_reset() / rattle_est_get(). */
rattle_err_t rattle_ref_est_gap(rattle_ref_est_t *est, uint32_t n_missing);
rattle_err_t rattle_ref_est_reset(rattle_ref_est_t *est);
rattle_err_t rattle_ref_est_get(const rattle_ref_est_t *est, rattle_ref_est_out_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_ESTIMATOR_H */
