/* Per-period part of the estimator's streaming side: at each wrap of the excitation phase, form
 * the closed period's plain and rising-edge sums, feed the tracker's ring and the windows
 * (estimator_window.c), and predict the next period (phase increment, baseline slope); plus the
 * small helpers shared with the hot path. Kept in its own translation unit so that the compiler
 * cannot inline this cold path into the per-sample loop of estimator_track.c (inlined, it makes
 * gcc spill loop registers). */
#include "estimator_internal.h"

#include <stdbool.h>

#include "inline_hint.h"

#define BASE_ONE ((int64_t)0x100000000LL) /* 2^32: Q15.16 -> Q16.48 */
#define CNT_ONE  ((int64_t)0x10000)       /* one sample in the Q16 weight sums */

static int64_t clamp_range(int64_t v, int64_t lo, int64_t hi)
{
    return (v < lo) ? lo : ((v > hi) ? hi : v);
}

uint32_t rattle_est_dphi(const rattle_est_t *e, rattle_q16_t omega)
{
    return rattle_est_dphi_of(e->k_phase, omega);
}

uint32_t rattle_est_block_n(const rattle_est_t *e)
{
    /* dphi >= 1 while tracking (rattle_est_dphi() of a speed >= 1 rad/s) */
    return (e->has_prev != 0u) ? (((e->phase - e->phase0) / e->dphi) + 1u) : 0u;
}

/* rattle_est_clear_block(), inline in the period end */
static inline RATTLE_ALWAYS_INLINE void clear_block(rattle_est_t *e, uint32_t n)
{
    rattle_est_count(&e->counters.samples, n); /* the block's samples were accepted */
    e->sum_w = 0;
    e->run_w = 0;
    e->sum_c = 0;
    e->sum_s = 0;
    e->run_c = 0;
    e->run_s = 0;
}

void rattle_est_clear_block(rattle_est_t *e, uint32_t n)
{
    clear_block(e, n);
}

int64_t rattle_est_mulshr32(int64_t b, uint32_t a)
{
    /* b = hi 2^32 + lo with lo unsigned: b a / 2^32 = hi a + lo a / 2^32; |hi| < 2^30 */
    const int64_t hi = rattle_asr64(b, 32u);
    const uint64_t lo = (uint64_t)b & 0xFFFFFFFFu;
    return (hi * (int64_t)a) + (int64_t)((lo * a) >> 32);
}

/* rising-edge sum of y over the block: sum_k (phase0 + k dphi) / 2^32 y_k, from the plain sum
 * sum_y and the running sum run_y (sum_k k y_k = n sum_y - run_y) */
static int64_t edge_sum(const rattle_est_t *e, uint32_t n, int64_t sum_y, int64_t run_y)
{
    const int64_t k_y = ((int64_t)n * sum_y) - run_y;
    return rattle_est_mulshr32(sum_y, e->phase0) + rattle_est_mulshr32(k_y, e->dphi);
}

/* ring slot `lag` periods before slot `newest` (lag < RATTLE_EST_RING_LEN: at most
 * max(cyl, 2 ceil(cyl / 2)) <= 16) */
static inline uint32_t ring_back(uint32_t newest, uint32_t lag)
{
    uint32_t slot = newest - lag; /* modulo 2^32, then modulo the ring */
    if (newest < lag) {
        slot += RATTLE_EST_RING_LEN;
    }
    return slot;
}

/* The tracker's mean over the last engine cycle: the ring's last cyl + 1 periods (their sums
 * kept in e->cyc_sw, e->cyc_n as periods enter and leave) with the windows' linear edges, or the
 * plain mean of the periods so far while there are fewer; r0 is the newest period. Returns the
 * mean (rad/s Q15.16). */
