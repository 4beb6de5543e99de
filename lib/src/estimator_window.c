/* Windows of the estimator (docs/estimator.md): excitation periods summed into windows with
 * linear edges (one engine cycle for the quality, whole engine cycles for the output), the
 * quality from the second differences of consecutive cycles, and the published output. Runs
 * once per period at most; the integer helpers it needs. */
#include "estimator_internal.h"

#include <stdbool.h>

#include "inline_hint.h"
#include "rattle/advanced/fix.h"

#define Q16_SHIFT  16u
#define MEAN_SHIFT 12u /* window means: num << 12 over the weight in Q12 (1/4096 sample) */
#define R_SAT      ((int64_t)0x1000000000000000LL) /* 2^60: residual saturation, (rad/s)^2 Q16 */

#if !(defined(UINTPTR_MAX) && (UINTPTR_MAX > 0xFFFFFFFFu))
/* One 8-bit digit of a long division by d < 2^24: the quotient digit of (*r 2^8 + byte) / d, the
 * remainder (< d) back in *r. *r < d: the dividend fits 32 bits. */
static inline RATTLE_ALWAYS_INLINE uint32_t digit8(uint32_t *r, uint32_t byte, uint32_t d)
{
    const uint32_t c = (*r << 8) | byte;
    const uint32_t q = c / d;
    *r = c - (q * d);
    return q;
}

/* floor((hi 2^32 + lo) / d) for 2^16 <= d < 2^24 (the windows' means: weights of up to 4096
 * samples in Q12): the high word by d, then the low word in four 8-bit digits, each partial
 * remainder below d, so every dividend fits 32 bits: five 32-bit divisions (one instruction
 * each on a Cortex-M4) and no correction steps, cheaper than udiv_norm(). */
static inline RATTLE_ALWAYS_INLINE uint64_t udiv24(uint32_t hi, uint32_t lo, uint32_t d)
{
    const uint32_t q_hi = hi / d;
    uint32_t r = hi - (q_hi * d);
    const uint32_t q3 = digit8(&r, lo >> 24, d);
    const uint32_t q2 = digit8(&r, (lo >> 16) & 0xFFu, d);
    const uint32_t q1 = digit8(&r, (lo >> 8) & 0xFFu, d);
    const uint32_t q0 = digit8(&r, lo & 0xFFu, d);
    const uint32_t q = (q3 << 24) | (q2 << 16) | (q1 << 8) | q0;
    return ((uint64_t)q_hi << 32) | q;
}

/* floor((hi 2^32 + lo) / d) for hi < d, d >= 2^16: the quotient fits 32 bits. Long division
 * in two 16-bit digits with a normalized divisor (Knuth D as in Hacker's Delight, divlu): each
 * digit estimate from one 32-bit division is at most 2 too large and corrected. */
static uint32_t udiv_norm(uint32_t hi, uint32_t lo, uint32_t d)
{
    /* d << sh has its top bit set; d >= 2^16: sh <= 15 (one CLZ instruction on a Cortex-M;
     * rattle_est_udiv() sends it d >= 2^24 only, but it is exact from 2^16 on) */
    const uint32_t sh = (uint32_t)__builtin_clz(d);
    const uint32_t dn = d << sh;
    const uint32_t d1 = dn >> 16;
    const uint32_t d0 = dn & 0xFFFFu;
    /* hi < d: hi << sh < 2^32 */
    const uint32_t u32 = (hi << sh) | ((sh > 0u) ? (lo >> (32u - sh)) : 0u);
    const uint32_t u10 = lo << sh;
    const uint32_t u1 = u10 >> 16;
    const uint32_t u0 = u10 & 0xFFFFu;
    uint32_t q1 = u32 / d1;
    uint32_t r = u32 - (q1 * d1);
    while ((q1 > 0xFFFFu) || ((q1 * d0) > ((r << 16) | u1))) {
        q1--;
        r += d1;
        if (r > 0xFFFFu) {
            break;
        }
    }
    const uint32_t u21 = ((u32 << 16) | u1) - (q1 * dn); /* < dn */
    uint32_t q0 = u21 / d1;
    r = u21 - (q0 * d1);
    while ((q0 > 0xFFFFu) || ((q0 * d0) > ((r << 16) | u0))) {
        q0--;
        r += d1;
        if (r > 0xFFFFu) {
            break;
        }
    }
    return (q1 << 16) | q0;
}
#endif

