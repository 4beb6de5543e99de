/* Bus output of rattle-sim: codec -> candump -L log and/or SocketCAN (see bus_out.h). */
#include "bus_out.h"

#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "rattle/codec.h"

#include "textout.h"
#include "fastmath.h"
#include "flatten.h"

struct sim_bus {
    sim_out_t *log; /* NULL: no log, or the log is the null device (nothing formatted) */
    char iface[IFNAMSIZ];
    int fd;
    bool realtime;
    double t0_epoch;
    struct timespec start; /* monotonic time of plant time 0 (real-time pacing) */
    bool started;          /* start is set at the first paced frame */
    uint8_t speed_seq;     /* 8-bit PinionSpeed sequence */
    uint8_t state_counter; /* GearboxState alive counter */
    sim_bus_stats_t st;
};

/* True if path names the null device: whatever is written there is discarded, so the candump
 * text is not built at all. */
static bool is_null_device(const char *path)
{
    struct stat a, n;
    return stat(path, &a) == 0 && S_ISCHR(a.st_mode) && stat("/dev/null", &n) == 0 &&
           a.st_rdev == n.st_rdev;
}

sim_bus_t *sim_bus_open(const char *log_path, const char *can_iface, bool realtime, double t0_epoch,
                        bool ref, char *err, size_t errlen)
{
    sim_bus_t *b = calloc(1, sizeof *b);
    if (b == NULL) {
        snprintf(err, errlen, "bus output: out of memory");
        return NULL;
    }
    b->fd = -1;
    b->realtime = realtime;
    b->t0_epoch = t0_epoch;
    snprintf(b->iface, sizeof b->iface, "%s", can_iface != NULL ? can_iface : "vcan0");
    if (can_iface != NULL) {
        if (strlen(can_iface) >= IFNAMSIZ) {
            snprintf(err, errlen, "--can %s: interface name too long", can_iface);
            free(b);
            return NULL;
        }
        b->fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
        if (b->fd < 0) {
            int e = errno;
            snprintf(err, errlen, "--can %s: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s%s", can_iface,
                     strerror(e),
                     e == EAFNOSUPPORT ? " (this kernel has no CAN support; use the log "
                                         "output, or run inside the QEMU harness tests/vm)"
                                       : "");
            free(b);
            return NULL;
        }
        struct ifreq ifr;
        memset(&ifr, 0, sizeof ifr);
        snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", can_iface);
        if (ioctl(b->fd, SIOCGIFINDEX, &ifr) < 0) {
            snprintf(err, errlen, "--can %s: no such interface: %s", can_iface, strerror(errno));
            close(b->fd);
            free(b);
            return NULL;
        }
        struct sockaddr_can addr;
        memset(&addr, 0, sizeof addr);
        addr.can_family = AF_CAN;
        addr.can_ifindex = ifr.ifr_ifindex;
        if (bind(b->fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
            snprintf(err, errlen, "--can %s: bind: %s", can_iface, strerror(errno));
            close(b->fd);
            free(b);
            return NULL;
        }
    }
    if (log_path != NULL && !is_null_device(log_path)) {
        b->log = sim_out_open(log_path, ref, err, errlen);
        if (b->log != NULL && realtime && b->fd >= 0) {
            sim_out_set_block(b->log, 4096); /* paced: the log keeps up with the bus */
        }
        if (b->log == NULL) {
            if (b->fd >= 0) {
                close(b->fd);
            }
            free(b);
            return NULL;
        }
    }
    b->started = false;
    return b;
}

static void pace(sim_bus_t *b, double t)
{
    if (!b->realtime || b->fd < 0) {
        return;
    }
    if (!b->started) { /* plant time t is "now": pacing starts with the first frame */
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        double s = (double)now.tv_sec + 1e-9 * (double)now.tv_nsec - t;
        b->start.tv_sec = (time_t)floor(s);
        b->start.tv_nsec = (long)((s - floor(s)) * 1e9);
        b->started = true;
    }
    struct timespec due = b->start;
    double whole = floor(t);
    due.tv_sec += (time_t)whole;
    due.tv_nsec += (long)((t - whole) * 1e9);
    if (due.tv_nsec >= 1000000000L) {
        due.tv_sec += 1;
        due.tv_nsec -= 1000000000L;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, NULL) == EINTR) {
    }
}

/* A failed log write: the message of the close, the log closed (no further frames). */
static bool log_failed(sim_bus_t *b, char *err, size_t errlen)
{
    (void)sim_out_close(b->log, err, errlen);
    b->log = NULL;
    return false;
}

