/* Streaming part of the estimator: the per-sample hot path (plausibility, phase accumulator,
 * demodulation), the per-period tracker update, faults and the averaged output. */
#include "estimator_internal.h"

#define BASE_ONE   ((int64_t)1 << 32) /* Q16.16 -> Q16.48 */
#define BLOCKS_SAT 255u

static void inc_sat(uint32_t *c, uint32_t d)
{
    *c = (*c > UINT32_MAX - d) ? UINT32_MAX : *c + d;
}

/* angle per sample for a mean speed omega (rad/s Q16.16, 1 .. 1000 rad/s) */
static uint32_t dphi_of(const rattle_est_t *e, rattle_q16_t omega)
{
    const uint64_t d = ((uint64_t)(uint32_t)omega * e->k_phase + ((uint64_t)1 << 28)) >> 29;
    return (uint32_t)d;
}

static void clear_block(rattle_est_t *e)
{
    e->sum_x = 0;
    e->sum_xc = 0;
    e->sum_xs = 0;
    e->sum_xx = 0;
    e->sum_px = 0;
    e->n = 0u;
}

static void clear_window(rattle_est_t *e)
{
    e->win_amp = 0;
    e->win_mean = 0;
    e->win_quality = 0u;
    e->win_count = 0u;
}

/* Stop tracking; the next plausible sample starts a new tracker. */
static void restart(rattle_est_t *e, rattle_est_state_t state)
{
    if (e->has_prev) {
        inc_sat(&e->counters.resets, 1u);
    }
    e->has_prev = 0u;
    e->blocks = 0u;
    e->periods = 0u;
    clear_block(e);
    clear_window(e);
    e->out_omega = 0;
    e->out_delta_omega = 0;
    e->out_quality = 0u;
    e->state = (uint8_t)state;
}

static void fault(rattle_est_t *e, rattle_est_fault_t why)
{
    e->last_fault = (uint8_t)why;
    restart(e, (why == RATTLE_EST_FAULT_MISSING || why == RATTLE_EST_FAULT_GAP)
                   ? RATTLE_EST_GAP
                   : RATTLE_EST_IMPLAUSIBLE);
}

/* Classify, count and act on a sample the hot path rejected (or the first one after a reset). */
static void bad_sample(rattle_est_t *e, rattle_q16_t w)
{
    if (w == RATTLE_SAMPLE_MISSING) {
        inc_sat(&e->counters.missing, 1u);
        /* a run of missing samples is one gap event */
        if (!(e->last_fault == (uint8_t)RATTLE_EST_FAULT_MISSING && !e->has_prev)) {
            inc_sat(&e->counters.gap_events, 1u);
        }
        fault(e, RATTLE_EST_FAULT_MISSING);
    } else if (w < e->speed_min) {
        inc_sat(&e->counters.low, 1u);
        fault(e, RATTLE_EST_FAULT_LOW);
    } else if ((uint32_t)(w - e->speed_min) > e->speed_span) {
        inc_sat(&e->counters.high, 1u);
        fault(e, RATTLE_EST_FAULT_HIGH);
    } else {
        inc_sat(&e->counters.step, 1u);
        fault(e, RATTLE_EST_FAULT_STEP);
    }
}

/* First plausible sample after a reset: phase 0, baseline = this sample, period from its speed. */
static void start(rattle_est_t *e, rattle_q16_t w)
{
    e->has_prev = 1u;
    e->prev = w;
    e->mean1 = w;
    e->mean2 = w;
    e->n1 = 0u;
    e->n2 = 0u;
    e->dphi = dphi_of(e, w);
    e->phase = 0u;
    e->phase0 = 0u;
    e->base0 = (int64_t)w * BASE_ONE;
    e->base = e->base0;
    e->base_step = 0;
    clear_block(e);
    e->n = 1u; /* this sample: x = 0, adds nothing to the sums */
    inc_sat(&e->counters.samples, 1u);
}

