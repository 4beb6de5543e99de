/* The harmonics of the firing order (docs/estimator.md, harmonics): the amplitudes of the orders
 * 2 n_o and 3 n_o over one engine cycle every RATTLE_EST_HARM_PERIODS excitation periods, and
 * their acceleration relative to the firing order's, h = (2 dw_2 + 3 dw_3) / delta_omega, which
 * the report uses to flag a severity the single-order impact model cannot give (docs/physics.md,
 * "One order"). An engine cycle (cyl periods) is a whole period of every half order and of the
 * runout as well as of the harmonics, so the rectangle window of one cycle keeps them out of the
 * two bins (one period would not: a half order leaks into them).
 *
 * The hot path (estimator_track.c) carries the two extra bins only in the measured cycle: there
 * e->slow has RATTLE_EST_SLOW_HARM, and its one test of e->slow per sample (shared with the window
 * edges' running sums) sends each sample, once taken, to rattle_est_harm_take() here. */
#include "estimator_internal.h"

#include <stdbool.h>

#include "inline_hint.h"
#include "rattle/advanced/fix.h"

#define CNT_ONE ((int64_t)0x10000) /* one sample in the Q16 weight sums */

/* Add a sample of the measured cycle (x = sample - baseline, rad/s Q15.16, as the hot path
 * formed it; e->phase is the sample's phase) to the four harmonic sums. Sin and cos of a full-turn
 * bin b are two lookups without a sign, table[b] and table[b + RATTLE_EST_TABLE_COS] (the table
 * holds a turn and a quarter). */
void rattle_est_harm_take(rattle_est_t *e, int32_t x)
{
    if ((e->slow & RATTLE_EST_SLOW_EDGE) != 0u) {
        rattle_est_run_cs(e, e->sum_c, e->sum_s); /* also a window edge's period */
    }
    const int16_t *const tab = rattle_est_sin_q15;
    const int16_t *const tab_cos = &rattle_est_sin_q15[RATTLE_EST_TABLE_COS];
    /* x less the firing order of the last cycle (a cos phi + b sin phi): the samples of a period
     * do not cover its turn evenly (N samples, the first anywhere in the first dphi), so the
     * firing order would leak into the bins by ~1 / N of itself */
    const uint32_t phase = e->phase;
    const uint32_t b1 = phase >> RATTLE_EST_TABLE_SHIFT;
    const int64_t fit = ((int64_t)e->cyc_a[0] * tab_cos[b1]) + ((int64_t)e->cyc_b[0] * tab[b1]);
    /* |a|, |b| <= |x| range (< 2^26): the fit and the residual fit 32 bits */
    const int64_t fit16 = rattle_asr64(fit, 15u);
    const int32_t r = x - (int32_t)fit16;
    /* full-turn bins of 2 phi and 3 phi (the angles wrap modulo a turn) */
    const uint32_t b2 = (2u * phase) >> RATTLE_EST_TABLE_SHIFT;
    const uint32_t b3 = (3u * phase) >> RATTLE_EST_TABLE_SHIFT;
    e->h_sum[0] += (int64_t)r * tab_cos[b2];
    e->h_sum[1] += (int64_t)r * tab[b2];
    e->h_sum[2] += (int64_t)r * tab_cos[b3];
    e->h_sum[3] += (int64_t)r * tab[b3];
}

/* Amplitude of the phasor (2 sc / n, 2 ss / n) of a period's sums sc, ss (Q15.16 x Q1.15) over
 * its weight cnt (samples Q16): rad/s Q15.16. */
static uint32_t amplitude(int64_t sc, int64_t ss, int64_t cnt)
{
    const int64_t a = rattle_est_win_mean(2 * rattle_asr64(sc, 15u), cnt);
    const int64_t b = rattle_est_win_mean(2 * rattle_asr64(ss, 15u), cnt);
    /* |a|, |b| <= 2^31: a^2 + b^2 < 2^63 */
    const int64_t aa = a * a;
    const int64_t bb = b * b;
    return rattle_isqrt64((uint64_t)aa + (uint64_t)bb);
}

void rattle_est_harm_step(rattle_est_t *e, uint32_t n)
{
    if (e->harm_wait == RATTLE_EST_HARM_ARM) {
        /* armed: the period after the next is measured from its first sample on */
        e->harm = 1u;
        e->harm_wait = 1u;
    } else if (e->harm_wait == 1u) {
        e->harm = 2u; /* the engine cycle this sample opens is measured (e->slow) */
        e->h_sum[0] = 0;
        e->h_sum[1] = 0;
        e->h_sum[2] = 0;
        e->h_sum[3] = 0;
        e->harm_n = 0u;
        e->harm_left = e->cyl;
        e->harm_wait = 0u;
    } else {
        e->harm_n += n; /* < 16 x 2^16 */
        e->harm_left--;
        if (e->harm_left > 0u) {
            return; /* more periods of the cycle to measure */
        }
        /* the measured cycle closed: 2 dw_2 + 3 dw_3, each < 2^31 */
        const int64_t cnt = (int64_t)e->harm_n * CNT_ONE;
        const uint64_t d2 = amplitude(e->h_sum[0], e->h_sum[1], cnt);
        const uint64_t d3 = amplitude(e->h_sum[2], e->h_sum[3], cnt);
        const uint64_t amp = (2u * d2) + (3u * d3);
        e->harm_amp = (rattle_q16_t)((amp > (uint64_t)INT32_MAX) ? (uint64_t)INT32_MAX : amp);
        e->harm = 0u;
        /* the next measured cycle starts RATTLE_EST_HARM_PERIODS after this one started */
        e->harm_wait = RATTLE_EST_HARM_PERIODS - (uint32_t)e->cyl - 1u;
    }
}

uint16_t rattle_est_harm_ratio(const rattle_est_t *e, uint32_t dw)
{
    /* dw = 0 has no valid output (its quality is 0): any ratio, no division by 0 */
    const uint32_t d = (dw > 0u) ? dw : 1u;
    const uint64_t num = (uint64_t)(uint32_t)e->harm_amp << 12; /* UQ4.12 of the quotient */
    const uint64_t half = (uint64_t)d / 2u;                     /* rounded to nearest */
    const uint64_t q = rattle_est_udiv(num + half, d);
    return (q > RATTLE_EST_HARMONICS_MAX) ? (uint16_t)RATTLE_EST_HARMONICS_MAX : (uint16_t)q;
}

uint32_t rattle_est_harm_first(const rattle_est_t *e)
{
    /* measured from period W + 1 after the start for a countdown W (armed at the end of period
     * W - 1): the last engine cycle of settling, W = (settle_cycles - 1) cyl >= 2 */
    return ((uint32_t)e->settle_cycles - 1u) * e->cyl;
}
