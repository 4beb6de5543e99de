/* Double-precision twin of lib/src/estimator_*.c: the same phase accumulator, cycle-mean
 * tracker, continuous baseline, edge-weighted engine-cycle windows, quality and fault handling
 * (docs/estimator.md), in double arithmetic. */
#include "rattle_ref/estimator.h"

#include <math.h>
#include <string.h>

#define TWO_PI                 6.283185307179586476925286766559
#define TURN                   4294967296.0 /* 2^32 */
#define RATTLE_REF_TABLE_SHIFT 20           /* 12-bit phase bins, as lib/src/estimator_table.c */

static void inc_sat(uint32_t *c, uint32_t d)
{
    *c = (*c > UINT32_MAX - d) ? UINT32_MAX : *c + d;
}

/* saturates just below a quarter turn, as rattle_est_dphi() */
static uint32_t dphi_of(const rattle_ref_est_t *e, double omega)
{
    const long long d = llround(omega * e->k_phase);
    return (d > 0x3FFFFFFFLL) ? 0x3FFFFFFFu : (uint32_t)d;
}

static void clear_block(rattle_ref_est_t *e)
{
    e->n = e->sw = e->sc = e->ss = e->pw = e->pc = e->ps = 0.0;
}

static void clear_win(rattle_ref_est_win_t *w)
{
    memset(w, 0, sizeof *w);
}

static void restart(rattle_ref_est_t *e, rattle_est_state_t state)
{
    if (e->has_prev) {
        inc_sat(&e->counters.resets, 1u);
    }
    e->has_prev = 0u;
    e->blocks = 0u;
    e->periods = 0u;
    clear_block(e);
    clear_win(&e->win);
    clear_win(&e->cyc);
    e->win_r = 0.0;
    e->out_omega = e->out_delta_omega = e->out_quality = e->out_harmonics = 0.0;
    e->harm = 0u;
    e->state = (uint8_t)state;
}

static void fault(rattle_ref_est_t *e, rattle_est_fault_t why)
{
    e->last_fault = (uint8_t)why;
    restart(e, (why == RATTLE_EST_FAULT_MISSING || why == RATTLE_EST_FAULT_GAP)
                   ? RATTLE_EST_GAP
                   : RATTLE_EST_IMPLAUSIBLE);
}

rattle_err_t rattle_ref_est_init(rattle_ref_est_t *est, const rattle_est_config_t *cfg,
                                 rattle_diag_t *diag)
{
    if (!est) {
        return RATTLE_ERR_NULL;
    }
    memset(est, 0, sizeof *est);
    const rattle_err_t err = rattle_est_check(cfg, diag);
    if (err != RATTLE_OK) {
        return err;
    }
    const double n_o = (double)rattle_est_half_order(cfg) / 2.0;
    est->k_phase = n_o * TURN / (TWO_PI * (double)cfg->sample_rate_hz);
    est->speed_min = (double)cfg->speed_min / 65536.0;
    est->speed_max = (double)cfg->speed_max / 65536.0;
    est->step_max = (double)cfg->step_max / 65536.0;
    est->cycle_blocks = cfg->cylinders;
    est->fs = cfg->sample_rate_hz;
    est->win_cycles_cfg = rattle_est_window_cycles(cfg);
    est->settle_cycles = rattle_est_settle_cycles(cfg);
    est->state = (uint8_t)RATTLE_EST_SETTLING;
    est->initialized = 1u;
    return RATTLE_OK;
}

static void add_sums(rattle_ref_est_sums_t *s, const rattle_ref_est_sums_t *b, double w)
{
    s->n += w * b->n;
    s->sx += w * b->sx;
    s->sxc += w * b->sxc;
    s->sxs += w * b->sxs;
}

/* Add a closed block (plain sums, rising-edge sums) to a window of nb periods; returns 1 when
 * the window is complete (its sums in *out), and the block then starts the next one. */
static int win_add(rattle_ref_est_win_t *w, const rattle_ref_est_sums_t *plain,
                   const rattle_ref_est_sums_t *edge, unsigned nb, rattle_ref_est_sums_t *out)
{
    if (w->blocks == 0u) {
        memset(&w->acc, 0, sizeof w->acc);
        add_sums(&w->acc, edge, 1.0);
        w->blocks = 1u;
        return 0;
    }
    if (w->blocks < nb) {
        add_sums(&w->acc, plain, 1.0);
        w->blocks++;
        return 0;
    }
    add_sums(&w->acc, plain, 1.0);
    add_sums(&w->acc, edge, -1.0);
    *out = w->acc;
    memset(&w->acc, 0, sizeof w->acc);
    add_sums(&w->acc, edge, 1.0);
    w->blocks = 1u;
    return 1;
}

