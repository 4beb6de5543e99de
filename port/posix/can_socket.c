/* rattlemon: SocketCAN raw socket (see can_socket.h). Pattern of can-utils candump.c. */
#define _GNU_SOURCE
#include "can_socket.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

static int set_opt(int fd, int level, int name, const void *val, socklen_t len)
{
    return setsockopt(fd, level, name, val, len) == 0 ? 0 : -errno;
}

int rmon_can_iface_exists(const char *ifname)
{
    return (ifname != NULL && if_nametoindex(ifname) != 0u) ? 1 : 0;
}

void rmon_can_close(rmon_can_sock_t *s)
{
    if (s != NULL && s->fd >= 0) {
        (void)close(s->fd);
        s->fd = -1;
    }
}

static int check_config(const rmon_can_config_t *cfg)
{
    size_t n = strnlen(cfg->ifname, RMON_CAN_IFNAME_MAX);
    if (n == 0u || n >= RMON_CAN_IFNAME_MAX) {
        return -EINVAL;
    }
    if (cfg->n_filters == 0u || cfg->n_filters > RMON_CAN_FILTERS_MAX) {
        return -EINVAL;
    }
    for (uint8_t i = 0; i < cfg->n_filters; i++) {
        if (cfg->filters[i].id > CAN_SFF_MASK || cfg->filters[i].mask > CAN_SFF_MASK) {
            return -EINVAL;
        }
    }
    return 0;
}

static int open_socket(rmon_can_sock_t *s)
{
    const rmon_can_config_t *cfg = &s->cfg;
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        return -errno;
    }
    struct can_filter flt[RMON_CAN_FILTERS_MAX];
    for (uint8_t i = 0; i < cfg->n_filters; i++) {
        /* Standard data frames only: EFF and RTR flags are compared too (must be clear). */
        flt[i].can_id = cfg->filters[i].id;
        flt[i].can_mask = cfg->filters[i].mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    int one = 1;
    can_err_mask_t em = (can_err_mask_t)(cfg->err_mask & CAN_ERR_MASK);
    int rc =
        set_opt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(sizeof(flt[0]) * cfg->n_filters));
    if (rc == 0) {
        rc = set_opt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof(em));
    }
    if (rc == 0) {
        rc = set_opt(fd, SOL_SOCKET, SO_TIMESTAMP, &one, sizeof(one));
    }
    if (rc == 0) {
        rc = set_opt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one));
    }
    if (rc == 0 && cfg->rcvbuf_bytes > 0) {
        /* Privileged callers may exceed rmem_max; others get what SO_RCVBUF allows. */
        if (set_opt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &cfg->rcvbuf_bytes, sizeof(int)) != 0) {
            (void)set_opt(fd, SOL_SOCKET, SO_RCVBUF, &cfg->rcvbuf_bytes, sizeof(int));
        }
    }
    if (rc == 0) {
        unsigned idx = if_nametoindex(cfg->ifname);
        if (idx == 0u) {
            rc = -ENODEV;
        } else {
            struct sockaddr_can addr;
            memset(&addr, 0, sizeof(addr));
            addr.can_family = AF_CAN;
            addr.can_ifindex = (int)idx;
            if (bind(fd, (struct sockaddr *)&addr, sizeof(addr)) != 0) {
                rc = -errno;
            } else {
                s->ifindex = (int)idx;
                /* bind() to an interface that is down sets ENETDOWN on the socket at once
                 * (net/can/raw.c): the state at open, not an event. Reading SO_ERROR clears
                 * it; the caller asks the interface for its state (IFF_UP). */
                int soerr = 0;
                socklen_t sl = sizeof(soerr);
                if (getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &sl) != 0) {
                    rc = -errno;
                }
            }
        }
    }
    if (rc != 0) {
        (void)close(fd);
        return rc;
    }
    s->fd = fd;
    s->kernel_drops = 0;
    return 0;
}

int rmon_can_open(rmon_can_sock_t *s, const rmon_can_config_t *cfg)
{
    if (s == NULL || cfg == NULL) {
        return -EINVAL;
    }
    s->fd = -1;
    s->ifindex = 0;
    s->kernel_drops = 0;
    s->drops_total = 0;
    int rc = check_config(cfg);
    if (rc != 0) {
        return rc;
    }
    s->cfg = *cfg;
    return open_socket(s);
}

int rmon_can_reopen(rmon_can_sock_t *s)
{
    if (s == NULL) {
        return -EINVAL;
    }
    rmon_can_close(s);
    return open_socket(s);
}

int rmon_can_recv(rmon_can_sock_t *s, rattle_can_frame_t *frame, rmon_can_rx_meta_t *meta)
{
    if (s == NULL || frame == NULL || meta == NULL || s->fd < 0) {
        return -EBADF;
    }
    struct can_frame cf;
    struct iovec iov = {.iov_base = &cf, .iov_len = sizeof(cf)};
    union {
        char buf[CMSG_SPACE(sizeof(struct timeval)) + CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctrl;
    struct msghdr msg;
    memset(&msg, 0, sizeof(msg));
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof(ctrl.buf);

    ssize_t n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
            return 0;
        }
        return -errno;
    }
    memset(meta, 0, sizeof(*meta));
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) {
            continue;
        }
        if (c->cmsg_type == SCM_TIMESTAMP && c->cmsg_len >= CMSG_LEN(sizeof(struct timeval))) {
            struct timeval tv;
            memcpy(&tv, CMSG_DATA(c), sizeof(tv));
            meta->t_ns = (uint64_t)tv.tv_sec * 1000000000u + (uint64_t)tv.tv_usec * 1000u;
        } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
            uint32_t drops;
            memcpy(&drops, CMSG_DATA(c), sizeof(drops));
            meta->new_drops = drops - s->kernel_drops; /* the kernel counter wraps mod 2^32 */
            s->kernel_drops = drops;
            s->drops_total += meta->new_drops;
        }
    }
    memset(frame, 0, sizeof(*frame));
    if ((size_t)n != CAN_MTU || cf.len > CAN_MAX_DLEN) {
        meta->kind = RMON_CAN_RX_BADLEN;
        return 1;
    }
    if ((cf.can_id & CAN_ERR_FLAG) != 0u) {
        meta->kind = RMON_CAN_RX_ERROR;
        meta->err_class = cf.can_id & CAN_ERR_MASK;
        memcpy(meta->err_data, cf.data, sizeof(meta->err_data));
        return 1;
    }
    if ((cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0u) {
        meta->kind = RMON_CAN_RX_OTHER;
        return 1;
    }
    meta->kind = RMON_CAN_RX_FRAME;
    frame->id = cf.can_id & CAN_SFF_MASK;
    frame->len = cf.len;
    memcpy(frame->data, cf.data, cf.len);
    return 1;
}

int rmon_can_send(rmon_can_sock_t *s, const rattle_can_frame_t *frame)
{
    if (s == NULL || frame == NULL || s->fd < 0) {
        return -EBADF;
    }
    if (frame->id > CAN_SFF_MASK || frame->len > CAN_MAX_DLEN) {
        return -EINVAL;
    }
    struct can_frame cf;
    memset(&cf, 0, sizeof(cf));
    cf.can_id = frame->id;
    cf.len = frame->len;
    memcpy(cf.data, frame->data, frame->len);
    ssize_t n = send(s->fd, &cf, sizeof(cf), MSG_DONTWAIT);
    if (n < 0) {
        return -errno;
    }
    return (size_t)n == sizeof(cf) ? 0 : -EIO;
}
