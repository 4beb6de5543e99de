/* Edge input, per block of two revolutions: the firing-order phasor from the edge times, the
 * block mean, the drift correction, the residual (quality), the output windows and the pitch
 * learning. docs/tooth-wheel.md derives each step. */
#include "edge_internal.h"

#include <stdbool.h>
#include <stddef.h>

#include "estimator_internal.h"

/* Largest third difference / bend taken into a residual, rad/s Q15.16 (4096 rad/s) */
#define RESID_CLAMP ((int64_t)268435456)

static int64_t edge_abs64(int64_t v)
{
    return (v < 0) ? -v : v;
}

static int64_t edge_clamp(int64_t v, int64_t lim)
{
    if (v > lim) {
        return lim;
    }
    return (v < -lim) ? -lim : v;
}

/* num / den rounded to nearest (den > 0). */
static int64_t edge_div_round(int64_t num, int64_t den)
{
    if (den <= 0) {
        return 0;
    }
    return (num >= 0) ? ((num + (den / 2)) / den) : -((-num + (den / 2)) / den);
}

static int32_t edge_sat32(int64_t v)
{
    return (int32_t)edge_clamp(v, (int64_t)INT32_MAX);
}

/* Corrected time of block position p of tooth k (p or p - teeth), counts: the learned
 * correction (corr, pitch Q1.15 of pitch_ct counts) taken off, at least 0. */
static inline RATTLE_ALWAYS_INLINE int64_t edge_time(const rattle_edge_t *e, uint32_t p, uint32_t k)
{
    /* pitch_ct = block counts / positions < 2^32 / 16: a 32 x 32-bit product */
    const int32_t pitch = (int32_t)e->pitch_ct;
    const int64_t t =
        (int64_t)e->blk_t[p] - rattle_asr64((int64_t)e->corr[k] * (int64_t)pitch, 15u);
    return (t < 0) ? 0 : t;
}

/* Shift the raw history by one block and store the new one at index 0. */
static void edge_push_hist(rattle_edge_t *e, int32_t a, int32_t b, int32_t m, uint32_t t_end)
{
    for (uint32_t i = RATTLE_EDGE_HIST; i > 0u; i--) {
        e->za[i] = e->za[i - 1u];
        e->zb[i] = e->zb[i - 1u];
        e->zm[i] = e->zm[i - 1u];
        e->zt[i] = e->zt[i - 1u];
    }
    e->za[0] = a;
    e->zb[0] = b;
    e->zm[0] = m;
    e->zt[0] = t_end;
    if (e->hist_n != UINT32_MAX) {
        e->hist_n++;
    }
}

/* Drift allowance of the block of t counts: 2 a_max T, rad/s Q15.16. */
static int64_t edge_allow(const rattle_edge_t *e, uint32_t t)
{
    const uint64_t allow = (2u * (uint64_t)RATTLE_EST_DRIFT_MAX * t) / e->clock_hz;
    return (int64_t)allow;
}

/* Bend of the block means i, i+1, i+2 beyond the drift allowance of block i, rad/s Q15.16. */
static int64_t edge_bend(const rattle_edge_t *e, uint32_t i)
{
    const int64_t d2 = (int64_t)e->zm[i] - (2 * (int64_t)e->zm[i + 1u]) + (int64_t)e->zm[i + 2u];
    const int64_t over = edge_abs64(d2) - edge_allow(e, e->zt[i]);
    return (over > 0) ? edge_clamp(over, RESID_CLAMP) : 0;
}

/* Residual of the newest finalized block, (rad/s)^2 Q16: n |third difference|^2 / 80 (as the
 * estimator), n |first difference|^2 / 8 (a phasor that moves against the wheel), both sigma^2
 * for white noise of sigma per tooth, plus the bend of the means beyond the drift allowance
 * squared. */
