/* Private to lib/src/node_*.c: what the receive and transmit halves of the bus node share. */
#ifndef RATTLE_NODE_INTERNAL_H
#define RATTLE_NODE_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "rattle/node.h"

/* A result the node does not act on, with the reason at the call (the call cannot fail there,
 * or the failure is counted elsewhere). */
#define RATTLE_NODE_IGNORE(e) ((void)(e))

/* true if time a is at or after time b on the wrapping 32-bit us clock (|a - b| < 2^31). */
static inline bool rattle_node_at_or_after(uint32_t a, uint32_t b)
{
    return (uint32_t)(a - b) < 0x80000000u;
}

/* true if node is not NULL and rattle_node_init succeeded on it (a zeroed node, or one whose init
 * failed, is not; a never-initialized node of garbage contents is undefined, node.h). */
static inline bool rattle_node_ok(const rattle_node_t *node)
{
    return (node != NULL) && node->initialized;
}

/* The node's clock at t_us (every frame of the input block, edges, rattle_node_run; the node is
 * started): a time more than one status period before the latest seen is a clock that went back
 * (counted in clock_back: a restart, the schedule re-anchored at t_us); a smaller one is the
 * jitter of a frame stamped before the last rattle_node_run(now) and changes nothing. */
void rattle_node_clock(rattle_node_t *node, uint32_t t_us);

#endif /* RATTLE_NODE_INTERNAL_H */
