/* The monitor: one estimator, N gear pairs in caller storage, one report per pair. */
#include "rattle/monitor.h"

#include <stdbool.h>
#include <stddef.h>

#include "inline_hint.h"

static rattle_err_t mon_fail(rattle_diag_t *diag, rattle_field_t f, rattle_err_t why, unsigned i)
{
    if (diag != NULL) {
        diag->field = f;
        diag->why = why;
        diag->index = (uint8_t)i;
    }
    return why;
}

static void mon_zero(rattle_monitor_t *mon)
{
    rattle_monitor_t z = {0};
    *mon = z;
    mon->trans_state = (uint8_t)RATTLE_TRANS_INVALID;
}

static void pair_start(rattle_pair_t *p)
{
    (void)rattle_drag_cache_init(&p->drag, RATTLE_DRAG_CACHE_SPEED_STEP,
                                 RATTLE_DRAG_CACHE_TEMP_STEP);
    p->updates = 0u;
    p->invalid = 0u;
    p->errors = 0u;
}

rattle_err_t rattle_monitor_init(rattle_monitor_t *mon, const rattle_monitor_config_t *cfg,
                                 rattle_pair_t *pairs, uint8_t n_pairs, rattle_diag_t *diag)
{
    if ((mon == NULL) || (cfg == NULL) || (pairs == NULL)) {
        if (mon != NULL) {
            mon_zero(mon);
        }
        return mon_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL, 0u);
    }
    mon_zero(mon);
    if ((n_pairs == 0u) || (n_pairs > RATTLE_CALIB_MAX_PAIRS)) {
        return mon_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY, 0u);
    }
    if (cfg->calib == NULL) {
        return mon_fail(diag, RATTLE_FIELD_CALIBRATION, RATTLE_ERR_NULL, 0u);
    }
    rattle_err_t e = rattle_calib_verify(cfg->calib, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    if (cfg->calib->n_pairs != n_pairs) {
        return mon_fail(diag, RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY, 0u);
    }
    const rattle_est_config_t *est = &cfg->calib->est;
    mon->oil = cfg->calib->oil;
    for (unsigned i = 0u; i < n_pairs; i++) {
        pairs[i].coef = cfg->calib->pair[i];
        pairs[i].zeta_q30 = rattle_gear_zeta_q30(&pairs[i].coef);
    }
    rattle_diag_t de = {RATTLE_FIELD_NONE, RATTLE_OK, 0u};
    e = rattle_est_init(&mon->est, est, &de);
    if (e != RATTLE_OK) {
        return mon_fail(diag, de.field, de.why, 0u);
    }
    for (unsigned i = 0u; i < n_pairs; i++) {
        pair_start(&pairs[i]);
    }
    mon->pairs = pairs;
    mon->n_pairs = n_pairs;
    mon->half_order = rattle_est_half_order(est);
    mon->initialized = 1u;
    return mon_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK, 0u);
}

static rattle_err_t usable(const rattle_monitor_t *mon)
{
    if (mon == NULL) {
        return RATTLE_ERR_NULL;
    }
    return (mon->initialized != 0u) ? RATTLE_OK : RATTLE_ERR_STATE;
}

rattle_err_t rattle_monitor_use_edges(rattle_monitor_t *mon, rattle_edge_t *edge,
                                      const rattle_edge_config_t *cfg, rattle_diag_t *diag)
{
    rattle_err_t e = usable(mon);
    if ((e == RATTLE_OK) && ((edge == NULL) || (cfg == NULL))) {
        e = RATTLE_ERR_NULL;
    }
    if ((e == RATTLE_OK) && (mon->edge != NULL)) {
        e = RATTLE_ERR_STATE;
    }
    if (e != RATTLE_OK) {
        return mon_fail(diag, RATTLE_FIELD_NONE, e, 0u);
    }
    e = rattle_edge_init(edge, cfg, diag);
    if (e != RATTLE_OK) {
        return e;
    }
    /* the report's half order 2 n_o = 4 cylinders / strokes, as the estimator's */
    if (((4u * (uint32_t)cfg->cylinders) / (uint32_t)cfg->strokes) != mon->half_order) {
        return mon_fail(diag, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_INCONSISTENT, 0u);
    }
    mon->edge = edge;
    return RATTLE_OK;
}