uint64_t rattle_est_udiv(uint64_t num, uint64_t den)
{
#if defined(UINTPTR_MAX) && (UINTPTR_MAX > 0xFFFFFFFFu)
    /* 64-bit machine: its native division is cheaper still (the result is the same) */
    return num / den;
#else
    if (den > UINT32_MAX) {
        return num / den;
    }
    const uint32_t d = (uint32_t)den;
    const uint32_t hi = (uint32_t)(num >> 32);
    const uint32_t lo = (uint32_t)num;
    if (d <= 0xFFFFu) {
        return rattle_est_udiv16(num, d);
    }
    if (d <= 0xFFFFFFu) {
        return udiv24(hi, lo, d);
    }
    const uint32_t q_hi = hi / d;
    const uint32_t r_hi = hi - (q_hi * d);
    return ((uint64_t)q_hi << 32) | udiv_norm(r_hi, lo, d);
#endif
}

int64_t rattle_est_sdiv(int64_t a, uint64_t d)
{
    const int64_t q = (int64_t)rattle_est_udiv((a >= 0) ? (uint64_t)a : (uint64_t)(-a), d);
    return (a >= 0) ? q : -q;
}

static void sub_sums(rattle_est_win_t *w, const rattle_est_sums_t *s)
{
    w->cnt -= s->cnt;
    w->sw -= s->sw;
    w->sc -= s->sc;
    w->ss -= s->ss;
}

/* Start window w with a period's rising-edge sums. */
static void win_start(rattle_est_win_t *w, const rattle_est_sums_t *edge)
{
    w->cnt = 0;
    w->sw = 0;
    w->sc = 0;
    w->ss = 0;
    rattle_est_win_accum(w, edge);
    w->blocks = 1u;
}

bool rattle_est_win_edge(rattle_est_win_t *w, const rattle_est_sums_t *plain,
                         const rattle_est_sums_t *edge, rattle_est_sums_t *out)
{
    if (w->blocks == 0u) {
        win_start(w, edge);
        return false;
    }
    /* blocks >= nb (rattle_est_win_add() takes the inner periods itself): the falling period,
     * weight 1 - rising */
    rattle_est_win_accum(w, plain);
    sub_sums(w, edge);
    out->cnt = w->cnt;
    out->sw = w->sw;
    out->sc = w->sc;
    out->ss = w->ss;
    win_start(w, edge);
    return true;
}

int32_t rattle_est_win_mean(int64_t num, int64_t cnt)
{
    /* |num| < 2^50 (at most 80 periods of < 2^16 samples of |value| < 2^26), cnt >= 2^16 */
    const int64_t d = rattle_asr64(cnt, Q16_SHIFT - MEAN_SHIFT);
    if (d <= 0) {
        return 0;
    }
    const uint64_t mag = ((num >= 0) ? (uint64_t)num : (uint64_t)(-num)) << MEAN_SHIFT;
    const uint64_t half = mag + ((uint64_t)d / 2u);
#if defined(UINTPTR_MAX) && (UINTPTR_MAX > 0xFFFFFFFFu)
    const uint64_t q = half / (uint64_t)d;
#else
    /* the usual weights (16 to 4095 samples) inline, the others by rattle_est_udiv() */
    uint64_t q;
    if ((d >= 0x10000) && (d <= 0xFFFFFF)) {
        q = udiv24((uint32_t)(half >> 32), (uint32_t)half, (uint32_t)d);
    } else {
        q = rattle_est_udiv(half, (uint64_t)d);
    }
#endif
    const uint64_t qs = (q > (uint64_t)INT32_MAX) ? (uint64_t)INT32_MAX : q;
    return (num >= 0) ? (int32_t)qs : -(int32_t)qs;
}

void rattle_est_win_open(rattle_est_win_t *w)
{
    /* field by field: a compound literal here is a call of memset */
    w->cnt = 0;
    w->sw = 0;
    w->sc = 0;
    w->ss = 0;
    w->blocks = 1u;
    w->pad = 0u;
}

void rattle_est_clear_windows(rattle_est_t *e)
{
    e->cyc = (rattle_est_win_t){0};
    e->win = (rattle_est_win_t){0};
    e->win_r = 0;
}

/* x^2 in Q16 for x in Q15.16 (|x| < 2^31): (x^2) >> 16 */
static int64_t sq16(int64_t x)
{
    const int64_t xx = x * x;
    const uint64_t sh = (uint64_t)xx >> Q16_SHIFT;
    return (int64_t)sh;
}

static int64_t add_sat(int64_t a, int64_t b)
{
    return ((a + b) > R_SAT) ? R_SAT : (a + b);
}