SIM_FLATTEN static bool emit(sim_bus_t *b, double t, const rattle_can_frame_t *f, char *err,
                             size_t errlen)
{
    if (b->log != NULL) { /* "(%.6f) %s %03X#" and "%02X" per byte; errors reported at close */
        sim_out_chr(b->log, '(');
        sim_out_fixed(b->log, b->t0_epoch + t, 6);
        sim_out_str(b->log, ") ");
        sim_out_str(b->log, b->iface);
        sim_out_chr(b->log, ' ');
        sim_out_hex(b->log, (unsigned)f->id, 3);
        sim_out_chr(b->log, '#');
        sim_out_hex_bytes(b->log, f->data, f->len);
        sim_out_chr(b->log, '\n');
        if (!sim_out_ok(b->log)) {
            return log_failed(b, err, errlen);
        }
    }
    if (b->fd >= 0) {
        pace(b, t);
        struct can_frame cf;
        memset(&cf, 0, sizeof cf);
        cf.can_id = f->id & CAN_SFF_MASK;
        cf.can_dlc = f->len;
        memcpy(cf.data, f->data, f->len);
        unsigned retries = 0;
        for (;;) {
            ssize_t n = write(b->fd, &cf, sizeof cf);
            if (n == (ssize_t)sizeof cf) {
                break;
            }
            if (n < 0 && errno == ENOBUFS) {
                /* transmit queue full: wait until the socket is writable. POLLOUT reflects the
                 * socket buffer, not the device queue that overflowed, so it may be ready at
                 * once: then back off 1, 2, 4 .. 64 ms before the next attempt (never spin). */
                struct pollfd p = {b->fd, POLLOUT, 0};
                b->st.enobufs_waits++;
                if (poll(&p, 1, 1000) < 0 && errno != EINTR) {
                    snprintf(err, errlen, "CAN poll: %s", strerror(errno));
                    return false;
                }
                long ms = 1L << (retries < 6 ? retries : 6);
                struct timespec ts = {0, ms * 1000000L};
                nanosleep(&ts, NULL);
                if (++retries > 200) {
                    snprintf(err, errlen, "CAN write: transmit queue full for > 10 s (ENOBUFS)");
                    return false;
                }
                continue;
            }
            if (n < 0 && errno == EINTR) {
                continue;
            }
            snprintf(err, errlen, "CAN write: %s", n < 0 ? strerror(errno) : "short write");
            return false;
        }
    }
    b->st.frames++;
    return true;
}

bool sim_bus_pinion_speed(sim_bus_t *b, double t, const double speed[3], const bool valid[3],
                          char *err, size_t errlen)
{
    rattle_msg_pinion_speed_t m;
    m.seq = b->speed_seq++;
    for (unsigned i = 0; i < 3; ++i) {
        double q = speed[i] * 65536.0;
        if (!valid[i]) {
            m.speed[i] = RATTLE_SAMPLE_MISSING;
        } else {
            m.speed[i] = q >= 2147483647.0 ? INT32_MAX : (rattle_q16_t)sim_llround(q);
        }
    }
    rattle_can_frame_t f;
    uint32_t sat = 0;
    rattle_err_t e = rattle_codec_encode_pinion_speed(&m, &f, &sat);
    if (e == RATTLE_ERR_OVERFLOW) {
        b->st.saturated++;
    } else if (e != RATTLE_OK) {
        snprintf(err, errlen, "PinionSpeed encode: %s", rattle_err_str(e));
        return false;
    }
    return emit(b, t, &f, err, errlen);
}

bool sim_bus_gearbox_state(sim_bus_t *b, double t, double oil_c, bool oil_valid, int trans,
                           bool clutch, bool idle, char *err, size_t errlen)
{
    rattle_msg_gearbox_state_t m;
    m.oil_temp = (rattle_q16_t)sim_llround(oil_c * 65536.0);
    m.oil_temp_valid = oil_valid;
    m.trans_state = (uint8_t)trans;
    m.clutch_engaged = clutch;
    m.idle = idle;
    rattle_can_frame_t f;
    uint32_t sat = 0;
    rattle_err_t e = rattle_codec_encode_gearbox_state(&m, b->state_counter, &f, &sat);
    b->state_counter = (uint8_t)((b->state_counter + 1u) & 0x0Fu);
    if (e == RATTLE_ERR_OVERFLOW) {
        b->st.saturated++;
    } else if (e != RATTLE_OK) {
        snprintf(err, errlen, "GearboxState encode: %s", rattle_err_str(e));
        return false;
    }
    return emit(b, t, &f, err, errlen);
}

bool sim_bus_close(sim_bus_t *b, sim_bus_stats_t *stats, char *err, size_t errlen)
{
    if (b == NULL) {
        return true;
    }
    bool ok = true;
    if (stats != NULL) {
        *stats = b->st;
    }
    if (!sim_out_close(b->log, err, errlen)) {
        ok = false;
    }
    if (b->fd >= 0) {
        close(b->fd);
    }
    free(b);
    return ok;
}