static int64_t edge_residual(const rattle_edge_t *e)
{
    const int64_t da = edge_clamp((int64_t)e->fa[0] - (3 * (int64_t)e->fa[1]) +
                                      (3 * (int64_t)e->fa[2]) - (int64_t)e->fa[3],
                                  RESID_CLAMP);
    const int64_t db = edge_clamp((int64_t)e->fb[0] - (3 * (int64_t)e->fb[1]) +
                                      (3 * (int64_t)e->fb[2]) - (int64_t)e->fb[3],
                                  RESID_CLAMP);
    const int64_t d3 = rattle_asr64(da * da, 16u) + rattle_asr64(db * db, 16u);
    /* the firing order is locked to the wheel: its phasor does not move from block to block */
    const int64_t fa1 = edge_clamp((int64_t)e->fa[0] - (int64_t)e->fa[1], RESID_CLAMP);
    const int64_t fb1 = edge_clamp((int64_t)e->fb[0] - (int64_t)e->fb[1], RESID_CLAMP);
    const int64_t d1 = rattle_asr64(fa1 * fa1, 16u) + rattle_asr64(fb1 * fb1, 16u);
    const int64_t bend = edge_bend(e, 1u);
    return ((d3 * (int64_t)e->block_len) / 80) + ((d1 * (int64_t)e->block_len) / 8) +
           rattle_asr64(bend * bend, 16u);
}

/* Publish the window. */
static void edge_publish(rattle_edge_t *e)
{
    const int64_t n = (int64_t)e->win_n;
    const int64_t a = e->win_a / n;
    const int64_t b = e->win_b / n;
    const int64_t pw = (a * a) + (b * b);
    const uint32_t dw = rattle_isqrt64((uint64_t)pw);
    const uint64_t wm = ((uint64_t)e->win_n * e->k_mean) / e->win_t;
    const uint64_t p = (((uint64_t)dw * dw) >> 16) / 2u;
    const uint64_t r = (uint64_t)e->win_r;
    uint64_t q = 0u;
    if ((p + r) > 0u) {
        q = (p << 16) / (p + r);
    }
    e->out_quality = (q > 65535u) ? 65535u : (uint16_t)q;
    rattle_edge_count(&e->counters.outputs);
    if (e->out_quality >= RATTLE_EST_QUALITY_MIN) {
        e->state = (uint8_t)RATTLE_EST_VALID;
        e->out_omega = (wm > (uint64_t)INT32_MAX) ? INT32_MAX : (rattle_q16_t)wm;
        e->out_delta_omega = (rattle_q16_t)dw;
    } else {
        rattle_edge_count(&e->counters.unexplained);
        e->state = (uint8_t)RATTLE_EST_UNEXPLAINED;
        e->out_omega = 0;
        e->out_delta_omega = 0;
    }
    e->win_a = 0;
    e->win_b = 0;
    e->win_t = 0u;
    e->win_r = 0;
    e->win_n = 0u;
}

/* Finalize the previous block (index 1) with the drift correction from its neighbours' means
 * and take it into the window. */
static void edge_finalize(rattle_edge_t *e)
{
    for (uint32_t i = RATTLE_EDGE_HIST - 1u; i > 0u; i--) {
        e->fa[i] = e->fa[i - 1u];
        e->fb[i] = e->fb[i - 1u];
    }
    /* a ramp a t of the mean adds 2 i a / Omega to Z = a - i b over whole periods:
     * b += (m_next - m_prev) / (2 pi P) */
    const int64_t dm = (int64_t)e->zm[0] - (int64_t)e->zm[2];
    const int64_t ramp =
        rattle_rshift_round((dm * RATTLE_EDGE_INV_TWO_PI_Q16) / (int64_t)e->periods, 16u);
    e->fa[0] = e->za[1];
    e->fb[0] = edge_sat32((int64_t)e->zb[1] + ramp);
    if (e->fin_n != UINT32_MAX) {
        e->fin_n++;
    }
    if (e->fin_n <= e->settle_blocks) {
        return;
    }
    const int64_t r = edge_residual(e);
    e->win_a += e->fa[0];
    e->win_b += e->fb[0];
    e->win_t += e->zt[1];
    e->win_r = (r > e->win_r) ? r : e->win_r;
    e->win_n++;
    if (e->win_n >= e->win_blocks) {
        edge_publish(e);
    }
}

