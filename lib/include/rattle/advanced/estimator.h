/* rattle streaming order-tracking estimator: mean pinion speed omega_m and the amplitude
 * delta_omega of the engine-order component n_o, from a stream of pinion speed samples.
 *
 * Algorithm (docs/estimator.md): a phase accumulator (rattle_angle_t, 2^32 = one excitation
 * period) advances each sample by n_o * omega_pred / fs, omega_pred the mean speed the tracker
 * predicts from the cycle means of the last periods (so the fluctuation itself does not modulate
 * the phase, and a drifting idle speed is followed). Each wrap of the phase closes a period; the
 * samples minus a continuous predicted baseline are demodulated at the firing order, and the
 * periods are summed into windows of whole engine cycles with linear edges (every half order,
 * harmonic and the runout are orthogonal to the firing order over them): one-cycle windows for
 * the quality, windows of rattle_est_window_cycles() cycles for the output.
 *
 * Fixed point only, no heap, no static state: the caller owns rattle_est_t. Not re-entrant per
 * object (one writer); distinct objects are independent. */
#ifndef RATTLE_ESTIMATOR_H
#define RATTLE_ESTIMATOR_H

#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A sample value meaning "this sample is missing" (e.g. 0xFFFF on the bus). */
#define RATTLE_SAMPLE_MISSING ((rattle_q16_t)INT32_MIN)

/* Lowest configurable speed_min, rad/s Q15.16 (1 rad/s): bounds one excitation period to
 * < 65536 samples at every configurable rate and order. */
#define RATTLE_EST_SPEED_MIN_LOW ((rattle_q16_t)0x00010000)
/* Highest configurable speed_max, rad/s Q15.16 (1000 rad/s). */
#define RATTLE_EST_SPEED_MAX_HIGH ((rattle_q16_t)(1000 * 65536))
/* Fewest samples per excitation period at speed_max: n_o * speed_max / (2 pi) <= fs / 4. */
#define RATTLE_EST_MIN_SAMPLES_PER_PERIOD 4u

/* Estimator state as reported by rattle_est_get(); values are stable (they travel on the bus). */
typedef enum rattle_est_state {
    RATTLE_EST_SETTLING = 0,    /* no valid output yet since init or rattle_est_reset() */
    RATTLE_EST_VALID = 1,       /* omega_m / delta_omega / quality are valid */
    RATTLE_EST_GAP = 2,         /* a gap (missing samples) reset the estimator; settling again */
    RATTLE_EST_IMPLAUSIBLE = 3, /* an implausible sample reset the estimator; settling again */
    RATTLE_EST_UNEXPLAINED = 4  /* the last window's quality was below RATTLE_EST_QUALITY_MIN:
                                   the input is not explained by engine-periodic speed (a chirp,
                                   a speed step, strong non-periodic content); not valid */
} rattle_est_state_t;

/* Lowest quality (Q0.16) of a valid output: the non-periodic residual power may be at most
 * equal to the power of the firing-order component (docs/estimator.md, quality). */
#define RATTLE_EST_QUALITY_MIN 32768u

/* Largest idle speed drift the estimator follows as drift rather than as unexplained content,
 * rad/s^2 Q15.16 (5.24 rad/s^2 = 50 rpm/s): a change of the mean speed's slope between cycles
 * up to twice this (a full reversal) is allowed for in the quality. */
#define RATTLE_EST_DRIFT_MAX ((rattle_q16_t)343409)

/* Cycles of history behind each cycle's residual (its third difference). Residuals start with
 * the fifth cycle after a (re)start, so that the first, which holds the tracker's lock-in, is
 * never part of one. */
#define RATTLE_EST_QUALITY_HISTORY 3u

/* A step of the mean speed inside an output window refuses the window when its effect on the
 * amplitude can exceed 1 % (RATTLE_EST_STEP_GAIN / 1000 = 200 / pi, the inverse of 2 / pi x
 * 1 %; docs/estimator.md). */
#define RATTLE_EST_STEP_GAIN 63662

/* Most cylinders (= excitation periods per engine cycle) the estimator tracks. */
#define RATTLE_EST_CYLINDERS_MAX 16u
/* Periods the tracker remembers: the last cycle + 1 (its mean) and the cycle means up to 16
 * periods back (its extrapolation). */
