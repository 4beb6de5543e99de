/* Prescribed speed of the measured (counter) shaft: a sum of engine orders, or a speed profile.
 *
 *   orders:  w_s(t) = omega_m + sum_k dw_k cos(order_k omega_m t + phase_k)
 *   profile: w_s(t) piecewise linear through (t_i, w_i), constant outside the table.
 *
 * A gear pair's pinion turns at pinion_ratio * w_s(t). Host only, double precision. */
#ifndef RATTLE_SIM_DRIVE_H
#define RATTLE_SIM_DRIVE_H

#include <stddef.h>

#include "lin2.h"

typedef struct sim_drive {
    double omega_m;               /* mean shaft speed, rad/s, > 0 */
    unsigned n;                   /* number of orders, 0 .. SIM_MAX_ORDERS */
    double order[SIM_MAX_ORDERS]; /* engine order (multiple of omega_m), > 0 */
    double amp[SIM_MAX_ORDERS];   /* speed amplitude dw_k, rad/s, >= 0 */
    double phase[SIM_MAX_ORDERS]; /* phase at t = 0, rad */
    const double *prof_t;         /* profile times, s, strictly increasing; NULL: orders */
    const double *prof_w;         /* profile speeds, rad/s */
    size_t prof_n;                /* profile length, >= 2 when used */
} sim_drive_t;

/* Shaft speed w_s(t), rad/s. */
double sim_drive_speed(const sim_drive_t *d, double t);

/* Shaft acceleration dw_s/dt at t, rad/s^2. */
double sim_drive_accel(const sim_drive_t *d, double t);

/* w_s(t) (rad/s) and *accel = dw_s/dt (rad/s^2) at t, with one sine and cosine per order. */
double sim_drive_speed_accel(const sim_drive_t *d, double t, double *accel);

/* The same, and sn[k], cs[k] = sin and cos of order_k omega_m t + phase_k (orders drive; the
 * values sim_sincos gives; untouched for a profile drive). */
double sim_drive_speed_accel_sc(const sim_drive_t *d, double t, double *accel, double *sn,
                                double *cs);

/* Index i of the profile piece [t_i, t_{i+1}) holding t (0 .. prof_n - 2); 0 without profile. */
size_t sim_drive_piece(const sim_drive_t *d, double t, size_t hint);

/* Constant shaft acceleration of profile piece i, rad/s^2 (0 outside the table). */
double sim_drive_piece_accel(const sim_drive_t *d, size_t i, double t);

/* End time of the profile piece holding t (infinity after the last breakpoint or without profile).
 */
double sim_drive_piece_end(const sim_drive_t *d, size_t i, double t);

/* Shaft angle of an orders drive at t up to a constant, rad, the exact integral of w_s:
 *   omega_m t + sum_k dw_k / W_k sin(W_k t + phase_k),  W_k = order_k omega_m
 * (the turn since t = 0 is angle(t) - angle(0)), and *omega = w_s(t) (rad/s). NAN for a
 * profile drive. */
double sim_drive_angle(const sim_drive_t *d, double t, double *omega);

/* Lower bound of w_s over all t, rad/s: omega_m - sum |dw_k| (orders), the smallest profile
 * speed (profile). */
double sim_drive_speed_min(const sim_drive_t *d);

/* Fundamental excitation frequency, rad/s: order[0] * omega_m (orders) or omega_m * order[0] with
 * the profile's mean speed stored in omega_m by the caller. */
double sim_drive_excitation(const sim_drive_t *d);

#endif /* RATTLE_SIM_DRIVE_H */
