/* rattle: the one error enum, and the field identifiers used in configuration diagnostics. */
#ifndef RATTLE_ERROR_H
#define RATTLE_ERROR_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks a function whose result the caller must check (nanopb's `checkreturn`): gcc and clang
 * warn, and -Werror fails, where a rattle_err_t is dropped. Empty for other compilers. */
#if defined(__GNUC__) || defined(__clang__)
#define RATTLE_CHECKRETURN __attribute__((warn_unused_result))
#else
#define RATTLE_CHECKRETURN
#endif

/* A broken contract that no correct caller can reach (littlefs's LFS_ASSERT): used by the
 * arithmetic building blocks of rattle/advanced/fix.h for their output pointers, where a NULL
 * check and its error code would only be noise on every internal call. Functions that take the
 * caller's state or configuration return RATTLE_ERR_NULL instead. Default: stop at once
 * (__builtin_trap, an undefined-instruction fault on the Cortex-M, SIGILL on a host). Define
 * RATTLE_ASSERT(c) when compiling lib to route it to the image's fault handler, or
 * RATTLE_NO_ASSERT to compile the checks out. */
#ifndef RATTLE_ASSERT
#if defined(RATTLE_NO_ASSERT)
#define RATTLE_ASSERT(c) ((void)0)
#elif defined(__GNUC__) || defined(__clang__)
#define RATTLE_ASSERT(c)                                                                           \
    do {                                                                                           \
        if (!(c)) {                                                                                \
            __builtin_trap();                                                                      \
        }                                                                                          \
    } while (0)
#else
#define RATTLE_ASSERT(c)                                                                           \
    do {                                                                                           \
        if (!(c)) {                                                                                \
            for (;;) {                                                                             \
            }                                                                                      \
        }                                                                                          \
    } while (0)
#endif
#endif

/* Every fallible rattle_ function returns one of these. 0 is success; errors are negative. */
typedef enum rattle_err {
    RATTLE_OK = 0,                /* success */
    RATTLE_ERR_NULL = -1,         /* a required pointer argument was NULL */
    RATTLE_ERR_BELOW_MIN = -2,    /* a parameter is below its documented minimum */
    RATTLE_ERR_ABOVE_MAX = -3,    /* a parameter is above its documented maximum */
    RATTLE_ERR_INCONSISTENT = -4, /* parameters are each in range but contradict each other */
    RATTLE_ERR_OVERFLOW = -5,     /* a result does not fit its Q format (value saturated) */
    RATTLE_ERR_DOMAIN = -6,       /* argument outside a math function's domain (e.g. log of 0) */
    RATTLE_ERR_DIV0 = -7,         /* division by zero */
    RATTLE_ERR_CRC = -8,          /* CRC mismatch (calibration blob or E2E frame) */
    RATTLE_ERR_LENGTH = -9,       /* wrong buffer or frame length */
    RATTLE_ERR_UNKNOWN_ID = -10,  /* CAN identifier not in the bus contract */
    RATTLE_ERR_SEQUENCE = -11,    /* E2E counter repeated or out of sequence */
    RATTLE_ERR_STALE = -12,       /* input older than its timeout */
    RATTLE_ERR_NOT_READY = -13,   /* estimator not settled: no valid output yet */
    RATTLE_ERR_CAPACITY = -14,    /* caller-provided storage too small */
    RATTLE_ERR_VERSION = -15,     /* calibration or frame layout version not supported */
    RATTLE_ERR_NO_CONVERGE = -16, /* a bounded iteration ended without meeting its tolerance */
    RATTLE_ERR_STATE = -17,       /* call not allowed in the object's current state */
    RATTLE_ERR_IO = -18,          /* host side only: file or socket I/O failed */
    RATTLE_ERR_PARSE = -19,       /* host side only: text input could not be parsed */
    RATTLE_ERR_NOT_BUILT = -20,   /* a selectable feature left out of this build (the kinematic
                                     impact model under RATTLE_NO_KINEMATIC, docs/porting.md) */
    RATTLE_ERR_NOT_ALLOWED = -21, /* a parameter is not one of its documented discrete values
                                     (strokes: 2 or 4) */
    RATTLE_ERR_ALIGN = -22        /* caller storage not aligned for its type (a calibration
                                     image at an address not a multiple of its alignment) */
} rattle_err_t;