static void publish(rattle_est_t *e)
{
    const int64_t k = (int64_t)e->win_count;
    e->out_omega = (rattle_q16_t)((e->win_mean + k / 2) / k);
    e->out_delta_omega = (rattle_q16_t)((e->win_amp + k / 2) / k);
    e->out_quality = (uint16_t)((e->win_quality + (uint32_t)k / 2u) / (uint32_t)k);
    e->state = (uint8_t)RATTLE_EST_VALID;
    inc_sat(&e->counters.outputs, 1u);
    clear_window(e);
}

/* Predict the next period's mean speed and slope from the last two block means, and set the
 * next block's phase increment and baseline. */
static void predict(rattle_est_t *e)
{
    const int64_t lo = (int64_t)e->speed_min * BASE_ONE;
    const int64_t hi = ((int64_t)e->speed_min + (int64_t)e->speed_span) * BASE_ONE;
    /* slope between the last two block centres, smoothed (gain 1/4): extrapolating the raw
     * difference would amplify alternating tracking errors (loop unstable for large dw/omega).
     * Block 1 ran on the first sample's speed, so slopes start from block 3. */
    if (e->blocks >= 3u) {
        const int64_t raw = ((int64_t)e->mean1 - (int64_t)e->mean2) * (2 * BASE_ONE) /
                            ((int64_t)e->n1 + (int64_t)e->n2);
        e->slope = (e->blocks == 3u) ? raw : e->slope + (raw - e->slope) / 2;
    } else {
        e->slope = 0;
    }
    int64_t slope = e->slope; /* Q16.48 per sample */
    int64_t pred = (int64_t)e->mean1 * BASE_ONE + slope * (int64_t)e->n1;
    pred = (pred < lo) ? lo : ((pred > hi) ? hi : pred);
    e->dphi = dphi_of(e, (rattle_q16_t)(pred / BASE_ONE));
    const int64_t n_next = (int64_t)((((uint64_t)1 << 32) + e->dphi / 2u) / e->dphi);
    int64_t base0 = pred - slope * (n_next - 1) / 2;
    const int64_t base_end = base0 + slope * n_next;
    /* keep the baseline inside [0, speed_max] so that |x| < 2^26 in the hot path */
    if (base0 < 0 || base0 > hi || base_end < 0 || base_end > hi) {
        slope = 0;
        base0 = pred;
    }
    e->base0 = base0;
    e->base = base0;
    e->base_step = slope;
}

/* The phase wrapped: close the block (e->sum_*, e->n), update tracker and output. */
static void block_end(rattle_est_t *e)
{
    const rattle_est_block_t blk = {e->n,      e->phase0, e->dphi,   e->sum_x, e->sum_xc,
                                    e->sum_xs, e->sum_xx, e->sum_px, e->base0, e->base_step};
    rattle_q16_t mean = e->mean1;
    rattle_q16_t amp = 0;
    uint16_t quality = 0u;
    const int ok = rattle_est_fit_block(&blk, &mean, &amp, &quality);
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
        clear_window(e);
    } else if (e->blocks < BLOCKS_SAT) {
        e->blocks++;
    }
    predict(e);
    clear_block(e);
    if (ok && e->blocks > e->settle_periods) {
        e->win_amp += amp;
        e->win_mean += mean;
        e->win_quality += quality;
        e->win_count++;
        if (e->win_count >= e->avg_periods) {
            publish(e);
        }
    }
}

/* The hot path: consume samples while they are plausible. Returns how many were consumed; the
 * sample at the returned index (if < n) was rejected and is left to the caller. */
