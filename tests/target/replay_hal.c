/* The replay HAL (see replay_hal.h). */
#include "replay_hal.h"

#include <stddef.h>

static void replay_poll(void *ctx, rattle_can_ring_t *rx)
{
    replay_hal_t *h = ctx;
    if (h->next >= h->n) {
        return;
    }
    /* advance the clock one main-loop period, but never past the last recorded frame: the
     * recording ends there, as the host replay does */
    const uint32_t last = h->frames[h->n - 1u].t_us;
    h->now_us = (last - h->now_us > h->step_us) ? h->now_us + h->step_us : last;
    while (h->next < h->n && h->frames[h->next].t_us <= h->now_us) {
        const rattle_can_rx_t r = {h->frames[h->next].frame, h->frames[h->next].t_us};
        if (!rattle_can_ring_push(rx, &r)) {
            return; /* ring full: deliver the rest on the next pass (nothing is skipped) */
        }
        h->next++;
    }
}

static uint32_t replay_now(void *ctx)
{
    const replay_hal_t *h = ctx;
    return h->now_us;
}

static rattle_err_t replay_send(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    (void)t_us; /* the replay records the frame at the simulated clock of the send */
    replay_hal_t *h = ctx;
    return h->sink != NULL ? h->sink(h->sink_ctx, h->now_us, frame) : RATTLE_OK;
}

void replay_hal_init(replay_hal_t *hal, const replay_frame_t *frames, uint32_t n,
                     rattle_can_ring_t *ring, rattle_can_hal_t *out)
{
    hal->frames = frames;
    hal->n = n;
    hal->next = 0u;
    hal->now_us = 0u;
    hal->step_us = 1000u;
    rattle_can_ring_init(ring);
    out->ctx = hal;
    out->send = replay_send;
    out->poll = replay_poll;
    out->now_us = replay_now;
    out->rx = ring;
}

bool replay_hal_done(const replay_hal_t *hal)
{
    return hal->next >= hal->n;
}
