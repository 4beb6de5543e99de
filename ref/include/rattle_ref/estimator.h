/* Double-precision twin of the fixed-point estimator (rattle/advanced/estimator.h): the same
 * algorithm (same uint32 phase accumulator, cycle-mean tracker, baseline, engine-cycle window fit,
 * quality, faults) with double arithmetic and direct sums instead of closed forms. Demodulation
 * uses the same 12-bit phase bins as the fixed-point table by default (exact trigonometry on
 * request). Host only; used as the reference in tests/estimator and the baseline in tests/bench. */
#ifndef RATTLE_REF_ESTIMATOR_H
#define RATTLE_REF_ESTIMATOR_H

#include <stdint.h>

#include "rattle/advanced/estimator.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Weighted sums of a window (or of one block, plain or edge-weighted): x = sample - baseline,
 * c / s = cos / sin of the demodulation phase (12-bit bin centre unless exact_trig). */
typedef struct rattle_ref_est_sums {
    double n;        /* sum of the weights (samples) */
    double sx;       /* sum of weight x sample, rad/s */
    double sxc, sxs; /* sum of weight x (sample - baseline) cos, sin, rad/s */
} rattle_ref_est_sums_t;

/* A window of B excitation periods with linear edges: the first period's samples weighted by
 * the rising phase (0 -> 1), B - 1 periods at weight 1, the period after them falling (1 -> 0);
 * the falling period of one window is the rising one of the next (docs/estimator.md). */
typedef struct rattle_ref_est_win {
    rattle_ref_est_sums_t acc; /* the window being filled */
    unsigned blocks;           /* periods added since its rising period, 0 = not started */
} rattle_ref_est_win_t;

/* Reference estimator state (caller-allocated). Units: rad/s, angles as in rattle_est_t. */
typedef struct rattle_ref_est {
    double k_phase;          /* angle per sample per rad/s */
    double speed_min;        /* rad/s */
    double speed_max;        /* rad/s */
    double step_max;         /* rad/s */
    unsigned cycle_blocks;   /* excitation periods per engine cycle (= cylinders) */
    double fs;               /* sample rate, Hz */
    unsigned win_cycles_cfg; /* engine cycles per output window */
    unsigned settle_cycles;  /* engine cycles after a reset before the first window */
    uint8_t state;           /* rattle_est_state_t */
    uint8_t last_fault;      /* rattle_est_fault_t */
    uint8_t has_prev;
    uint8_t initialized;
    uint8_t exact_trig; /* 0: demodulate at the 12-bit phase bin centre, as the fixed-point
                           table does (the default); 1: exact cos/sin of the 32-bit phase */
    /* current block: plain sums of w, x cos, x sin and their running sums (sum over k of the
     * sums after sample k) */
    double n, sw, sc, ss, pw, pc, ps;
    double base;      /* baseline at the next sample, rad/s */
    double base_step; /* per sample, rad/s */
    uint32_t phase, dphi, phase0;
    uint32_t t; /* samples since the tracker started */
    double prev;
    unsigned blocks, ring_head;
    uint32_t periods, cycles;
    struct {
        double n, sw;    /* samples and sum of samples of a block */
        double ne, swe;  /* the same with the rising-edge weights */
        double cm, c_cm; /* cycle mean after that block, its centre (sample index) */
    } ring[RATTLE_EST_RING_LEN];
    rattle_ref_est_win_t cyc, win;            /* one-cycle windows (quality), output windows */
    double cyc_a[RATTLE_EST_QUALITY_HISTORY]; /* the last cycles' phasors and means, newest */
    double cyc_b[RATTLE_EST_QUALITY_HISTORY]; /* first, rad/s */
    double cyc_m[RATTLE_EST_QUALITY_HISTORY];
    double win_r; /* sum of the window's cycle residuals r_c */
    /* harmonics (as rattle_est_t): 0 idle, 1 armed, 2 measuring; the countdown to the next
     * armed period; the measured period's sums of x cos 2 phi, x sin 2 phi, x cos 3 phi,
     * x sin 3 phi (12-bit bin centres of 2 phi and 3 phi, as the fixed-point table); and
     * 2 dw_2 + 3 dw_3 of the last measured period, rad/s */
    unsigned harm;
    uint32_t harm_wait;
    unsigned harm_left; /* periods of the measured cycle still to close */
    double harm_n;      /* samples of its closed periods */
    double h_sum[4];
    double harm_amp;
    double out_harmonics; /* (2 dw_2 + 3 dw_3) / delta_omega of the output */
    double out_omega, out_delta_omega, out_quality;
    rattle_est_counters_t counters;
} rattle_ref_est_t;

/* Output of rattle_ref_est_get(); values 0 unless state == RATTLE_EST_VALID. */
typedef struct rattle_ref_est_out {
    double omega_m;     /* rad/s */
    double delta_omega; /* rad/s */
    double quality;     /* 0 .. 1 (the fixed-point quality / 65536) */
    double harmonics;   /* h = (2 dw_2 + 3 dw_3) / delta_omega (the fixed-point one x 4096) */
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
