/* Scenario files of rattle-sim (the INI files in host-sim/scenarios, parsed with inih). Sections
 * and keys (plain SI; every key optional unless marked):
 *
 *   [scenario] name; gearbox (required, path relative to the scenario file); duration (s, 1);
 *              settle (s, start of steady-state statistics, 0.25); seed (integer, 1)
 *   [drive]    mode = kinematic | driveline (kinematic); omega_m (rad/s, gearbox idle_speed);
 *              order1..order8, amp1..amp8 (rad/s), phase1..phase8 (rad): orders of omega_m
 *              (default: order1 = 2 cylinders / strokes, amp1 = gearbox idle_delta);
 *              profile (CSV "t,omega" file, rad/s, replaces the orders' sum; order1 still gives
 *              the excitation period); clutch_stiffness (N m/rad), clutch_damping (N m s/rad),
 *              inertia_shaft (kg m^2, default pair 0's inertia_p / ratio^2) for driveline
 *   [plant]    damping = contact | always (contact); drag = gearbox | constant (gearbox);
 *              drag_torque (N m, with drag = constant); oil_temp (degC, gearbox oil_temp);
 *              tol_t (s), dt_min (s), drag_dt (s), rk4_steps (steps per natural period, driveline)
 *   [sensor]   rate (whole Hz, gearbox sample_rate); noise (rad/s RMS, 0); missing (probability,
 * 0); quantum (rad/s, 0.01); trans_state = neutral | in_gear | shifting (neutral); clutch_engaged
 * (0/1, 1); idle (0/1, 1); oil_temp_noise (degC RMS, 0) [wheel]    the toothed-wheel sensor of the
 * measured shaft (edges.csv, docs/tooth-wheel.md): teeth (positions per revolution, missing ones
 * included, 8 .. 200, 60); gap (missing teeth of the reference gap, 0 .. 2, 2); pitch_error (deg,
 * each tooth's position error uniform in +-pitch_error, 0.05); runout (1, apparent speed error
 *              runout x omega once per revolution, 0 .. 0.05, 0); clock (timer Hz, 1e6 .. 8e7,
 *              1e6); jitter (s RMS of the capture time, 0 .. 1e-4, 0); count0 (the timer's
 *              count at t = 0, integer, 4294000000: it wraps 0.97 s into a run at 1 MHz);
 *              seed (integer, the scenario's seed)
 *   [output]   trace_rate (Hz, 20000; 0 disables traces)
 * Errors name the file, the line, the section and the key. */
#ifndef RATTLE_SIM_SCENARIO_H
#define RATTLE_SIM_SCENARIO_H

#include <stdbool.h>
#include <stddef.h>

#include "drive.h"

#define SIM_PATH_LEN 512

enum { SIM_DRIVE_KINEMATIC = 0, SIM_DRIVE_DRIVELINE = 1 };
enum { SIM_DRAG_GEARBOX = 0, SIM_DRAG_CONSTANT = 1 };

typedef struct sim_scenario {
    char path[SIM_PATH_LEN];
    char name[64];
    char gearbox[SIM_PATH_LEN]; /* resolved against the scenario's folder */
    double duration, settle;    /* s */
    unsigned long seed;
    int drive_mode;    /* SIM_DRIVE_* */
    sim_drive_t drive; /* omega_m < 0 / n == 0 until defaults are applied */
    bool omega_m_set, orders_set;
    unsigned omega_m_line, order1_line, rate_line; /* line of the key in the file, 0: absent */
    char profile[SIM_PATH_LEN];
    double *prof_t, *prof_w; /* owned (sim_scenario_free) */
    size_t prof_n;
    double clutch_k, clutch_c, inertia_shaft; /* driveline */
    bool damping_always;
    int drag;           /* SIM_DRAG_* */
    double drag_torque; /* N m */
    double oil_temp;    /* degC, NAN: gearbox default */
    double tol_t, dt_min, drag_dt, rk4_steps;
    double rate, noise, missing, quantum, oil_temp_noise;
    int trans_state; /* 0 neutral, 1 in gear, 2 shifting */
    bool clutch_engaged, idle;
    double trace_rate; /* Hz */
    /* [wheel] */
    double wheel_teeth, wheel_gap;          /* whole numbers (checked at load) */
    double wheel_pitch, wheel_runout;       /* deg, 1 */
    double wheel_clock, wheel_jitter;       /* Hz, s */
    unsigned long wheel_count0, wheel_seed; /* timer count at t = 0; seed of the pitch errors */
    bool wheel_seed_set;
} sim_scenario_t;

/* Defaults for every field (no gearbox, no drive). */
void sim_scenario_defaults(sim_scenario_t *s);

/* Load path; on error false with "path:line: [section] key: reason" in err. */
bool sim_scenario_load(const char *path, sim_scenario_t *s, char *err, size_t errlen);

/* Read a "t,omega" CSV profile (header line optional); on error false with a message. */
bool sim_profile_load(const char *path, double **t, double **w, size_t *n, char *err,
                      size_t errlen);

void sim_scenario_free(sim_scenario_t *s);

#endif /* RATTLE_SIM_SCENARIO_H */
