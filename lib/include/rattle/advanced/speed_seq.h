/* rattle: frames lost on the PinionSpeed stream, counted exactly from its 8-bit frame sequence
 * (SpeedSeq:Counter, 0..255) and the receive time against the frame cycle.
 *
 * Contract (docs/bus.md): the sender advances the sequence once per frame cycle, whether or not
 * the frame reaches the bus; so every missing number is a lost frame. The 4-bit E2E alive
 * counter alone cannot tell 16 lost frames from none. The tracker keeps a reference schedule
 * (the earliest receive time consistent with the sequence so far) and takes, for a new frame,
 * the one advance a = d8 + 256 k (k >= 0) whose a cycles lie within [elapsed - late, elapsed +
 * early]: late = RATTLE_SPEED_SEQ_LATE_CYCLES cycles (a sender or kernel that delivers late,
 * a VM stall), early = RATTLE_SPEED_SEQ_EARLY_US + RATTLE_SPEED_SEQ_EARLY_CYCLES cycles (at most
 * RATTLE_SPEED_SEQ_EARLY_MAX_CYCLES), both plus 1/RATTLE_SPEED_SEQ_DRIFT_DIV of the elapsed time
 * (sender clock error). The window is narrower than 256 cycles, so at most one a fits and the
 * count is exact, for a silence of up to about 190 000 cycles (9.5 min at the nominal 3 ms,
 * 39 s at 5 kHz). A longer silence cannot be counted: RATTLE_SPEED_SEQ_RESYNC. A number that fits
 * no advance is a stray frame or the first of a restarted sender: WRONG (do not use it); if the
 * next frame follows it in order, the stream resyncs there; after a silence of more than 256
 * cycles such a frame starts a new stream at once. Integer only, no state outside the struct. */
#ifndef RATTLE_SPEED_SEQ_H
#define RATTLE_SPEED_SEQ_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_SPEED_SEQ_LATE_CYCLES      224u   /* late tolerance, frame cycles */
#define RATTLE_SPEED_SEQ_EARLY_US         20000u /* early tolerance, us (20 ms) ... */
#define RATTLE_SPEED_SEQ_EARLY_CYCLES     2u     /* ... plus this many cycles ... */
#define RATTLE_SPEED_SEQ_EARLY_MAX_CYCLES 24u    /* ... but at most this many cycles */
#define RATTLE_SPEED_SEQ_DRIFT_DIV        16384u /* clock error allowed: 1/16384 (61 ppm) */
#define RATTLE_SPEED_SEQ_CYCLE_MIN        100u   /* shortest frame cycle accepted, us */
#define RATTLE_SPEED_SEQ_CYCLE_MAX        10000u /* longest frame cycle accepted, us */

typedef enum rattle_speed_seq_status {
    RATTLE_SPEED_SEQ_FIRST = 0,    /* first frame (or first after a reset): nothing to compare */
    RATTLE_SPEED_SEQ_OK = 1,       /* next in sequence, nothing lost */
    RATTLE_SPEED_SEQ_LOST = 2,     /* *lost >= 1 frames missing just before this one */
    RATTLE_SPEED_SEQ_REPEATED = 3, /* same number again within the tolerance: do not use */
    RATTLE_SPEED_SEQ_WRONG = 4,    /* number does not fit the elapsed time: do not use */
    RATTLE_SPEED_SEQ_RESYNC = 5    /* a new stream (after a WRONG frame, or a silence too long to
                                      count): use it; frames lost there are unknown */
} rattle_speed_seq_status_t;

/* Tracker state; caller-owned, one per PinionSpeed stream. */
typedef struct rattle_speed_seq {
    uint32_t cycle_us; /* frame cycle, us: 3 samples / sample rate (3000 at 1 kHz) */
    bool have;         /* a reference frame exists */
    bool have_cand;    /* a WRONG frame that may start a new stream */
    uint8_t last;      /* sequence number of the reference frame */
    uint8_t cand;      /* sequence number of the candidate */
    uint32_t t_ideal;  /* reference schedule time of the last frame, us (free-running, wraps) */
    uint32_t t_cand;   /* receive time of the candidate, us */
} rattle_speed_seq_t;

/* Start with no reference. cycle_us RATTLE_SPEED_SEQ_CYCLE_MIN .. _MAX, else
 * RATTLE_ERR_BELOW_MIN / RATTLE_ERR_ABOVE_MAX (s unchanged); RATTLE_ERR_NULL. */
rattle_err_t rattle_speed_seq_init(rattle_speed_seq_t *s, uint32_t cycle_us);

/* Forget the reference (an input break the caller knows of): the next frame is FIRST. */
void rattle_speed_seq_reset(rattle_speed_seq_t *s);

/* Classify frame seq (0..255) received at t_us (free-running us clock, wraps at 2^32; a time
 * before the reference counts as the same time; a silence of 2^30 us, 18 min, or more is a
 * resync, and the caller must reset before 2^31 us).
 * *lost: frames missing before this one (LOST: >= 1, else 0). s or lost NULL: WRONG. */
rattle_speed_seq_status_t rattle_speed_seq_check(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us,
                                                 uint32_t *lost);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_SPEED_SEQ_H */
