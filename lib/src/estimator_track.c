/* Streaming part of the estimator: the per-sample hot path (plausibility, phase accumulator,
 * demodulation), faults and resets, and the API; the per-period update is estimator_period.c,
 * the windows and the output estimator_window.c. */
#include "estimator_internal.h"

#include <stdbool.h>
#include <stddef.h>

#include "rattle/advanced/fix.h"

/* Stop tracking; the next plausible sample starts a new tracker. */
static void restart(rattle_est_t *e, rattle_est_state_t state)
{
    if (e->has_prev != 0u) {
        rattle_est_count(&e->counters.resets, 1u);
    }
    rattle_est_clear_block(e, rattle_est_block_n(e)); /* the open block's samples were accepted */
    e->has_prev = 0u;
    e->accept_lim = 0u; /* the hot path takes no sample until start() */
    e->blocks = 0u;
    e->periods = 0u;
    e->cycles = 0u;
    rattle_est_clear_windows(e);
    e->out_omega = 0;
    e->out_delta_omega = 0;
    e->out_quality = 0u;
    e->out_harmonics = 0u;
    e->harm = 0u;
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
    e->accept_lim = e->speed_span + 1u; /* speed_span < 2^26 */
    e->prev = w;
    e->dphi = rattle_est_dphi(e, w);
    e->phase = 0u;
    e->phase0 = 0u;
    e->base = (uint32_t)w << RATTLE_EST_BASE_SHIFT; /* w <= speed_max < 2^26 */
    e->base_step = 0;
    e->ring_head = 0u;
    e->cycles = 0u;
    e->cyc_n = 0u;
    e->cyc_sw = 0;
    e->slow = (uint8_t)RATTLE_EST_SLOW_EDGE; /* the first period starts the first one-cycle
                                                window */
    e->harm = 0u;
    e->harm_amp = 0;
    e->harm_wait = rattle_est_harm_first(e);
    rattle_est_clear_block(e, 0u);
    rattle_est_clear_windows(e);
    /* this sample (the block's first, phase = phase0): x = 0 adds nothing to the demodulation
     * sums; counted with its block */
    e->sum_w = (int64_t)w;
    e->run_w = (int64_t)w;
    e->t = 0u;
}

/* A sample the hot path did not take: the first plausible one after a reset starts the tracker,
 * any other is rejected. */
static void other_sample(rattle_est_t *e, rattle_q16_t w)
{
    if ((e->has_prev == 0u) && (((uint32_t)w - (uint32_t)e->speed_min) <= e->speed_span)) {
        start(e, w);
    } else {
        bad_sample(e, w);
    }
}

/* The hot path: consume the samples from s up to end (s < end) while they are plausible.
 * Returns where it stopped: end, or the sample it rejected, left to the caller.
 *
 * Per sample (rattle_est_take()): the plain sums of w and of x cos, x sin (x the sample minus the
 * baseline; the exact products, Q15.16 x Q1.15, one multiply-accumulate each), and the running sum
 * of w (sum over the block of the sums after each sample), from which the period end forms the
 * rising-edge weighted sums in closed form; the running sums of the two demodulation sums
 * (of their partial sums in Q15.16, floor(sum / 2^15)) only in a period that is an edge of a
 * window (e->slow's RATTLE_EST_SLOW_EDGE: one period of each engine cycle), the only periods
 * whose edge sums of them are used; in the harmonics' measured cycle (RATTLE_EST_SLOW_HARM) the
 * sample also goes to the harmonic sums (rattle_est_harm_take(), out of line). One test of
 * e->slow per sample covers both. Bit 31 of the phase is the half turn and bits 30 .. 20 the bin
 * within it, so the demodulation reads three quarters of a turn of the table (cos at a quarter turn
 * past sin): in the second half turn the four demodulation sums hold their negated values, negated
 * at each half-turn boundary (dphi < 2^30: a step crosses at most one) but the period end's, where
 * the period end takes them negated (and clears them).
 *
 * Written for the way it is fed (one CAN frame of a few samples per call). No sample counter:
 * the block's length follows from its phase (rattle_est_block_n()); the tracker's clock and the
 * sample counter advance by it at the block's end (rattle_est_period_end(),
 * rattle_est_clear_block()). */
static const rattle_q16_t *run(rattle_est_t *e, const rattle_q16_t *s, const rattle_q16_t *end)
{
    const rattle_q16_t *p = s;
    do {
        const rattle_q16_t w = *p;
        /* missing, low or high (or not tracking: accept_lim 0); or |w - prev| > step_max */
        if (!rattle_est_plausible(e, w, e->accept_lim)) {
            break;
        }
        rattle_est_take(e, w);
        p++;
    } while (p != end);
    return p;
}

rattle_err_t rattle_est_push(rattle_est_t *est, const rattle_q16_t *samples, uint32_t n)
{
    if ((est == NULL) || ((samples == NULL) && (n > 0u))) {
        return RATTLE_ERR_NULL;
    }
    if (n == 0u) {
        /* (samples may be NULL) */
        return (est->fs == 0u) ? RATTLE_ERR_STATE : RATTLE_OK;
    }
    const rattle_q16_t *p = samples;
    const rattle_q16_t *const end = &samples[n];
    do { /* bounded: every pass consumes at least one sample */
        /* the hot path; it stops at once unless tracking (accept_lim), so that the fast path
         * has no test of the state (has_prev, initialized) */
        p = run(est, p, end);
        if (p == end) {
            break;
        }
        if (est->fs == 0u) { /* zero unless initialized (as k_phase; a 16-bit load) */
            return RATTLE_ERR_STATE;
        }
        other_sample(est, *p); /* rejected, or the first after a reset */
        p++;
    } while (p != end);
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
    out->harmonics = valid ? est->out_harmonics : 0u;
    out->state = est->state;
    out->last_fault = est->last_fault;
    out->periods = est->periods;
    out->counters = est->counters;
    /* the current block's samples are counted when it closes */
    rattle_est_count(&out->counters.samples, rattle_est_block_n(est));
    return valid ? RATTLE_OK : RATTLE_ERR_NOT_READY;
}