static double clamp(double v, double lo, double hi)
{
    return (v < lo) ? lo : ((v > hi) ? hi : v);
}

#define RING RATTLE_EST_RING_LEN

/* ring entry `lag` periods before the newest */
static unsigned ring_at(const rattle_ref_est_t *e, unsigned lag)
{
    return (e->ring_head + 2u * RING - 1u - lag) % RING;
}

/* The tracker: the smooth mean speed over the last engine cycle, from the ring's last cycle + 1
 * periods with the same linear edges as the windows (the plain mean of the periods so far until
 * there are that many), extrapolated through the cycle means L and 2 L periods before
 * (L = ceil(cyl / 2); a line through one earlier mean while there are not three); from it the
 * next period's phase increment (mean predicted at its centre) and the continuous baseline
 * heading for the prediction at its end. */
static void predict(rattle_ref_est_t *e)
{
    const unsigned cyl = e->cycle_blocks;
    const unsigned len = cyl + 1u;
    const unsigned lag_l = (cyl + 1u) / 2u;
    const int full = e->blocks >= len;
    const unsigned have = full ? len : e->blocks;
    double cn = 0.0;
    double cw = 0.0;
    double span_n = 0.0; /* samples spanned */
    for (unsigned k = 0; k < have; k++) {
        const unsigned i = ring_at(e, k);
        double wn = e->ring[i].n;
        double ww = e->ring[i].sw;
        if (full && k == 0u) { /* newest: falling edge */
            wn -= e->ring[i].ne;
            ww -= e->ring[i].swe;
        } else if (full && k == len - 1u) { /* oldest: rising edge */
            wn = e->ring[i].ne;
            ww = e->ring[i].swe;
        }
        cn += wn;
        cw += ww;
        span_n += e->ring[i].n;
    }
    const double cm = cw / cn;
    const double t_now = (double)e->t;        /* samples since reset, at the next sample */
    const double c_cm = t_now - span_n / 2.0; /* centre of the samples spanned */
    const double span = e->speed_max - e->speed_min;
    const double lim = span / span_n; /* the mean moves by at most the span over the cycle */
    double s1 = 0.0;                  /* slope, rad/s per sample */
    double k2 = 0.0;                  /* curvature, rad/s per sample^2 */
    double c1 = c_cm;
    if (e->blocks > len) {
        const unsigned lag = (e->blocks - len < lag_l) ? e->blocks - len : lag_l;
        const unsigned i = ring_at(e, lag);
        c1 = e->ring[i].c_cm;
        if (c_cm > c1) {
            s1 = clamp((cm - e->ring[i].cm) / (c_cm - c1), -lim, lim);
        }
        if (e->blocks > len + 2u * lag_l - 1u && lag == lag_l) {
            const unsigned j = ring_at(e, 2u * lag_l);
            const double c2 = e->ring[j].c_cm;
            if (c1 > c2 && c_cm > c2) {
                const double s2 = clamp((e->ring[i].cm - e->ring[j].cm) / (c1 - c2), -lim, lim);
                k2 = (s1 - s2) / (c_cm - c2);
            }
        }
    }
    const unsigned newest = ring_at(e, 0u);
    /* a step of the mean inside the output window (estimator_period.c, step_check) */
    if (e->win.blocks > 0u && e->blocks >= len + 2u) {
        const double d2 = cm - 2.0 * e->ring[ring_at(e, 1u)].cm + e->ring[ring_at(e, 2u)].cm;
        const double allowed = 2.0 * (RATTLE_EST_DRIFT_MAX / 65536.0) * e->ring[newest].n / e->fs;
        if (fabs(d2) > allowed) {
            const double v = (fabs(d2) - allowed) * cyl * (RATTLE_EST_STEP_GAIN / 1000.0) /
                             (double)(cyl * e->win_cycles_cfg);
            const double r = v * v / 2.0;
            e->win_r = (r > e->win_r) ? r : e->win_r;
        }
    }
    e->ring[newest].cm = cm;
    e->ring[newest].c_cm = c_cm;
    const double n_last = e->ring[newest].n;
    const double t_mid = t_now + n_last / 2.0;
    /* Newton form through (c1, cm1), (c_cm, cm) and the curvature; the curvature term is held
     * to the speed span */
    const double d0 = t_mid - c_cm;
    const double d1 = t_mid - c1;
    const double kl = (d0 * d1 > 0.0) ? span / (d0 * d1) : 0.0;
    const double kc = clamp(k2, -kl, kl);
    const double pred = clamp(cm + s1 * d0 + kc * d0 * d1, e->speed_min, e->speed_max);
    e->dphi = dphi_of(e, pred);
    const uint32_t half_dphi = e->dphi / 2u; /* integer halving, as the fixed-point code */
    const double n_next = floor((TURN + (double)half_dphi) / (double)e->dphi);
    const double t_end = t_now + n_next;
    const double e0 = t_end - c_cm;
    const double e1 = t_end - c1;
    const double kle = (e0 * e1 > 0.0) ? span / (e0 * e1) : 0.0;
    const double ke = clamp(k2, -kle, kle);
    const double target = clamp(cm + s1 * e0 + ke * e0 * e1, e->speed_min, e->speed_max);
    e->base = clamp(e->base, 0.0, e->speed_max);
    /* spread over n_next + 1 samples, as the fixed-point code (which so stays between the
     * baseline and the target through the longest period) */
    e->base_step = (target - e->base) / (n_next + 1.0);
}

