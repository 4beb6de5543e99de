/* Double-precision twin of lib/src/edge_*.c (see rattle_ref/edge.h). */
#include "rattle_ref/edge.h"

#include <math.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

static void inc(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

int rattle_ref_edge_init(rattle_ref_edge_t *e, const rattle_edge_config_t *cfg)
{
    memset(e, 0, sizeof(*e));
    if (rattle_edge_check(cfg, NULL) != RATTLE_OK) {
        return -1;
    }
    e->clock = cfg->clock_hz;
    e->teeth = cfg->teeth;
    e->gap = cfg->gap;
    e->block_len = 2u * cfg->teeth;
    e->periods = 4u * cfg->cylinders / cfg->strokes;
    e->win_blocks = cfg->win_blocks;
    e->settle_blocks = cfg->settle_blocks;
    e->learn_shift = cfg->learn_shift;
    const double k_tooth = TWO_PI * cfg->clock_hz / cfg->teeth;
    e->dt_min = floor(k_tooth / (cfg->speed_max / 65536.0));
    e->dt_max = floor(k_tooth / (cfg->speed_min / 65536.0));
    /* the gap fill: least squares over the block's present positions of a periodic model of
     * the block harmonics 1 .. P and 2 P, 3 P below the Nyquist (teeth), in the angle domain:
     * with the uniform grid's projection kernel k(m) = (1 + 2 sum_q cos(2 pi q m / n)) / n,
     * the fills f = (I - K_gg)^-1 K_gp d (docs/tooth-wheel.md, Method 5) */
    e->fill_k = 0u;
    for (unsigned q = 1u; cfg->gap != 0u && q < cfg->teeth; q++) {
        if (q <= e->periods || q == 2u * e->periods || q == 3u * e->periods) {
            e->fill_q[e->fill_k++] = q;
        }
    }
    const unsigned n = e->block_len;
    if (n == 0u) {
        return -1; /* 2 teeth >= 16 after rattle_edge_check(): not reached */
    }
    for (unsigned m = 0u; m < n; m++) {
        double k = 1.0;
        for (unsigned i = 0u; i < e->fill_k; i++) {
            k += 2.0 * cos(TWO_PI * e->fill_q[i] * m / n);
        }
        e->kern[m] = k / n;
    }
    e->n_gap = 2u * e->gap;
    for (unsigned j = 0u; j < e->gap; j++) {
        e->gap_pos[j] = e->teeth - e->gap + j;
        e->gap_pos[e->gap + j] = n - e->gap + j;
    }
    /* (I - K_gg)^-1 by Gauss-Jordan */
    double a[4][8] = {{0}};
    const unsigned g2 = e->n_gap;
    for (unsigned i = 0u; i < g2; i++) {
        for (unsigned j = 0u; j < g2; j++) {
            a[i][j] = (i == j) - e->kern[(e->gap_pos[i] + n - e->gap_pos[j]) % n];
        }
        a[i][g2 + i] = 1.0;
    }
    for (unsigned c = 0u; c < g2; c++) {
        const double piv = a[c][c];
        if (piv == 0.0) {
            return -1; /* I - K_gg is positive definite: not reached */
        }
        for (unsigned j = 0u; j < 2u * g2; j++) {
            a[c][j] /= piv;
        }
        for (unsigned i = 0u; i < g2; i++) {
            if (i != c) {
                const double f = a[i][c];
                for (unsigned j = 0u; j < 2u * g2; j++) {
                    a[i][j] -= f * a[c][j];
                }
            }
        }
    }
    for (unsigned i = 0u; i < g2; i++) {
        for (unsigned j = 0u; j < g2; j++) {
            e->fill_m[i][j] = a[i][g2 + j];
        }
    }
    e->harm_on = e->teeth >= RATTLE_EDGE_HARM_TEETH_MIN && 3u * e->periods < e->teeth;
    e->harm_wait = e->settle_blocks + 1u;
    e->state = RATTLE_EST_SETTLING;
    return 0;
}

void rattle_ref_edge_learn(rattle_ref_edge_t *e, int on)
{
    e->learn_on = (on != 0) && (e->learn_shift > 0u);
}

static void restart(rattle_ref_edge_t *e)
{
    e->synced = 0;
    e->running = 0;
    e->pos = 0u;
    e->hist_n = e->fin_n = e->win_n = 0u;
    e->fill_fit = 0u;
    e->win_a = e->win_b = e->win_t = e->win_r = 0.0;
    e->out_omega = e->out_dw = e->out_q = 0.0;
    e->harm_wait = e->settle_blocks + 1u;
    e->harm_pend = 0;
    if (e->gap == 0u) {
        memset(e->corr, 0, sizeof(e->corr));
    }
}

static int fault(rattle_ref_edge_t *e, rattle_edge_fault_t f, uint32_t *counter)
{
    inc(counter);
    e->counters.last_fault = (uint8_t)f;
    if (e->running) {
        inc(&e->counters.resets);
    }
    restart(e);
    const int gap_like = f == RATTLE_EDGE_FAULT_LOST || f == RATTLE_EDGE_FAULT_STOPPED ||
                         f == RATTLE_EDGE_FAULT_TIMEOUT || f == RATTLE_EDGE_FAULT_GAP_MISSING;
    e->state = gap_like ? RATTLE_EST_GAP : RATTLE_EST_IMPLAUSIBLE;
    return -1;
}

static int about(double dt, double p, double k)
{
    return dt >= 0.625 * k * p && dt <= 1.6 * k * p;
}

static double time_at(const rattle_ref_edge_t *e, unsigned p)
{
    const unsigned k = p >= e->teeth ? p - e->teeth : p;
    const double t = e->blk_t[p] - e->corr[k] * e->pitch_ct;
    return t < 0.0 ? 0.0 : t;
}

static double allow(const rattle_ref_edge_t *e, double t)
{
    return 2.0 * (RATTLE_EST_DRIFT_MAX / 65536.0) * t / e->clock;
}

static void publish(rattle_ref_edge_t *e)
{
    const double a = e->win_a / e->win_n, b = e->win_b / e->win_n;
    const double dw = sqrt(a * a + b * b);
    const double p = dw * dw / 2.0;
    const double q = (p + e->win_r > 0.0) ? p / (p + e->win_r) : 0.0;
    inc(&e->counters.outputs);
    e->out_q = q;
    if (q * 65536.0 >= RATTLE_EST_QUALITY_MIN) {
        e->state = RATTLE_EST_VALID;
        e->out_omega = 2.0 * TWO_PI * e->clock * e->win_n / e->win_t;
        e->out_dw = dw;
        e->out_h = e->harm_on ? e->harm_amp / dw : -1.0;
    } else {
        inc(&e->counters.unexplained);
        e->state = RATTLE_EST_UNEXPLAINED;
        e->out_omega = e->out_dw = 0.0;
    }
    e->win_a = e->win_b = e->win_t = e->win_r = 0.0;
    e->win_n = 0u;
}

static void finalize(rattle_ref_edge_t *e)
{
    for (unsigned i = RATTLE_EDGE_HIST - 1u; i > 0u; i--) {
        e->fa[i] = e->fa[i - 1u];
        e->fb[i] = e->fb[i - 1u];
    }
    e->fa[0] = e->za[1];
    e->fb[0] = e->zb[1] + (e->zm[0] - e->zm[2]) / (TWO_PI * e->periods);
    e->fin_n++;
    if (e->fin_n <= e->settle_blocks) {
        return;
    }
    const double da = e->fa[0] - 3 * e->fa[1] + 3 * e->fa[2] - e->fa[3];
    const double db = e->fb[0] - 3 * e->fb[1] + 3 * e->fb[2] - e->fb[3];
    const double d2 = e->zm[1] - 2 * e->zm[2] + e->zm[3];
    double bend = fabs(d2) - allow(e, e->zt[1]);
    bend = bend > 0.0 ? bend : 0.0;
    const double d1a = e->fa[0] - e->fa[1], d1b = e->fb[0] - e->fb[1];
    const double r = e->block_len * (da * da + db * db) / 80.0 +
                     e->block_len * (d1a * d1a + d1b * d1b) / 8.0 + bend * bend;
    e->win_a += e->fa[0];
    e->win_b += e->fb[0];
    e->win_t += e->zt[1];
    e->win_r = fmax(e->win_r, r);
    e->win_n++;
    if (e->win_n >= e->win_blocks) {
        publish(e);
    }
}

static double dev(const rattle_ref_edge_t *e, unsigned p, double t_n, double t_end)
{
    const double n = e->teeth, x = p;
    const double q = t_n * x * (2 * n - x) / (n * n) + t_end * x * (x - n) / (2 * n * n);
    return (time_at(e, p) - q) / e->pitch_ct;
}

static void learn_block(rattle_ref_edge_t *e, double t_end)
{
    const double z = hypot(e->za[0], e->zb[0]);
    const double d2 = e->zm[0] - 2 * e->zm[1] + e->zm[2];
    if (e->hist_n < 3u || z > e->zm[0] * RATTLE_EDGE_LEARN_DW_MAX / 65536.0 ||
        fabs(d2) > allow(e, t_end)) {
        inc(&e->counters.learn_frozen);
        return;
    }
    const double t_n = time_at(e, e->teeth);
    const double d0 = dev(e, 0u, t_n, t_end);
    const double lim = RATTLE_EDGE_LEARN_MAX / 32768.0;
    for (unsigned k = 1u; k < e->teeth - e->gap; k++) {
        const double d = 0.5 * (dev(e, k, t_n, t_end) + dev(e, k + e->teeth, t_n, t_end)) - d0;
        double c = e->corr[k] + ldexp(d, -(int)e->learn_shift);
        e->corr[k] = c > lim ? lim : (c < -lim ? -lim : c);
    }
    inc(&e->counters.learned);
}

/* The last block's model omega = m + sum_q a_q cos(q psi) + b_q sin(q psi) (q = fill_q[],
 * psi = 2 pi t / T over this block's length T) at t counts: the fluctuation's angle in
 * mean-speed counts, dev = T sum_q (a_q sin q psi - b_q cos q psi) / (2 pi q m), and
 * *du = 1 + fluctuation / m. Without a model (the first block) 0 and 1. */
static double model(const rattle_ref_edge_t *e, double t, double t_blk, double *du)
{
    *du = 1.0;
    if (e->hist_n == 0u) {
        return 0.0;
    }
    const double m = e->hm, k = TWO_PI / t_blk;
    double d = 0.0, w = 0.0;
    for (unsigned i = 0; i < e->fill_k; i++) {
        const unsigned q = e->fill_q[i];
        const double ph = q * k * t;
        d += (e->ha[i] * sin(ph) - e->hb[i] * cos(ph)) / q;
        w += e->ha[i] * cos(ph) + e->hb[i] * sin(ph);
    }
    *du = 1.0 + w / m;
    return d / (k * m);
}

/* The missing positions of the block that closes at t_end: the deviations d_p of the present
 * positions from the block's line and its drift parabola D x (1 - x) (D from the last block's
 * length: a ramp of the mean), least squares of the periodic model over them, placed. */
static void fill_gaps(rattle_ref_edge_t *e, double t_end)
{
    const unsigned n = e->block_len;
    const double tp = e->zt[0];
    const double dd = (e->hist_n > 0u) ? t_end * t_end * (tp - t_end) / (tp * (t_end + tp)) : 0.0;
    double du;
    const double u0 = model(e, 0.0, t_end, &du);
    const double u1 = t_end + model(e, t_end, t_end, &du);
    double raw[4] = {0}, base[4] = {0};
    unsigned gi = 0u;
    for (unsigned p = 0u; p < n; p++) {
        const double x = (double)p / n;
        const double line = u0 + (u1 - u0) * x + dd * x * (1.0 - x);
        if (gi < e->n_gap && p == e->gap_pos[gi]) {
            base[gi++] = line;
            continue;
        }
        const double t = time_at(e, p);
        const double d = t + model(e, t, t_end, &du) - line;
        for (unsigned i = 0u; i < e->n_gap; i++) {
            raw[i] += e->kern[(e->gap_pos[i] + n - p) % n] * d;
        }
    }
    for (unsigned i = 0u; i < e->n_gap; i++) {
        double f = 0.0;
        for (unsigned j = 0u; j < e->n_gap; j++) {
            f += e->fill_m[i][j] * raw[j];
        }
        const double target = base[i] + f;
        double t = e->blk_t[e->gap_pos[i]];
        for (int it = 0; it < 3; it++) {
            const double u = t + model(e, t, t_end, &du);
            t -= (u - target) / du;
        }
        e->blk_t[e->gap_pos[i]] = t;
    }
}

/* The harmonics ratio (docs/tooth-wheel.md, harmonics): the block harmonics 2 P and 3 P of the
 * measured block (exact trigonometry), finalized with the ramp of the mean when the next block
 * has closed, 2 dw_2 + 3 dw_3 into harm_amp. */
static void harm_block(rattle_ref_edge_t *e, double t_end, double m)
{
    if (e->harm_pend) {
        const double dm = e->zm[0] - e->zm[2];
        e->harm_amp = 0.0;
        for (unsigned h = 2u, k = 0u; h <= 3u; h++, k += 2u) {
            const double q = (double)h * e->periods;
            e->harm_amp += h * hypot(e->hz[k], e->hz[k + 1u] + dm / (TWO_PI * q));
        }
        e->harm_pend = 0;
    }
    if (e->harm_wait > 0u) {
        e->harm_wait--;
        return;
    }
    double s[4] = {0};
    for (unsigned p = 0u; p < e->block_len; p++) {
        const double psi = TWO_PI * time_at(e, p) / t_end;
        for (unsigned h = 2u, k = 0u; h <= 3u; h++, k += 2u) {
            s[k] += cos((double)h * e->periods * psi);
            s[k + 1u] += sin((double)h * e->periods * psi);
        }
    }
    for (unsigned i = 0u; i < 4u; i++) {
        e->hz[i] = 2.0 * m * s[i] / e->block_len;
    }
    e->harm_pend = 1;
    e->harm_wait = RATTLE_EDGE_HARM_BLOCKS - 1u;
}

static void block_end(rattle_ref_edge_t *e, double t_end)
{
    const unsigned n = e->block_len;
    if (e->pitch_ct == 0.0) {
        e->pitch_ct = t_end / n;
    }
    fill_gaps(e, t_end);
    /* the gap model's phasors fitted on every RATTLE_EDGE_FIT_BLOCKS-th block and on the block
     * before the harmonics ratio's measured one (as the fixed-point input) */
    const int fit = (e->fill_fit == 0u) || (e->harm_on && e->harm_wait == 1u);
    e->fill_fit = fit ? RATTLE_EDGE_FIT_BLOCKS - 1u : e->fill_fit - 1u;
    double sc = 0.0, ss = 0.0, hc[RATTLE_EDGE_FILL_MAX] = {0}, hs[RATTLE_EDGE_FILL_MAX] = {0};
    for (unsigned p = 0u; p < n; p++) {
        const double psi = TWO_PI * time_at(e, p) / t_end;
        sc += cos(e->periods * psi);
        ss += sin(e->periods * psi);
        for (unsigned q = 0; q < e->fill_k; q++) {
            hc[q] += cos(e->fill_q[q] * psi);
            hs[q] += sin(e->fill_q[q] * psi);
        }
    }
    const double m = 2.0 * TWO_PI * e->clock / t_end;
    if (fit) {
        for (unsigned q = 0; q < e->fill_k; q++) {
            e->ha[q] = 2.0 * m * hc[q] / n;
            e->hb[q] = 2.0 * m * hs[q] / n;
        }
        e->hm = m;
    }
    for (unsigned i = RATTLE_EDGE_HIST; i > 0u; i--) {
        e->za[i] = e->za[i - 1u];
        e->zb[i] = e->zb[i - 1u];
        e->zm[i] = e->zm[i - 1u];
        e->zt[i] = e->zt[i - 1u];
    }
    e->za[0] = 2.0 * m * sc / n;
    e->zb[0] = 2.0 * m * ss / n;
    e->zm[0] = m;
    e->zt[0] = t_end;
    e->hist_n++;
    if (e->harm_on) {
        harm_block(e, t_end, m);
    }
    inc(&e->counters.blocks);
    if (e->learn_on) {
        learn_block(e, t_end);
    }
    e->pitch_ct = t_end / n;
    if (e->hist_n >= 3u) {
        finalize(e);
    }
}

static void store(rattle_ref_edge_t *e, double dt, unsigned steps)
{
    const double base = e->blk_t[e->pos];
    for (unsigned j = 1u; j < steps; j++) {
        e->blk_t[e->pos + j] = base + dt * j / steps; /* placed at the block's end */
    }
    const unsigned next = e->pos + steps;
    if (next >= e->block_len) {
        block_end(e, base + dt);
        e->blk_t[0] = 0.0;
        e->pos = 0u;
    } else {
        e->blk_t[next] = base + dt;
        e->pos = next;
    }
}

static void accept(rattle_ref_edge_t *e, uint32_t ts, double dt, int gap_cls, int skip)
{
    const unsigned steps = gap_cls ? e->gap + 1u : 1u;
    const double pitch = steps == 1u ? dt : floor(dt / steps);
    inc(&e->counters.edges);
    e->running = 1;
    if (e->synced && !skip) {
        store(e, dt, steps);
    } else if (gap_cls || (e->gap == 0u && e->has_dt == 2)) {
        e->synced = 1;
        e->pos = 0u;
        e->blk_t[0] = 0.0;
        if (gap_cls) {
            inc(&e->counters.syncs);
        }
    }
    e->prev_ts = ts;
    e->prev_dt = pitch;
}

static int gap_due(const rattle_ref_edge_t *e)
{
    const unsigned tooth = e->pos >= e->teeth ? e->pos - e->teeth : e->pos;
    return e->gap != 0u && e->synced && tooth + e->gap + 1u == e->teeth;
}

/* 1: normal, 2: gap, -1: fault */
static int classify(rattle_ref_edge_t *e, double dt)
{
    const double p = e->prev_dt, steps = e->gap + 1.0;
    if (gap_due(e)) {
        if (about(dt, p, steps)) {
            return 2;
        }
        if (about(dt, p, 1.0)) {
            return fault(e, RATTLE_EDGE_FAULT_GAP_MISSING, &e->counters.gap_missing);
        }
    } else if (about(dt, p, 1.0)) {
        return 1;
    } else if (e->gap != 0u && !e->synced && about(dt, p, steps)) {
        return 2;
    }
    if (dt < 0.625 * p) {
        return fault(e, RATTLE_EDGE_FAULT_EXTRA, &e->counters.extra);
    }
    return fault(e, RATTLE_EDGE_FAULT_LOST, &e->counters.lost);
}

static void one(rattle_ref_edge_t *e, uint32_t ts)
{
    if (!e->has_prev) {
        e->has_prev = 1;
        e->prev_ts = ts;
        inc(&e->counters.edges);
        return;
    }
    const uint32_t dtu = ts - e->prev_ts;
    const double dt = dtu;
    if (dtu == 0u) {
        if (e->zero_run) {
            fault(e, RATTLE_EDGE_FAULT_STOPPED, &e->counters.stopped);
        } else {
            e->zero_run = 1;
            fault(e, RATTLE_EDGE_FAULT_DUPLICATE, &e->counters.duplicate);
        }
        return;
    }
    e->zero_run = 0;
    const double steps_max = e->gap + 1.0;
    if (dtu > 0x7FFFFFFFu) {
        fault(e, RATTLE_EDGE_FAULT_BACKWARDS, &e->counters.backwards);
    } else if (dt > e->dt_max * steps_max) {
        fault(e, RATTLE_EDGE_FAULT_LOW, &e->counters.low);
    } else if (e->has_dt != 2) {
        const int same = e->has_dt == 1 && about(dt, e->prev_dt, 1.0);
        e->has_dt = same ? 2 : 1;
        if (dt < e->dt_min) {
            fault(e, RATTLE_EDGE_FAULT_HIGH, &e->counters.high);
        } else {
            accept(e, ts, dt, 0, 1);
        }
        return;
    } else {
        const int c = classify(e, dt);
        if (c < 0) {
            /* the pitch is confirmed anew after any fault of the classification (lib) */
            if (e->counters.last_fault != RATTLE_EDGE_FAULT_EXTRA) {
                e->prev_ts = ts;
            }
            e->has_dt = 0;
            return;
        }
        const double steps = c == 2 ? steps_max : 1.0;
        if (dt < e->dt_min * steps) {
            fault(e, RATTLE_EDGE_FAULT_HIGH, &e->counters.high);
        } else if (dt > e->dt_max * steps) {
            fault(e, RATTLE_EDGE_FAULT_LOW, &e->counters.low);
        } else {
            accept(e, ts, dt, c == 2, 0);
            return;
        }
    }
    e->prev_ts = ts;
    e->has_dt = 0;
}

void rattle_ref_edge_push(rattle_ref_edge_t *e, const uint32_t *ts, uint32_t n)
{
    for (uint32_t i = 0u; i < n; i++) {
        one(e, ts[i]);
    }
}

void rattle_ref_edge_lost(rattle_ref_edge_t *e)
{
    fault(e, RATTLE_EDGE_FAULT_LOST, &e->counters.lost);
    e->has_prev = 0;
    e->has_dt = 0;
}

int rattle_ref_edge_get(const rattle_ref_edge_t *e, rattle_est_out_t *out)
{
    memset(out, 0, sizeof(*out));
    out->state = (uint8_t)e->state;
    out->counters.samples = e->counters.edges;
    out->counters.outputs = e->counters.outputs;
    out->counters.unexplained = e->counters.unexplained;
    out->counters.resets = e->counters.resets;
    if (e->state == RATTLE_EST_UNEXPLAINED || e->state == RATTLE_EST_VALID) {
        out->quality = (uint16_t)fmin(65535.0, floor(e->out_q * 65536.0));
    }
    if (e->state != RATTLE_EST_VALID) {
        return -1;
    }
    out->omega_m = (rattle_q16_t)lround(e->out_omega * 65536.0);
    out->delta_omega = (rattle_q16_t)lround(e->out_dw * 65536.0);
    out->harmonics = e->harm_on ? (uint16_t)fmin(RATTLE_EST_HARMONICS_MAX, round(e->out_h * 4096.0))
                                : (uint16_t)RATTLE_EST_HARMONICS_UNMEASURED;
    return 0;
}
