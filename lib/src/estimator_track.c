/* Streaming part of the estimator: the per-sample hot path (plausibility, phase accumulator,
 * demodulation), faults and resets, and the API; the per-period update is estimator_period.c,
 * the windows and the output estimator_window.c. */
#include "estimator_internal.h"

#include <stdbool.h>
#include <stddef.h>

#include "rattle/advanced/fix.h"

#define BASE_ONE ((int64_t)0x100000000LL) /* 2^32: Q16.16 -> Q16.48 */

/* Stop tracking; the next plausible sample starts a new tracker. */
static void restart(rattle_est_t *e, rattle_est_state_t state)
{
    if (e->has_prev != 0u) {
        rattle_est_count(&e->counters.resets, 1u);
    }
    e->has_prev = 0u;
    e->blocks = 0u;
    e->periods = 0u;
    e->cycles = 0u;
    rattle_est_clear_block(e);
    rattle_est_clear_windows(e);
    e->out_omega = 0;
    e->out_delta_omega = 0;
    e->out_quality = 0u;
    e->state = (uint8_t)state;
}

static void fault(rattle_est_t *e, rattle_est_fault_t why)
{
    e->last_fault = (uint8_t)why;
    restart(e, ((why == RATTLE_EST_FAULT_MISSING) || (why == RATTLE_EST_FAULT_GAP))
                   ? RATTLE_EST_GAP
                   : RATTLE_EST_IMPLAUSIBLE);
}

/* Classify, count and act on a sample the hot path rejected (or the first one after a reset). */
static void bad_sample(rattle_est_t *e, rattle_q16_t w)
{
    if (w == RATTLE_SAMPLE_MISSING) {
        rattle_est_count(&e->counters.missing, 1u);
        /* a run of missing samples is one gap event */
        if (!((e->last_fault == (uint8_t)RATTLE_EST_FAULT_MISSING) && (e->has_prev == 0u))) {
            rattle_est_count(&e->counters.gap_events, 1u);
        }
        fault(e, RATTLE_EST_FAULT_MISSING);
    } else if (w < e->speed_min) {
        rattle_est_count(&e->counters.low, 1u);
        fault(e, RATTLE_EST_FAULT_LOW);
    } else if (((uint32_t)w - (uint32_t)e->speed_min) > e->speed_span) {
        rattle_est_count(&e->counters.high, 1u);
        fault(e, RATTLE_EST_FAULT_HIGH);
    } else {
        rattle_est_count(&e->counters.step, 1u);
        fault(e, RATTLE_EST_FAULT_STEP);
    }
}

/* First plausible sample after a reset: phase 0, baseline = this sample, period from its speed. */
static void start(rattle_est_t *e, rattle_q16_t w)
{
    e->has_prev = 1u;
    e->prev = w;
    e->dphi = rattle_est_dphi(e, w);
    e->phase = 0u;
    e->phase0 = 0u;
    e->base = (int64_t)w * BASE_ONE;
    e->base_step = 0;
    e->ring_head = 0u;
    e->cycles = 0u;
    rattle_est_clear_block(e);
    rattle_est_clear_windows(e);
    /* this sample: x = 0 adds nothing to the demodulation sums */
    e->sum_w = (int64_t)w;
    e->run_w = (int64_t)w;
    e->n = 1u;
    e->t = 1u;
    rattle_est_count(&e->counters.samples, 1u);
}

/* Write the hot loop's block sums and baseline back to the state. */
static inline void store_block(rattle_est_t *e, int64_t sw, int64_t rw, int64_t sc, int64_t ss,
                               int64_t rc, int64_t rs, int64_t base)
{
    e->sum_w = sw;
    e->run_w = rw;
    e->sum_c = sc;
    e->sum_s = ss;
    e->run_c = rc;
    e->run_s = rs;
    e->base = base;
}

/* The hot path: consume samples while they are plausible. Returns how many were consumed; the
 * sample at the returned index (if < n) was rejected and is left to the caller.
 *
 * Per sample: the plain sums of w and of y = floor(x cos / 2^15), floor(x sin / 2^15) (x the
 * sample minus the baseline), and the running sums of each (sum over the block of the sums after
 * each sample), from which the period end forms the rising-edge weighted sums in closed form.
 * The phase runs as a half-turn bit and the angle within the half turn (2^32 per half turn), so
 * the demodulation needs a table of three quarters of a turn only (cos at a quarter turn past
 * sin): in the second half turn the four demodulation sums hold their negated values, negated at
 * each half-turn boundary; after the second (the period end) they are the true sums again. */