int64_t rattle_edge_div_trunc(int64_t num, int64_t den)
{
    const int64_t an = (num < 0) ? -num : num;
    const uint64_t mag = (uint64_t)an;
    const uint64_t d = (uint64_t)den;
    uint64_t q;
    if ((mag <= (uint64_t)INT32_MAX) && (d <= (uint64_t)INT32_MAX)) {
        const uint32_t q32 = (uint32_t)mag / (uint32_t)d;
        q = q32;
    } else if ((d < ((uint64_t)1u << 17u)) && (mag < ((uint64_t)1u << 47u))) {
        const uint32_t d32 = (uint32_t)d;
        const uint32_t a = (uint32_t)(mag >> 15u);
        const uint32_t qa = a / d32;
        const uint32_t lo = ((a - (qa * d32)) << 15u) | ((uint32_t)mag & 0x7FFFu);
        const uint32_t ql = lo / d32;
        q = ((uint64_t)qa << 15u) + ql;
    } else {
        q = mag / d;
    }
    return (num < 0) ? -(int64_t)q : (int64_t)q;
}

/* Deviation of position p (tooth k) from the parabola through positions 0, N, 2 N, pitch Q1.15. */
static int64_t edge_dev(const rattle_edge_t *e, uint32_t p, uint32_t k, int64_t t_n, int64_t t_end)
{
    const int64_t n = (int64_t)e->teeth;
    const int64_t x = (int64_t)p;
    /* q(x) = t_n x (2N - x) / N^2 + t_end x (x - N) / (2 N^2) */
    const int64_t num = (2 * t_n * x * ((2 * n) - x)) + (t_end * x * (x - n));
    const int64_t q = rattle_edge_div_trunc(num, 2 * n * n);
    const int64_t d = edge_time(e, p, k) - q;
    return rattle_edge_div_trunc(d * 32768, (int64_t)e->pitch_ct);
}

/* One block of pitch learning (learning on, steady mean, no excitation); else counted frozen. */
static void edge_learn_block(rattle_edge_t *e, uint32_t t_end)
{
    const int64_t z2 = ((int64_t)e->za[0] * e->za[0]) + ((int64_t)e->zb[0] * e->zb[0]);
    const int64_t lim = rattle_asr64((int64_t)e->zm[0] * (int64_t)RATTLE_EDGE_LEARN_DW_MAX, 16u);
    const int64_t d2 = (int64_t)e->zm[0] - (2 * (int64_t)e->zm[1]) + (int64_t)e->zm[2];
    if ((e->hist_n < 3u) || (z2 > (lim * lim)) || (edge_abs64(d2) > edge_allow(e, t_end))) {
        rattle_edge_count(&e->counters.learn_frozen);
        return;
    }
    const int64_t t_n = edge_time(e, e->teeth, 0u);
    const uint32_t present = (uint32_t)e->teeth - e->gap;
    const int64_t d0 = edge_dev(e, 0u, 0u, t_n, (int64_t)t_end);
    for (uint32_t k = 1u; k < present; k++) {
        const int64_t dev = ((edge_dev(e, k, k, t_n, (int64_t)t_end) +
                              edge_dev(e, k + e->teeth, k, t_n, (int64_t)t_end)) /
                             2) -
                            d0;
        /* rattle_round_shr64() is rattle_rshift_round() here: 1 <= learn_shift <= 10 and
         * |dev| < 2^49 (|d| < 2^33 counts, a pitch of at least 1) */
        const int64_t c = (int64_t)e->corr[k] + rattle_round_shr64(dev, e->learn_shift);
        e->corr[k] = (int16_t)edge_clamp(c, RATTLE_EDGE_LEARN_MAX);
    }
    rattle_edge_count(&e->counters.learned);
}

