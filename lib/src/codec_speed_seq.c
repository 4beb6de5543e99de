/* PinionSpeed frame sequence tracker (see rattle/advanced/speed_seq.h). 32-bit arithmetic only:
 * every product is bounded by the ambiguity limit (both tolerances together < 256 cycles). */
#include "rattle/advanced/speed_seq.h"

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

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
void rattle_speed_seq_reset(rattle_speed_seq_t *s)
{
    if (s != NULL) {
        s->have = false;
        s->have_cand = false;
        s->last = 0u;
        s->cand = 0u;
        s->t_ideal = 0u;
        s->t_cand = 0u;
    }
}

/* Tolerances for an elapsed time dt (us) against the reference: early (the frame came sooner
 * than its sequence says) and late. */
static uint32_t tol_early(const rattle_speed_seq_t *s, uint32_t dt)
{
    const uint32_t c = s->cycle_us;
    uint32_t e = RATTLE_SPEED_SEQ_EARLY_US + (RATTLE_SPEED_SEQ_EARLY_CYCLES * c);
    if (e > (RATTLE_SPEED_SEQ_EARLY_MAX_CYCLES * c)) {
        e = RATTLE_SPEED_SEQ_EARLY_MAX_CYCLES * c;
    }
    return e + (dt / RATTLE_SPEED_SEQ_DRIFT_DIV);
}

static uint32_t tol_late(const rattle_speed_seq_t *s, uint32_t dt)
{
    return (RATTLE_SPEED_SEQ_LATE_CYCLES * s->cycle_us) + (dt / RATTLE_SPEED_SEQ_DRIFT_DIV);
}

static bool ambiguous(const rattle_speed_seq_t *s, uint32_t dt)
{
    return (dt >= 0x40000000u) || ((tol_early(s, dt) + tol_late(s, dt)) >= (SEQ_MOD * s->cycle_us));
}

/* The advance a >= 1 (a = d8 + 256 k) with a cycles in [dt - late, dt + early], or 0 if none
 * (the window is narrower than 256 cycles: at most one fits). dt is not ambiguous. */
static uint32_t advance_of(const rattle_speed_seq_t *s, uint8_t d8, uint32_t dt)
{
    const uint32_t c = s->cycle_us;
    const uint32_t span = SEQ_MOD * c;
    const uint32_t late = tol_late(s, dt);
    uint32_t lo = 0u; /* earliest a * c allowed */
    if (dt > late) {
        lo = dt - late;
    }
    const uint32_t d8c = (uint32_t)d8 * c;
    uint32_t k = 0u;
    if (lo > d8c) {
        k = ((lo - d8c) + (span - 1u)) / span;
    }
    uint32_t a = (uint32_t)d8 + (SEQ_MOD * k);
    if (a == 0u) {
        a = SEQ_MOD; /* the same number a whole turn later */
    }
    const uint32_t ac = a * c;
    const uint32_t hi = dt + tol_early(s, dt);
    return ((ac >= lo) && (ac <= hi)) ? a : 0u;
}

/* New reference after a frame of advance a at t_us: the earliest time consistent with the
 * sequence (a late frame does not move the schedule later; 1/1024 per cycle follows a sender
 * whose clock runs slow). */
static void take(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us, uint32_t a)
{
    uint32_t ideal = t_us;
    if (s->have && (a != 0u)) {
        const uint32_t pred = s->t_ideal + (a * s->cycle_us) + ((a * s->cycle_us) / 1024u);
        if ((uint32_t)(t_us - pred) < 0x80000000u) {
            ideal = pred; /* arrived at or after the prediction: late, keep the schedule */
        }
    }
    s->have = true;
    s->have_cand = false;
    s->last = seq;
    s->t_ideal = ideal;
}

rattle_speed_seq_status_t rattle_speed_seq_check(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us,
                                                 uint32_t *lost)
{
    if ((s == NULL) || (lost == NULL)) {
        return RATTLE_SPEED_SEQ_WRONG;
    }
    *lost = 0u;
    if (!s->have) {
        take(s, seq, t_us, 0u);
        return RATTLE_SPEED_SEQ_FIRST;
    }
    uint32_t dt = t_us - s->t_ideal;
    if (dt >= 0x80000000u) {
        dt = 0u; /* earlier than the reference: the same time */
    }
    if (ambiguous(s, dt)) {
        take(s, seq, t_us, 0u);
        return RATTLE_SPEED_SEQ_RESYNC;
    }
    const uint8_t d8 = (uint8_t)(seq - s->last);
    const uint32_t a = advance_of(s, d8, dt);
    if (a == 0u) {
        if ((d8 == 0u) && (dt <= tol_late(s, dt))) {
            return RATTLE_SPEED_SEQ_REPEATED;
        }
        /* Does not fit: a stray frame, or the first of a restarted sender. The next frame in
         * order from it makes it the new reference. After a silence of more than 256 cycles a
         * frame that does not fit starts a new stream at once. */
        bool fits_cand = false;
        if (s->have_cand) {
            uint32_t dtc = t_us - s->t_cand;
            dtc = (dtc >= 0x80000000u) ? 0u : dtc;
            const uint8_t dc = (uint8_t)(seq - s->cand);
            fits_cand = (dc != 0u) && !ambiguous(s, dtc) && (advance_of(s, dc, dtc) != 0u);
        }
        if (!fits_cand && (dt <= (SEQ_MOD * s->cycle_us))) {
            s->have_cand = true;
            s->cand = seq;
            s->t_cand = t_us;
            return RATTLE_SPEED_SEQ_WRONG;
        }
        take(s, seq, t_us, 0u);
        return RATTLE_SPEED_SEQ_RESYNC;
    }
    take(s, seq, t_us, a);
    if (a == 1u) {
        return RATTLE_SPEED_SEQ_OK;
    }
    *lost = a - 1u;
    return RATTLE_SPEED_SEQ_LOST;
}
