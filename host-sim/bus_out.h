/* The one interface through which rattle-sim emits bus frames. Frames are encoded by the
 * library's codec (rattle/codec.h, contract A of can-dbc/rattle.dbc) and written to a can-utils
 * log (candump -L format "(1700000000.123456) vcan0 0C0#...") and/or a SocketCAN interface
 * (raw CAN_RAW socket; ENOBUFS -> poll for POLLOUT and retry, never spin; paced in real time
 * or as fast as possible). */
#ifndef RATTLE_SIM_BUS_OUT_H
#define RATTLE_SIM_BUS_OUT_H

#include <stdbool.h>
#include <stddef.h>

typedef struct sim_bus sim_bus_t;

/* Counters of one bus output session. */
typedef struct sim_bus_stats {
    unsigned long frames;        /* frames encoded and written */
    unsigned long saturated;     /* frames whose encoder reported a saturated field */
    unsigned long enobufs_waits; /* ENOBUFS -> poll() waits on the socket */
} sim_bus_stats_t;

/* Open the outputs: log_path (NULL: none; the null device: frames are encoded and counted but
 * no text is built), can_iface (NULL: none), realtime pacing of the socket (ignored without
 * socket). t0_epoch is the log timestamp of plant time 0 (s). ref: the log's numbers through
 * snprintf (textout.h) instead of the fast formats (the same text).
 * Returns NULL with a message in err on failure (e.g. the kernel has no CAN: EAFNOSUPPORT). */
sim_bus_t *sim_bus_open(const char *log_path, const char *can_iface, bool realtime, double t0_epoch,
                        bool ref, char *err, size_t errlen);

/* PinionSpeed frame at plant time t with three consecutive samples (rad/s; valid[i] false
 * marks a missing sample). Returns false on an I/O or encoder error (message in err). */
bool sim_bus_pinion_speed(sim_bus_t *b, double t, const double speed[3], const bool valid[3],
                          char *err, size_t errlen);

/* GearboxState frame at plant time t: oil temperature (degC, valid flag), transmission state
 * 0 neutral / 1 in gear / 2 shifting / 3 invalid, clutch engaged, idle. */
bool sim_bus_gearbox_state(sim_bus_t *b, double t, double oil_c, bool oil_valid, int trans,
                           bool clutch, bool idle, char *err, size_t errlen);

/* Close everything; stats may be NULL. Returns false (err: "cannot write PATH: reason") if the
 * log could not be written completely. */
bool sim_bus_close(sim_bus_t *b, sim_bus_stats_t *stats, char *err, size_t errlen);

#endif /* RATTLE_SIM_BUS_OUT_H */