#define RATTLE_EST_RING_LEN (RATTLE_EST_CYLINDERS_MAX + 1u)

/* Why the last reset happened (est->last_fault, out.last_fault). */
typedef enum rattle_est_fault {
    RATTLE_EST_FAULT_NONE = 0,    /* no fault since init */
    RATTLE_EST_FAULT_MISSING = 1, /* RATTLE_SAMPLE_MISSING in the stream */
    RATTLE_EST_FAULT_GAP = 2,     /* rattle_est_gap() called */
    RATTLE_EST_FAULT_LOW = 3,     /* sample < speed_min */
    RATTLE_EST_FAULT_HIGH = 4,    /* sample > speed_max */
    RATTLE_EST_FAULT_STEP = 5     /* |sample - previous sample| > step_max */
} rattle_est_fault_t;

/* Excitation periods between two measurements of the harmonics (the start of one measured
 * engine cycle to the next; > RATTLE_EST_CYLINDERS_MAX + 3): their sums run in one cycle of
 * these only (a rarer branch of the hot loop), so that they add little to the mean cost per
 * sample (docs/estimator.md, harmonics). */
#define RATTLE_EST_HARM_PERIODS 128u
/* Largest harmonics value (UQ4.12, 15.9995): a larger ratio saturates here. */
#define RATTLE_EST_HARMONICS_MAX 0xFFFEu
/* harmonics of an input that does not measure them (rattle_edge_get()). */
#define RATTLE_EST_HARMONICS_UNMEASURED 0xFFFFu

/* Event counters since init; each saturates at UINT32_MAX. */
typedef struct rattle_est_counters {
    uint32_t samples;     /* samples accepted (plausible) */
    uint32_t missing;     /* samples missing: RATTLE_SAMPLE_MISSING plus rattle_est_gap() counts */
    uint32_t gap_events;  /* gap events (a run of missing samples, or one rattle_est_gap() call) */
    uint32_t low;         /* samples rejected below speed_min */
    uint32_t high;        /* samples rejected above speed_max */
    uint32_t step;        /* samples rejected for a step > step_max */
    uint32_t resets;      /* restarts of a running tracker by a fault, plus rattle_est_reset()
                             calls (further bad samples before the next good one: no count) */
    uint32_t outputs;     /* window outputs produced, valid or not (sequence number) */
    uint32_t unexplained; /* window outputs refused for a quality below RATTLE_EST_QUALITY_MIN */
} rattle_est_counters_t;

/* Output of rattle_est_get(). Values are 0 unless state == RATTLE_EST_VALID. */
typedef struct rattle_est_out {
    rattle_q16_t omega_m;     /* mean pinion speed over the averaging window, rad/s Q15.16,
                                 within [speed_min, speed_max] of the configuration */
    rattle_q16_t delta_omega; /* amplitude of the order-n_o component, rad/s Q15.16, >= 0 */
    uint16_t quality;         /* Q0.16 in [0, 65535]: per period p / (p + r), p the power of the
                                 fitted order component, r the residual power of the fit; mean
                                 over the window. ~65535 for a clean order component, ~2/N for
                                 noise only (N samples per period) */
    uint16_t harmonics;       /* h = (2 dw_2 + 3 dw_3) / delta_omega, the acceleration of the
                                 harmonics 2 n_o, 3 n_o relative to the firing order's, UQ4.12:
                                 [0, RATTLE_EST_HARMONICS_MAX] (0 .. 15.9995, LSB 2.4e-4,
                                 saturating), measured over one engine cycle every
                                 RATTLE_EST_HARM_PERIODS periods (docs/estimator.md, harmonics);
                                 RATTLE_EST_HARMONICS_UNMEASURED from an input that does not
                                 measure it (the edge input below RATTLE_EDGE_HARM_TEETH_MIN
                                 teeth or with 3 n_o >= teeth / 2); 0 unless state == VALID */
    uint8_t state;            /* rattle_est_state_t */
    uint8_t last_fault;       /* rattle_est_fault_t of the last fault reset */
    uint32_t periods;         /* complete excitation periods since the last reset */
    rattle_est_counters_t counters;
} rattle_est_out_t;