/* RATTLE_OK if mon is initialized and takes edges (want_edges) or samples (!want_edges). */
static rattle_err_t usable_for(const rattle_monitor_t *mon, bool want_edges)
{
    rattle_err_t e = usable(mon);
    if ((e == RATTLE_OK) && ((mon->edge != NULL) != want_edges)) {
        e = RATTLE_ERR_STATE;
    }
    return e;
}

/* An input call that took n > 0 samples or edges (push result e) feeds the next update. */
static void note_input(rattle_monitor_t *mon, rattle_err_t e, uint32_t n)
{
    if ((e == RATTLE_OK) && (n != 0u)) {
        mon->fed = 1u;
    }
}

rattle_err_t rattle_monitor_push_edges(rattle_monitor_t *mon, const uint32_t *counts, uint32_t n)
{
    rattle_err_t e = usable_for(mon, true);
    if (e == RATTLE_OK) {
        e = rattle_edge_push(mon->edge, counts, n);
        note_input(mon, e, n);
    }
    return e;
}

rattle_err_t rattle_monitor_edge_idle(rattle_monitor_t *mon, uint32_t now)
{
    rattle_err_t e = usable_for(mon, true);
    return (e != RATTLE_OK) ? e : rattle_edge_idle(mon->edge, now);
}

rattle_err_t rattle_monitor_push(rattle_monitor_t *mon, const rattle_q16_t *samples, uint32_t n)
{
    rattle_err_t e = usable_for(mon, false);
    if (e == RATTLE_OK) {
        e = rattle_est_push(&mon->est, samples, n);
        note_input(mon, e, n);
    }
    return e;
}

/* Restart the settling of whichever input the monitor takes (cannot fail: initialized). */
static void input_reset(rattle_monitor_t *mon)
{
    rattle_err_t e;
    if (mon->edge != NULL) {
        e = rattle_edge_reset(mon->edge);
    } else {
        e = rattle_est_reset(&mon->est);
    }
    (void)e;
}

rattle_err_t rattle_monitor_gap(rattle_monitor_t *mon, uint32_t n_missing)
{
    rattle_err_t e = usable(mon);
    if (e != RATTLE_OK) {
        return e;
    }
    if (mon->edge != NULL) {
        /* a broken input stream: the edge input restarts (its own faults are found per edge) */
        return (n_missing == 0u) ? RATTLE_OK : rattle_edge_reset(mon->edge);
    }
    return rattle_est_gap(&mon->est, n_missing);
}

rattle_err_t rattle_monitor_set_oil(rattle_monitor_t *mon, rattle_q16_t temp_c_q16, uint8_t valid)
{
    rattle_err_t e = usable(mon);
    if (e != RATTLE_OK) {
        return e;
    }
    mon->oil_temp = valid ? temp_c_q16 : 0;
    mon->oil_valid = valid ? 1u : 0u;
    return RATTLE_OK;
}

static int state_ok(uint8_t s)
{
    return (s == (uint8_t)RATTLE_TRANS_NEUTRAL) || (s == (uint8_t)RATTLE_TRANS_IN_GEAR);
}

rattle_err_t rattle_monitor_set_state(rattle_monitor_t *mon, uint8_t trans_state)
{
    rattle_err_t e = usable(mon);
    if (e != RATTLE_OK) {
        return e;
    }
    rattle_err_t ret = RATTLE_OK;
    uint8_t st = trans_state;
    if (st > (uint8_t)RATTLE_TRANS_INVALID) {
        st = (uint8_t)RATTLE_TRANS_INVALID;
        ret = RATTLE_ERR_ABOVE_MAX;
    }
    if (st != mon->trans_state) {
        if (state_ok(st) != state_ok(mon->trans_state)) {
            input_reset(mon);
        }
        if (mon->state_changes != UINT32_MAX) {
            mon->state_changes++;
        }
        mon->trans_state = st;
    }
    return ret;
}

