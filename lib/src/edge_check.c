/* Edge input: configuration check, initialization, reset, learning switch and the getters. */
#include "edge_internal.h"

#include <stddef.h>

#define CYLINDERS_MAX   16u
#define WIN_BLOCKS_MAX  16u
#define SETTLE_MIN      3u
#define SETTLE_MAX      16u
#define LEARN_SHIFT_MAX 10u
/* round(2 pi 2^32) */
#define TWO_PI_Q32 26986075409ULL

static rattle_err_t edge_fail(rattle_diag_t *diag, rattle_field_t field, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = field;
        diag->why = why;
        diag->index = 0u;
    }
    return why;
}

/* 2 pi f 2^16 / teeth: tooth speed Q15.16 = this / counts per pitch. */
static uint64_t edge_k_tooth(const rattle_edge_config_t *cfg)
{
    return ((TWO_PI_Q32 * (uint64_t)cfg->clock_hz) / cfg->teeth) >> 16;
}

static rattle_err_t edge_check_wheel(const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    if (cfg->clock_hz < RATTLE_EDGE_CLOCK_MIN) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_CLOCK, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->clock_hz > RATTLE_EDGE_CLOCK_MAX) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_CLOCK, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->teeth < RATTLE_EDGE_TEETH_MIN) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->teeth > RATTLE_EDGE_TEETH_MAX) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_ABOVE_MAX);
    }
    if ((cfg->gap > RATTLE_EDGE_GAP_MAX) || ((8u * (uint32_t)cfg->gap) > cfg->teeth)) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_GAP, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->cylinders < 1u) {
        return edge_fail(diag, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->cylinders > CYLINDERS_MAX) {
        return edge_fail(diag, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_ABOVE_MAX);
    }
    if ((cfg->strokes != 2u) && (cfg->strokes != 4u)) {
        return edge_fail(diag, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED);
    }
    /* teeth per excitation period = 2 teeth / periods per block >= 4 */
    const uint32_t periods = (4u * (uint32_t)cfg->cylinders) / cfg->strokes;
    if ((2u * (uint32_t)cfg->teeth) < (RATTLE_EDGE_MIN_TEETH_PER_PERIOD * periods)) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_TEETH, RATTLE_ERR_INCONSISTENT);
    }
    return RATTLE_OK;
}