/* A window of excitation periods with linear edges (docs/estimator.md): sums over its samples,
 * each weighted 0..1 on the rising period, 1 inside, 1..0 on the falling period. */
typedef struct rattle_est_win {
    int64_t cnt;     /* sum of the weights, samples Q16 (< 2^39) */
    int64_t sw;      /* sum of weight x sample, rad/s Q15.16 x samples (< 2^49) */
    int64_t sc;      /* sum of weight x (sample - baseline) cos(phase), same unit */
    int64_t ss;      /* sum of weight x (sample - baseline) sin(phase), same unit */
    uint32_t blocks; /* periods since its rising period, 0 = not started */
    uint32_t pad;
} rattle_est_win_t;

/* One closed excitation period in the tracker's ring. */
typedef struct rattle_est_ring {
    int64_t sw;      /* sum of its samples, rad/s Q15.16 x samples */
    int64_t swe;     /* the same with the rising-edge weights */
    int64_t ne;      /* sum of the rising-edge weights, samples Q16 */
    uint32_t n;      /* samples */
    rattle_q16_t cm; /* tracker's cycle mean after this period, rad/s Q15.16 */
    uint32_t c_cm;   /* its centre, half samples since the tracker started (wrapping) */
    uint32_t pad;
    int64_t s_raw; /* slope of cm from the cycle mean ceil(cyl / 2) periods before, rad/s per
                      sample Q16.48 (|s_raw| < 2^61), before its clamp; 0 if none */
} rattle_est_ring_t;

/* Estimator state; caller-allocated, opaque in use (read only through rattle_est_get()).
 * Units noted per field; "angle" = rattle_angle_t, 2^32 per excitation period. */
