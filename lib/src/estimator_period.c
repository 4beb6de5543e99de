/* Per-period part of the estimator's streaming side: at each wrap of the excitation phase, fit
 * the closed block (estimator_fit.c), update the tracker (mean, smoothed slope, next phase
 * increment and baseline) and the averaged output; plus the small helpers shared with the hot
 * path. Kept in its own translation unit so that the compiler cannot inline this cold path into
 * the per-sample loop of estimator_track.c (measured: inlined, it made gcc spill loop
 * registers, 41 instead of 39 instructions per sample). */
#include "estimator_internal.h"

#include <stdbool.h>

#define BASE_ONE   ((int64_t)0x100000000LL) /* 2^32: Q16.16 -> Q16.48 */
#define BLOCKS_SAT 255u

void rattle_est_count(uint32_t *c, uint32_t d)
{
    *c = (*c > (UINT32_MAX - d)) ? UINT32_MAX : (*c + d);
}

static int64_t clamp_range(int64_t v, int64_t lo, int64_t hi)
{
    return (v < lo) ? lo : ((v > hi) ? hi : v);
}

static int64_t clamp_mag(int64_t v, int64_t lim)
{
    return clamp_range(v, -lim, lim);
}

/* angle per sample for a mean speed omega (rad/s Q16.16, 1 .. 1000 rad/s), below a quarter turn:
 * rattle_est_check() admits speed_max up to dphi = 2^30 + 0.5 before rounding, and the hot path
 * needs every step to cross at most one quadrant boundary (4 or more samples per period) */
uint32_t rattle_est_dphi(const rattle_est_t *e, rattle_q16_t omega)
{
    const uint64_t d = (((uint64_t)(uint32_t)omega * e->k_phase) + ((uint64_t)1u << 28)) >> 29;
    return (d > RATTLE_EST_DPHI_MAX) ? RATTLE_EST_DPHI_MAX : (uint32_t)d;
}

void rattle_est_clear_block(rattle_est_t *e)
{
    e->sum_x = 0;
    e->sum_xc = 0;
    e->sum_xs = 0;
    e->sum_xx = 0;
    e->sum_px = 0;
    e->n = 0u;
}

void rattle_est_clear_window(rattle_est_t *e)
{
    e->win_amp = 0;
    e->win_mean = 0;
    e->win_quality = 0u;
    e->win_count = 0u;
}

/* a / d truncated toward zero, as C's division; d >= 1 (rattle_est_udiv(): no 64-bit division
 * helper for d <= 65535) */
static int64_t sdiv(int64_t a, uint32_t d)
{
    const int64_t q = (int64_t)rattle_est_udiv((a >= 0) ? (uint64_t)a : (uint64_t)(-a), d);
    return (a >= 0) ? q : -q;
}

static void publish(rattle_est_t *e)
{
    const int64_t k = (int64_t)e->win_count;
    /* The fitted mean of plausible samples can leave the plausible range by rounding (found by
     * fuzz_estimator: speed_min - 1 LSB on a 2 rad/s span); the output is held inside it. */
    const int64_t lo = (int64_t)e->speed_min;
    const int64_t hi = lo + (int64_t)e->speed_span;
    e->out_omega = (rattle_q16_t)clamp_range(sdiv(e->win_mean + (k / 2), e->win_count), lo, hi);
    e->out_delta_omega = (rattle_q16_t)sdiv(e->win_amp + (k / 2), e->win_count);
    e->out_quality = (uint16_t)((e->win_quality + ((uint32_t)k / 2u)) / (uint32_t)k);
    e->state = (uint8_t)RATTLE_EST_VALID;
    rattle_est_count(&e->counters.outputs, 1u);
    rattle_est_clear_window(e);
}

/* Predict the next period's mean speed and slope from the last two block means, and set the
 * next block's phase increment and baseline. */
