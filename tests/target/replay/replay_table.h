/* The replay test's tables, generated at build time by replay_gen (host) into
 * <build>/gen/replay_<name>.c: the calibration, the recorded input frames (candump -L log) and
 * the status frames the HOST build of the same ECU application sent for them. */
#ifndef RATTLE_REPLAY_TABLE_H
#define RATTLE_REPLAY_TABLE_H

#include <stdint.h>

#include "rattle/calib.h"
#include "rattle/can.h"

/* One recorded frame with its time relative to the first frame of the log. */
typedef struct replay_frame {
    uint32_t t_us;            /* microseconds since the first frame */
    rattle_can_frame_t frame; /* as logged */
} replay_frame_t;

extern const rattle_calib_t replay_calib;   /* placed in section .rattle_calib */
extern const replay_frame_t replay_input[]; /* the log */
extern const uint32_t replay_input_count;
extern const rattle_can_frame_t replay_expected[]; /* what the host build sent, in order */
extern const uint32_t replay_expected_count;
extern const char replay_name[]; /* name of the log */

#endif /* RATTLE_REPLAY_TABLE_H */