typedef struct rattle_est {
    /* configuration, derived at init */
    uint64_t k_phase;       /* angle per sample per rad/s, Q.13 (dphi = omega_q16 * k >> 29) */
    rattle_q16_t speed_min; /* rad/s Q15.16 */
    uint32_t speed_span;    /* speed_max - speed_min, rad/s Q15.16 */
    uint32_t step_max;      /* rad/s Q15.16 */
    uint32_t accept_lim;    /* speed_span + 1 while tracking (has_prev), 0 otherwise: the hot
                               path takes a sample only if sample - speed_min < accept_lim, so it
                               stops at once on an estimator that is not tracking */
    uint16_t fs;            /* sample rate, Hz: 500..5000 */
    uint8_t cyl;            /* excitation periods per engine cycle (= cylinders), 1..16 */
    uint8_t win_cycles;     /* engine cycles per output window, 2..64 */
    uint8_t settle_cycles;  /* engine cycles before the first window, 3..64 */
    uint8_t state;          /* rattle_est_state_t */
    uint8_t last_fault;     /* rattle_est_fault_t */
    uint8_t has_prev;       /* 0 after a reset: the next sample starts a new tracker */
    uint8_t ring_head;      /* next ring slot, 0 .. RATTLE_EST_RING_LEN - 1 */
    uint8_t slow;           /* the hot path's rarer per-sample work, one test per sample: bit 0
                               while the open period is an edge of a window (its running sums
                               run_c, run_s are kept; they stay 0 otherwise), bit 1 while the
                               harmonic sums h_sum run (harm 2) */
    uint8_t harm;           /* harmonics schedule: 0 idle, 1 armed (the period before the
                               measured cycle), 2 measuring (the cycle's harmonic sums h_sum) */
    uint8_t harm_left;      /* periods of the measured cycle still to close (harm 2) */
    /* current period (block): plain and running sums as accumulated by the hot path. Between
     * samples sum_c, sum_s, run_c, run_s are negated while phase is in its second half turn.
     * Its sample count is (phase - phase0) / dphi + 1 (rattle_est_block_n()). */
    int64_t sum_w;     /* sum of samples, rad/s Q15.16 (< 2^42) */
    int64_t run_w;     /* sum over the block of the running sum_w, Q15.16 (< 2^58) */
    int64_t sum_c;     /* sum of x cos, x = sample - baseline, Q15.16 x Q1.15 (< 2^57) */
    int64_t sum_s;     /* sum of x sin, Q15.16 x Q1.15 */
    int64_t run_c;     /* sum of floor(running sum_c / 2^15), Q15.16 (< 2^58; slow bit 0 only) */
    int64_t run_s;     /* the same of sum_s */
    uint32_t phase;    /* angle of the last sample */
    uint32_t dphi;     /* angle per sample in this block */
    uint32_t phase0;   /* angle of the block's first sample */
    uint32_t cyc_n;    /* samples of the ring's last cycle + 1 periods (the tracker's span) */
    uint32_t base;     /* baseline at the next sample, rad/s Q10.22, in [0, speed_max] */
    int32_t base_step; /* baseline change per sample, rad/s Q10.22 */
    rattle_q16_t prev; /* last accepted sample, rad/s Q15.16 */
    uint32_t t;        /* samples since the tracker started, to the current block (wrapping) */
    uint32_t blocks;   /* complete blocks since reset, saturating at UINT32_MAX */
    uint32_t periods;  /* complete periods since reset (saturating) */
    uint32_t cycles;   /* one-cycle windows completed since reset (saturating) */
    uint32_t drift_q;  /* 2 RATTLE_EST_DRIFT_MAX / fs: the drift allowance per sample, rad/s
                          Q15.16 x 2^16 (< 2^27) */
    int64_t cyc_sw;    /* sum of the samples of those periods, rad/s Q15.16 x samples */
    /* harmonics (docs/estimator.md): sums over the measured cycle of x cos 2 phi, x sin 2 phi,
     * x cos 3 phi, x sin 3 phi (x = sample - baseline - the last cycle's firing order),
     * Q15.16 x Q1.15 (< 2^61: < 2^20 samples); here, within the reach of a Cortex-M4 LDRD/STRD
     * offset (1020 B), where rattle_est_harm_take() adds to them with one instruction each */
    int64_t h_sum[4];
    rattle_est_ring_t ring[RATTLE_EST_RING_LEN]; /* the last periods, newest at ring_head - 1 */
    rattle_est_win_t cyc; /* one-cycle windows (quality); blocks counts its periods */
    rattle_est_win_t win; /* output windows: the sums of its closed one-cycle windows; blocks =
                             1 + the cycles in it (0 = settling, no window yet) */
    /* the last cycles' phasors (a cos + b sin) and means, newest first, rad/s Q15.16 */
    rattle_q16_t cyc_a[RATTLE_EST_QUALITY_HISTORY];
    rattle_q16_t cyc_b[RATTLE_EST_QUALITY_HISTORY];
    rattle_q16_t cyc_m[RATTLE_EST_QUALITY_HISTORY];
    int64_t win_r;         /* worst cycle residual r_c in the window, (rad/s)^2 Q16 */
    uint32_t harm_wait;    /* periods before the next measurement is armed (countdown) */
    uint32_t harm_n;       /* samples of the measured cycle's closed periods */
    rattle_q16_t harm_amp; /* 2 dw_2 + 3 dw_3 of the last measured cycle, rad/s Q15.16 (the
                              first is measured in the last cycle of settling, before the first
                              output) */
    /* published output */
    rattle_q16_t out_omega;       /* rad/s Q15.16 */
    rattle_q16_t out_delta_omega; /* rad/s Q15.16 */
    uint16_t out_quality;         /* Q0.16 */
    uint16_t out_harmonics;       /* UQ4.12, as rattle_est_out_t.harmonics */
    rattle_est_counters_t counters;
} rattle_est_t;

/* Check an estimator configuration. Returns RATTLE_OK, RATTLE_ERR_NULL, or the first failing
 * field in *diag (diag may be NULL):
 *   sample_rate_hz  500 .. 5000                     (RATTLE_FIELD_SAMPLE_RATE)
 *   cylinders       1 .. 16                         (RATTLE_FIELD_CYLINDERS)
 *   strokes         2 or 4 (else ERR_INCONSISTENT)  (RATTLE_FIELD_STROKES)
 *   speed_min       RATTLE_EST_SPEED_MIN_LOW .. speed_max - 1 LSB    (RATTLE_FIELD_SPEED_MIN)
 *   speed_max       .. RATTLE_EST_SPEED_MAX_HIGH, and n_o * speed_max / (2 pi) <= fs / 4
 *                   (else ERR_INCONSISTENT)        (RATTLE_FIELD_SPEED_MAX)
 *   step_max        1 LSB .. speed_max - speed_min  (RATTLE_FIELD_SPEED_STEP)
 *   avg_periods     1 .. 64                         (RATTLE_FIELD_AVERAGING)
 *   settle_periods  1 .. 64                         (RATTLE_FIELD_SETTLE)
 * n_o = 2 * cylinders / strokes may be a half order (0.5 .. 16). */
