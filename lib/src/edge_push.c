/* Edge input hot path: per timestamp, the interval checks and the position bookkeeping. */
#include "edge_internal.h"

#include <stdbool.h>
#include <stddef.h>

/* Intervals are compared with the last pitch p: "about k pitches" is [5/8, 8/5] k p. */
#define BAND_LO 5u
#define BAND_HI 8u

typedef enum edge_class {
    EDGE_NORMAL = 0, /* one pitch */
    EDGE_GAP = 1,    /* the reference gap (gap + 1 pitches) */
    EDGE_SKIP = 2,   /* accepted, not classified (first interval, or waiting for the gap) */
    EDGE_BAD = 3     /* a fault was recorded */
} edge_class_t;

static edge_class_t edge_fault(rattle_edge_t *e, rattle_edge_fault_t fault, uint32_t *counter)
{
    rattle_edge_count(counter);
    e->counters.last_fault = (uint8_t)fault;
    if (e->running != 0u) {
        rattle_edge_count(&e->counters.resets);
    }
    rattle_edge_restart(e);
    const bool gap_like =
        (fault == RATTLE_EDGE_FAULT_LOST) || (fault == RATTLE_EDGE_FAULT_STOPPED) ||
        (fault == RATTLE_EDGE_FAULT_TIMEOUT) || (fault == RATTLE_EDGE_FAULT_GAP_MISSING);
    const rattle_est_state_t st = gap_like ? RATTLE_EST_GAP : RATTLE_EST_IMPLAUSIBLE;
    e->state = (uint8_t)st;
    return EDGE_BAD;
}

/* The pitch p of the next interval's checks, and edge_fast()'s bounds of one pitch from it:
 * dt * 8 >= 5 p and dt * 5 <= 8 p (edge_about(dt, p, 1)) within [dt_min, dt_max]. */
static void edge_set_pitch(rattle_edge_t *e, uint32_t p)
{
    /* p <= dt_max <= 6.3e7 (8 teeth at 80 MHz and 1 rad/s): 8 p stays in 32 bits */
    const uint32_t lo = ((p * BAND_LO) + (BAND_HI - 1u)) / BAND_HI;
    const uint32_t hi = (p * BAND_HI) / BAND_LO;
    e->prev_dt = p;
    e->fast_lo = (lo > e->dt_min) ? lo : e->dt_min;
    e->fast_hi = (hi < e->dt_max) ? hi : e->dt_max;
}

/* dt within [5/8, 8/5] of k pitches p. */
static bool edge_about(uint32_t dt, uint32_t p, uint32_t k)
{
    const uint64_t kp = (uint64_t)p * k;
    return (((uint64_t)dt * BAND_HI) >= (kp * BAND_LO)) &&
           (((uint64_t)dt * BAND_LO) <= (kp * BAND_HI));
}

/* The reference gap is due after this edge position. */
static bool edge_gap_due(const rattle_edge_t *e)
{
    const uint32_t tooth = (e->pos >= e->teeth) ? ((uint32_t)e->pos - e->teeth) : e->pos;
    return (e->gap != 0u) && (e->synced != 0u) && ((tooth + e->gap + 1u) == e->teeth);
}

/* Classify an interval against the confirmed pitch prev_dt. */
static edge_class_t edge_classify(rattle_edge_t *e, uint32_t dt)
{
    const uint32_t p = e->prev_dt;
    const uint32_t steps = (uint32_t)e->gap + 1u;
    if (edge_gap_due(e)) {
        if (edge_about(dt, p, steps)) {
            return EDGE_GAP;
        }
        if (edge_about(dt, p, 1u)) {
            return edge_fault(e, RATTLE_EDGE_FAULT_GAP_MISSING, &e->counters.gap_missing);
        }
    } else if (edge_about(dt, p, 1u)) {
        return EDGE_NORMAL;
    } else if ((e->gap != 0u) && (e->synced == 0u) && edge_about(dt, p, steps)) {
        return EDGE_GAP;
    } else {
        /* neither one pitch nor a gap that is due: below */
    }
    if (((uint64_t)dt * BAND_HI) < ((uint64_t)p * BAND_LO)) {
        return edge_fault(e, RATTLE_EDGE_FAULT_EXTRA, &e->counters.extra);
    }
    return edge_fault(e, RATTLE_EDGE_FAULT_LOST, &e->counters.lost);
}

