/* PinionSpeed frame sequence tracker (see rattle/speed_seq.h). 32-bit arithmetic only: every
 * product is bounded by the ambiguity limit (tolerance < 128 cycles, cycle <= 10 ms). */
#include "rattle/speed_seq.h"

#include <stddef.h>

#define SEQ_MOD 256u

rattle_err_t rattle_speed_seq_init(rattle_speed_seq_t *s, uint32_t cycle_us)
{
    if (s == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (cycle_us < RATTLE_SPEED_SEQ_CYCLE_MIN) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (cycle_us > RATTLE_SPEED_SEQ_CYCLE_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    s->cycle_us = cycle_us;
    rattle_speed_seq_reset(s);
    return RATTLE_OK;
}

void rattle_speed_seq_reset(rattle_speed_seq_t *s)
{
    if (s != NULL) {
        s->have = false;
        s->have_cand = false;
        s->last = 0u;
        s->cand = 0u;
        s->t_last = 0u;
        s->t_cand = 0u;
    }
}

static uint32_t tolerance(const rattle_speed_seq_t *s, uint32_t dt)
{
    return RATTLE_SPEED_SEQ_TOL_US + (RATTLE_SPEED_SEQ_TOL_CYCLES * s->cycle_us) + (dt / 1024u);
}

static bool ambiguous(const rattle_speed_seq_t *s, uint32_t dt)
{
    return tolerance(s, dt) >= ((SEQ_MOD / 2u) * s->cycle_us);
}

/* Advance a >= 1 (a = d8 + 256 k) nearest to dt, or 0 if none is within the tolerance. dt is
 * not ambiguous, so dt < 1024 * 128 cycles and a * cycle < 2^32. */
static uint32_t advance_of(const rattle_speed_seq_t *s, uint8_t d8, uint32_t dt)
{
    const uint32_t c = s->cycle_us;
    const uint32_t span = SEQ_MOD * c;
    const uint32_t d8c = (uint32_t)d8 * c;
    uint32_t k = 0u;
    if (dt > d8c) {
        k = ((dt - d8c) + (span / 2u)) / span;
    }
    uint32_t a = (uint32_t)d8 + (SEQ_MOD * k);
    if (a == 0u) {
        a = SEQ_MOD; /* the same number a whole turn later */
    }
    const uint32_t ta = a * c;
    const uint32_t err = (ta > dt) ? (ta - dt) : (dt - ta);
    return (err <= tolerance(s, dt)) ? a : 0u;
}

static void take(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us)
{
    s->have = true;
    s->have_cand = false;
    s->last = seq;
    s->t_last = t_us;
}

rattle_speed_seq_status_t rattle_speed_seq_check(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us,
                                                 uint32_t *lost)
{
    if ((s == NULL) || (lost == NULL)) {
        return RATTLE_SPEED_SEQ_WRONG;
    }
    *lost = 0u;
    if (!s->have) {
        take(s, seq, t_us);
        return RATTLE_SPEED_SEQ_FIRST;
    }
    uint32_t dt = t_us - s->t_last;
    if (dt >= 0x80000000u) {
        dt = 0u; /* earlier than the reference: the same time */
    }
    if (ambiguous(s, dt)) {
        take(s, seq, t_us);
        return RATTLE_SPEED_SEQ_RESYNC;
    }
    const uint8_t d8 = (uint8_t)(seq - s->last);
    if ((d8 == 0u) && (dt < tolerance(s, dt))) {
        return RATTLE_SPEED_SEQ_REPEATED;
    }
    const uint32_t a = advance_of(s, d8, dt);
    if (a == 0u) {
        /* Does not fit: a stray frame, or the first of a restarted sender. The next frame in
         * order from it makes it the new reference. */
        bool fits_cand = false;
        if (s->have_cand) {
            uint32_t dtc = t_us - s->t_cand;
            dtc = (dtc >= 0x80000000u) ? 0u : dtc;
            const uint8_t dc = (uint8_t)(seq - s->cand);
            fits_cand = (dc != 0u) && !ambiguous(s, dtc) && (advance_of(s, dc, dtc) != 0u);
        }
        if (!fits_cand && (dt <= ((SEQ_MOD / 2u) * s->cycle_us))) {
            s->have_cand = true;
            s->cand = seq;
            s->t_cand = t_us;
            return RATTLE_SPEED_SEQ_WRONG;
        }
        take(s, seq, t_us);
        return RATTLE_SPEED_SEQ_RESYNC;
    }
    take(s, seq, t_us);
    if (a == 1u) {
        return RATTLE_SPEED_SEQ_OK;
    }
    *lost = a - 1u;
    return RATTLE_SPEED_SEQ_LOST;
}
