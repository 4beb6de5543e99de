/* Double-precision rebound model (the physics of RATTLE_IMPACT_REBOUND, docs/physics.md).
 *
 * Impact speed: the steady orbit of the backlash oscillator x'' = sin(phi) - rho on [0, beta]
 * (lead of the wheel in units of V / Omega, phase phi = Omega t, rho = a_w / A,
 * beta = 2 b Omega / V) whose contacts are the damped mesh oscillation of finite duration
 * (about pi / kappa rad of excitation phase, kappa = omega_n / Omega): the wheel leaves each
 * contact with the damped rebound (restitution e = exp(-pi zeta / sqrt(1 - zeta^2)) of the free
 * oscillation) and the forced response superposed, and stays in contact while the relative
 * acceleration holds it there. The dominant impact of each excitation period (largest speed, as
 * rattle-sim's truth) is averaged over the measured periods.
 *
 * Window: the RMS of the wheel acceleration over [0, pi/omega_d] after an impact of speed v_d with
 * the relative acceleration F (pressing the wheel into the flank) and the drag a_w superposed:
 *   RMS = v_d omega_n g_exact(zeta) W,
 *   W^2 = 1 + 2 q c1 + q^2 c2 + 2 w c0 + 2 q w c3 + w^2 c4,  q = F / (v_d omega_n),
 *   w = s a_w / (v_d omega_n) (s = +1 coast flank, -1 drive flank), c_i functions of zeta only.
 * Host only. */
#ifndef RATTLE_REF_REBOUND_H
#define RATTLE_REF_REBOUND_H

#ifdef __cplusplus
extern "C" {
#endif

/* Result of the dimensionless rebound orbit. */
typedef struct rattle_ref_rebound_nd {
    double u;      /* mean dominant impact speed / V */
    double f;      /* mean relative acceleration pressing into the flank at the dominant impact / A
                      (sin(phi) - rho on the coast flank, rho - sin(phi) on the drive flank) */
    double side;   /* mean flank sign of the dominant impacts: +1 coast, -1 drive */
    double cv;     /* coefficient of variation of the dominant speeds over the measured periods */
    int klass;     /* rattle_impact_class_t majority of the measured periods (0 none) */
    long n_impact; /* impacts computed */
    int ok;        /* 1 if the orbit was followed to the end (no step guard hit) */
} rattle_ref_rebound_nd_t;

/* Orbit for 0 <= rho < 1, beta > 0 (settle periods, then periods measured, 1 .. 100000 each),
 * each contact integrated over its finite duration: the penetration y beyond the flank obeys y'' +
 * 2 zeta kappa y' + kappa^2 y = (relative acceleration), kappa = omega_n / Omega (the mesh's
 * natural frequency in units of the excitation's), damping in contact only, so the excitation phase
 * advances during each contact and the wheel leaves with the forced response superposed on the
 * damped rebound. 0 < zeta < 1, kappa > 1. */
void rattle_ref_rebound_nd_contact(double rho, double beta, double zeta, double kappa, int settle,
                                   int periods, rattle_ref_rebound_nd_t *out);

/* Restitution of the contact e(zeta) = exp(-pi zeta / sqrt(1 - zeta^2)), 0 <= zeta < 1. */
double rattle_ref_restitution(double zeta);

/* Window coefficients c[0..4] of W^2 above for zeta in (0, 1) (Gauss-Legendre quadrature,
 * relative error < 1e-12). */
void rattle_ref_window_coef(double zeta, double c[5]);

/* W for zeta, q and w as above (W^2 clamped at 1e-6: only for |q|, |w| >> 1). */
double rattle_ref_window_factor(double zeta, double q, double w);

/* The rebound table's "uncertain" rule (tools/gen/gen_rebound_table.c, docs/physics.md): a
 * node's orbit is irregular when its cv (rattle_ref_rebound_nd_t.cv) exceeds this; a table cell
 * is uncertain when any of its 16 corner nodes is irregular. */
#define RATTLE_REF_REBOUND_CV_UNCERTAIN 0.10

/* Grid of the rebound table (lib/src/impact_rebound_table.h): nodes per axis, in the order
 * kappa, zeta, beta, sqrt(rho) of rattle_ref_rebound_cell. */
#define RATTLE_REF_REBOUND_NK 9
#define RATTLE_REF_REBOUND_NZ 11
#define RATTLE_REF_REBOUND_NB 23
#define RATTLE_REF_REBOUND_NR 13

/* The double twin of the fixed-point lookup's cell selection: the cell of the rebound table that
 * holds (rho in [0, 1), beta > 0, zeta, kappa > 0), each axis clamped to the grid as the lookup
 * clamps it (a point beyond an end is in the last cell). cell[0..3] = node index of the cell's
 * lower corner along kappa, zeta, beta, sqrt(rho); frac[0..3] = the position inside the cell,
 * 0 .. 1 (the distance to a cell boundary, for comparisons with the fixed-point selection). */
void rattle_ref_rebound_cell(double rho, double beta, double zeta, double kappa, int cell[4],
                             double frac[4]);

/* Defaults of the orbit used by the table and by rattle_ref_rebound_eval. */
#define RATTLE_REF_REBOUND_SETTLE  20
#define RATTLE_REF_REBOUND_PERIODS 60

/* Full double model in SI: V (m/s), Omega (rad/s), a_w (m/s^2), b (m), zeta, omega_n (rad/s).
 * v_d in m/s, rms in m/s^2 (0 without rattle), klass the kinematic class
 * (rattle/advanced/impact.h). */
typedef struct rattle_ref_rebound {
    int rattle;
    int klass;
    double v_d;
    double rms;
    double q;  /* F / (v_d omega_n) */
    double w;  /* s a_w / (v_d omega_n) */
    double cv; /* of the orbit (rattle_ref_rebound_nd_t.cv) */
} rattle_ref_rebound_t;

void rattle_ref_rebound_eval(double v_amp, double omega, double a_w, double b, double zeta,
                             double omega_n, rattle_ref_rebound_t *out);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REF_REBOUND_H */