rattle_err_t rattle_est_check(const rattle_est_config_t *cfg, rattle_diag_t *diag);

/* Check cfg and initialize est (state SETTLING, counters 0). On error est is zeroed and every
 * later call on it returns RATTLE_ERR_STATE. */
rattle_err_t rattle_est_init(rattle_est_t *est, const rattle_est_config_t *cfg,
                             rattle_diag_t *diag);

/* Feed n consecutive samples (rad/s Q15.16; RATTLE_SAMPLE_MISSING marks a missing sample).
 * The per-sample hot path. A missing or implausible sample is counted, resets the tracker and
 * starts settling again (state GAP or IMPLAUSIBLE). Returns RATTLE_OK, RATTLE_ERR_NULL
 * (est NULL, or samples NULL with n > 0) or RATTLE_ERR_STATE (est not initialized). */
rattle_err_t rattle_est_push(rattle_est_t *est, const rattle_q16_t *samples, uint32_t n);

/* Report n_missing samples lost (e.g. a lost CAN frame): counted as one gap event, resets the
 * tracker (state GAP). n_missing == 0 does nothing. Returns RATTLE_OK, ERR_NULL or ERR_STATE. */
rattle_err_t rattle_est_gap(rattle_est_t *est, uint32_t n_missing);

/* Restart settling without a fault (e.g. on a change of transmission state); counted in resets.
 * Returns RATTLE_OK, ERR_NULL or ERR_STATE. */
rattle_err_t rattle_est_reset(rattle_est_t *est);

/* Copy the current output. Returns RATTLE_OK when out->state == RATTLE_EST_VALID,
 * RATTLE_ERR_NOT_READY otherwise (out is still filled: values 0, state, counters),
 * RATTLE_ERR_NULL or RATTLE_ERR_STATE. */
rattle_err_t rattle_est_get(const rattle_est_t *est, rattle_est_out_t *out);

/* Fewest engine cycles between a (re)start and the first output window: the tracker needs one
 * cycle mean and its slope, the quality one cycle phasor and two cycle means before the window. */
#define RATTLE_EST_SETTLE_CYCLES_MIN 3u
/* Fewest excitation periods of settling (the tracker's extrapolation needs cyl + 1 + 2 ceil(cyl
 * / 2) periods; engines of few cylinders have short cycles). */
#define RATTLE_EST_SETTLE_PERIODS_MIN 8u

/* Fewest engine cycles in an output window (the noise and the window edges average over it). */
#define RATTLE_EST_WINDOW_CYCLES_MIN 2u

/* Engine cycles per output window of cfg: max(RATTLE_EST_WINDOW_CYCLES_MIN, ceil(avg_periods /
 * cylinders)), 2 .. 64; 0 if the cylinder count is invalid. One engine cycle = `cylinders`
 * excitation periods (one crankshaft cycle of 2 revolutions for a 4-stroke, 1 for a 2-stroke). */
uint32_t rattle_est_window_cycles(const rattle_est_config_t *cfg);

/* Engine cycles of settling after a (re)start of cfg: max(RATTLE_EST_SETTLE_CYCLES_MIN,
 * ceil(max(settle_periods, RATTLE_EST_SETTLE_PERIODS_MIN) / cylinders)); 0 if the cylinder count
 * is invalid. */
uint32_t rattle_est_settle_cycles(const rattle_est_config_t *cfg);

/* Excitation order n_o of cfg in half orders (2 * n_o = 4 * cylinders / strokes), 0 if invalid. */
uint32_t rattle_est_half_order(const rattle_est_config_t *cfg);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_ESTIMATOR_H */
