/* Private to the estimator sources (lib/src/estimator_*.c) and its unit tests. */
#ifndef RATTLE_ESTIMATOR_INTERNAL_H
#define RATTLE_ESTIMATOR_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/advanced/estimator.h"

#include "inline_hint.h"

/* Demodulation table: RATTLE_EST_TABLE_BINS bins per turn (the top 12 phase bits), stored for
 * a turn and a quarter (RATTLE_EST_TABLE_LEN entries; the estimator reads three quarters, the
 * edge input's sin [b] and cos [b + RATTLE_EST_TABLE_COS] of any full-turn bin b). Within a half
 * turn the bin index is the top RATTLE_EST_TABLE_QBITS bits of the in-half-turn angle, sin =
 * table[bin] and cos = table[bin + RATTLE_EST_TABLE_COS]; the second half turn follows by symmetry
 * (rattle_est_table_sin()). Three quarters rather than a quarter wave: a quarter-wave table
 * would need the sums rotated a quarter turn per quadrant, and that rotation costs register
 * moves in the per-sample loop, which is the hot path. */
#define RATTLE_EST_TABLE_BITS  12u
#define RATTLE_EST_TABLE_BINS  ((uint32_t)1u << RATTLE_EST_TABLE_BITS)
#define RATTLE_EST_TABLE_QBITS (RATTLE_EST_TABLE_BITS - 1u)
#define RATTLE_EST_TABLE_COS   (RATTLE_EST_TABLE_BINS / 4u)
#define RATTLE_EST_TABLE_LEN   (RATTLE_EST_TABLE_BINS + RATTLE_EST_TABLE_COS)
#define RATTLE_EST_TABLE_SHIFT (32u - RATTLE_EST_TABLE_BITS)
/* Bit of the phase (2^32 per excitation period) that is its half turn. */
#define RATTLE_EST_HALF_TURN 0x80000000u

/* Largest angle per sample (just below a quarter turn, so at least 4 samples per period),
 * rattle_est_dphi() saturates there. */
#define RATTLE_EST_DPHI_MAX 0x3FFFFFFFu

/* Baseline format in the state: rad/s with 22 fractional bits (Q10.22 in uint32, 0 .. 1024
 * rad/s; its slope per sample Q10.22 in int32). The tracker computes in Q16.48 (int64) and
 * converts; the hot path takes x = sample - (base >> RATTLE_EST_BASE_SHIFT) in Q15.16. */
#define RATTLE_EST_BASE_FRAC  22u
#define RATTLE_EST_BASE_SHIFT (RATTLE_EST_BASE_FRAC - 16u)
/* k_phase format: angle per sample per rad/s with 13 fractional bits. */
#define RATTLE_EST_K_FRAC 13u

/* sin(2 pi (i + 0.5) / 4096) in Q1.15 (32767 = 1), i = 0 .. RATTLE_EST_TABLE_LEN - 1 (a turn and
 * a quarter). cos of bin i (0 .. 4095) is rattle_est_sin_q15[i + RATTLE_EST_TABLE_COS]. */
extern const int16_t rattle_est_sin_q15[RATTLE_EST_TABLE_LEN];

/* sin of full-turn bin b (0 .. RATTLE_EST_TABLE_BINS - 1, taken modulo a turn) at its centre,
 * Q1.15, from the quarter-wave table; cos(b) = rattle_est_table_sin(b + RATTLE_EST_TABLE_COS).
 * Equal to the hot path's demodulation values (which use quadrant rotation instead). */
static inline int32_t rattle_est_table_sin(uint32_t b)
{
    /* bit RATTLE_EST_TABLE_QBITS of b is the half turn, the bits below it the in-half-turn bin */
    const uint32_t half_turn = (uint32_t)1u << RATTLE_EST_TABLE_QBITS;
    const int32_t v = rattle_est_sin_q15[b & (half_turn - 1u)];
    return ((b & half_turn) != 0u) ? -v : v;
}

/* Sums of one closed excitation period as the window code needs them: plain (every sample
 * weight 1) and rising-edge (sample k weighted by its phase / 2^32, 0 .. 1). */
typedef struct rattle_est_sums {
    int64_t cnt; /* sum of the weights, samples Q16 */
    int64_t sw;  /* sum of weight x sample, rad/s Q15.16 x samples */
    int64_t sc;  /* sum of weight x (sample - baseline) cos, same unit */
    int64_t ss;  /* sum of weight x (sample - baseline) sin, same unit */
} rattle_est_sums_t;

/* w += s (the four sums). */
static inline RATTLE_ALWAYS_INLINE void rattle_est_win_accum(rattle_est_win_t *w,
                                                             const rattle_est_sums_t *s)
{
    w->cnt += s->cnt;
    w->sw += s->sw;
    w->sc += s->sc;
    w->ss += s->ss;
}

