/* rattle_conf: host-only loader of the gearbox description INI file (docs/gearbox-ini.md).
 *
 * rattle_conf_load() parses the file with inih into plain SI doubles (for the simulator, the
 * reference and rattle-calib); rattle_conf_to_*() convert to the library's integer parameter
 * structs with the library's own range checks, returning a rattle_diag_t, and
 * rattle_conf_diag_str() turns such a diagnostic back into "file:line: [section] key: reason".
 * Every error names the file, the line, the section, the key and the reason. */
#ifndef RATTLE_CONF_GEARBOX_H
#define RATTLE_CONF_GEARBOX_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "rattle/calib.h"
#include "rattle/error.h"
#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_CONF_MAX_PAIRS 8u  /* [pair NAME] sections per file */
#define RATTLE_CONF_NAME_LEN  32u /* names, including the terminating NUL */
#define RATTLE_CONF_PATH_LEN  256u
#define RATTLE_CONF_MAX_BYTES 65536u /* largest gearbox file accepted, bytes (64 KiB) */

/* Keys of one [pair NAME] section (index into rattle_conf_pair_t.line[]). */
typedef enum rattle_conf_pair_key {
    RATTLE_CONF_K_INERTIA_W = 0,
    RATTLE_CONF_K_STIFFNESS,
    RATTLE_CONF_K_ZETA,
    RATTLE_CONF_K_HALF_BACKLASH,
    RATTLE_CONF_K_RB_PINION,
    RATTLE_CONF_K_RB_WHEEL,
    RATTLE_CONF_K_TEETH_PINION,
    RATTLE_CONF_K_TEETH_WHEEL,
    RATTLE_CONF_K_MODULE,
    RATTLE_CONF_K_PRESSURE_ANGLE,
    RATTLE_CONF_K_PINION_RATIO,
    RATTLE_CONF_K_RMS_REF,
    RATTLE_CONF_K_INERTIA_P,
    RATTLE_CONF_K_IMPACT_MODEL,
    RATTLE_CONF_K_RMS_MODEL,
    RATTLE_CONF_K_DRAG,
    RATTLE_CONF_K_DRAG_TORQUE,
    RATTLE_CONF_K_BEARING_F0,
    RATTLE_CONF_K_BEARING_DM,
    RATTLE_CONF_K_BEARING_T1,
    RATTLE_CONF_K_CHURN_AREA,
    RATTLE_CONF_K_CHURN_DEPTH,
    RATTLE_CONF_K_CHURN_DIAMETER,
    RATTLE_CONF_K_OIL_VOLUME,
    RATTLE_CONF_K_CHURN_RADIUS,
    RATTLE_CONF_PAIR_KEYS
} rattle_conf_pair_key_t;

/* One gear pair, SI units. Values of keys that were not given hold their documented default
 * (line[k] == 0 then). */
typedef struct rattle_conf_pair {
    char name[RATTLE_CONF_NAME_LEN];      /* NAME of [pair NAME] */
    unsigned section_line;                /* line of the [pair NAME] header */
    unsigned line[RATTLE_CONF_PAIR_KEYS]; /* line of each key, 0 if absent */
    double inertia_w;                     /* wheel inertia I_w, kg m^2 */
    double stiffness;                     /* mesh stiffness k_g, N/m */
    double zeta;                          /* mesh damping factor, 1 */
    double half_backlash;                 /* b, m */
    double rb_pinion;      /* base radius r_bp, m (given, or from teeth/module/angle) */
    double rb_wheel;       /* base radius r_bw, m */
    double teeth_pinion;   /* z_p (0 if radii were given) */
    double teeth_wheel;    /* z_w (0 if radii were given) */
    double module;         /* m, m (0 if radii were given) */
    double pressure_angle; /* alpha, degrees (0 if radii were given) */
    double pinion_ratio;   /* pinion speed / measured shaft speed (default 1) */
    double rms_ref;        /* RMS_ref, m/s^2 */
    double inertia_p;      /* equivalent pinion inertia I_p, kg m^2 (default 6 I_w; sim only) */
    int impact_model;      /* rattle_impact_model_t (default rebound) */
    int rms_model;         /* rattle_rms_model_t (default approx) */
    int drag_mode;         /* rattle_drag_mode_t (required) */
    double drag_torque;    /* constant drag, N m (constant mode) */
    double bearing_f0;     /* Palmgren f_0, 1 */
    double bearing_dm;     /* bearing pitch diameter d_m, m */
    double bearing_t1;     /* load torque T_1, N m (default 0) */
    double churn_area;     /* immersed area S_m, m^2 */
    double churn_depth;    /* immersion depth h, m */
    double churn_diameter; /* gear pitch diameter d_c, m */
    double oil_volume;     /* oil volume V_0, m^3 */
    double churn_radius;   /* r_p = r_c, m (default churn_diameter / 2) */
} rattle_conf_pair_t;