/* Store an accepted interval at its positions from pos (= e->pos, passed so that a caller that
 * holds it in a register saves the reload); the missing teeth of a gap provisionally on the line
 * between its edges (placed when the block closes: rattle_edge_fill()). Returns the closing
 * block's end (its last position time) when the interval closes the block, else 0: the caller
 * runs rattle_edge_block_end() on it (which reads none of the fields this call or the rest of the
 * edge's bookkeeping writes after it: the position, the timestamp, the pitch), from the frame of
 * rattle_edge_push(), not from edge_one()'s. */
static inline RATTLE_ALWAYS_INLINE uint32_t edge_store(rattle_edge_t *e, uint32_t pos, uint32_t dt,
                                                       uint32_t steps)
{
    const uint32_t base = e->blk_t[pos];
    for (uint32_t j = 1u; j < steps; j++) {
        e->blk_t[pos + j] = base + (uint32_t)(((uint64_t)dt * j) / steps);
    }
    const uint32_t next = pos + steps;
    uint32_t t_end = 0u;
    if (next >= e->block_len) {
        t_end = base + dt;
        e->blk_t[0] = 0u;
        e->pos = 0u;
    } else {
        e->blk_t[next] = base + dt;
        e->pos = (uint16_t)next;
    }
    return t_end;
}

/* Accept the interval dt of class c ending at ts; returns edge_store()'s block end (0: none). */
static inline RATTLE_ALWAYS_INLINE uint32_t edge_accept(rattle_edge_t *e, uint32_t ts, uint32_t dt,
                                                        edge_class_t c)
{
    uint32_t t_end = 0u;
    const uint32_t steps = (c == EDGE_GAP) ? ((uint32_t)e->gap + 1u) : 1u;
    const uint32_t pitch = (steps == 1u) ? dt : (dt / steps);
    rattle_edge_count(&e->counters.edges);
    e->running = 1u;
    if ((e->synced != 0u) && (c != EDGE_SKIP)) {
        t_end = edge_store(e, e->pos, dt, steps);
    } else if ((c == EDGE_GAP) || ((e->gap == 0u) && (e->has_dt == 2u))) {
        /* the first block starts at this edge: after the gap, or at any confirmed edge */
        e->synced = 1u;
        e->pos = 0u;
        e->blk_t[0] = 0u;
        if (c == EDGE_GAP) {
            rattle_edge_count(&e->counters.syncs);
        }
    } else {
        /* waiting for the gap */
    }
    e->prev_ts = ts;
    edge_set_pitch(e, pitch);
    return t_end;
}

/* One timestamp; returns the end of the block it closes (0: none, rattle_edge_block_end() of 0
 * does nothing), closed by the caller. Out of line: rattle_edge_push()'s fast path then saves
 * fewer registers, and the block's close runs from the caller's smaller frame. */
static RATTLE_NOINLINE uint32_t edge_one(rattle_edge_t *e, uint32_t ts)
{
    if (e->has_prev == 0u) {
        e->has_prev = 1u;
        e->prev_ts = ts;
        rattle_edge_count(&e->counters.edges);
        return 0u;
    }
    const uint32_t dt = ts - e->prev_ts;
    if (dt == 0u) {
        if (e->zero_run != 0u) {
            (void)edge_fault(e, RATTLE_EDGE_FAULT_STOPPED, &e->counters.stopped);
        } else {
            e->zero_run = 1u;
            (void)edge_fault(e, RATTLE_EDGE_FAULT_DUPLICATE, &e->counters.duplicate);
        }
        return 0u;
    }
    e->zero_run = 0u;
    const uint32_t steps_max = (uint32_t)e->gap + 1u;
    edge_class_t take = EDGE_BAD; /* the class to accept the edge as (one call: inlined once) */
    bool new_ref = true;          /* else: this edge is the new reference, the pitch unknown */
    if (dt > 0x7FFFFFFFu) {
        (void)edge_fault(e, RATTLE_EDGE_FAULT_BACKWARDS, &e->counters.backwards);
    } else if (dt > (e->dt_max * steps_max)) {
        (void)edge_fault(e, RATTLE_EDGE_FAULT_LOW, &e->counters.low);
    } else if (e->has_dt != 2u) {
        /* no confirmed pitch yet: take this interval as the pitch (confirmed when the next one
         * is about the same), no fault can be judged */
        const bool same = (e->has_dt == 1u) && edge_about(dt, e->prev_dt, 1u);
        e->has_dt = same ? 2u : 1u;
        if (dt < e->dt_min) {
            (void)edge_fault(e, RATTLE_EDGE_FAULT_HIGH, &e->counters.high);
        } else {
            take = EDGE_SKIP;
        }
        new_ref = false;
    } else {
        const edge_class_t c = edge_classify(e, dt);
        if (c == EDGE_BAD) {
            /* an extra edge is dropped (the next interval is measured from the last good edge);
             * after any other fault this edge is the new reference. Either way the pitch is
             * confirmed anew: the fault may be the pitch's own (a double interval taken as the
             * gap, or as one pitch), and a wrong one kept would judge every interval after it
             * (every real pitch a gap or an extra edge, for ever) */
            if (e->counters.last_fault != (uint8_t)RATTLE_EDGE_FAULT_EXTRA) {
                e->prev_ts = ts;
            }
            e->has_dt = 0u;
            return 0u;
        }
        const uint32_t steps = (c == EDGE_GAP) ? steps_max : 1u;
        if (dt < (e->dt_min * steps)) {
            (void)edge_fault(e, RATTLE_EDGE_FAULT_HIGH, &e->counters.high);
        } else if (dt > (e->dt_max * steps)) {
            (void)edge_fault(e, RATTLE_EDGE_FAULT_LOW, &e->counters.low);
        } else {
            take = c;
        }
    }
    uint32_t t_end = 0u;
    if (take != EDGE_BAD) {
        t_end = edge_accept(e, ts, dt, take);
    } else if (new_ref) {
        /* backwards, low or high */
        e->prev_ts = ts;
        e->has_dt = 0u;
    } else {
        /* too fast before a pitch was confirmed: counted, the reference kept */
    }
    return t_end;
}