static rattle_q16_t cycle_mean(const rattle_est_t *e, uint32_t newest)
{
    const rattle_est_ring_t *r0 = &e->ring[newest];
    const uint32_t len = (uint32_t)e->cyl + 1u;
    int64_t sum = e->cyc_sw;
    int64_t cnt = (int64_t)e->cyc_n * CNT_ONE;
    if (e->blocks >= len) {
        /* the newest period's falling edge (weight 1 - rising), the oldest's rising edge */
        const rattle_est_ring_t *rl = &e->ring[ring_back(newest, len - 1u)];
        cnt += (rl->ne - ((int64_t)rl->n * CNT_ONE)) - r0->ne;
        sum += (rl->swe - rl->sw) - r0->swe;
    }
    return rattle_est_win_mean(sum, cnt);
}

/* slope between two cycle means (rad/s Q15.16) dt half samples apart: rad/s per sample Q16.48
 * (|slope| < 2^61), not yet held to the span (slope_clamp()); 0 unless 0 < dt < 2^31 */
static int64_t slope_of(rattle_q16_t m_new, rattle_q16_t m_old, uint32_t dt)
{
    if ((dt == 0u) || (dt >= 0x80000000u)) {
        return 0;
    }
    /* Q15.16 << 33 per half sample = Q16.48 per sample; |dm| < 2^27 */
    const int64_t dm = (int64_t)m_new - (int64_t)m_old;
    return rattle_est_sdiv32(dm * ((int64_t)2 * BASE_ONE), dt);
}

/* A slope s (Q16.48 per sample, |s| < 2^61) held to +-span48 / n (the speed span over the n >= 1
 * samples of the tracker's cycle). The test compares |s| n with the span in units of 2^20 (no
 * division; the products stay below 2^62), so the bound engages within 2^-17 of its exact
 * place; only a slope beyond it costs the division. */
static int64_t slope_clamp(int64_t s, uint32_t n, int64_t span48)
{
    const uint64_t mag = (s >= 0) ? (uint64_t)s : (uint64_t)(-s);
    if (((mag >> 20) * n) <= ((uint64_t)span48 >> 20)) {
        return s;
    }
    const int64_t lim = rattle_est_sdiv(span48, n);
    return (s >= 0) ? lim : -lim;
}

/* The curvature k2 (Q16.48 per half sample^2 x 4) held so that its term k2 dd / 4 stays
 * within the span (Q16.48). A curvature whose term is within it is kept as it is, found without
 * a division when the product is small enough to compare directly (both factors below 2^31: the
 * product is exact), the usual case; otherwise |k2| <= floor(4 span / (dd + 1)). */
static int64_t curv_clamp(int64_t k2, uint64_t dd, int64_t span48)
{
    const uint64_t span4 = (uint64_t)span48 * 4u; /* < 2^60 */
    const uint64_t kmag = (k2 >= 0) ? (uint64_t)k2 : (uint64_t)(-k2);
    if (((kmag | dd) >> 31) == 0u) {
        if ((kmag * dd) <= span4) {
            return k2;
        }
    }
    /* over dd + 1 (dd may be 0: then the term is 0 whatever the clamp): the bound is lower by
     * a relative 1 / dd at most */
    const int64_t kl = (int64_t)rattle_est_udiv(span4, dd + 1u);
    return clamp_range(k2, -kl, kl);
}

/* The extrapolated mean (Q16.48) at d0 half samples after the cycle centre and d1 after the
 * earlier centre: cm + s1 d0 + k d0 d1 (Newton form), the curvature term held to the span. */
static int64_t extrapolate(int64_t cm48, int64_t s1, int64_t k2, uint32_t d0, uint32_t d1,
                           int64_t span48)
{
    const uint64_t dd = (uint64_t)d0 * d1; /* < 2^46 */
    const int64_t kc = curv_clamp(k2, dd, span48);
    /* |kc d0| <= 4 span / d1: the product with d1 stays within 4 span < 2^61; the halving and
     * quartering floor (1 LSB of Q16.48 at most) */
    const int64_t quad = rattle_asr64((kc * (int64_t)d0) * (int64_t)d1, 2u);
    return cm48 + rattle_asr64(s1 * (int64_t)d0, 1u) + quad;
}