/* One engine cycle window closed: the second differences of its phasor and mean against the
 * two cycles before give the non-periodic residual r_c (docs/estimator.md, quality); a steady
 * drift of phase or speed has none. */
static void cycle_end(rattle_ref_est_t *e, const rattle_ref_est_sums_t *s)
{
    const double a = 2.0 * s->sxc / s->n;
    const double b = 2.0 * s->sxs / s->n;
    const double m = s->sx / s->n;
    if (e->cycles > RATTLE_EST_QUALITY_HISTORY) {
        const double da = a - 3.0 * e->cyc_a[0] + 3.0 * e->cyc_a[1] - e->cyc_a[2];
        const double db = b - 3.0 * e->cyc_b[0] + 3.0 * e->cyc_b[1] - e->cyc_b[2];
        const double d2 = m - 2.0 * e->cyc_m[0] + e->cyc_m[1];
        const double n = floor(s->n);
        const double allowed = 2.0 * (RATTLE_EST_DRIFT_MAX / 65536.0) * n / e->fs;
        const double excess = (fabs(d2) > allowed) ? fabs(d2) - allowed : 0.0;
        const double r = n * (da * da + db * db) / 80.0 + excess * excess;
        if (e->win.blocks > 0u && r > e->win_r) {
            e->win_r = r; /* the window's worst cycle */
        }
    }
    for (unsigned k = RATTLE_EST_QUALITY_HISTORY - 1u; k > 0u; k--) {
        e->cyc_a[k] = e->cyc_a[k - 1u];
        e->cyc_b[k] = e->cyc_b[k - 1u];
        e->cyc_m[k] = e->cyc_m[k - 1u];
    }
    e->cyc_a[0] = a;
    e->cyc_b[0] = b;
    e->cyc_m[0] = m;
    if (e->cycles < UINT32_MAX) {
        e->cycles++;
    }
}

static void publish(rattle_ref_est_t *e, const rattle_ref_est_sums_t *s)
{
    const double a = 2.0 * s->sxc / s->n;
    const double b = 2.0 * s->sxs / s->n;
    const double dw = sqrt(a * a + b * b);
    /* powers at the fixed-point resolution, (rad/s)^2 in steps of 2^-16: an amplitude below
     * 0.0055 rad/s has no measurable power, and its window is refused */
    const double p = floor(dw * dw * 65536.0 / 2.0) / 65536.0;
    const double r = floor(e->win_r * 65536.0) / 65536.0;
    const double q = (p + r <= 0.0) ? 0.0 : p / (p + r);
    e->out_omega = clamp(s->sx / s->n, e->speed_min, e->speed_max);
    e->out_delta_omega = dw;
    e->out_quality = q;
    e->out_harmonics = (dw > 0.0) ? e->harm_amp / dw : 0.0;
    if (q >= RATTLE_EST_QUALITY_MIN / 65536.0) {
        e->state = (uint8_t)RATTLE_EST_VALID;
    } else {
        e->state = (uint8_t)RATTLE_EST_UNEXPLAINED;
        inc_sat(&e->counters.unexplained, 1u);
    }
    inc_sat(&e->counters.outputs, 1u);
    e->win_r = 0.0;
}

/* The phase wrapped: the closed block's plain and rising-edge sums (weights phase / 2^32 of
 * each sample, from the running sums in closed form) feed the cycle ring, the one-cycle windows
 * and the output window; then the tracker predicts the next block. */
/* The harmonics' schedule at a period end (lib/src/estimator_harm.c): arm, start the measured
 * cycle, or add a period of n samples to it and close it after its last (the amplitudes of
 * 2 n_o and 3 n_o over its samples). */