/* Z's block sums. */
typedef struct edge_sums {
    int32_t sc; /* sum cos(phi), Q1.15: |sum| <= 400 x 32767 < 2^24 */
    int32_t ss; /* sum sin(phi) */
} edge_sums_t;

/* The gap model's harmonics at block phase psi: their sums (hsum_nc, hsum_s) and the last
 * block's model there (rattle_edge_fill_term() summed). A call of its own: the loop then has the
 * registers to itself. */
static RATTLE_NOINLINE int64_t edge_harmonics(rattle_edge_t *e, uint32_t psi)
{
    /* the loop's operands in locals (the sums' stores could otherwise alias them) */
    const uint8_t *const fq = e->fill_q;
    const int32_t *const ha = e->ha;
    const int32_t *const hb = e->hb;
    int32_t *const hnc = e->hsum_nc;
    int32_t *const hs = e->hsum_s;
    const int16_t *const tab_s = rattle_est_sin_q15;
    const int16_t *const tab_c = &rattle_est_sin_q15[RATTLE_EST_TABLE_COS];
    int64_t gs = 0; /* sum a_q sin */
    int64_t gc = 0; /* sum b_q cos */
    for (uint32_t i = e->fill_k; i > 0u; i--) {
        const uint32_t j = i - 1u;
        /* the full-turn bin (rattle_edge_sincos() without its mask: the shift leaves 12 bits) */
        const uint32_t bin = (psi * fq[j]) >> RATTLE_EST_TABLE_SHIFT;
        const int32_t sn = tab_s[bin];
        const int32_t cs = tab_c[bin];
        hnc[j] -= cs;
        hs[j] += sn;
        gs += (int64_t)ha[j] * sn;
        gc += (int64_t)hb[j] * cs;
    }
    return gs - gc;
}

/* Add position at tp counts (k: excitation phase scale, k1: block phase scale) to Z's sums and
 * the harmonics' (hsum_nc, hsum_s); return the last block's model there from the same table
 * lookups (0 without a gap: no harmonics). */
static inline RATTLE_ALWAYS_INLINE int64_t edge_sum_pos(rattle_edge_t *e, uint64_t tp, uint64_t k,
                                                        uint64_t k1, edge_sums_t *s)
{
    int32_t sn;
    int32_t cs;
    /* the bin is the top 12 bits of the angle (tp k) >> 12, i.e. bits 32 .. 43 of tp k */
    rattle_edge_sincos((uint32_t)((tp * k) >> 32u), &sn, &cs);
    s->sc += cs;
    s->ss += sn;
    return edge_harmonics(e, (uint32_t)((tp * k1) >> RATTLE_EDGE_K_FRAC));
}

/* The block's pass over positions p0 .. p0 + count - 1 of one revolution (tooth0 the first one's
 * tooth), in position order: Z's and the harmonics' sums and, with fill not NULL, the fill's
 * least squares (p0 = 0 or teeth, count = teeth - gap). Its own frame (the stack bound): the
 * per-position work inlined here, not in rattle_edge_block_end()'s frame. */
static RATTLE_NOINLINE void edge_pass(rattle_edge_t *e, uint64_t k, uint64_t k1, edge_sums_t *s,
                                      rattle_edge_fill_ctx_t *fill, uint32_t p0, uint32_t tooth0,
                                      uint32_t count)
{
    if (fill != NULL) {
        rattle_edge_fill_pass(e, fill, p0);
        for (uint32_t j = 0u; j < count; j++) {
            const int64_t tp = edge_time(e, p0 + j, tooth0 + j);
            const int64_t g = edge_sum_pos(e, (uint64_t)tp, k, k1, s);
            rattle_edge_fill_add(e, fill, j, tp, g);
        }
        return;
    }
    for (uint32_t j = 0u; j < count; j++) {
        const int64_t tp = edge_time(e, p0 + j, tooth0 + j);
        (void)edge_sum_pos(e, (uint64_t)tp, k, k1, s);
    }
}