/* rattle_est_win_add() of a period that starts window w (w->blocks == 0) or closes it (w->blocks
 * >= its nb periods): returns true when it closed it. */
bool rattle_est_win_edge(rattle_est_win_t *w, const rattle_est_sums_t *plain,
                         const rattle_est_sums_t *edge, rattle_est_sums_t *out);

/* Add a closed period (plain and rising-edge sums) to a window of nb periods (started, or
 * started by it). Returns true when the window is complete: *out holds its sums, and the period
 * (its falling edge) has started the next window as its rising edge. Inline for an inner period
 * (the usual case, once per period), rattle_est_win_edge() otherwise. */
static inline bool rattle_est_win_add(rattle_est_win_t *w, const rattle_est_sums_t *plain,
                                      const rattle_est_sums_t *edge, uint32_t nb,
                                      rattle_est_sums_t *out)
{
    if ((w->blocks != 0u) && (w->blocks < nb)) {
        rattle_est_win_accum(w, plain);
        w->blocks++;
        return false;
    }
    return rattle_est_win_edge(w, plain, edge, out);
}

/* A one-cycle window closed inside the output window (e->win started): add it; after the
 * window's win_cycles cycles publish the window and start the next. */
void rattle_est_win_cycle(rattle_est_t *e, const rattle_est_sums_t *cyc);

/* Open window w with no sums yet: its first period (blocks = 1) is still to be added. */
void rattle_est_win_open(rattle_est_win_t *w);

/* num / cnt for a window sum num (rad/s Q15.16 x samples) and its weight cnt (samples Q16,
 * >= 1 sample): rad/s Q15.16, rounded to nearest, clamped to +-2^31. */
int32_t rattle_est_win_mean(int64_t num, int64_t cnt);

/* A one-cycle window closed: update the quality history (and the output window's worst
 * cycle). */
void rattle_est_cycle_end(rattle_est_t *e, const rattle_est_sums_t *cyc);

/* floor(b * a / 2^32) for |b| < 2^62, without a 128-bit product. */
int64_t rattle_est_mulshr32(int64_t b, uint32_t a);

/* floor(num / den) for den >= 1, exact. On a 32-bit machine with den < 2^32 it runs on 32-bit
 * divisions (one instruction each on a Cortex-M4): three for den <= 65535, five (8-bit digits)
 * for den < 2^24 (the windows' means), a normalized two-digit long division otherwise, instead
 * of the 64-bit division helper (about 100 instructions); on a 64-bit machine it is the C division.
 * Checked against the C division on the target (tests/target/test_unit_target.c) and by the
 * bit-exact vectors. */
uint64_t rattle_est_udiv(uint64_t num, uint64_t den);

/* a / d truncated toward zero, as C's division (d >= 1, |a| < 2^63), on rattle_est_udiv(). */
int64_t rattle_est_sdiv(int64_t a, uint64_t d);

/* floor(num / d) for 1 <= d <= 65535, exact: rattle_est_udiv()'s path for such divisors (three
 * 32-bit divisions on a 32-bit machine, the C division on a 64-bit one), inline for the
 * per-period path, where most divisors are below 2^16 (spans of a few periods in samples). */
static inline RATTLE_ALWAYS_INLINE uint64_t rattle_est_udiv16(uint64_t num, uint32_t d)
{
#if defined(UINTPTR_MAX) && (UINTPTR_MAX > 0xFFFFFFFFu)
    return num / d;
#else
    /* long division: the high word by d, then two 16-bit digits; each partial remainder is
     * below d < 2^16, so every dividend below fits 32 bits */
    const uint32_t hi = (uint32_t)(num >> 32);
    const uint32_t lo = (uint32_t)num;
    const uint32_t q_hi = hi / d;
    const uint32_t c1 = ((hi - (q_hi * d)) << 16) | (lo >> 16);
    const uint32_t q1 = c1 / d;
    const uint32_t c2 = ((c1 - (q1 * d)) << 16) | (lo & 0xFFFFu);
    const uint32_t q2 = c2 / d;
    return ((uint64_t)q_hi << 32) | ((uint64_t)q1 << 16) | q2;
#endif
}

/* a / d truncated toward zero for 1 <= d < 2^32 (|a| < 2^63): rattle_est_udiv16() inline for
 * d <= 65535, rattle_est_sdiv() otherwise. */
