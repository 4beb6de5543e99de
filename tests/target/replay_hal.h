/* The replay HAL: a rattle_can_hal_t without a CAN controller (QEMU models none). poll()
 * plays a const table of recorded frames into the receive ring as an RX interrupt would,
 * against a simulated clock that advances 1 ms per main-loop pass; send() hands each frame to a
 * sink (the image prints and checks it). */
#ifndef RATTLE_REPLAY_HAL_H
#define RATTLE_REPLAY_HAL_H

#include <stdbool.h>
#include <stdint.h>

#include "can_hal.h"
#include "replay_table.h"

typedef struct replay_hal {
    const replay_frame_t *frames; /* the recording */
    uint32_t n;                   /* frames in it */
    uint32_t next;                /* next frame to deliver */
    uint32_t now_us;              /* simulated clock, us */
    uint32_t step_us;             /* clock advance per poll (main-loop period) */
    rattle_err_t (*sink)(void *sink_ctx, uint32_t now_us, const rattle_can_frame_t *frame);
    void *sink_ctx;
} replay_hal_t;

/* Set up hal for the recording and fill *out with its callbacks; ring is the receive ring. */
void replay_hal_init(replay_hal_t *hal, const replay_frame_t *frames, uint32_t n,
                     rattle_can_ring_t *ring, rattle_can_hal_t *out);

/* true once every frame was delivered (the ring may still hold some). */
bool replay_hal_done(const replay_hal_t *hal);

#endif /* RATTLE_REPLAY_HAL_H */
