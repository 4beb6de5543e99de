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

/* h = amp / dw in UQ4.12, rounded, saturating at RATTLE_EST_HARMONICS_MAX (amp < 2^30; dw >= 1:
 * a valid window's quality is above 0, so is its firing-order power). */
static uint16_t edge_harm_ratio(uint32_t amp, uint32_t dw)
{
    const uint64_t q = (((uint64_t)amp << 12) + ((uint64_t)dw / 2u)) / dw;
    return (q > RATTLE_EST_HARMONICS_MAX) ? (uint16_t)RATTLE_EST_HARMONICS_MAX : (uint16_t)q;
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
        e->out_harmonics = (uint16_t)RATTLE_EST_HARMONICS_UNMEASURED;
        if (e->harm_on != 0u) {
            e->out_harmonics = edge_harm_ratio(e->harm_amp, dw);
        }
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
 * and take it into the window. Out of line: rattle_edge_block_end()'s frame stays small. */
/* The phasor correction of a ramp of the mean over block 1 of the history, for block harmonic q
 * (periods x the order): a ramp a t of the mean adds 2 i a / Omega to Z = a - i b over whole
 * periods, so b += (m_next - m_prev) / (2 pi q). */
static inline int64_t edge_ramp(const rattle_edge_t *e, int64_t q)
{
    const int64_t dm = (int64_t)e->zm[0] - (int64_t)e->zm[2];
    return rattle_rshift_round((dm * RATTLE_EDGE_INV_TWO_PI_Q16) / q, 16u);
}

static RATTLE_NOINLINE void edge_finalize(rattle_edge_t *e)
{
    for (uint32_t i = RATTLE_EDGE_HIST - 1u; i > 0u; i--) {
        e->fa[i] = e->fa[i - 1u];
        e->fb[i] = e->fb[i - 1u];
    }
    const int64_t ramp = edge_ramp(e, (int64_t)e->periods);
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

/* Corrected time of block position p of tooth k in Q15 counts: edge_time() with the
 * correction's fraction kept, at least 0; < 2^46. */
static inline RATTLE_ALWAYS_INLINE int64_t edge_time_q15(const rattle_edge_t *e, uint32_t p,
                                                         uint32_t k)
{
    const int32_t pitch = (int32_t)e->pitch_ct;
    const int64_t t = ((int64_t)e->blk_t[p] * 32768) - ((int64_t)e->corr[k] * (int64_t)pitch);
    return (t < 0) ? 0 : t;
}

/* floor(x / den), x mod den (den > 0, < 2^31). */
static rattle_edge_qr_t edge_qr_of(int64_t x, int32_t den)
{
    rattle_edge_qr_t v;
    v.q = x / den;
    int64_t r = x - (v.q * den);
    if (r < 0) {
        v.q -= 1;
        r += den;
    }
    v.r = (int32_t)r;
    return v;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_edge_parab_init(rattle_edge_parab_t *s, int64_t t_n, int64_t t_end, uint32_t teeth)
{
    const int64_t n = (int64_t)teeth;
    const uint32_t den_u = 2u * teeth * teeth; /* <= 80000 */
    const int32_t den = (int32_t)den_u;
    /* num(1) - num(0), the second difference, num(N) - num(0) and its step per tooth, times 2^15:
     * |dn| < 2^41, |ddn| < 2^33, off < 2^48, |doff| < 2^41 */
    const int64_t dn = (2 * t_n * ((2 * n) - 1)) + (t_end * (1 - n));
    const int64_t ddn = (2 * t_end) - (4 * t_n);
    const int64_t off = 2 * t_n * n * n;
    const int64_t doff = 2 * n * (t_end - (2 * t_n));
    s->den = den;
    s->p.q = 0;
    s->p.r = 0;
    s->dp = edge_qr_of(dn * 32768, den);
    s->ddp = edge_qr_of(ddn * 32768, den);
    s->o = edge_qr_of(off * 32768, den);
    s->dop = edge_qr_of(doff * 32768, den);
}

/* One block of pitch learning (learning on, steady mean, no excitation); else counted frozen.
 * The parabola through the block's tooth-0 edges, q(x) = t_n x (2N - x) / N^2 + t_end x (x - N)
 * / (2 N^2), by its numerator num(x) = 2 t_n x (2N - x) + t_end x (x - N), stepped exactly from
 * tooth to tooth (a quadratic: its second difference 2 t_end - 4 t_n), and num(x + N) = num(x) +
 * 2 t_n N^2 + 2 N x (t_end - 2 t_n) for the second revolution: no product per position. Its own
 * frame (the stack bound): not in rattle_edge_block_end()'s. */
static RATTLE_NOINLINE void edge_learn_block(rattle_edge_t *e, uint32_t t_end)
{
    const int64_t z2 = ((int64_t)e->za[0] * e->za[0]) + ((int64_t)e->zb[0] * e->zb[0]);
    const int64_t lim = rattle_asr64((int64_t)e->zm[0] * (int64_t)RATTLE_EDGE_LEARN_DW_MAX, 16u);
    const int64_t d2 = (int64_t)e->zm[0] - (2 * (int64_t)e->zm[1]) + (int64_t)e->zm[2];
    if ((e->hist_n < 3u) || (z2 > (lim * lim)) || (edge_abs64(d2) > edge_allow(e, t_end))) {
        rattle_edge_count(&e->counters.learn_frozen);
        return;
    }
    const uint32_t teeth = e->teeth;
    const int64_t pitch = (int64_t)e->pitch_ct;
    const uint32_t present = teeth - (uint32_t)e->gap;
    rattle_edge_parab_t pb;
    rattle_edge_parab_init(&pb, edge_time(e, teeth, 0u), (int64_t)t_end, teeth);
    /* the parabola is 0 at position 0 */
    const int64_t d0 = rattle_edge_div_trunc(edge_time_q15(e, 0u, 0u), pitch);
    for (uint32_t k = 1u; k < present; k++) {
        int64_t p1;
        int64_t p2;
        rattle_edge_parab_step(&pb, &p1, &p2);
        /* the deviations from the parabola, pitch Q1.15 */
        const int64_t dev = ((rattle_edge_div_trunc(edge_time_q15(e, k, k) - p1, pitch) +
                              rattle_edge_div_trunc(edge_time_q15(e, k + teeth, k) - p2, pitch)) /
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

/* The block's phase scales: the firing order's angle (bits 32 .. 43 of counts x k: the
 * full-turn bin; k < 2^40 as two 32-bit halves) and the block's phase psi (counts x k1 >> 12,
 * 2^32 per block). */
typedef struct edge_scale {
    uint32_t k_lo;
    uint32_t k_hi;
    uint64_t k1;
} edge_scale_t;

/* Harmonic h at angle ang (2^32 per turn), the table's sin at tab_s and cos at tab_c: its
 * sums, and its model term added to *g (two products accumulated one by one). */
static inline RATTLE_ALWAYS_INLINE void edge_harm_add(rattle_edge_harm_t *h, const int16_t *tab_s,
                                                      const int16_t *tab_c, uint32_t ang,
                                                      int64_t *g)
{
    /* the full-turn bin (rattle_edge_sincos() without its mask: the shift leaves 12 bits) */
    const uint32_t bin = ang >> RATTLE_EST_TABLE_SHIFT;
    const int32_t sn = tab_s[bin];
    const int32_t cs = tab_c[bin];
    h->nc -= cs;
    h->s += sn;
    *g += (int64_t)h->a * sn;
    *g += (int64_t)h->bn * cs;
}

/* The gap model's harmonics at block phase psi: their sums (harm[].nc, .s) and the last block's
 * model there (rattle_edge_fill_term() summed). A call of its own: the loop then has the
 * registers to itself. */
static RATTLE_NOINLINE int64_t edge_harmonics(rattle_edge_t *e, uint32_t psi)
{
    const int16_t *const tab_s = rattle_est_sin_q15;
    const int16_t *const tab_c = &rattle_est_sin_q15[RATTLE_EST_TABLE_COS];
    int64_t g = 0;
    uint32_t ang = psi;
    rattle_edge_harm_t *hp = e->harm;
    /* q = 1 .. P (fill_np): the angle q psi (mod 2^32) by addition; then 2 P, 3 P */
    for (uint32_t i = e->fill_np; i > 0u; i--) {
        edge_harm_add(hp, tab_s, tab_c, ang, &g);
        ang += psi;
        hp++;
    }
    const uint8_t *const xq = &e->fill_q[e->fill_np];
    for (uint32_t i = 0u; i < e->fill_nx; i++) {
        edge_harm_add(hp, tab_s, tab_c, psi * (uint32_t)xq[i], &g);
        hp++;
    }
    return g;
}

/* The gap model at block phase psi without the harmonics' sums (a block between fits): the
 * same terms as edge_harmonics(), summed in the same order. */
static RATTLE_NOINLINE int64_t edge_model(const rattle_edge_t *e, uint32_t psi)
{
    const int16_t *const tab_s = rattle_est_sin_q15;
    const int16_t *const tab_c = &rattle_est_sin_q15[RATTLE_EST_TABLE_COS];
    int64_t g = 0;
    uint32_t ang = psi;
    const rattle_edge_harm_t *hp = e->harm;
    for (uint32_t i = e->fill_np; i > 0u; i--) {
        const uint32_t bin = ang >> RATTLE_EST_TABLE_SHIFT;
        g += (int64_t)hp->a * tab_s[bin];
        g += (int64_t)hp->bn * tab_c[bin];
        ang += psi;
        hp++;
    }
    const uint8_t *const xq = &e->fill_q[e->fill_np];
    for (uint32_t i = 0u; i < e->fill_nx; i++) {
        const uint32_t bin = (psi * (uint32_t)xq[i]) >> RATTLE_EST_TABLE_SHIFT;
        g += (int64_t)hp->a * tab_s[bin];
        g += (int64_t)hp->bn * tab_c[bin];
        hp++;
    }
    return g;
}

/* Corrected time of a position (blk_t, the learned correction corr of its tooth, pitch_ct),
 * counts, at least 0 (edge_time()); below 2^32. */
static inline RATTLE_ALWAYS_INLINE uint32_t edge_time_at(uint32_t t, int32_t corr, int32_t pitch)
{
    const int64_t c = (int64_t)t - rattle_asr64((int64_t)corr * (int64_t)pitch, 15u);
    return (c < 0) ? 0u : (uint32_t)c;
}

/* The firing order's full-turn bin of time tp (bits 32 .. 43 of tp k). */
static inline RATTLE_ALWAYS_INLINE uint32_t edge_bin(const edge_scale_t *sc, uint32_t tp)
{
    const uint32_t hi = (uint32_t)(((uint64_t)tp * sc->k_lo) >> 32u) + (tp * sc->k_hi);
    return hi & (RATTLE_EST_TABLE_BINS - 1u);
}

/* The firing order's phasor sums (cos into *zc, sin into *zs) at time tp. */
static inline RATTLE_ALWAYS_INLINE void edge_phasor_add(const edge_scale_t *sc, uint32_t tp,
                                                        int32_t *zc, int32_t *zs)
{
    const uint32_t bin = edge_bin(sc, tp);
    *zc += rattle_est_sin_q15[bin + RATTLE_EST_TABLE_COS];
    *zs += rattle_est_sin_q15[bin];
}

/* The block's pass over positions p0 .. p0 + count - 1 (tooth0 the first one's tooth), in
 * position order, without the fill: Z's sums and, on a fit block with a gap (sums), the
 * harmonics' sums. */
static RATTLE_NOINLINE void edge_pass(rattle_edge_t *e, const edge_scale_t *sc, edge_sums_t *s,
                                      uint32_t p0, uint32_t tooth0, uint32_t count, bool sums)
{
    const uint32_t *const bt = &e->blk_t[p0];
    const int16_t *const cr = &e->corr[tooth0];
    const int32_t pitch = (int32_t)e->pitch_ct;
    int32_t zc = s->sc;
    int32_t zs = s->ss;
    for (uint32_t j = 0u; j < count; j++) {
        const uint32_t tp = edge_time_at(bt[j], cr[j], pitch);
        edge_phasor_add(sc, tp, &zc, &zs);
        if (sums) {
            (void)edge_harmonics(e, (uint32_t)(((uint64_t)tp * sc->k1) >> RATTLE_EDGE_K_FRAC));
        }
    }
    s->sc = zc;
    s->ss = zs;
}

/* The same over the present positions of one revolution (p0 = 0 or teeth, count = teeth - gap,
 * tooth 0 first) with the fill's least squares (rattle_edge_fill_pass()): per position d = t -
 * line + the model's angle (rattle_edge_fill_dev_of()), its kernel products into K_gp d (two per
 * missing position, no index arithmetic: on the block's circle the kernel index of a missing
 * position of the same revolution falls by one a position, of the other one rises by one). Its
 * own frame (the stack bound): the per-position work inlined here, not in
 * rattle_edge_block_end()'s frame. */
static RATTLE_NOINLINE void edge_pass_fill(rattle_edge_t *e, const edge_scale_t *sc, edge_sums_t *s,
                                           rattle_edge_fill_ctx_t *f, uint32_t p0, uint32_t count,
                                           bool fit)
{
    rattle_edge_fill_pass(e, f, p0);
    const uint32_t *const bt = &e->blk_t[p0];
    const int16_t *const cr = e->corr;
    const int32_t pitch = (int32_t)e->pitch_ct;
    const uint32_t gap = e->gap;
    const int32_t *ka = &e->kern[(uint32_t)e->teeth - gap];
    const int32_t *kb = &e->kern[gap];
    int64_t *const ra = f->raw_a;
    int64_t *const rb = f->raw_b;
    /* the line and the parabola stepped (Q16 counts), in locals */
    int64_t s_lp = f->s_lp;
    int64_t s_dp = f->s_dp;
    const int64_t curve2 = f->curve2;
    const int64_t u0 = f->u0;
    int32_t zc = s->sc;
    int32_t zs = s->ss;
    for (uint32_t j = 0u; j < count; j++) {
        const uint32_t tp = edge_time_at(bt[j], cr[j], pitch);
        edge_phasor_add(sc, tp, &zc, &zs);
        const uint32_t psi = (uint32_t)(((uint64_t)tp * sc->k1) >> RATTLE_EDGE_K_FRAC);
        const int64_t g = fit ? edge_harmonics(e, psi) : edge_model(e, psi);
        /* d = t - line + dev in 32 bits: t - line clamped to +-2^30, |dev| < 2^30 (|r23| <=
         * 2^24, t_blk < 2^31), so |d| < 2^31 and the kernel products are 32 x 32 bits */
        const int64_t line = u0 + rattle_asr64(s_lp, 16u);
        s_lp += s_dp;
        s_dp -= curve2;
        const int32_t tl =
            (int32_t)rattle_edge_fill_clamp((int64_t)tp - line, RATTLE_EDGE_FILL_DEV_MAX);
        const int32_t d32 = tl + (int32_t)rattle_edge_fill_dev_of(f, g);
        const int64_t d = (int64_t)d32;
        /* i = 0 and, with two missing teeth, i = 1 (RATTLE_EDGE_GAP_MAX = 2) */
        ra[0] += (int64_t)ka[0] * d;
        rb[0] += (int64_t)kb[0] * d;
        if (gap > 1u) {
            ra[1] += (int64_t)ka[1] * d;
            rb[1] += (int64_t)kb[-1] * d;
        }
        ka--;
        kb++;
    }
    s->sc = zc;
    s->ss = zs;
}

/* The harmonics ratio's pass over the measured block (docs/tooth-wheel.md, harmonics): the sums
 * of cos and sin of the block harmonics 2 P and 3 P over every position (the missing ones as the
 * fill placed them) at the block phase psi of its corrected time, Q0.31 (|sum| < 2^40), into
 * s[0 .. 3] (cos 2P, sin 2P, cos 3P, sin 3P). The same exact substitution as the firing order's
 * Z: no angle -> time correction. rattle_sincos_fast_q31() (error 2^-17) rather than the 12-bit
 * table: the bins are small against the firing order, and they run one block in
 * RATTLE_EDGE_HARM_BLOCKS. */
static RATTLE_NOINLINE void edge_harm_pass(const rattle_edge_t *e, uint64_t k1, int64_t *s)
{
    const uint32_t q2 = 2u * (uint32_t)e->periods;
    const uint32_t q3 = 3u * (uint32_t)e->periods;
    const uint32_t teeth = e->teeth;
    const int32_t pitch = (int32_t)e->pitch_ct;
    int64_t c2 = 0;
    int64_t s2 = 0;
    int64_t c3 = 0;
    int64_t s3 = 0;
    for (uint32_t p = 0u; p < e->block_len; p++) {
        const uint32_t k = (p < teeth) ? p : (p - teeth);
        /* the corrected time in Q15 counts, the correction's fraction kept (edge_time_at()
         * drops it: a pattern of up to a count per tooth that 2P, 3P would read as harmonics
         * after learning, at 1 MHz and a few thousand counts per pitch up to 0.008 of h);
         * tq < 2^46 and tq k1 < 2^59 (tq <= t_end 2^15, k1 = 2^44 / t_end) */
        const uint64_t tb = (uint64_t)e->blk_t[p] * 32768u;
        const int64_t tc = (int64_t)tb - ((int64_t)e->corr[k] * (int64_t)pitch);
        const uint64_t tq = (tc < 0) ? 0u : (uint64_t)tc;
        const uint32_t psi = (uint32_t)((tq * k1) >> (RATTLE_EDGE_K_FRAC + 15u));
        rattle_q31_t sn;
        rattle_q31_t cs;
        rattle_sincos_fast_q31(psi * q2, &sn, &cs);
        c2 += cs;
        s2 += sn;
        rattle_sincos_fast_q31(psi * q3, &sn, &cs);
        c3 += cs;
        s3 += sn;
    }
    s[0] = c2;
    s[1] = s2;
    s[2] = c3;
    s[3] = s3;
}

/* The measured block (now index 1 of the history) finalized as the firing order's phasor is (the
 * ramp of the mean: b_q += (m_next - m_prev) / (2 pi q)), and 2 dw_2 + 3 dw_3 into harm_amp. */
static void edge_harm_finish(rattle_edge_t *e)
{
    uint64_t amp = 0u;
    /* hz[k], hz[k + 1]: the phasor of harmonic 2 + k / 2 of the firing order */
    for (uint32_t k = 0u; k < 4u; k += 2u) {
        const uint32_t order = (k / 2u) + 2u;
        const int64_t q = (int64_t)order * (int64_t)e->periods;
        const int64_t ramp = edge_ramp(e, q);
        const int64_t a = e->hz[k];
        const int64_t b = (int64_t)edge_sat32((int64_t)e->hz[k + 1u] + ramp);
        /* |a|, |b| <= 2^31: a^2 + b^2 < 2^63 */
        const int64_t pw = (a * a) + (b * b);
        amp += (uint64_t)order * rattle_isqrt64((uint64_t)pw);
    }
    e->harm_amp = (uint32_t)amp; /* < 2^30 (rattle_edge_t.harm_amp) */
    e->harm_pend = 0u;
}

/* The harmonics ratio's schedule at the close of a block (its phasor scale k1, mean m): finish a
 * measured block whose neighbour has closed, measure this one if due. */
static void edge_harm_block(rattle_edge_t *e, uint64_t k1, int64_t m)
{
    if (e->harm_pend != 0u) {
        edge_harm_finish(e);
    }
    if (e->harm_wait > 0u) {
        e->harm_wait--;
    } else {
        int64_t s[4];
        edge_harm_pass(e, k1, s);
        /* as Z = 2 m sum / n, the sums in Q0.19 (< 2^28: 2 m sum < 2^60) */
        const int64_t den19 = (int64_t)e->block_len * 524288;
        for (uint32_t i = 0u; i < 4u; i++) {
            e->hz[i] = edge_sat32(edge_div_round(2 * m * rattle_asr64(s[i], 12u), den19));
        }
        e->harm_pend = 1u;
        e->harm_wait = (uint8_t)(RATTLE_EDGE_HARM_BLOCKS - 1u);
    }
}

/* The block's passes, its phasor and mean into the history, the gap model's fit. Its own frame
 * (the fill's context, the phase scales): rattle_edge_block_end()'s learning and windows do
 * not stack on it. */
static RATTLE_NOINLINE void edge_block_sums(rattle_edge_t *e, uint32_t t_end)
{
    const uint32_t n = e->block_len;
    if (e->pitch_ct == 0u) {
        e->pitch_ct = t_end / n;
    }
    /* angle of position p: counts x k >> 12, 2^32 per excitation period (k1: per block) */
    const uint64_t k = ((uint64_t)e->periods << (32u + RATTLE_EDGE_K_FRAC)) / t_end;
    edge_scale_t sc;
    sc.k_lo = (uint32_t)k;
    sc.k_hi = (uint32_t)(k >> 32u);
    sc.k1 = ((uint64_t)1u << (32u + RATTLE_EDGE_K_FRAC)) / t_end;
    edge_sums_t sums = {0};
    /* the gap model's phasors fitted on this block (every RATTLE_EDGE_FIT_BLOCKS-th), and on
     * the block before the harmonics ratio's measured one, whose fill then has a model one block
     * old (after a change of the signal, such as the firing resuming, an older model misplaces
     * the missing positions at 2P, 3P); RATTLE_EDGE_HARM_BLOCKS is a multiple of
     * RATTLE_EDGE_FIT_BLOCKS: after a (re)start both schedules stay aligned */
    const bool fit = (e->fill_fit == 0u) || ((e->harm_on != 0u) && (e->harm_wait == 1u));
    e->fill_fit = fit ? (uint8_t)(RATTLE_EDGE_FIT_BLOCKS - 1u) : (uint8_t)(e->fill_fit - 1u);
    if (fit) {
        for (uint32_t i = 0u; i < e->fill_k; i++) {
            e->harm[i].nc = 0;
            e->harm[i].s = 0;
        }
    }
    const uint32_t teeth = e->teeth;
    const uint32_t present = teeth - (uint32_t)e->gap;
    if (e->gap != 0u) {
        /* with a gap: the present positions first (their sums and the fill's least squares),
         * then the missing ones placed and summed (the sums are exact: their order does not
         * matter) */
        rattle_edge_fill_ctx_t fill;
        rattle_edge_fill_begin(e, t_end, &fill);
        edge_pass_fill(e, &sc, &sums, &fill, 0u, present, fit);
        edge_pass_fill(e, &sc, &sums, &fill, teeth, present, fit);
        rattle_edge_fill_end(e, &fill, t_end);
        edge_pass(e, &sc, &sums, present, present, e->gap, fit);
        edge_pass(e, &sc, &sums, teeth + present, present, e->gap, fit);
    } else {
        /* no gap model (fill_k 0) */
        edge_pass(e, &sc, &sums, 0u, 0u, teeth, false);
        edge_pass(e, &sc, &sums, teeth, 0u, teeth, false);
    }
    const int64_t sc_sum = sums.sc;
    const int64_t ss_sum = sums.ss;
    /* the block mean, saturated (a block shorter than speed_max allows never reaches here) */
    const uint64_t mu = e->k_mean / t_end;
    const int64_t m = (mu > (uint64_t)INT32_MAX) ? (int64_t)INT32_MAX : (int64_t)mu;
    /* Z = (2 / n) sum e^{-i phi} x m: a = 2 m sum cos / (n 32767), b = 2 m sum sin / (n 32767) */
    const int64_t den = (int64_t)n * 32767;
    const int32_t a = edge_sat32(edge_div_round(2 * m * sc_sum, den));
    const int32_t b = edge_sat32(edge_div_round(2 * m * ss_sum, den));
    /* on a fit block, the gap model's phasors of this block / q, in place of the ones the fill
     * used: a_q from minus the sum of cos, b_q negated (the rounding and the clamp are odd
     * functions), and the mean they are relative to */
    if (fit) {
        for (uint32_t i = 0u; i < e->fill_k; i++) {
            const int64_t dq = den * (int64_t)e->fill_q[i];
            e->harm[i].a = -edge_sat32(edge_div_round(2 * m * (int64_t)e->harm[i].nc, dq));
            e->harm[i].bn = -edge_sat32(edge_div_round(2 * m * (int64_t)e->harm[i].s, dq));
        }
        e->harm_m = edge_sat32(m);
    }
    edge_push_hist(e, a, b, edge_sat32(m), t_end);
    if (e->harm_on != 0u) {
        edge_harm_block(e, sc.k1, m);
    }
    rattle_edge_count(&e->counters.blocks);
}

void rattle_edge_block_end(rattle_edge_t *e, uint32_t t_end)
{
    const uint32_t n = e->block_len;
    if ((n == 0u) || (t_end == 0u)) {
        return; /* not initialized, or a block of no duration: nothing to close */
    }
    edge_block_sums(e, t_end);
    if ((e->learn_on != 0u) && (e->learn_shift != 0u)) {
        edge_learn_block(e, t_end);
    }
    e->pitch_ct = t_end / n;
    if (e->hist_n >= 3u) {
        edge_finalize(e);
    }
}