/* A step of the mean speed inside the output window: the tracker's cycle mean, taken after
 * every period, bends by more than an idle drift can bend it (second difference over three
 * periods beyond 2 RATTLE_EST_DRIFT_MAX x the period's duration). A step S of the mean moves the
 * cycle mean by S / cyl per period for one cycle, so the excess gives S; its effect on the
 * window's amplitude is at most 2 S / (pi P) for a window of P periods, and the residual is set
 * so that it reaches the firing-order power p when that effect reaches 1 % of the amplitude
 * (RATTLE_EST_STEP_GAIN; docs/estimator.md, quality). */
static void step_check(rattle_est_t *e, rattle_q16_t cm, uint32_t newest, uint32_t n_last)
{
    const uint32_t len = (uint32_t)e->cyl + 1u;
    if ((e->win.blocks == 0u) || (e->blocks < (len + 2u))) {
        return; /* no window yet */
    }
    const int64_t d2 = (int64_t)cm - (2 * (int64_t)e->ring[ring_back(newest, 1u)].cm) +
                       (int64_t)e->ring[ring_back(newest, 2u)].cm;
    /* n_last < 2^16, drift_q < 2^27: allowed < 2^27 */
    const int64_t allowed = (int64_t)(((uint64_t)n_last * e->drift_q) >> 16);
    const int64_t mag = (d2 >= 0) ? d2 : -d2;
    if (mag <= allowed) {
        return;
    }
    const int64_t p_win = (int64_t)e->cyl * (int64_t)e->win_cycles;
    /* implied amplitude error x amplitude, rad/s Q15.16: 2 cyl excess / (pi P), over the budget
     * (1/100): cyl excess 200 / (pi P); |excess| < 2^28, P <= 80 */
    const int64_t v = rattle_est_sdiv(((mag - allowed) * (int64_t)e->cyl) * RATTLE_EST_STEP_GAIN,
                                      (uint64_t)p_win * 1000u);
    const int64_t v_max = (int64_t)0x40000000; /* 2^30 */
    const int64_t vs = (v > v_max) ? v_max : v;
    const int64_t vv = vs * vs;
    const uint64_t vvu = (uint64_t)vv >> 16;
    const int64_t r = (int64_t)vvu / 2;
    if (r > e->win_r) {
        e->win_r = r;
    }
}

/* Predict the next period: the mean over the last cycle, extrapolated through the cycle means
 * L and 2 L periods before (L = ceil(cyl / 2); a line through one earlier mean while there are
 * not three), gives the mean speed at the next period's centre (its phase increment) and at its
 * end (the baseline heads there, so it stays continuous). */