void rattle_edge_block_end(rattle_edge_t *e, uint32_t t_end)
{
    const uint32_t n = e->block_len;
    if ((n == 0u) || (t_end == 0u)) {
        return; /* not initialized, or a block of no duration: nothing to close */
    }
    if (e->pitch_ct == 0u) {
        e->pitch_ct = t_end / n;
    }
    /* angle of position p: counts x k >> 12, 2^32 per excitation period (k1: per block) */
    const uint64_t k = ((uint64_t)e->periods << (32u + RATTLE_EDGE_K_FRAC)) / t_end;
    const uint64_t k1 = ((uint64_t)1u << (32u + RATTLE_EDGE_K_FRAC)) / t_end;
    edge_sums_t sums = {0};
    for (uint32_t i = 0u; i < e->fill_k; i++) {
        e->hsum_nc[i] = 0;
        e->hsum_s[i] = 0;
    }
    /* with a gap: the present positions first (their sums and the fill's least squares), then
     * the missing ones placed and summed */
    rattle_edge_fill_ctx_t fill;
    const bool filling = (e->gap != 0u);
    if (filling) {
        rattle_edge_fill_begin(e, t_end, &fill);
    }
    const uint32_t teeth = e->teeth;
    const uint32_t present = teeth - (uint32_t)e->gap;
    rattle_edge_fill_ctx_t *const fp = filling ? &fill : NULL;
    edge_pass(e, k, k1, &sums, fp, 0u, 0u, present);
    edge_pass(e, k, k1, &sums, fp, teeth, 0u, present);
    if (filling) {
        /* the missing positions once placed (the sums are exact: their order does not matter) */
        rattle_edge_fill_end(e, &fill, t_end);
        edge_pass(e, k, k1, &sums, NULL, present, present, e->gap);
        edge_pass(e, k, k1, &sums, NULL, teeth + present, present, e->gap);
    }
    const int64_t sc = sums.sc;
    const int64_t ss = sums.ss;
    /* the block mean, saturated (a block shorter than speed_max allows never reaches here) */
    const uint64_t mu = e->k_mean / t_end;
    const int64_t m = (mu > (uint64_t)INT32_MAX) ? (int64_t)INT32_MAX : (int64_t)mu;
    /* Z = (2 / n) sum e^{-i phi} x m: a = 2 m sum cos / (n 32767), b = 2 m sum sin / (n 32767) */
    const int64_t den = (int64_t)n * 32767;
    const int32_t a = edge_sat32(edge_div_round(2 * m * sc, den));
    const int32_t b = edge_sat32(edge_div_round(2 * m * ss, den));
    /* the gap model's phasors of this block / q, in place of the last block's (the fill used
     * those) */
    for (uint32_t i = 0u; i < e->fill_k; i++) {
        const int64_t dq = den * (int64_t)e->fill_q[i];
        /* a_q from minus the sum of cos: the rounding and the clamp are odd functions */
        e->ha[i] = -edge_sat32(edge_div_round(2 * m * (int64_t)e->hsum_nc[i], dq));
        e->hb[i] = edge_sat32(edge_div_round(2 * m * (int64_t)e->hsum_s[i], dq));
    }
    edge_push_hist(e, a, b, edge_sat32(m), t_end);
    rattle_edge_count(&e->counters.blocks);
    if ((e->learn_on != 0u) && (e->learn_shift != 0u)) {
        edge_learn_block(e, t_end);
    }
    e->pitch_ct = t_end / n;
    if (e->hist_n >= 3u) {
        edge_finalize(e);
    }
}