/* Identifies the configuration field a diagnostic refers to. Append new fields at the end of a
 * group; values are stable because they travel in diagnostics frames. */
typedef enum rattle_field {
    RATTLE_FIELD_NONE = 0,
    /* gear pair (rattle_gear_params_t) */
    RATTLE_FIELD_INERTIA_W = 1,
    RATTLE_FIELD_STIFFNESS = 2,
    RATTLE_FIELD_ZETA = 3,
    RATTLE_FIELD_HALF_BACKLASH = 4,
    RATTLE_FIELD_RB_PINION = 5,
    RATTLE_FIELD_RB_WHEEL = 6,
    RATTLE_FIELD_PINION_RATIO = 7,
    RATTLE_FIELD_RMS_REF = 8,
    RATTLE_FIELD_TEETH = 9,
    RATTLE_FIELD_MODULE = 10,
    RATTLE_FIELD_PRESSURE_ANGLE = 11,
    RATTLE_FIELD_IMPACT_MODEL = 12,
    RATTLE_FIELD_RMS_MODEL = 13,
    /* drag (rattle_drag_params_t) */
    RATTLE_FIELD_DRAG_MODE = 32,
    RATTLE_FIELD_DRAG_CONST = 33,
    RATTLE_FIELD_BEARING_F0 = 34,
    RATTLE_FIELD_BEARING_DM = 35,
    RATTLE_FIELD_BEARING_T1 = 36,
    RATTLE_FIELD_CHURN_DENSITY = 37,
    RATTLE_FIELD_CHURN_AREA = 38,
    RATTLE_FIELD_CHURN_DEPTH = 39,
    RATTLE_FIELD_CHURN_DIAMETER = 40,
    RATTLE_FIELD_CHURN_VOLUME = 41,
    RATTLE_FIELD_CHURN_RADIUS = 42,
    /* oil */
    RATTLE_FIELD_OIL_NU40 = 64,
    RATTLE_FIELD_OIL_NU100 = 65,
    RATTLE_FIELD_OIL_TEMP = 66,
    /* engine and sensor (rattle_est_config_t) */
    RATTLE_FIELD_CYLINDERS = 96,
    RATTLE_FIELD_STROKES = 97,
    RATTLE_FIELD_SAMPLE_RATE = 98,
    RATTLE_FIELD_SPEED_MIN = 99,
    RATTLE_FIELD_SPEED_MAX = 100,
    RATTLE_FIELD_SPEED_STEP = 101,
    RATTLE_FIELD_AVERAGING = 102,
    RATTLE_FIELD_SETTLE = 103,
    /* edge input (rattle/edge.h) */
    RATTLE_FIELD_EDGE_CLOCK = 104,
    RATTLE_FIELD_EDGE_TEETH = 105,
    RATTLE_FIELD_EDGE_GAP = 106,
    RATTLE_FIELD_EDGE_LEARN = 107,
    /* monitor */
    RATTLE_FIELD_PAIR_COUNT = 128,
    RATTLE_FIELD_CALIBRATION = 129,
    RATTLE_FIELD_TIMEOUT = 130
} rattle_field_t;

/* A configuration diagnostic: which field was rejected and why. */
typedef struct rattle_diag {
    rattle_field_t field; /* offending field, RATTLE_FIELD_NONE if not field-specific */
    rattle_err_t why;     /* reason, e.g. RATTLE_ERR_BELOW_MIN */
    uint8_t index;        /* gear pair index for per-pair fields, else 0 */
} rattle_diag_t;

/* Short constant name of an error code ("RATTLE_ERR_CRC"); never NULL. */
const char *rattle_err_str(rattle_err_t err);

/* Short constant name of a field ("inertia_w"), matching the gearbox INI key; never NULL. */
const char *rattle_field_str(rattle_field_t field);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_ERROR_H */