static void predict(rattle_est_t *e, uint32_t i_new)
{
    rattle_est_ring_t *newest = &e->ring[i_new];
    const int64_t lo = (int64_t)e->speed_min * BASE_ONE;
    const int64_t hi = ((int64_t)e->speed_min + (int64_t)e->speed_span) * BASE_ONE;
    const uint32_t len = (uint32_t)e->cyl + 1u;
    const uint32_t lag_l = len / 2u;
    const uint32_t span_n = e->cyc_n;
    const rattle_q16_t cm = cycle_mean(e, i_new);
    step_check(e, cm, i_new, newest->n);
    /* centres in half samples since the tracker started (wrapping differences) */
    const uint32_t c0 = (2u * e->t) - span_n;
    const uint32_t span_c = (span_n > 0u) ? span_n : 1u;
    int64_t s1_raw = 0; /* rad/s per sample, Q16.48, before the clamp */
    int64_t s1 = 0;     /* rad/s per sample, Q16.48 */
    int64_t k2 = 0;     /* rad/s per sample^2, Q16.48 */
    uint32_t c1 = c0;
    if (e->blocks > len) {
        const uint32_t lag = ((e->blocks - len) < lag_l) ? (e->blocks - len) : lag_l;
        const rattle_est_ring_t *r1 = &e->ring[ring_back(i_new, lag)];
        c1 = r1->c_cm;
        s1_raw = slope_of(cm, r1->cm, c0 - c1);
        s1 = slope_clamp(s1_raw, span_c, hi - lo);
        if ((e->blocks >= (len + (2u * lag_l))) && (lag == lag_l)) {
            /* the slope from r2 to r1 is the one r1 computed when it was the newest (then
             * also over lag_l periods: blocks was >= len + lag_l), held to today's span */
            const rattle_est_ring_t *r2 = &e->ring[ring_back(i_new, 2u * lag_l)];
            const int64_t s2 = slope_clamp(r1->s_raw, span_c, hi - lo);
            const uint32_t dt = c0 - r2->c_cm;
            if ((dt > 0u) && (dt < 0x80000000u)) {
                k2 = rattle_est_sdiv32((s1 - s2) * 2, dt);
            }
        }
    }
    newest->cm = cm;
    newest->c_cm = c0;
    newest->s_raw = s1_raw;
    const int64_t cm48 = (int64_t)cm * BASE_ONE;
    /* the next period's centre: 2 t + n_last half samples */
    const uint32_t mid = (2u * e->t) + newest->n;
    const int64_t pred =
        clamp_range(extrapolate(cm48, s1, k2, mid - c0, mid - c1, hi - lo), lo, hi);
    e->dphi = rattle_est_dphi_of(e->k_phase, (rattle_q16_t)(pred / BASE_ONE));
    /* round(2^32 / dphi) in 32-bit divisions: 2^32 + dphi/2 = (2^32 - 1) + 1 + dphi/2 */
    const uint32_t q0 = UINT32_MAX / e->dphi;
    const uint32_t r0 = UINT32_MAX - (q0 * e->dphi); /* < dphi < 2^30: r0 + 1 + dphi/2 fits */
    const uint32_t n_next = q0 + ((r0 + 1u + (e->dphi / 2u)) / e->dphi);
    const uint32_t end = (2u * e->t) + (2u * n_next);
    const int64_t target =
        clamp_range(extrapolate(cm48, s1, k2, end - c0, end - c1, hi - lo), lo, hi);
    /* the baseline (Q10.22) heads for the target, its slope truncated toward zero and spread
     * over n_next + 1 samples: a period holds at most n_next + 1 samples (its first phase is
     * below dphi), so the baseline stays between its start and the target, inside
     * [0, speed_max] (< 2^32 in Q10.22), and |x| < 2^26 in the hot path. The distance is below
     * 2^32, so one 32-bit division gives the slope. */
    const uint32_t hi22 = (uint32_t)((uint64_t)hi >> (48u - RATTLE_EST_BASE_FRAC));
    const uint32_t target22 = (uint32_t)((uint64_t)target >> (48u - RATTLE_EST_BASE_FRAC));
    const uint32_t base = (e->base > hi22) ? hi22 : e->base;
    const bool up = target22 >= base;
    uint32_t dist = base - target22;
    if (up) {
        dist = target22 - base;
    }
    const uint32_t slope = dist / (n_next + 1u); /* n_next >= 4: < 2^31 */
    e->base = base;
    e->base_step = up ? (int32_t)slope : -(int32_t)slope;
}

void rattle_est_half_turn(rattle_est_t *e, uint32_t next)
{
    if (next < e->phase) {
        /* the phase wrapped: this sample opens the next period (the period end takes the
         * demodulation sums negated, as they are in the second half turn, and clears them); a
         * tail call, so that this function needs no frame of its own */
        rattle_est_period_end(e, next);
    } else {
        /* the table's sin and cos change sign with the half turn (estimator_track.c) */
        e->sum_c = -e->sum_c;
        e->sum_s = -e->sum_s;
        if ((e->slow & RATTLE_EST_SLOW_EDGE) != 0u) { /* 0 otherwise */
            e->run_c = -e->run_c;
            e->run_s = -e->run_s;
        }
    }
}