/* The usual edge in few instructions: a synced block, a confirmed pitch p, no gap due after the
 * last position, and an interval of about one pitch within the speed limits (the bounds
 * [ceil(5 p / 8), floor(8 p / 5)] and [dt_min, dt_max], the same tests as edge_classify() and
 * edge_one()). Returns false, having changed nothing, for any other edge (edge_one() then). */
static inline RATTLE_ALWAYS_INLINE bool edge_fast(rattle_edge_t *e, uint32_t ts)
{
    const uint32_t dt = ts - e->prev_ts;
    const uint32_t pos = e->pos;
    if ((e->has_dt != 2u) || (e->synced == 0u) || (dt < e->fast_lo) || (dt > e->fast_hi) ||
        (pos == e->fast_gap1) || (pos == e->fast_gap2)) {
        return false;
    }
    /* zero_run is 0 and running 1 here: synced is set only by an accepted edge, after
     * edge_one() cleared zero_run and with running set, and every path that sets zero_run or
     * clears running restarts (synced 0). rattle_edge_count() in line */
    if (e->counters.edges != UINT32_MAX) {
        e->counters.edges++;
    }
    const uint32_t t_end = edge_store(e, pos, dt, 1u); /* one step: inlined without its loop */
    if (t_end != 0u) {
        rattle_edge_block_end(e, t_end);
    }
    e->prev_ts = ts;
    edge_set_pitch(e, dt);
    return true;
}

rattle_err_t rattle_edge_push(rattle_edge_t *e, const uint32_t *ts, uint32_t n)
{
    if ((e == NULL) || ((ts == NULL) && (n > 0u))) {
        return RATTLE_ERR_NULL;
    }
    if (e->block_len == 0u) {
        return RATTLE_ERR_STATE;
    }
    for (uint32_t i = 0u; i < n; i++) {
        if (!edge_fast(e, ts[i])) {
            const uint32_t t_end = edge_one(e, ts[i]);
            if (t_end != 0u) {
                rattle_edge_block_end(e, t_end);
            }
        }
    }
    return RATTLE_OK;
}

rattle_err_t rattle_edge_idle(rattle_edge_t *e, uint32_t now)
{
    if (e == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (e->block_len == 0u) {
        return RATTLE_ERR_STATE;
    }
    const uint32_t since = now - e->prev_ts;
    if ((e->has_prev != 0u) && (since <= 0x7FFFFFFFu) &&
        (since > (e->dt_max * ((uint32_t)e->gap + 1u)))) {
        (void)edge_fault(e, RATTLE_EDGE_FAULT_TIMEOUT, &e->counters.timeout);
        /* the next edge starts a new acquisition */
        e->has_prev = 0u;
        e->has_dt = 0u;
    }
    return RATTLE_OK;
}

rattle_err_t rattle_edge_lost(rattle_edge_t *e)
{
    if (e == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (e->block_len == 0u) {
        return RATTLE_ERR_STATE;
    }
    (void)edge_fault(e, RATTLE_EDGE_FAULT_LOST, &e->counters.lost);
    e->has_prev = 0u;
    e->has_dt = 0u;
    return RATTLE_OK;
}