static inline RATTLE_ALWAYS_INLINE int64_t rattle_est_sdiv32(int64_t a, uint32_t d)
{
    if (d > 0xFFFFu) {
        return rattle_est_sdiv(a, d);
    }
    const uint64_t mag = (a >= 0) ? (uint64_t)a : (0u - (uint64_t)a);
    const uint64_t q = rattle_est_udiv16(mag, d);
    return (a >= 0) ? (int64_t)q : -(int64_t)q;
}

/* Shared by the hot path (estimator_track.c), the per-period update (estimator_period.c) and the
 * windows (estimator_window.c). */
/* *c += d, saturating at UINT32_MAX. */
static inline void rattle_est_count(uint32_t *c, uint32_t d)
{
    *c = (*c > (UINT32_MAX - d)) ? UINT32_MAX : (*c + d);
}
/* Angle per sample at mean speed omega (rad/s Q15.16, 1 .. 1000 rad/s) for k_phase (angle per
 * sample per rad/s, Q.13), below a quarter turn: rattle_est_check() admits speed_max up to
 * dphi = 2^30 + 0.5 before rounding, and the hot path needs every step to cross at most one
 * quadrant boundary (4 or more samples per period). Inline for the per-period path. */
static inline uint32_t rattle_est_dphi_of(uint64_t k_phase, rattle_q16_t omega)
{
    const uint64_t d = (((uint64_t)(uint32_t)omega * k_phase) + ((uint64_t)1u << 28)) >> 29;
    return (d > RATTLE_EST_DPHI_MAX) ? RATTLE_EST_DPHI_MAX : (uint32_t)d;
}
/* rattle_est_dphi_of() of the estimator's k_phase. */
uint32_t rattle_est_dphi(const rattle_est_t *e, rattle_q16_t omega);
/* Samples in the open block: (phase - phase0) / dphi + 1 while tracking (the phase advances by
 * dphi per sample within a block and does not wrap inside it), 0 otherwise. */
uint32_t rattle_est_block_n(const rattle_est_t *e);
/* Zero the current block's sums; its n samples go to counters.samples. */
void rattle_est_clear_block(rattle_est_t *e, uint32_t n);
/* Zero both windows and the quality history of the current window. */
void rattle_est_clear_windows(rattle_est_t *e);
/* The phase of the sample being pushed (next; e->phase is the last sample's) crossed into the
 * other half turn: negate the demodulation sums (the hot path's three-quarter table) or, if it
 * wrapped, close the period (rattle_est_period_end(), which takes them negated) and start the
 * next at phase next. Kept
 * out of the hot loop's translation unit, so that its loads stay off the per-sample path. */
void rattle_est_half_turn(rattle_est_t *e, uint32_t next);
/* The phase wrapped: close the block (e->sum_*, e->run_*, rattle_est_block_n(); the
 * demodulation sums sum_c, sum_s, run_c, run_s negated, as they are held in the second half
 * turn), feed the ring and the windows, predict the next block's phase increment and baseline
 * slope. Clears the block sums and opens the next block at phase next (its first sample's). */
void rattle_est_period_end(rattle_est_t *e, uint32_t next);

/* Harmonics schedule (docs/estimator.md, harmonics): harm_wait at this value or below at a
 * period end arms (2), starts the measured period (1) or closes it (0). */
#define RATTLE_EST_HARM_ARM 2u

/* A plausible sample for a tracker whose acceptance limit is lim (speed_span + 1 while
 * tracking): within the speed range and within step_max of the previous sample. */
static inline bool rattle_est_plausible(const rattle_est_t *e, rattle_q16_t w, uint32_t lim)
{
    const uint32_t step = e->step_max;
    return (((uint32_t)w - (uint32_t)e->speed_min) < lim) &&
           ((((uint32_t)w - (uint32_t)e->prev) + step) <= (2u * step));
}

/* Bits of e->slow, the hot path's rarer per-sample work (one test per sample while it is 0):
 * the open period is an edge of a window (its demodulation running sums run_c, run_s), and the
 * measured cycle of the harmonics (harm 2: the four harmonic sums). */
#define RATTLE_EST_SLOW_EDGE 1u
#define RATTLE_EST_SLOW_HARM 2u

/* The running sums of a window edge's period: run_c, run_s += floor(sc / 2^15), floor(ss / 2^15)
 * for the demodulation sums sc, ss after the sample (Q15.16, < 2^58). */
static inline RATTLE_ALWAYS_INLINE void rattle_est_run_cs(rattle_est_t *e, int64_t sc, int64_t ss)
{
    e->run_c += rattle_asr64(sc, 15u);
    e->run_s += rattle_asr64(ss, 15u);
}

/* The hot path's step for a sample of the measured cycle (e->slow has RATTLE_EST_SLOW_HARM; the
 * sample is taken: e->phase is its phase, e->sum_c, e->sum_s hold it): the running sums if the
 * period is also a window edge (rattle_est_run_cs()), and x (sample - baseline, rad/s Q15.16)
 * into the four harmonic sums. */
