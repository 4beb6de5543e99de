/* Event-driven, piecewise-analytic integrator of one gear pair (Eq. 4-5) with prescribed pinion
 * motion (kinematic drive).
 *
 * Coordinate: the dynamic transmission error xi = r_bp theta_p - r_bw theta_w (m). With the wheel's
 * equivalent mass m_e = I_w / r_bw^2, omega_n^2 = k_g / m_e, alpha = zeta omega_n and the drag
 * deceleration a_w = r_bw T_drag / I_w, the relative motion obeys between events
 *   free flight:        xi'' (+ 2 alpha xi')          = u_p'' + a_w
 *   contact (y=xi-+b):  y'' + 2 alpha y' + omega_n^2 y = u_p'' + a_w
 * where u_p'' is the pinion's tangential acceleration. Each piece is solved in closed form
 * (lin2.h); contact entry and exit |xi| = b are located by guaranteed-safe stepping (a quadratic
 * lower bound from the closed form's acceleration bound) and a safeguarded second-order Newton
 * root finder.
 * Speed-dependent drag enters each piece linear in time (exact ramp forcing); pieces end at
 * drag refreshes and profile breakpoints, with the state carried over exactly. */
#ifndef RATTLE_SIM_PAIR_H
#define RATTLE_SIM_PAIR_H

#include <stdbool.h>
#include <stddef.h>

#include "drive.h"
#include "lin2.h"

/* Drag torque on the wheel, N m, as a function of wheel speed (rad/s). ctx is caller data. */
typedef double (*sim_drag_fn)(const void *ctx, double omega_w);

/* The same drag's three values a segment start needs, in one call: *torque = T(omega_w), returns
 * T(omega_w + 0.5) - T(omega_w - 0.5) (N m), each as the sim_drag_fn it goes with computes it. */
typedef double (*sim_drag3_fn)(const void *ctx, double omega_w, double *torque);

/* Physical parameters of one pair (SI). */
typedef struct sim_pair_cfg {
    double inertia_w;     /* I_w, kg m^2, > 0 */
    double stiffness;     /* k_g, N/m, > 0 */
    double zeta;          /* mesh damping factor, 0 <= zeta < 1 */
    double half_backlash; /* b, m, > 0 */
    double rb_pinion;     /* r_bp, m, > 0 */
    double rb_wheel;      /* r_bw, m, > 0 */
    double pinion_ratio;  /* pinion speed / shaft speed, > 0 */
    double drag_torque;   /* constant drag, N m, >= 0 (used when drag == NULL) */
    sim_drag_fn drag;     /* speed-dependent drag, or NULL for drag_torque */
    const void *drag_ctx; /* passed to drag */
    sim_drag3_fn drag3;   /* NULL, or drag's three values in one call (used only with drag) */
    bool damping_always;  /* true: c_g xi' also in free flight (the paper's Eq. 4 as printed) */
} sim_pair_cfg_t;

/* Numerical settings. */
typedef struct sim_num {
    double tol_t;    /* event time tolerance, s (default 1e-11) */
    double dt_min;   /* smallest search step, s (default 1e-3 / omega_n) */
    double drag_dt;  /* longest piece with frozen speed-dependent drag, s (default 1/20 period) */
    double quad_len; /* quadrature piece length in contact, s (default pi / (4 omega_d)) */
    double drag_tol; /* relative drag error of the linear-in-time piece in contact (1e-3) */
} sim_num_t;

enum { SIM_FREE = 0, SIM_DRIVE = 1, SIM_COAST = -1 };

typedef enum sim_ev_kind {
    SIM_EV_NONE = 0,   /* reached the time limit */
    SIM_EV_IMPACT = 1, /* contact entry: flank SIM_DRIVE or SIM_COAST, speed v_d */
    SIM_EV_EXIT = 2    /* contact exit (separation) */
} sim_ev_kind_t;