static rattle_err_t edge_check_speed(const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    if (cfg->speed_max > RATTLE_EST_SPEED_MAX_HIGH) {
        return edge_fail(diag, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->speed_min < RATTLE_EST_SPEED_MIN_LOW) {
        return edge_fail(diag, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->speed_min >= cfg->speed_max) {
        return edge_fail(diag, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_ABOVE_MAX);
    }
    if ((edge_k_tooth(cfg) / (uint64_t)cfg->speed_max) < RATTLE_EDGE_MIN_COUNTS) {
        return edge_fail(diag, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT);
    }
    return RATTLE_OK;
}

static rattle_err_t edge_check_windows(const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    if (cfg->win_blocks < 1u) {
        return edge_fail(diag, RATTLE_FIELD_AVERAGING, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->win_blocks > WIN_BLOCKS_MAX) {
        return edge_fail(diag, RATTLE_FIELD_AVERAGING, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->settle_blocks < SETTLE_MIN) {
        return edge_fail(diag, RATTLE_FIELD_SETTLE, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->settle_blocks > SETTLE_MAX) {
        return edge_fail(diag, RATTLE_FIELD_SETTLE, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->learn_shift > LEARN_SHIFT_MAX) {
        return edge_fail(diag, RATTLE_FIELD_EDGE_LEARN, RATTLE_ERR_ABOVE_MAX);
    }
    return RATTLE_OK;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
rattle_err_t rattle_edge_check(const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    if (cfg == NULL) {
        return edge_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL);
    }
    rattle_err_t err = edge_check_wheel(cfg, diag);
    if (err == RATTLE_OK) {
        err = edge_check_speed(cfg, diag);
    }
    if (err == RATTLE_OK) {
        err = edge_check_windows(cfg, diag);
    }
    if (err == RATTLE_OK) {
        (void)edge_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK);
    }
    return err;
}

rattle_err_t rattle_edge_init(rattle_edge_t *e, const rattle_edge_config_t *cfg,
                              rattle_diag_t *diag)
{
    if (e == NULL) {
        return edge_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL);
    }
    *e = (rattle_edge_t){0};
    const rattle_err_t err = rattle_edge_check(cfg, diag);
    if (err != RATTLE_OK) {
        return err;
    }
    e->k_tooth = edge_k_tooth(cfg);
    e->k_mean = ((2u * TWO_PI_Q32) * (uint64_t)cfg->clock_hz) >> 16;
    e->dt_min = (uint32_t)(e->k_tooth / (uint64_t)cfg->speed_max);
    e->dt_max = (uint32_t)(e->k_tooth / (uint64_t)cfg->speed_min);
    e->clock_hz = cfg->clock_hz;
    e->teeth = cfg->teeth;
    e->block_len = (uint16_t)(2u * (uint32_t)cfg->teeth);
    e->gap = cfg->gap;
    /* the positions after which the gap is due (none without a gap: beyond the block) */
    e->fast_gap1 = (cfg->gap != 0u) ? (uint16_t)(cfg->teeth - cfg->gap - 1u) : UINT16_MAX;
    e->fast_gap2 = (cfg->gap != 0u) ? (uint16_t)(e->fast_gap1 + cfg->teeth) : UINT16_MAX;
    e->periods = (uint8_t)((4u * (uint32_t)cfg->cylinders) / cfg->strokes);
    e->win_blocks = cfg->win_blocks;
    e->settle_blocks = cfg->settle_blocks;
    e->learn_shift = cfg->learn_shift;
    /* the gap model (with a gap): block harmonics 1 .. P (the engine orders up to the firing
     * order) and 2 P, 3 P, each below the block's Nyquist (teeth): no aliased phasor; the
     * fill's kernel over them */
    if (cfg->gap != 0u) {
        for (uint32_t q = 1u; q < cfg->teeth; q++) {
            const uint32_t p = e->periods;
            if ((q <= p) || (q == (2u * p)) || (q == (3u * p))) {
                e->fill_q[e->fill_k] = (uint8_t)q;
                e->fill_k++;
            }
        }
        e->fill_np = e->periods; /* P < teeth: 1 .. P all taken */
        e->fill_nx = (uint8_t)(e->fill_k - e->fill_np);
        rattle_edge_fill_init(e);
    }
    /* the harmonics ratio: 2 P and 3 P below the block's Nyquist (teeth), as the gap model, on
     * wheels of RATTLE_EDGE_HARM_TEETH_MIN teeth and more */
    e->harm_on = 0u;
    if ((cfg->teeth >= RATTLE_EDGE_HARM_TEETH_MIN) &&
        ((3u * (uint32_t)e->periods) < (uint32_t)cfg->teeth)) {
        e->harm_on = 1u;
    }
    e->harm_wait = (uint8_t)(cfg->settle_blocks + 1u);
    e->state = (uint8_t)RATTLE_EST_SETTLING;
    return RATTLE_OK;
}

/* An initialized object has a block length (a zeroed one does not). */
static rattle_err_t edge_usable(const rattle_edge_t *e)
{
    if (e == NULL) {
        return RATTLE_ERR_NULL;
    }
    return (e->block_len == 0u) ? RATTLE_ERR_STATE : RATTLE_OK;
}

void rattle_edge_restart(rattle_edge_t *e)
{
    e->synced = 0u;
    e->running = 0u;
    e->pos = 0u;
    e->hist_n = 0u;
    e->fin_n = 0u;
    e->fill_fit = 0u;
    e->win_a = 0;
    e->win_b = 0;
    e->win_t = 0u;
    e->win_r = 0;
    e->win_n = 0u;
    e->out_omega = 0;
    e->out_delta_omega = 0;
    e->out_quality = 0u;
    e->harm_wait = (uint8_t)(e->settle_blocks + 1u); /* block settle + 2 is measured */
    e->harm_pend = 0u;
    if (e->gap == 0u) {
        /* no reference: the tooth identity of the next start is unknown */
        for (uint32_t k = 0u; k < RATTLE_EDGE_TEETH_MAX; k++) {
            e->corr[k] = 0;
        }
    }
}

rattle_err_t rattle_edge_reset(rattle_edge_t *e)
{
    const rattle_err_t err = edge_usable(e);
    if (err != RATTLE_OK) {
        return err;
    }
    rattle_edge_count(&e->counters.resets);
    rattle_edge_restart(e);
    e->state = (uint8_t)RATTLE_EST_SETTLING;
    return RATTLE_OK;
}

rattle_err_t rattle_edge_learn(rattle_edge_t *e, uint8_t on)
{
    const rattle_err_t err = edge_usable(e);
    if (err != RATTLE_OK) {
        return err;
    }
    if (e->learn_shift == 0u) {
        return RATTLE_ERR_STATE;
    }
    e->learn_on = (on != 0u) ? 1u : 0u;
    return RATTLE_OK;
}

static void edge_map_counters(const rattle_edge_counters_t *c, rattle_est_counters_t *o)
{
    const uint64_t missing = (uint64_t)c->lost + c->stopped + c->timeout;
    const uint64_t gaps = missing + c->gap_missing;
    const uint64_t step = (uint64_t)c->duplicate + c->backwards + c->extra;
    o->samples = c->edges;
    o->missing = (missing > UINT32_MAX) ? UINT32_MAX : (uint32_t)missing;
    o->gap_events = (gaps > UINT32_MAX) ? UINT32_MAX : (uint32_t)gaps;
    o->low = c->low;
    o->high = c->high;
    o->step = (step > UINT32_MAX) ? UINT32_MAX : (uint32_t)step;
    o->resets = c->resets;
    o->outputs = c->outputs;
    o->unexplained = c->unexplained;
}

/* The estimator's fault code of an edge fault (the bus carries rattle_est_fault_t). */
static uint8_t edge_est_fault(uint8_t f)
{
    uint8_t r;
    switch (f) {
    case (uint8_t)RATTLE_EDGE_FAULT_NONE:
        r = (uint8_t)RATTLE_EST_FAULT_NONE;
        break;
    case (uint8_t)RATTLE_EDGE_FAULT_LOW:
        r = (uint8_t)RATTLE_EST_FAULT_LOW;
        break;
    case (uint8_t)RATTLE_EDGE_FAULT_HIGH:
        r = (uint8_t)RATTLE_EST_FAULT_HIGH;
        break;
    case (uint8_t)RATTLE_EDGE_FAULT_LOST:
    case (uint8_t)RATTLE_EDGE_FAULT_STOPPED:
    case (uint8_t)RATTLE_EDGE_FAULT_TIMEOUT:
    case (uint8_t)RATTLE_EDGE_FAULT_GAP_MISSING:
        r = (uint8_t)RATTLE_EST_FAULT_MISSING;
        break;
    default:
        r = (uint8_t)RATTLE_EST_FAULT_STEP;
        break;
    }
    return r;
}

rattle_err_t rattle_edge_get(const rattle_edge_t *e, rattle_est_out_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    const rattle_err_t err = edge_usable(e);
    if (err != RATTLE_OK) {
        return err;
    }
    *out = (rattle_est_out_t){0};
    out->state = e->state;
    out->last_fault = edge_est_fault(e->counters.last_fault);
    const uint64_t periods = (uint64_t)e->hist_n * e->periods;
    out->periods = (periods > UINT32_MAX) ? UINT32_MAX : (uint32_t)periods;
    edge_map_counters(&e->counters, &out->counters);
    if (e->state == (uint8_t)RATTLE_EST_UNEXPLAINED) {
        out->quality = e->out_quality;
    }
    if (e->state != (uint8_t)RATTLE_EST_VALID) {
        return RATTLE_ERR_NOT_READY;
    }
    out->omega_m = e->out_omega;
    out->delta_omega = e->out_delta_omega;
    out->quality = e->out_quality;
    out->harmonics = e->out_harmonics; /* docs/tooth-wheel.md, harmonics */
    return RATTLE_OK;
}

rattle_err_t rattle_edge_counters(const rattle_edge_t *e, rattle_edge_counters_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    const rattle_err_t err = edge_usable(e);
    if (err != RATTLE_OK) {
        return err;
    }
    *out = e->counters;
    return RATTLE_OK;
}

rattle_q16_t rattle_edge_tooth_speed(const rattle_edge_t *e)
{
    if ((edge_usable(e) != RATTLE_OK) || (e->has_dt == 0u) || (e->prev_dt == 0u)) {
        return 0;
    }
    const uint64_t w = e->k_tooth / e->prev_dt;
    return (w > (uint64_t)INT32_MAX) ? INT32_MAX : (rattle_q16_t)w;
}

int32_t rattle_edge_pitch_error(const rattle_edge_t *e, uint32_t k)
{
    if ((edge_usable(e) != RATTLE_OK) || (k >= e->teeth)) {
        return 0;
    }
    return e->corr[k];
}
