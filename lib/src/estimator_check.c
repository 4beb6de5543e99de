/* Estimator configuration: range checks (one diagnostic per field) and initialization. */
#include "estimator_internal.h"

#include <stddef.h>

#define SAMPLE_RATE_MIN 500u
#define SAMPLE_RATE_MAX 5000u
#define CYLINDERS_MAX   16u
#define PERIODS_MAX     64u
/* round(2^44 / (2 pi)) = 2^31 / (2 pi) in Q13: angle per sample per rad/s per half order, times fs
 */
#define K_NUM_Q13 2799883368761ULL

static rattle_err_t est_check_fail(rattle_diag_t *diag, rattle_field_t field, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = field;
        diag->why = why;
        diag->index = 0u;
    }
    return why;
}

uint32_t rattle_est_half_order(const rattle_est_config_t *cfg)
{
    if ((cfg == NULL) || (cfg->cylinders < 1u) || (cfg->cylinders > CYLINDERS_MAX) ||
        ((cfg->strokes != 2u) && (cfg->strokes != 4u))) {
        return 0u;
    }
    return 4u * cfg->cylinders / cfg->strokes;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
uint32_t rattle_est_window_cycles(const rattle_est_config_t *cfg)
{
    if ((cfg == NULL) || (cfg->cylinders < 1u) || (cfg->cylinders > CYLINDERS_MAX)) {
        return 0u;
    }
    const uint32_t c = ((uint32_t)cfg->avg_periods + cfg->cylinders - 1u) / cfg->cylinders;
    return (c < RATTLE_EST_WINDOW_CYCLES_MIN) ? RATTLE_EST_WINDOW_CYCLES_MIN : c;
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
uint32_t rattle_est_settle_cycles(const rattle_est_config_t *cfg)
{
    if ((cfg == NULL) || (cfg->cylinders < 1u) || (cfg->cylinders > CYLINDERS_MAX)) {
        return 0u;
    }
    /* at least RATTLE_EST_SETTLE_PERIODS_MIN periods and RATTLE_EST_SETTLE_CYCLES_MIN cycles */
    const uint32_t p = (cfg->settle_periods > RATTLE_EST_SETTLE_PERIODS_MIN)
                           ? (uint32_t)cfg->settle_periods
                           : RATTLE_EST_SETTLE_PERIODS_MIN;
    const uint32_t c = (p + cfg->cylinders - 1u) / cfg->cylinders;
    return (c < RATTLE_EST_SETTLE_CYCLES_MIN) ? RATTLE_EST_SETTLE_CYCLES_MIN : c;
}

/* angle per sample per rad/s (Q13) for this configuration */
static uint64_t k_phase(const rattle_est_config_t *cfg)
{
    const uint64_t num = K_NUM_Q13 * rattle_est_half_order(cfg);
    return (num + (cfg->sample_rate_hz / 2u)) / cfg->sample_rate_hz;
}

rattle_err_t rattle_est_check(const rattle_est_config_t *cfg, rattle_diag_t *diag)
{
    if (diag != NULL) {
        diag->field = RATTLE_FIELD_NONE;
        diag->why = RATTLE_OK;
        diag->index = 0u;
    }
    if (cfg == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (cfg->sample_rate_hz < SAMPLE_RATE_MIN) {
        return est_check_fail(diag, RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->sample_rate_hz > SAMPLE_RATE_MAX) {
        return est_check_fail(diag, RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->cylinders < 1u) {
        return est_check_fail(diag, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->cylinders > CYLINDERS_MAX) {
        return est_check_fail(diag, RATTLE_FIELD_CYLINDERS, RATTLE_ERR_ABOVE_MAX);
    }
    if ((cfg->strokes != 2u) && (cfg->strokes != 4u)) {
        return est_check_fail(diag, RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED);
    }
    if (cfg->speed_min < RATTLE_EST_SPEED_MIN_LOW) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->speed_max > RATTLE_EST_SPEED_MAX_HIGH) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->speed_min >= cfg->speed_max) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_ABOVE_MAX);
    }
    /* at speed_max one period must hold >= 4 samples: dphi(speed_max) <= 2^32 / 4 */
    const uint64_t dphi_max =
        ((uint64_t)cfg->speed_max * k_phase(cfg)) >> (16u + RATTLE_EST_K_FRAC);
    if (dphi_max > ((uint64_t)1 << 32) / RATTLE_EST_MIN_SAMPLES_PER_PERIOD) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT);
    }
    if (cfg->step_max < 1) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_STEP, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->step_max > (cfg->speed_max - cfg->speed_min)) {
        return est_check_fail(diag, RATTLE_FIELD_SPEED_STEP, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->avg_periods < 1u) {
        return est_check_fail(diag, RATTLE_FIELD_AVERAGING, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->avg_periods > PERIODS_MAX) {
        return est_check_fail(diag, RATTLE_FIELD_AVERAGING, RATTLE_ERR_ABOVE_MAX);
    }
    if (cfg->settle_periods < 1u) {
        return est_check_fail(diag, RATTLE_FIELD_SETTLE, RATTLE_ERR_BELOW_MIN);
    }
    if (cfg->settle_periods > PERIODS_MAX) {
        return est_check_fail(diag, RATTLE_FIELD_SETTLE, RATTLE_ERR_ABOVE_MAX);
    }
    return RATTLE_OK;
}

rattle_err_t rattle_est_init(rattle_est_t *est, const rattle_est_config_t *cfg, rattle_diag_t *diag)
{
    if (est == NULL) {
        return RATTLE_ERR_NULL;
    }
    *est = (rattle_est_t){0};
    const rattle_err_t err = rattle_est_check(cfg, diag);
    if (err != RATTLE_OK) {
        return err;
    }
    est->k_phase = k_phase(cfg);
    est->speed_min = cfg->speed_min;
    est->speed_span = (uint32_t)cfg->speed_max - (uint32_t)cfg->speed_min;
    est->step_max = (uint32_t)cfg->step_max;
    est->fs = cfg->sample_rate_hz;
    /* 2 RATTLE_EST_DRIFT_MAX / fs in Q15.16 x 2^16, rounded: < 2^27 */
    const uint64_t drift_num = ((uint64_t)2u * (uint64_t)RATTLE_EST_DRIFT_MAX) << 16;
    const uint64_t drift_q =
        (drift_num + ((uint64_t)cfg->sample_rate_hz / 2u)) / cfg->sample_rate_hz;
    est->drift_q = (uint32_t)drift_q;
    est->cyl = cfg->cylinders;
    est->win_cycles = (uint8_t)rattle_est_window_cycles(cfg);
    est->settle_cycles = (uint8_t)rattle_est_settle_cycles(cfg);
    est->state = (uint8_t)RATTLE_EST_SETTLING;
    est->last_fault = (uint8_t)RATTLE_EST_FAULT_NONE;
    return RATTLE_OK;
}