void rattle_est_cycle_end(rattle_est_t *e, const rattle_est_sums_t *cyc)
{
    const rattle_q16_t a = rattle_est_win_mean(2 * cyc->sc, cyc->cnt);
    const rattle_q16_t b = rattle_est_win_mean(2 * cyc->ss, cyc->cnt);
    const rattle_q16_t m = rattle_est_win_mean(cyc->sw, cyc->cnt);
    if (e->cycles > RATTLE_EST_QUALITY_HISTORY) {
        /* third differences of the phasor (a drift of the tracker's phase that changes smoothly
         * has none), second difference of the mean beyond what an idle drift can do (a step of
         * the mean is also caught period by period, estimator_period.c) */
        const int64_t da = (int64_t)a - (3 * (int64_t)e->cyc_a[0]) + (3 * (int64_t)e->cyc_a[1]) -
                           (int64_t)e->cyc_a[2];
        const int64_t db = (int64_t)b - (3 * (int64_t)e->cyc_b[0]) + (3 * (int64_t)e->cyc_b[1]) -
                           (int64_t)e->cyc_b[2];
        const int64_t dm = (int64_t)m - (2 * (int64_t)e->cyc_m[0]) + (int64_t)e->cyc_m[1];
        /* r_c = n |d3 Z|^2 / 80 + (|d2 m| - allowed)^2, (rad/s)^2 Q16; |d| < 2^35, n < 2^23
         * samples; allowed = 2 RATTLE_EST_DRIFT_MAX x the cycle's duration n / fs (drift_q) */
        const int64_t e2 = add_sat(sq16(da), sq16(db));
        const int64_t n = rattle_asr64(cyc->cnt, Q16_SHIFT);
        const int64_t rz = (e2 > rattle_est_sdiv(R_SAT, (n > 0) ? (uint64_t)n : 1u))
                               ? R_SAT
                               : rattle_est_sdiv(e2 * n, 80u);
        const int64_t allowed = rattle_asr64(n * (int64_t)e->drift_q, 16u);
        const int64_t dm_abs = (dm >= 0) ? dm : -dm;
        int64_t excess = 0;
        if (dm_abs > allowed) {
            excess = dm_abs - allowed;
        }
        const int64_t r = add_sat(rz, sq16(excess));
        if ((e->win.blocks > 0u) && (r > e->win_r)) {
            e->win_r = r; /* the window's worst cycle */
        }
    }
    for (uint32_t k = RATTLE_EST_QUALITY_HISTORY - 1u; k > 0u; k--) {
        e->cyc_a[k] = e->cyc_a[k - 1u];
        e->cyc_b[k] = e->cyc_b[k - 1u];
        e->cyc_m[k] = e->cyc_m[k - 1u];
    }
    e->cyc_a[0] = a;
    e->cyc_b[0] = b;
    e->cyc_m[0] = m;
    rattle_est_count(&e->cycles, 1u);
}

/* An output window closed: publish omega_m, delta_omega, quality and the state. */
static void publish(rattle_est_t *e, const rattle_est_sums_t *win)
{
    const int64_t a = rattle_est_win_mean(2 * win->sc, win->cnt);
    const int64_t b = rattle_est_win_mean(2 * win->ss, win->cnt);
    /* |a|, |b| <= 2^31 - 1: a^2 + b^2 < 2^63 */
    const int64_t aa = a * a;
    const int64_t bb = b * b;
    const uint32_t dw = rattle_isqrt64((uint64_t)aa + (uint64_t)bb);
    const int64_t p = sq16((int64_t)dw) / 2; /* power of the firing-order term, (rad/s)^2 Q16 */
    const int64_t r = e->win_r;
    uint32_t q = 0u;
    if ((p + r) > 0) {
        const int64_t pr = p + r;
        const int64_t qq = rattle_est_sdiv(p * 65536, (uint64_t)pr);
        q = (qq > 65535) ? 65535u : (uint32_t)qq;
    }
    const int64_t lo = (int64_t)e->speed_min;
    const int64_t hi = lo + (int64_t)e->speed_span;
    const int64_t m = rattle_est_win_mean(win->sw, win->cnt);
    e->out_omega = (rattle_q16_t)((m < lo) ? lo : ((m > hi) ? hi : m));
    e->out_delta_omega = (rattle_q16_t)((dw > (uint32_t)INT32_MAX) ? (uint32_t)INT32_MAX : dw);
    e->out_quality = (uint16_t)q;
    e->out_harmonics = rattle_est_harm_ratio(e, dw);
    if (q >= RATTLE_EST_QUALITY_MIN) {
        e->state = (uint8_t)RATTLE_EST_VALID;
    } else {
        e->state = (uint8_t)RATTLE_EST_UNEXPLAINED;
        rattle_est_count(&e->counters.unexplained, 1u);
    }
    rattle_est_count(&e->counters.outputs, 1u);
    e->win_r = 0;
}

void rattle_est_win_cycle(rattle_est_t *e, const rattle_est_sums_t *cyc)
{
    rattle_est_win_accum(&e->win, cyc);
    if (e->win.blocks < (uint32_t)e->win_cycles) {
        e->win.blocks++;
        return;
    }
    const rattle_est_sums_t done = {e->win.cnt, e->win.sw, e->win.sc, e->win.ss};
    publish(e, &done);
    rattle_est_win_open(&e->win); /* the next window starts with the next cycle window */
}