/* The phase wrapped: close the block, feed ring and windows, predict. */
/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_est_period_end(rattle_est_t *e, uint32_t next)
{
    /* the block's samples (rattle_est_block_n() while tracking, which the caller is) */
    const uint32_t n = ((e->phase - e->phase0) / e->dphi) + 1u;
    const uint32_t cyl = e->cyl;
    /* the harmonics' schedule (estimator_harm.c) */
    if (e->harm_wait <= RATTLE_EST_HARM_ARM) {
        rattle_est_harm_step(e, n);
    } else {
        e->harm_wait--;
    }
    const uint32_t len = cyl + 1u;
    rattle_est_sums_t plain;
    plain.cnt = (int64_t)n * CNT_ONE;
    plain.sw = e->sum_w;
    /* the demodulation sums are held negated in the second half turn, which ends here
     * (|sums| < 2^58) */
    plain.sc = rattle_asr64(-e->sum_c, 15u); /* Q15.16 x Q1.15 -> Q15.16 (floor) */
    plain.ss = rattle_asr64(-e->sum_s, 15u);
    rattle_est_sums_t edge;
    /* sum of the weights: (phase0 n + dphi n (n - 1) / 2) / 2^32, in Q16 (floor): the terms
     * < 2^48 and < 2^61 */
    const uint32_t n_1 = n - 1u;
    const uint64_t tri = ((uint64_t)n * (uint64_t)n_1) / 2u; /* n <= 2^16: < 2^31 */
    const uint64_t wsum = ((uint64_t)n * e->phase0) + (tri * e->dphi);
    const uint64_t wsum16 = wsum >> 16;
    edge.cnt = (int64_t)wsum16;
    edge.sw = edge_sum(e, n, e->sum_w, e->run_w);
    edge.sc = 0; /* used only where the period is a window edge, which keeps its running sums */
    edge.ss = 0;
    if ((e->slow & RATTLE_EST_SLOW_EDGE) != 0u) {
        edge.sc = edge_sum(e, n, plain.sc, -e->run_c);
        edge.ss = edge_sum(e, n, plain.ss, -e->run_s);
    }
    const uint32_t head = e->ring_head; /* the slot of this period */
    if (e->blocks >= len) {
        /* the oldest period of the tracker's cycle leaves it (read before its slot is reused:
         * len periods before this one) */
        const rattle_est_ring_t *old = &e->ring[ring_back(head, len)];
        e->cyc_sw -= old->sw;
        e->cyc_n -= old->n;
    }
    e->cyc_sw += plain.sw;
    e->cyc_n += n;
    rattle_est_ring_t *slot = &e->ring[head];
    slot->n = n;
    slot->sw = plain.sw;
    slot->swe = edge.sw;
    slot->ne = edge.cnt;
    e->ring_head = (uint8_t)((head >= (RATTLE_EST_RING_LEN - 1u)) ? 0u : (head + 1u));
    e->periods += (e->periods != UINT32_MAX) ? 1u : 0u; /* saturating */
    e->blocks += (e->blocks != UINT32_MAX) ? 1u : 0u;
    e->t += n;        /* the tracker's clock: samples since it started, at the end of this block */
    predict(e, head); /* its slot: now the newest */
    rattle_est_sums_t done;
    if (rattle_est_win_add(&e->cyc, &plain, &edge, cyl, &done)) {
        rattle_est_cycle_end(e, &done);
        /* an output window is its win_cycles consecutive one-cycle windows: their edges add up
         * to its own (each inner edge period's rising and falling parts sum to the period) */
        if (e->win.blocks > 0u) {
            rattle_est_win_cycle(e, &done);
        } else if (e->blocks == (((uint32_t)e->settle_cycles * cyl) + 1u)) {
            /* settled: the cycle window this period starts is the first output window's first */
            rattle_est_win_open(&e->win);
            e->win_r = 0;
        } else {
            /* settling */
        }
    }
    /* the windows' edges are the periods that close a one-cycle window (every window starts
     * and ends with one): the next one does when this one completed the cycle window's cyl - 1
     * inner periods; the harmonic sums run in the measured cycle (from its first sample, this
     * period end's, on) */
    uint8_t slow = 0u;
    if (e->cyc.blocks >= cyl) {
        slow = (uint8_t)RATTLE_EST_SLOW_EDGE;
    }
    if (e->harm == 2u) {
        slow = (uint8_t)(slow | RATTLE_EST_SLOW_HARM);
    }
    e->slow = slow;
    e->phase0 = next; /* the next period's first sample */
    clear_block(e, n);
}