/* The whole gearbox file, SI units. */
typedef struct rattle_conf_gearbox {
    char path[RATTLE_CONF_PATH_LEN]; /* file it was loaded from */
    char name[RATTLE_CONF_NAME_LEN]; /* [gearbox] name */
    unsigned cylinders;              /* [engine] cylinders, 1 .. 16 */
    unsigned strokes;                /* [engine] strokes, 2 or 4 */
    double idle_speed;               /* [engine] nominal idle pinion speed omega_m, rad/s */
    double idle_delta;               /* [engine] nominal order amplitude delta_omega, rad/s */
    double nu40;                     /* [oil] kinematic viscosity at 40 degC, m^2/s */
    double nu100;                    /* [oil] kinematic viscosity at 100 degC, m^2/s */
    double density;                  /* [oil] density, kg/m^3 */
    double oil_temp;                 /* [oil] design (report) temperature, degC (default 70) */
    double sample_rate;              /* [sensor] Hz */
    double speed_min;                /* [sensor] rad/s */
    double speed_max;                /* [sensor] rad/s */
    double speed_step_max;           /* [sensor] rad/s */
    unsigned avg_periods;            /* [sensor] */
    unsigned settle_periods;         /* [sensor] */
    unsigned line[16];               /* lines of the non-pair keys (internal order) */
    unsigned n_pairs;                /* 1 .. RATTLE_CONF_MAX_PAIRS */
    rattle_conf_pair_t pairs[RATTLE_CONF_MAX_PAIRS];
} rattle_conf_gearbox_t;

/* Load and check the syntax of a gearbox file. On error, err (errlen bytes, may be NULL/0)
 * holds "path:line: [section] key: reason" (line 0 when the problem is a missing section).
 * Returns RATTLE_OK; RATTLE_ERR_NULL; RATTLE_ERR_IO (cannot open/read); RATTLE_ERR_PARSE
 * (syntax, unknown section or key, duplicate, missing required key, number not fully parsed,
 * unknown enum word, non-finite number, line too long); RATTLE_ERR_CAPACITY (more than
 * RATTLE_CONF_MAX_PAIRS pairs); RATTLE_ERR_INCONSISTENT (both radii and teeth/module given, or
 * neither). Value ranges are checked by the conversions below. */
rattle_err_t rattle_conf_load(const char *path, rattle_conf_gearbox_t *out, char *err,
                              size_t errlen);

/* Pair `pair` (0-based) as library parameters (SI to integer sub-units, rounded to nearest),
 * checked by the library (rattle_gear_check, rattle_drag_check). Values that do not fit the
 * integer field get RATTLE_ERR_BELOW_MIN / ABOVE_MAX for their field. diag->index = pair. */
rattle_err_t rattle_conf_to_params(const rattle_conf_gearbox_t *conf, uint8_t pair,
                                   rattle_gear_params_t *out, rattle_diag_t *diag);

/* Engine and sensor as the estimator's configuration, checked by rattle_est_check. */
rattle_err_t rattle_conf_to_est_config(const rattle_conf_gearbox_t *conf, rattle_est_config_t *out,
                                       rattle_diag_t *diag);

/* Oil as rattle_oil_params_t, checked by rattle_oil_check. */
rattle_err_t rattle_conf_to_oil(const rattle_conf_gearbox_t *conf, rattle_oil_params_t *out,
                                rattle_diag_t *diag);

/* The whole gearbox as its sealed calibration image: the three conversions above, then
 * rattle_calib_build() (the one coefficient path, lib/include/rattle/calib.h). n_pairs above
 * RATTLE_CALIB_MAX_PAIRS gives RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_CAPACITY. Errors as the
 * conversions (describe them with rattle_conf_diag_str); *out is zeroed on error. */
rattle_err_t rattle_conf_to_calib(const rattle_conf_gearbox_t *conf, rattle_calib_t *out,
                                  rattle_diag_t *diag);

/* Write the sealed image c as a C definition `const rattle_calib_t symbol = {...};` to f: every
 * field in declaration order, the coefficients with their values in comments, in the section
 * .rattle_calib (RATTLE_CALIB_SECTION, a GCC/Clang attribute unless predefined). conf (the file
 * c was built from) names the gearbox and the pairs in comments. The caller writes the file's own
 * header and `#include "rattle/calib.h"`. Returns 0, or -1 if a write to f failed. */
int rattle_conf_emit_calib(FILE *f, const rattle_conf_gearbox_t *conf, const rattle_calib_t *c,
                           const char *symbol);

/* Result of rattle_conf_check_speed: which check a mean pinion speed fails. */
typedef enum rattle_conf_speed {
    RATTLE_CONF_SPEED_OK = 0,    /* measurable */
    RATTLE_CONF_SPEED_RANGE = 1, /* outside [sensor] speed_min .. speed_max */
    RATTLE_CONF_SPEED_RATE = 2 /* fewer than 4 samples per excitation period at the firing order */
} rattle_conf_speed_t;

/* Whether the estimator can measure the mean pinion speed `speed` (rad/s, > 0) with conf's sensor
 * and engine: inside [sensor] speed_min .. speed_max and at least 4 samples per excitation period.
 * conf and what must not be NULL. On a failure msg (msglen bytes; NULL with 0) holds the
 * reason, naming the speed as `what` (e.g. "[engine] idle_speed" or "--speed"). Checks whose inputs
 * are outside their own range (cylinders, strokes, sample_rate) pass: those fields get their own
 * message. */
rattle_conf_speed_t rattle_conf_check_speed(const rattle_conf_gearbox_t *conf, double speed,
                                            const char *what, char *msg, size_t msglen);

/* rattle_conf_check_speed at the sample rate `rate` (Hz) instead of conf's [sensor] sample_rate
 * (e.g. a simulation scenario's own rate); the message still names it [sensor] sample_rate. */
rattle_conf_speed_t rattle_conf_check_speed_rate(const rattle_conf_gearbox_t *conf, double speed,
                                                 double rate, const char *what, char *msg,
                                                 size_t msglen);

/* Describe a diagnostic from the conversions: "path:line: [section] key: reason (RATTLE_ERR_..)".
 * Returns buf. */
const char *rattle_conf_diag_str(const rattle_conf_gearbox_t *conf, const rattle_diag_t *diag,
                                 char *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_CONF_GEARBOX_H */