void rattle_est_harm_take(rattle_est_t *e, int32_t x);

/* The per-sample step after the half-turn test (rattle_est_take()): the sample w's phase is
 * next (no half turn between it and the last sample's, or one already crossed by
 * rattle_est_half_turn()); add w and x = w - baseline demodulated at the firing order to the
 * block sums, and, in the rare periods that need them (e->slow), the running sums of the
 * demodulation sums or the harmonic sums.
 *
 * Every field is read from and written to the state itself (on a 32-bit target a load, two
 * adds and a store per 64-bit sum) rather than loaded into locals first and stored back, which
 * on a register-starved target spills and costs more than the samples themselves. The baseline
 * is 32-bit (Q10.22): one add per sample. Bit 31 of the phase is the half turn and bits 30 .. 20
 * the bin within it: in the second half turn the four demodulation sums hold their negated
 * values (estimator_track.c). The two rare parts share one test of e->slow; the common one of
 * them (a window edge, one period per engine cycle) inline. */
static inline RATTLE_ALWAYS_INLINE void rattle_est_take_at(rattle_est_t *e, rattle_q16_t w,
                                                           uint32_t next)
{
    const int16_t *const tab = rattle_est_sin_q15;
    const int16_t *const tab_cos = &rattle_est_sin_q15[RATTLE_EST_TABLE_COS];
    e->phase = next;
    /* base <= speed_max < 2^32 (Q10.22, kept there by the tracker) */
    const uint32_t base = e->base;
    const uint32_t base16 = base >> RATTLE_EST_BASE_SHIFT; /* Q15.16 */
    const int32_t x = w - (int32_t)base16;
    e->base = base + (uint32_t)e->base_step; /* two's complement: base += slope */
    /* bits 30 .. 20 of the phase: the bin within the half turn */
    const uint32_t bin = (next >> RATTLE_EST_TABLE_SHIFT) & ((RATTLE_EST_TABLE_BINS / 2u) - 1u);
    const int64_t sw = e->sum_w + w;
    e->sum_w = sw;
    e->run_w += sw;
    /* x cos, x sin exact (Q15.16 x Q1.15: |product| < 2^41), one multiply-accumulate each */
    const int64_t sc = e->sum_c + ((int64_t)x * tab_cos[bin]);
    e->sum_c = sc;
    const int64_t ss = e->sum_s + ((int64_t)x * tab[bin]);
    e->sum_s = ss;
    const uint32_t slow = e->slow;
    if (slow != 0u) {
        if (slow == RATTLE_EST_SLOW_EDGE) {
            /* the running sums in Q15.16 (floor of the partial sums): < 2^58 */
            rattle_est_run_cs(e, sc, ss);
        } else {
            rattle_est_harm_take(e, x); /* the measured cycle: out of line */
        }
    }
}

/* Take a plausible sample w into the open block (the hot path's run() per sample): advance the
 * phase (a half-turn crossing, out of line, may close the period), then rattle_est_take_at();
 * e->phase is the sample's phase. */
static inline RATTLE_ALWAYS_INLINE void rattle_est_take(rattle_est_t *e, rattle_q16_t w)
{
    e->prev = w;
    const uint32_t phase = e->phase;
    const uint32_t next = phase + e->dphi;
    if (((next ^ phase) & RATTLE_EST_HALF_TURN) != 0u) {
        rattle_est_half_turn(e, next); /* twice per period, out of line */
    }
    rattle_est_take_at(e, w, next);
}

/* A period of n samples closed with e->harm_wait <= RATTLE_EST_HARM_ARM: arm the measurement,
 * start the measured cycle (e->slow's RATTLE_EST_SLOW_HARM: the hot path adds its samples to the
 * harmonic sums), or add the period to it and, at its last, close it (the amplitudes
 * of 2 n_o and 3 n_o over its samples into e->harm_amp) and restart the countdown. */
void rattle_est_harm_step(rattle_est_t *e, uint32_t n);

/* The harmonics ratio h of the output (UQ4.12, rattle_est_out_t.harmonics) for a firing-order
 * amplitude dw (rad/s Q15.16): harm_amp / dw, saturating at RATTLE_EST_HARMONICS_MAX. */
uint16_t rattle_est_harm_ratio(const rattle_est_t *e, uint32_t dw);

/* Periods from a (re)start to the first armed measurement: the measured cycle is the last of
 * settling (the tracker has locked on), so the first output window has a measurement. */
uint32_t rattle_est_harm_first(const rattle_est_t *e);

#endif /* RATTLE_ESTIMATOR_INTERNAL_H */