static void inc(uint32_t *c)
{
    if (*c != UINT32_MAX) {
        (*c)++;
    }
}

/* The inputs common to every pair's report: the estimate (its rattle_est_out_t lives only here,
 * off the stack of the pair updates), oil and transmission state. */
static RATTLE_NOINLINE void update_inputs(const rattle_monitor_t *mon, rattle_report_in_t *in)
{
    rattle_est_out_t eo;
    eo.omega_m = 0; /* the fields read below, for a failed get (mon is usable here) */
    eo.delta_omega = 0;
    eo.harmonics = 0u;
    eo.state = (uint8_t)RATTLE_EST_SETTLING;
    const rattle_err_t ee = rattle_monitor_est(mon, &eo);
    in->omega_m = eo.omega_m;
    in->delta_omega = eo.delta_omega;
    in->half_order = mon->half_order;
    in->oil_temp = mon->oil_temp;
    in->speed_valid = ((ee == RATTLE_OK) && (eo.state == (uint8_t)RATTLE_EST_VALID)) ? 1u : 0u;
    in->oil_valid = mon->oil_valid;
    in->state_ok = (uint8_t)state_ok(mon->trans_state);
    in->harmonics_high = rattle_report_harmonics_high(eo.harmonics); /* h 0 unless valid */
}

rattle_err_t rattle_monitor_update(rattle_monitor_t *mon, rattle_report_t *reports, uint8_t n)
{
    rattle_err_t e = usable(mon);
    if (e != RATTLE_OK) {
        return e;
    }
    if (reports == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (n > mon->n_pairs) {
        return RATTLE_ERR_CAPACITY;
    }
    rattle_report_in_t in;
    update_inputs(mon, &in);
    /* no sample or edge since the previous update: the estimate is stale (the monitor has no
     * clock; a silent sensor must not keep the last estimate valid) */
    if (mon->fed == 0u) { /* read from mon, not kept in a local: the update's stack */
        in.speed_valid = 0u;
    }
    rattle_err_t ret = RATTLE_OK;
    for (unsigned i = 0u; i < n; i++) {
        rattle_pair_t *p = &mon->pairs[i];
        in.zeta_q30 = p->zeta_q30;
        rattle_err_t r = rattle_report_update(&p->coef, &mon->oil, &p->drag, &in, &reports[i]);
        reports[i].pair = (uint8_t)i;
        if (mon->fed == 0u) {
            reports[i].status |= RATTLE_REPORT_S_STALE;
        }
        inc(&p->updates);
        if (r != RATTLE_OK) {
            inc(&p->errors);
        }
        uint32_t need = RATTLE_REPORT_V_SPEED | RATTLE_REPORT_V_DRAG | RATTLE_REPORT_V_FLAG |
                        RATTLE_REPORT_V_CLASS | RATTLE_REPORT_V_VD | RATTLE_REPORT_V_RMS |
                        RATTLE_REPORT_V_INDEX;
        if ((reports[i].valid & need) != need) {
            inc(&p->invalid);
        }
        if ((ret == RATTLE_OK) && (r != RATTLE_OK)) {
            ret = r;
        }
    }
    if (mon->fed == 0u) {
        ret = RATTLE_ERR_STALE;
    } else if (!in.speed_valid) {
        ret = RATTLE_ERR_NOT_READY;
    } else {
        /* ret: the first report's error */
    }
    mon->fed = 0u;
    return ret;
}

rattle_err_t rattle_monitor_est(const rattle_monitor_t *mon, rattle_est_out_t *out)
{
    rattle_err_t e = usable(mon);
    if (e != RATTLE_OK) {
        return e;
    }
    return (mon->edge != NULL) ? rattle_edge_get(mon->edge, out) : rattle_est_get(&mon->est, out);
}
