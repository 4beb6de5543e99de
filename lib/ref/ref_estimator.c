/* Double-precision twin of lib/src/estimator_*.c: same phase accumulator, tracker, per-period
 * least-squares fit, averaging and fault handling; direct sums, exact trigonometry. */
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
    e->sx = e->sxc = e->sxs = e->sxx = 0.0;
    e->sc = e->ss = e->sc2 = e->ss2 = 0.0;
    e->skx = e->skc = e->sks = 0.0;
    e->n = 0u;
}

static void clear_window(rattle_ref_est_t *e)
{
    e->win_amp = e->win_mean = e->win_quality = 0.0;
    e->win_count = 0u;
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
    clear_window(e);
    e->out_omega = e->out_delta_omega = e->out_quality = 0.0;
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
    est->avg_periods = cfg->avg_periods;
    est->settle_periods = cfg->settle_periods;
    est->state = (uint8_t)RATTLE_EST_SETTLING;
    est->initialized = 1u;
    return RATTLE_OK;
}

/* Least-squares fit of x = a0 + a cos + b sin over the block. */
static int fit_block(const rattle_ref_est_t *e, double *mean, double *amp, double *quality)
{
    if (e->n < RATTLE_EST_MIN_SAMPLES_PER_PERIOD) {
        return 0;
    }
    const double n = (double)e->n;
    const double mc = e->sc / n;
    const double ms = e->ss / n;
    const double mc2 = e->sc2 / n;
    const double ms2 = e->ss2 / n;
    /* ramp u_k = (k - (n-1)/2) / n: means of u cos, u sin, u^2, u x */
    const double h = (n - 1.0) / 2.0;
    const double mu_c = (e->skc - h * e->sc) / (n * n);
    const double mu_s = (e->sks - h * e->ss) / (n * n);
    const double uu = (n * n - 1.0) / (12.0 * n * n);
    const double a11 = (1.0 + mc2) / 2.0 - mc * mc - mu_c * mu_c / uu;
    const double a22 = (1.0 - mc2) / 2.0 - ms * ms - mu_s * mu_s / uu;
    const double a12 = ms2 / 2.0 - mc * ms - mu_c * mu_s / uu;
    const double det = a11 * a22 - a12 * a12;
    if (det < 1.0 / 64.0) {
        return 0;
    }
    const double xm = e->sx / n;
    const double xu = (e->skx - h * e->sx) / (n * n);
    const double h1 = e->sxc / n - mc * xm;
    const double h2 = e->sxs / n - ms * xm;
    const double r1 = h1 - mu_c * xu / uu;
    const double r2 = h2 - mu_s * xu / uu;
    const double a = (a22 * r1 - a12 * r2) / det;
    const double b = (a11 * r2 - a12 * r1) / det;
    const double a0 = xm - mc * a - ms * b;
    const double a1 = (xu - mu_c * a - mu_s * b) / uu;
    const double base_mid = e->base0_ref + e->base_step * (n - 1.0) / 2.0;
    *mean = base_mid + a0;
    *amp = sqrt(a * a + b * b);
    const double var = e->sxx / n - xm * xm;
    const double fitted = a * h1 + b * h2 + a1 * xu;
    const double rss = (var > fitted) ? var - fitted : 0.0;
    const double p = (a * a + b * b) / 2.0;
    /* below one LSB of the fixed-point power format (Q.26, (rad/s)^2): no measurable signal */
    *quality = (p + rss < 0x1p-26) ? 0.0 : p / (p + rss);
    return 1;
}

static double clamp_mag(double v, double lim)
{
    return (v > lim) ? lim : ((v < -lim) ? -lim : v);
}

