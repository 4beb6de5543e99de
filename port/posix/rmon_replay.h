/* rattlemon replay: read a candump -L log ("(1700000000.123456) vcan0 0C0#0011...") frame by
 * frame, and write frames in the same format (so canplayer, candump and rattlemon --replay all
 * exchange logs). */
#ifndef RMON_REPLAY_H
#define RMON_REPLAY_H

#include <stdint.h>
#include <stdio.h>

#include "can_socket.h"
#include "rattle/can.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rmon_replay {
    FILE *f;
    unsigned line; /* line just read */
    const char *path;
    unsigned long records; /* records returned so far (0: the format is not confirmed yet) */
} rmon_replay_t;

#define RMON_REPLAY_SEC_MAX 4294967295ull /* latest time stamp accepted, s (year 2106) */

/* One record of the log. */
typedef struct rmon_replay_rec {
    uint64_t t_ns;            /* log time, ns since the epoch */
    rmon_can_rx_kind_t kind;  /* FRAME (standard data frame), ERROR or OTHER (extended, remote,
                                 CAN FD: what names it) */
    const char *what;         /* OTHER: "CAN FD frame", "remote frame" or "extended frame" */
    uint32_t err_class;       /* ERROR: CAN_ERR_* bits */
    rattle_can_frame_t frame; /* FRAME: the frame */
} rmon_replay_rec_t;

/* Open path ("-" = stdin); a directory or an unreadable path is refused. Returns 0, or -1 with
 * err filled. */
int rmon_replay_open(rmon_replay_t *rp, const char *path, char *err, size_t errlen);

/* Next record: 1 = *rec filled, 0 = end of log, -1 = malformed line (err: "path:line: why";
 * reading may continue), -2 = the log is refused (err says why and what format is expected:
 * an empty log, a first record that is not candump -L (plain candump output is named as
 * such), or a time stamp past RMON_REPLAY_SEC_MAX). Blank lines and '#' lines are skipped. */
int rmon_replay_next(rmon_replay_t *rp, rmon_replay_rec_t *rec, char *err, size_t errlen);

void rmon_replay_close(rmon_replay_t *rp);

/* Write one frame as a candump -L line. */
void rmon_replay_write(FILE *f, uint64_t t_ns, const char *ifname, const rattle_can_frame_t *fr);

#ifdef __cplusplus
}
#endif

#endif /* RMON_REPLAY_H */
