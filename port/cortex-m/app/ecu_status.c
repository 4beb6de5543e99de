/* Library results -> bus contract status messages (see ecu_status.h). */
#include "ecu_status.h"

#include "rattle/fix.h"

static rattle_q16_t uq32_to_q16(rattle_uq32_t v)
{
    const uint64_t q16 = (v + ((uint64_t)1 << 15)) >> 16; /* rounded */
    return q16 > (uint64_t)INT32_MAX ? RATTLE_Q16_MAX : (rattle_q16_t)q16;
}

void rattle_ecu_rattle_msg(const rattle_report_t *rep, uint8_t pair, bool inputs_fresh,
                           rattle_msg_rattle_status_t *m)
{
    const rattle_msg_rattle_status_t zero = {0};
    *m = zero;
    m->pair = pair;
    if (!inputs_fresh) {
        return; /* every value "not available" */
    }
    const uint32_t v = rep->valid;
    if ((v & RATTLE_REPORT_V_FLAG) != 0u && (v & RATTLE_REPORT_V_CLASS) != 0u &&
        rep->impact_class <= (uint8_t)RATTLE_CODEC_IMPACT_DOUBLE) {
        m->valid |= RATTLE_CODEC_RS_VALID_STATUS;
        m->rattle = rep->rattle != 0u;
        m->impact_class = rep->impact_class;
    }
    rattle_q16_t level = 0;
    if ((v & RATTLE_REPORT_V_RMS) != 0u &&
        rattle_codec_rms_level(rep->rms, 32u, &level) == RATTLE_OK) {
        m->valid |= RATTLE_CODEC_RS_VALID_RMS; /* RMS UQ32.32 -> dB re 1 um/s^2 */
        m->rms_level = level;
    }
    if ((v & RATTLE_REPORT_V_INDEX) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_INDEX;
        m->index = rep->index > (uint32_t)INT32_MAX ? RATTLE_Q16_MAX : (rattle_q16_t)rep->index;
    }
    if ((v & RATTLE_REPORT_V_DB) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_DB;
        m->level_db = rep->level_db;
    }
    if ((v & RATTLE_REPORT_V_VD) != 0u) {
        m->valid |= RATTLE_CODEC_RS_VALID_VD;
        m->v_d = uq32_to_q16(rep->v_d);
    }
}

void rattle_ecu_est_msg(const rattle_est_out_t *out, bool speed_fresh,
                        rattle_msg_estimator_status_t *m)
{
    const rattle_msg_estimator_status_t zero = {0};
    *m = zero;
    m->state = out->state <= (uint8_t)RATTLE_EST_UNEXPLAINED ? out->state
                                                             : (uint8_t)RATTLE_EST_UNEXPLAINED;
    m->periods = out->periods > 255u ? 255u : (uint8_t)out->periods;
    if (speed_fresh && out->state == (uint8_t)RATTLE_EST_VALID) {
        m->valid = RATTLE_CODEC_ES_VALID_ALL;
        m->omega_m = out->omega_m;
        m->delta_omega = out->delta_omega;
        m->quality = (rattle_q16_t)out->quality; /* Q0.16 -> Q15.16: same raw value */
    } else if (speed_fresh && out->state == (uint8_t)RATTLE_EST_UNEXPLAINED) {
        m->valid = RATTLE_CODEC_ES_VALID_QUALITY; /* the quality says why */
        m->quality = (rattle_q16_t)out->quality;
    }
}