typedef struct sim_event {
    sim_ev_kind_t kind;
    double t;   /* event time, s */
    int flank;  /* SIM_DRIVE (+1) or SIM_COAST (-1) */
    double v_d; /* impact: relative tangential speed |xi'|, m/s */
} sim_event_t;

/* Full state at one time. */
typedef struct sim_pair_state {
    double xi;      /* DTE, m */
    double xi_dot;  /* m/s */
    double acc_w;   /* wheel tangential acceleration, m/s^2 */
    double force;   /* mesh force along the line of action, N (0 in free flight) */
    double omega_w; /* wheel speed, rad/s */
    double omega_p; /* pinion speed, rad/s */
    int mode;       /* SIM_FREE, SIM_DRIVE, SIM_COAST */
} sim_pair_state_t;

struct sim_pair;
/* Called for every interval [ta, tb] on which the current closed form is valid, before it is
 * replaced (use sim_pair_eval inside). */
typedef void (*sim_interval_fn)(void *ctx, const struct sim_pair *p, double ta, double tb);

typedef struct sim_pair {
    sim_pair_cfg_t cfg;
    const sim_drive_t *drive;
    sim_num_t num;
    double wn, wd, alpha, m_e; /* omega_n, omega_d (rad/s), zeta omega_n (1/s), I_w/r_bw^2 (kg) */
    double up_gain;            /* r_bp * pinion_ratio, m/rad */
    double drive_jerk_max;     /* bound of |d^2 w_s/dt^2|, rad/s^3 */
    int mode;
    double a_w;               /* drag deceleration at the start of the current piece, m/s^2 */
    double a_w1;              /* its rate of change over the piece, m/s^3 */
    sim_lin2_mode_t modes[2]; /* the closed forms' equations: [0] free flight, [1] contact */
    sim_lin2_t seg;           /* current closed form (coordinate y = xi - mode b) */
    double seg_limit;         /* time at which the closed form must be refreshed */
    double search_t;          /* no event in [seg.t0, search_t] */
    sim_lin2_at_t at;         /* the closed form's factors at the end of the interval reported */
    size_t piece;             /* profile piece hint */
    unsigned long n_eval;     /* closed-form evaluations (statistics) */
    sim_interval_fn on_interval;
    void *on_interval_ctx;
} sim_pair_t;

/* Fill num with defaults for cfg and drive (fields left 0 by the caller get defaults). */
void sim_num_defaults(sim_num_t *num, const sim_pair_cfg_t *cfg, const sim_drive_t *drive);

/* Validate cfg; on error return false and write a message naming the field into err. */
bool sim_pair_cfg_check(const sim_pair_cfg_t *cfg, char *err, size_t errlen);

/* Initialise at time t0 resting on the drive flank in quasi-static equilibrium (drag pushes the
 * wheel against the pinion). num may be NULL for defaults. Returns false on invalid parameters. */
bool sim_pair_init(sim_pair_t *p, const sim_pair_cfg_t *cfg, const sim_drive_t *drive,
                   const sim_num_t *num, double t0);

/* Initialise with an explicit state (xi, xi') and mode at t0 (mode must match xi). */
bool sim_pair_init_state(sim_pair_t *p, const sim_pair_cfg_t *cfg, const sim_drive_t *drive,
                         const sim_num_t *num, double t0, double xi, double xi_dot, int mode);

/* Advance to the next event or to t_limit, whichever comes first; fills ev. */
void sim_pair_step(sim_pair_t *p, double t_limit, sim_event_t *ev);

/* State at time t within the current closed form's validity (seg.t0 <= t <= last step end). */
sim_pair_state_t sim_pair_eval(const sim_pair_t *p, double t);

/* Pinion tangential speed r_bp * ratio * w_s(t), m/s. */
double sim_pair_pinion_v(const sim_pair_t *p, double t);

#endif /* RATTLE_SIM_PAIR_H */
