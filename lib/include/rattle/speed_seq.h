/* rattle: frames lost on the PinionSpeed stream, counted exactly from its 8-bit frame sequence
 * (SpeedSeq:Counter, 0..255) and the receive time against the frame cycle.
 *
 * The 4-bit E2E alive counter alone cannot tell 16 lost frames from none. The 8-bit sequence
 * advances by a = lost + 1 modulo 256 and the receive time by about a cycles: the tracker takes
 * the one advance a = d8 + 256 k (k >= 0) nearest to the elapsed time, and accepts it only if
 * a cycles lie within the tolerance RATTLE_SPEED_SEQ_TOL_US + RATTLE_SPEED_SEQ_TOL_CYCLES cycles
 * + 1/1024 of the elapsed time (receive-time jitter, sender clock error) of the elapsed time.
 * The count is exact while that tolerance stays below 128 cycles: for a silence shorter than
 * 366 s at the nominal 3 ms cycle (73 s at 5 kHz, 0.6 ms). A longer silence cannot be counted:
 * RATTLE_SPEED_SEQ_RESYNC. A sequence number that does not fit the time within 128 cycles of
 * the last frame is a stray frame or the first of a restarted sender: WRONG (do not use it); if
 * the next frame follows that one in order, the stream resyncs there. After a longer silence
 * (the sender paused, its sequence stood still) a frame that does not fit is a resync too.
 * Integer only, no state outside the caller's struct. */
#ifndef RATTLE_SPEED_SEQ_H
#define RATTLE_SPEED_SEQ_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_SPEED_SEQ_TOL_US     20000u /* receive-time error tolerated, us (20 ms) ... */
#define RATTLE_SPEED_SEQ_TOL_CYCLES 2u     /* ... plus this many frame cycles */
#define RATTLE_SPEED_SEQ_CYCLE_MIN  100u   /* shortest frame cycle accepted, us */
#define RATTLE_SPEED_SEQ_CYCLE_MAX  10000u /* longest frame cycle accepted, us */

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
    uint32_t t_last;   /* receive time of the reference, us (free-running, wraps) */
    uint32_t t_cand;   /* receive time of the candidate, us */
} rattle_speed_seq_t;

/* Start with no reference. cycle_us RATTLE_SPEED_SEQ_CYCLE_MIN .. _MAX, else
 * RATTLE_ERR_BELOW_MIN / RATTLE_ERR_ABOVE_MAX (s unchanged); RATTLE_ERR_NULL. */
rattle_err_t rattle_speed_seq_init(rattle_speed_seq_t *s, uint32_t cycle_us);

/* Forget the reference (an input break the caller knows of): the next frame is FIRST. */
void rattle_speed_seq_reset(rattle_speed_seq_t *s);

/* Classify frame seq (0..255) received at t_us (free-running us clock, wraps at 2^32; a time
 * before the reference counts as the same time, so a silence must stay below 2^31 us, 35 min:
 * the caller resets before).
 * *lost: frames missing before this one (LOST: >= 1, else 0). s or lost NULL: WRONG. */
rattle_speed_seq_status_t rattle_speed_seq_check(rattle_speed_seq_t *s, uint8_t seq, uint32_t t_us,
                                                 uint32_t *lost);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_SPEED_SEQ_H */