static uint32_t run(rattle_est_t *e, const rattle_q16_t *s, uint32_t n)
{
    const uint32_t lo = (uint32_t)e->speed_min;
    const uint32_t span = e->speed_span;
    const uint32_t step = e->step_max;
    const uint32_t step2 = 2u * step;
    const int16_t *const tab = rattle_est_sin_q15;
    int64_t sx = e->sum_x;
    int64_t sxc = e->sum_xc;
    int64_t sxs = e->sum_xs;
    uint64_t sxx = e->sum_xx;
    int64_t spx = e->sum_px;
    int64_t base = e->base;
    int64_t dbase = e->base_step;
    uint32_t ph = e->phase;
    uint32_t dphi = e->dphi;
    uint32_t cnt0 = e->n;              /* samples of the current block before this call */
    const rattle_q16_t *blk_start = s; /* the block's first sample in this call */
    rattle_q16_t prev = e->prev;
    const rattle_q16_t *p = s;
    const rattle_q16_t *const end = s + n;
    for (; p != end; p++) {
        const rattle_q16_t w = *p;
        if ((uint32_t)w - lo > span) {
            break; /* missing, low or high */
        }
        if ((uint32_t)(w - prev) + step > step2) {
            break; /* |w - prev| > step_max */
        }
        prev = w;
        const uint32_t next = ph + dphi;
        if (next < ph) {
            /* phase wrapped: this sample opens the next period */
            e->sum_x = sx;
            e->sum_xc = sxc;
            e->sum_xs = sxs;
            e->sum_xx = sxx;
            e->sum_px = spx;
            e->n = cnt0 + (uint32_t)(p - blk_start);
            block_end(e);
            e->phase0 = next;
            sx = 0;
            sxc = 0;
            sxs = 0;
            sxx = 0;
            spx = 0;
            cnt0 = 0u;
            blk_start = p;
            base = e->base;
            dbase = e->base_step;
            dphi = e->dphi;
        }
        ph = next;
        /* base >= 0 (predict() keeps it in [0, speed_max]) so the shift is a floor */
        const int32_t x = w - (int32_t)(base >> 32);
        base += dbase;
        const uint32_t bin = ph >> RATTLE_EST_TABLE_SHIFT;
        const int32_t sn = tab[bin];
        const int32_t cs = tab[bin + RATTLE_EST_TABLE_COS];
        sx += x;
        spx += sx;
        sxc += (int64_t)x * cs;
        sxs += (int64_t)x * sn;
        sxx += (uint64_t)((int64_t)x * x) >> 6;
    }
    e->sum_x = sx;
    e->sum_xc = sxc;
    e->sum_xs = sxs;
    e->sum_xx = sxx;
    e->sum_px = spx;
    e->base = base;
    e->phase = ph;
    e->n = cnt0 + (uint32_t)(p - blk_start);
    e->prev = prev;
    const uint32_t used = (uint32_t)(p - s);
    inc_sat(&e->counters.samples, used);
    return used;
}

rattle_err_t rattle_est_push(rattle_est_t *est, const rattle_q16_t *samples, uint32_t n)
{
    if (!est || (!samples && n > 0u)) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    uint32_t i = 0u;
    while (i < n) { /* bounded: every pass consumes at least one sample */
        const rattle_q16_t w = samples[i];
        if (!est->has_prev) {
            if ((uint32_t)w - (uint32_t)est->speed_min > est->speed_span) {
                bad_sample(est, w);
            } else {
                start(est, w);
            }
            i++;
            continue;
        }
        i += run(est, samples + i, n - i);
        if (i < n) {
            bad_sample(est, samples[i]);
            i++;
        }
    }
    return RATTLE_OK;
}

rattle_err_t rattle_est_gap(rattle_est_t *est, uint32_t n_missing)
{
    if (!est) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    if (n_missing == 0u) {
        return RATTLE_OK;
    }
    inc_sat(&est->counters.missing, n_missing);
    inc_sat(&est->counters.gap_events, 1u);
    fault(est, RATTLE_EST_FAULT_GAP);
    return RATTLE_OK;
}

rattle_err_t rattle_est_reset(rattle_est_t *est)
{
    if (!est) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    inc_sat(&est->counters.resets, est->has_prev ? 0u : 1u);
    restart(est, RATTLE_EST_SETTLING);
    return RATTLE_OK;
}

rattle_err_t rattle_est_get(const rattle_est_t *est, rattle_est_out_t *out)
{
    if (!est || !out) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    const int valid = est->state == (uint8_t)RATTLE_EST_VALID;
    out->omega_m = valid ? est->out_omega : 0;
    out->delta_omega = valid ? est->out_delta_omega : 0;
    out->quality = valid ? est->out_quality : 0u;
    out->state = est->state;
    out->last_fault = est->last_fault;
    out->periods = est->periods;
    out->counters = est->counters;
    return valid ? RATTLE_OK : RATTLE_ERR_NOT_READY;
}