static void harm_step(rattle_ref_est_t *e, double n)
{
    if (e->harm_wait > 2u) {
        e->harm_wait--;
    } else if (e->harm_wait == 2u) {
        e->harm = 1u;
        e->harm_wait = 1u;
    } else if (e->harm_wait == 1u) {
        e->harm = 2u;
        memset(e->h_sum, 0, sizeof e->h_sum);
        e->harm_n = 0.0;
        e->harm_left = e->cycle_blocks;
        e->harm_wait = 0u;
    } else {
        e->harm_n += n;
        if (--e->harm_left > 0u) {
            return;
        }
        const double m = e->harm_n;
        const double d2 = hypot(2.0 * e->h_sum[0] / m, 2.0 * e->h_sum[1] / m);
        const double d3 = hypot(2.0 * e->h_sum[2] / m, 2.0 * e->h_sum[3] / m);
        e->harm_amp = 2.0 * d2 + 3.0 * d3;
        e->harm = 0u;
        e->harm_wait = RATTLE_EST_HARM_PERIODS - e->cycle_blocks - 1u;
    }
}

static void block_end(rattle_ref_est_t *e)
{
    harm_step(e, e->n);
    const unsigned cyl = e->cycle_blocks;
    const double n = e->n;
    const double p0 = (double)e->phase0 / TURN;
    const double d = (double)e->dphi / TURN;
    const rattle_ref_est_sums_t plain = {n, e->sw, e->sc, e->ss};
    /* sum k y_k = n S - P */
    rattle_ref_est_sums_t edge;
    edge.n = p0 * n + d * n * (n - 1.0) / 2.0;
    edge.sx = p0 * e->sw + d * (n * e->sw - e->pw);
    edge.sxc = p0 * e->sc + d * (n * e->sc - e->pc);
    edge.sxs = p0 * e->ss + d * (n * e->ss - e->ps);
    e->ring[e->ring_head].n = n;
    e->ring[e->ring_head].sw = plain.sx;
    e->ring[e->ring_head].ne = edge.n;
    e->ring[e->ring_head].swe = edge.sx;
    e->ring_head = (e->ring_head + 1u) % RING;
    if (e->periods < UINT32_MAX) {
        e->periods++;
    }
    if (e->blocks < 255u) {
        e->blocks++;
    }
    predict(e);
    rattle_ref_est_sums_t done;
    if (win_add(&e->cyc, &plain, &edge, cyl, &done)) {
        cycle_end(e, &done);
    }
    if (e->win.blocks > 0u) {
        if (win_add(&e->win, &plain, &edge, cyl * e->win_cycles_cfg, &done)) {
            publish(e, &done);
        }
    } else if (e->blocks == e->settle_cycles * cyl + 1u) {
        (void)win_add(&e->win, &plain, &edge, cyl * e->win_cycles_cfg, &done);
        e->win_r = 0.0;
    }
    clear_block(e);
}

/* Add sample w to the block sums. */
static void accumulate(rattle_ref_est_t *e, double w)
{
    const double x = w - e->base;
    const double phi_d = e->exact_trig
                             ? TWO_PI * (double)e->phase / TURN
                             : TWO_PI * ((double)(e->phase >> RATTLE_REF_TABLE_SHIFT) + 0.5) /
                                   (double)(1u << (32 - RATTLE_REF_TABLE_SHIFT));
    e->sw += w;
    e->sc += x * cos(phi_d);
    e->ss += x * sin(phi_d);
    if (e->harm == 2u) {
        /* less the last cycle's firing order, as the fixed point */
        const double r = x - (e->cyc_a[0] * cos(phi_d) + e->cyc_b[0] * sin(phi_d));
        const uint32_t p2 = 2u * e->phase; /* the angles of 2 phi, 3 phi wrap modulo a turn */
        const uint32_t p3 = 3u * e->phase;
        const double bins = (double)(1u << (32 - RATTLE_REF_TABLE_SHIFT));
        const double phi2 = e->exact_trig
                                ? TWO_PI * (double)p2 / TURN
                                : TWO_PI * ((double)(p2 >> RATTLE_REF_TABLE_SHIFT) + 0.5) / bins;
        const double phi3 = e->exact_trig
                                ? TWO_PI * (double)p3 / TURN
                                : TWO_PI * ((double)(p3 >> RATTLE_REF_TABLE_SHIFT) + 0.5) / bins;
        e->h_sum[0] += r * cos(phi2);
        e->h_sum[1] += r * sin(phi2);
        e->h_sum[2] += r * cos(phi3);
        e->h_sum[3] += r * sin(phi3);
    }
    e->pw += e->sw;
    e->pc += e->sc;
    e->ps += e->ss;
    e->n += 1.0;
    e->base += e->base_step;
    e->t++;
}

