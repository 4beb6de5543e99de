/* rattle: one classic CAN frame, as the codec produces and consumes it (no OS types). */
#ifndef RATTLE_CAN_H
#define RATTLE_CAN_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_CAN_MAX_LEN  8u     /* classic CAN payload limit, bytes */
#define RATTLE_CAN_SFF_MASK 0x7FFu /* 11-bit standard identifier mask */

/* A classic CAN data frame with an 11-bit identifier. */
typedef struct rattle_can_frame {
    uint32_t id;     /* standard identifier 0 .. 0x7FF (no flag bits) */
    uint8_t len;     /* payload length 0 .. 8 (bytes); the bus contract uses 8 everywhere */
    uint8_t data[8]; /* payload; bytes at index >= len are don't-care */
} rattle_can_frame_t;

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_CAN_H */
