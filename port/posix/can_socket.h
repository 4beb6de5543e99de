/* rattlemon: the SocketCAN layer (Linux raw CAN socket), kept apart from the application logic.
 *
 * One non-blocking CAN_RAW socket bound to one interface, with:
 *  - CAN_RAW_FILTER: the caller's (id, mask) list; standard data frames only (the EFF and RTR
 *    flags are part of every mask, so extended and remote frames never pass);
 *  - CAN_RAW_ERR_FILTER: the caller's error class mask (error frames are reported separately);
 *  - SO_TIMESTAMP: every received frame carries the kernel receive time;
 *  - SO_RXQ_OVFL: the kernel's count of frames dropped on this socket's receive queue;
 *  - classic CAN only (no CAN_RAW_FD_FRAMES): a read must return exactly CAN_MTU bytes.
 *
 * Link semantics (kernel net/can/raw.c): interface down -> reads fail with ENETDOWN and the socket
 * stays bound; interface removed -> ENODEV, the socket is unbound and must be re-created once the
 * interface exists again (rmon_can_reopen). Errors are returned as negative errno values; nothing
 * here prints or exits. */
#ifndef RMON_CAN_SOCKET_H
#define RMON_CAN_SOCKET_H

#include <stddef.h>
#include <stdint.h>

#include "rattle/can.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RMON_CAN_IFNAME_MAX  16u /* IFNAMSIZ, including the terminating NUL */
#define RMON_CAN_FILTERS_MAX 8u  /* receive filters per socket */

/* One receive filter: a standard frame passes when (frame_id & mask) == (id & mask). */
typedef struct rmon_can_filter {
    uint32_t id;   /* 11-bit identifier 0 .. 0x7FF */
    uint32_t mask; /* 11-bit mask 0 .. 0x7FF (0x7FF = exactly id) */
} rmon_can_filter_t;

/* Socket configuration (kept for re-creation after the interface was removed). */
typedef struct rmon_can_config {
    char ifname[RMON_CAN_IFNAME_MAX]; /* interface name, e.g. "vcan0" */
    rmon_can_filter_t filters[RMON_CAN_FILTERS_MAX];
    uint8_t n_filters; /* 1 .. RMON_CAN_FILTERS_MAX */
    uint32_t err_mask; /* CAN_ERR_* classes to receive as error frames (0 = none) */
    int rcvbuf_bytes;  /* receive buffer size request, bytes (0 = kernel default) */
} rmon_can_config_t;

/* An open socket. fd < 0 when closed. */
typedef struct rmon_can_sock {
    int fd;                /* the socket, non-blocking; -1 when closed */
    int ifindex;           /* interface index at open time */
    uint32_t kernel_drops; /* last SO_RXQ_OVFL value seen (cumulative for this socket) */
    uint64_t drops_total;  /* kernel drops summed over every socket opened through this object */
    rmon_can_config_t cfg; /* what it was opened with */
} rmon_can_sock_t;

/* What one receive returned. */
typedef enum rmon_can_rx_kind {
    RMON_CAN_RX_FRAME = 0,  /* a standard data frame: *frame is filled */
    RMON_CAN_RX_ERROR = 1,  /* an error frame: *err_class holds its CAN_ERR_* bits */
    RMON_CAN_RX_BADLEN = 2, /* the read returned a length other than CAN_MTU, or DLC > 8 */
    RMON_CAN_RX_OTHER = 3   /* an extended or remote frame (cannot pass the filters; counted) */
} rmon_can_rx_kind_t;

/* Metadata of a received frame. */
typedef struct rmon_can_rx_meta {
    rmon_can_rx_kind_t kind;
    uint64_t t_ns;       /* kernel receive time (SO_TIMESTAMP), ns since the epoch; 0 if absent */
    uint32_t err_class;  /* RMON_CAN_RX_ERROR: can_id & CAN_ERR_MASK */
    uint8_t err_data[8]; /* RMON_CAN_RX_ERROR: the error frame's payload (controller detail) */
    uint32_t new_drops;  /* frames the kernel dropped on this socket since the previous receive */
} rmon_can_rx_meta_t;

/* Open (socket, options, bind) per cfg. Returns 0, or -errno (-ENODEV: no such interface,
 * -EINVAL: bad cfg, -EAFNOSUPPORT: this kernel has no CAN). On error s->fd is -1. An interface
 * that is down at the bind is not reported as ENETDOWN by a later read (the kernel's bind-time
 * error is cleared): only a NETDEV_DOWN after the open is. */
int rmon_can_open(rmon_can_sock_t *s, const rmon_can_config_t *cfg);

/* Close and open again with the stored configuration (after ENODEV). Returns as rmon_can_open. */
int rmon_can_reopen(rmon_can_sock_t *s);

/* Close (idempotent). Kernel drop totals are kept. */
void rmon_can_close(rmon_can_sock_t *s);

/* Receive one frame without blocking. Returns 1 when *frame / *meta hold something (see
 * meta->kind), 0 when nothing is queued (EAGAIN), or -errno (-ENETDOWN: link down, socket still
 * bound; -ENODEV: interface removed, the socket must be re-opened; others: unexpected). */
int rmon_can_recv(rmon_can_sock_t *s, rattle_can_frame_t *frame, rmon_can_rx_meta_t *meta);

/* Send one standard data frame without blocking. Returns 0, or -errno (-ENOBUFS / -EAGAIN:
 * transmit queue full, poll for POLLOUT and retry; -ENETDOWN; -ENODEV; -EINVAL: id or len out of
 * range). */
int rmon_can_send(rmon_can_sock_t *s, const rattle_can_frame_t *frame);

/* 1 if the interface named ifname exists (if_nametoindex), else 0. */
int rmon_can_iface_exists(const char *ifname);

#ifdef __cplusplus
}
#endif

#endif /* RMON_CAN_SOCKET_H */