static void predict(rattle_ref_est_t *e)
{
    if (e->blocks >= 3u) {
        const double raw = (e->mean1 - e->mean2) * 2.0 / ((double)e->n1 + (double)e->n2);
        e->slope = (e->blocks == 3u) ? raw : e->slope + (raw - e->slope) / 2.0;
    } else {
        e->slope = 0.0;
    }
    const double span = e->speed_max - e->speed_min;
    e->slope = clamp_mag(e->slope, span / (double)(e->n1 > 0u ? e->n1 : 1u));
    double slope = e->slope;
    double pred = e->mean1 + slope * (double)e->n1;
    pred = (pred < e->speed_min) ? e->speed_min : ((pred > e->speed_max) ? e->speed_max : pred);
    e->dphi = dphi_of(e, pred);
    const uint32_t half_dphi = e->dphi / 2u; /* integer halving, as the fixed-point code */
    const double n_next = floor((TURN + (double)half_dphi) / (double)e->dphi);
    slope = clamp_mag(slope, span / n_next);
    double base0 = pred - slope * (n_next - 1.0) / 2.0;
    const double base_end = base0 + slope * n_next;
    if (base0 < 0.0 || base0 > e->speed_max || base_end < 0.0 || base_end > e->speed_max) {
        slope = 0.0;
        base0 = pred;
    }
    e->base0_ref = base0;
    e->base = base0;
    e->base_step = slope;
}

static void block_end(rattle_ref_est_t *e)
{
    double mean = e->mean1;
    double amp = 0.0;
    double quality = 0.0;
    const int ok = fit_block(e, &mean, &amp, &quality);
    e->mean2 = e->mean1;
    e->n2 = e->n1;
    e->mean1 = mean;
    e->n1 = e->n;
    if (e->periods < UINT32_MAX) {
        e->periods++;
    }
    if (!ok) {
        e->blocks = 0u;
        clear_window(e);
    } else if (e->blocks < 255u) {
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
            const double k = (double)e->win_count;
            e->out_omega = fmin(fmax(e->win_mean / k, e->speed_min), e->speed_max);
            e->out_delta_omega = e->win_amp / k;
            e->out_quality = e->win_quality / k;
            e->state = (uint8_t)RATTLE_EST_VALID;
            inc_sat(&e->counters.outputs, 1u);
            clear_window(e);
        }
    }
}

static void accumulate(rattle_ref_est_t *e, double w)
{
    const double x = w - e->base;
    e->base += e->base_step;
    /* the basis sums (sc, ss, sc2, ss2, skc, sks) use the exact phase, as the fixed-point closed
     * forms do; the data correlation uses the phase bin centre unless exact_trig is set */
    const double phi = TWO_PI * (double)e->phase / TURN;
    const double phi_d = e->exact_trig
                             ? phi
                             : TWO_PI * ((double)(e->phase >> RATTLE_REF_TABLE_SHIFT) + 0.5) /
                                   (double)(1u << (32 - RATTLE_REF_TABLE_SHIFT));
    const double c = cos(phi);
    const double s = sin(phi);
    const double cd = cos(phi_d);
    const double sd = sin(phi_d);
    e->sx += x;
    e->skx += (double)e->n * x;
    e->skc += (double)e->n * c;
    e->sks += (double)e->n * s;
    e->sxc += x * cd;
    e->sxs += x * sd;
    e->sxx += x * x;
    e->sc += c;
    e->ss += s;
    e->sc2 += cos(2.0 * phi);
    e->ss2 += sin(2.0 * phi);
    e->n++;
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
        e->mean1 = e->mean2 = w;
        e->n1 = e->n2 = 0u;
        e->dphi = dphi_of(e, w);
        e->phase = 0u;
        e->phase0 = 0u;
        e->base0_ref = w;
        e->base = w;
        e->base_step = 0.0;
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
    out->quality = valid ? est->out_quality : 0.0;
    out->state = est->state;
    out->last_fault = est->last_fault;
    out->periods = est->periods;
    out->counters = est->counters;
    return valid ? RATTLE_OK : RATTLE_ERR_NOT_READY;
}