static void predict(rattle_est_t *e)
{
    const int64_t lo = (int64_t)e->speed_min * BASE_ONE;
    const int64_t hi = ((int64_t)e->speed_min + (int64_t)e->speed_span) * BASE_ONE;
    /* slope between the last two block centres, smoothed (gain 1/2): extrapolating the raw
     * difference would amplify alternating tracking errors (loop unstable for large dw/omega).
     * Block 1 ran on the first sample's speed, so slopes start from block 3. */
    if (e->blocks >= 3u) {
        const int64_t raw =
            sdiv(((int64_t)e->mean1 - (int64_t)e->mean2) * (2 * BASE_ONE), e->n1 + e->n2);
        e->slope = (e->blocks == 3u) ? raw : (e->slope + ((raw - e->slope) / 2));
    } else {
        e->slope = 0;
    }
    /* physical bound: the mean cannot move by more than the speed span within one block (this
     * also keeps every product below far from overflow) */
    const int64_t span = hi - lo;
    e->slope = clamp_mag(e->slope, sdiv(span, (e->n1 > 0u) ? e->n1 : 1u));
    int64_t slope = e->slope; /* Q16.48 per sample */
    int64_t pred = ((int64_t)e->mean1 * BASE_ONE) + (slope * (int64_t)e->n1);
    pred = clamp_range(pred, lo, hi);
    e->dphi = rattle_est_dphi(e, (rattle_q16_t)(pred / BASE_ONE));
    /* round(2^32 / dphi) in 32-bit divisions: 2^32 + dphi/2 = (2^32 - 1) + 1 + dphi/2 */
    const uint32_t q0 = UINT32_MAX / e->dphi;
    const uint32_t r0 = UINT32_MAX - (q0 * e->dphi); /* < dphi < 2^30: r0 + 1 + dphi/2 fits */
    const uint32_t n_next32 = q0 + ((r0 + 1u + (e->dphi / 2u)) / e->dphi);
    const int64_t n_next = (int64_t)n_next32;
    slope = clamp_mag(slope, sdiv(span, n_next32));
    int64_t base0 = pred - slope * (n_next - 1) / 2;
    const int64_t base_end = base0 + (slope * n_next);
    /* keep the baseline inside [0, speed_max] so that |x| < 2^26 in the hot path */
    if ((base0 < 0) || (base0 > hi) || (base_end < 0) || (base_end > hi)) {
        slope = 0;
        base0 = pred;
    }
    e->base0 = base0;
    e->base = base0;
    e->base_step = slope;
}

/* The phase wrapped: close the block (e->sum_*, e->n), update tracker and output. */
void rattle_est_period_end(rattle_est_t *e)
{
    const rattle_est_block_t blk = {e->n,      e->phase0, e->dphi,   e->sum_x, e->sum_xc,
                                    e->sum_xs, e->sum_xx, e->sum_px, e->base0, e->base_step};
    rattle_q16_t mean = e->mean1;
    rattle_q16_t amp = 0;
    uint16_t quality = 0u;
    const bool ok = rattle_est_fit_block(&blk, &mean, &amp, &quality) != 0;
    e->mean2 = e->mean1;
    e->n2 = e->n1;
    e->mean1 = mean;
    e->n1 = e->n;
    if (e->periods < UINT32_MAX) {
        e->periods++;
    }
    if (!ok) {
        /* cannot happen for a configuration that passed rattle_est_check(); settle again */
        e->blocks = 0u;
        rattle_est_clear_window(e);
    } else if (e->blocks < BLOCKS_SAT) {
        e->blocks++;
    } else {
        /* nothing: the block count saturates */
    }
    predict(e);
    rattle_est_clear_block(e);
    if (ok && (e->blocks > e->settle_periods)) {
        e->win_amp += amp;
        e->win_mean += mean;
        e->win_quality += quality;
        e->win_count++;
        if (e->win_count >= e->avg_periods) {
            publish(e);
        }
    }
}