static uint32_t run(rattle_est_t *e, const rattle_q16_t *s, uint32_t n)
{
    const uint32_t lo = (uint32_t)e->speed_min;
    const uint32_t span = e->speed_span;
    const uint32_t step = e->step_max;
    const uint32_t step2 = 2u * step;
    const int16_t *const tab = rattle_est_sin_q15;
    int64_t sw = e->sum_w;
    int64_t rw = e->run_w;
    int64_t sc = e->sum_c;
    int64_t ss = e->sum_s;
    int64_t rc = e->run_c;
    int64_t rs = e->run_s;
    int64_t base = e->base;
    int64_t dbase = e->base_step;
    uint32_t half = e->phase >> 31;
    uint32_t th = e->phase << 1; /* angle within the half turn, 2^32 per half turn */
    uint32_t dth = e->dphi << 1; /* dphi < 2^30 (rattle_est_dphi()): never 0, one crossing */
    /* samples of the current block = cnt0 + i (mod 2^32): the block's samples before this call,
     * then 0 - i at the sample i that opens a new block; the same for the tracker's clock */
    uint32_t cnt0 = e->n;
    const uint32_t t0 = e->t;
    rattle_q16_t prev = e->prev;
    uint32_t i = 0u;
    for (; i < n; i++) {
        const rattle_q16_t w = s[i];
        /* missing, low or high; or |w - prev| > step_max */
        if ((((uint32_t)w - lo) > span) || ((((uint32_t)w - (uint32_t)prev) + step) > step2)) {
            break;
        }
        prev = w;
        const uint32_t next = th + dth;
        if (next < th) {
            /* crossed into the other half turn: the table's sin and cos change sign */
            sc = -sc;
            ss = -ss;
            rc = -rc;
            rs = -rs;
            half ^= 1u;
            if (half == 0u) {
                /* phase wrapped: this sample opens the next period */
                store_block(e, sw, rw, sc, ss, rc, rs, base);
                e->n = cnt0 + i;
                e->t = t0 + i;
                rattle_est_period_end(e);
                e->phase0 = next >> 1;
                sw = 0;
                rw = 0;
                sc = 0;
                ss = 0;
                rc = 0;
                rs = 0;
                cnt0 = 0u - i;
                base = e->base;
                dbase = e->base_step;
                dth = e->dphi << 1;
            }
        }
        th = next;
        /* base >= 0 (the tracker keeps it in [0, speed_max]) so the shift is a floor */
        const int32_t x = w - (int32_t)rattle_asr64(base, RATTLE_EST_BASE_FRAC - 16u);
        base += dbase;
        /* the top RATTLE_EST_TABLE_QBITS bits of th: 32 - QBITS = RATTLE_EST_TABLE_SHIFT + 1 */
        const uint32_t bin = th >> (RATTLE_EST_TABLE_SHIFT + 1u);
        const int32_t sn = tab[bin];
        const int32_t cs = tab[bin + RATTLE_EST_TABLE_COS];
        sw += w;
        rw += sw;
        sc += rattle_asr64((int64_t)x * cs, 15u);
        ss += rattle_asr64((int64_t)x * sn, 15u);
        rc += sc;
        rs += ss;
    }
    store_block(e, sw, rw, sc, ss, rc, rs, base);
    e->phase = (half << 31) | (th >> 1);
    e->n = cnt0 + i;
    e->t = t0 + i;
    e->prev = prev;
    rattle_est_count(&e->counters.samples, i);
    return i;
}

rattle_err_t rattle_est_push(rattle_est_t *est, const rattle_q16_t *samples, uint32_t n)
{
    if ((est == NULL) || ((samples == NULL) && (n > 0u))) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    uint32_t i = 0u;
    while (i < n) { /* bounded: every pass consumes at least one sample */
        const rattle_q16_t w = samples[i];
        if (est->has_prev == 0u) {
            if (((uint32_t)w - (uint32_t)est->speed_min) > est->speed_span) {
                bad_sample(est, w);
            } else {
                start(est, w);
            }
            i++;
            continue;
        }
        i += run(est, &samples[i], n - i);
        if (i < n) {
            bad_sample(est, samples[i]);
            i++;
        }
    }
    return RATTLE_OK;
}

rattle_err_t rattle_est_gap(rattle_est_t *est, uint32_t n_missing)
{
    if (est == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    if (n_missing == 0u) {
        return RATTLE_OK;
    }
    rattle_est_count(&est->counters.missing, n_missing);
    rattle_est_count(&est->counters.gap_events, 1u);
    fault(est, RATTLE_EST_FAULT_GAP);
    return RATTLE_OK;
}

rattle_err_t rattle_est_reset(rattle_est_t *est)
{
    if (est == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    rattle_est_count(&est->counters.resets, (est->has_prev != 0u) ? 0u : 1u);
    restart(est, RATTLE_EST_SETTLING);
    return RATTLE_OK;
}

rattle_err_t rattle_est_get(const rattle_est_t *est, rattle_est_out_t *out)
{
    if ((est == NULL) || (out == NULL)) {
        return RATTLE_ERR_NULL;
    }
    if (est->k_phase == 0u) {
        return RATTLE_ERR_STATE;
    }
    const bool valid = est->state == (uint8_t)RATTLE_EST_VALID;
    const bool judged = valid || (est->state == (uint8_t)RATTLE_EST_UNEXPLAINED);
    out->omega_m = valid ? est->out_omega : 0;
    out->delta_omega = valid ? est->out_delta_omega : 0;
    out->quality = judged ? est->out_quality : 0u;
    out->state = est->state;
    out->last_fault = est->last_fault;
    out->periods = est->periods;
    out->counters = est->counters;
    return valid ? RATTLE_OK : RATTLE_ERR_NOT_READY;
}
