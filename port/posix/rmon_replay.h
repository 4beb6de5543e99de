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
} rmon_replay_t;

/* One record of the log. */
typedef struct rmon_replay_rec {
    uint64_t t_ns;            /* log time, ns since the epoch */
    rmon_can_rx_kind_t kind;  /* FRAME (standard data frame), ERROR, OTHER (extended, remote,
                                 CAN FD) or BADLEN (more than 8 data bytes) */
    uint32_t err_class;       /* ERROR: CAN_ERR_* bits */
    rattle_can_frame_t frame; /* FRAME: the frame */
} rmon_replay_rec_t;

/* Open path ("-" = stdin). Returns 0, or -1 with err filled. */
int rmon_replay_open(rmon_replay_t *rp, const char *path, char *err, size_t errlen);

/* Next record: 1 = *rec filled, 0 = end of log, -1 = malformed line (err says where and why;
 * reading may continue). Blank lines and lines starting with '#' are skipped. */
int rmon_replay_next(rmon_replay_t *rp, rmon_replay_rec_t *rec, char *err, size_t errlen);

void rmon_replay_close(rmon_replay_t *rp);

/* Write one frame as a candump -L line. */
void rmon_replay_write(FILE *f, uint64_t t_ns, const char *ifname, const rattle_can_frame_t *fr);

#ifdef __cplusplus
}
#endif

#endif /* RMON_REPLAY_H */