static void one_sample(rattle_ref_est_t *e, double w)
{
    if (isnan(w)) {
        inc_sat(&e->counters.missing, 1u);
        if (!(e->last_fault == (uint8_t)RATTLE_EST_FAULT_MISSING && !e->has_prev)) {
            inc_sat(&e->counters.gap_events, 1u);
        }
        fault(e, RATTLE_EST_FAULT_MISSING);
        return;
    }
    if (w < e->speed_min) {
        inc_sat(&e->counters.low, 1u);
        fault(e, RATTLE_EST_FAULT_LOW);
        return;
    }
    if (w > e->speed_max) {
        inc_sat(&e->counters.high, 1u);
        fault(e, RATTLE_EST_FAULT_HIGH);
        return;
    }
    inc_sat(&e->counters.samples, 1u);
    if (!e->has_prev) {
        e->has_prev = 1u;
        e->prev = w;
        e->dphi = dphi_of(e, w);
        e->phase = 0u;
        e->phase0 = 0u;
        e->base = w;
        e->base_step = 0.0;
        e->t = 0u;
        e->ring_head = 0u;
        e->cycles = 0u;
        e->harm = 0u;
        e->harm_amp = 0.0;
        e->harm_wait = (e->settle_cycles - 1u) * e->cycle_blocks;
        clear_block(e);
        accumulate(e, w);
        return;
    }
    if (fabs(w - e->prev) > e->step_max) {
        e->counters.samples--;
        inc_sat(&e->counters.step, 1u);
        fault(e, RATTLE_EST_FAULT_STEP);
        return;
    }
    e->prev = w;
    const uint32_t next = e->phase + e->dphi;
    if (next < e->phase) {
        block_end(e);
        e->phase0 = next;
    }
    e->phase = next;
    accumulate(e, w);
}

void rattle_ref_est_set_exact_trig(rattle_ref_est_t *est, int exact)
{
    if (est) {
        est->exact_trig = exact ? 1u : 0u;
    }
}

rattle_err_t rattle_ref_est_push(rattle_ref_est_t *est, const double *samples, uint32_t n)
{
    if (!est || (!samples && n > 0u)) {
        return RATTLE_ERR_NULL;
    }
    if (!est->initialized) {
        return RATTLE_ERR_STATE;
    }
    for (uint32_t i = 0u; i < n; i++) {
        one_sample(est, samples[i]);
    }
    return RATTLE_OK;
}

rattle_err_t rattle_ref_est_gap(rattle_ref_est_t *est, uint32_t n_missing)
{
    if (!est) {
        return RATTLE_ERR_NULL;
    }
    if (!est->initialized) {
        return RATTLE_ERR_STATE;
    }
    if (n_missing > 0u) {
        inc_sat(&est->counters.missing, n_missing);
        inc_sat(&est->counters.gap_events, 1u);
        fault(est, RATTLE_EST_FAULT_GAP);
    }
    return RATTLE_OK;
}

rattle_err_t rattle_ref_est_reset(rattle_ref_est_t *est)
{
    if (!est) {
        return RATTLE_ERR_NULL;
    }
    if (!est->initialized) {
        return RATTLE_ERR_STATE;
    }
    inc_sat(&est->counters.resets, est->has_prev ? 0u : 1u);
    restart(est, RATTLE_EST_SETTLING);
    return RATTLE_OK;
}

rattle_err_t rattle_ref_est_get(const rattle_ref_est_t *est, rattle_ref_est_out_t *out)
{
    if (!est || !out) {
        return RATTLE_ERR_NULL;
    }
    if (!est->initialized) {
        return RATTLE_ERR_STATE;
    }
    const int valid = est->state == (uint8_t)RATTLE_EST_VALID;
    out->omega_m = valid ? est->out_omega : 0.0;
    out->delta_omega = valid ? est->out_delta_omega : 0.0;
    out->quality =
        (valid || est->state == (uint8_t)RATTLE_EST_UNEXPLAINED) ? est->out_quality : 0.0;
    out->harmonics = valid ? est->out_harmonics : 0.0;
    out->state = est->state;
    out->last_fault = est->last_fault;
    out->periods = est->periods;
    out->counters = est->counters;
    return valid ? RATTLE_OK : RATTLE_ERR_NOT_READY;
}
