/* rattle per-gear-pair report: rattle flag, impact class, v_d, RMS acceleration, index, dB, drag.
 *
 * Every value has a validity bit; a value whose inputs were not valid has its bit clear and the
 * value 0 (never a stale or default number presented as valid). Formats:
 *   UQ32.32 (rattle_uq32_t): [0, 4.29e9), LSB 2.3e-10 (v_d in m/s, RMS and accelerations in m/s^2);
 *   UQ16.16 (index): [0, 65536), LSB 1.5e-5, saturating with RATTLE_REPORT_S_SATURATED;
 *   Q15.16 (dB, speeds): [-32768, 32768), LSB 1.5e-5;
 *   UQ4.28 (torque, rattle_torque_t of rattle/advanced/drag.h): [0, 16) N m, LSB 3.7e-9 N m;
 *   Q7.24 (log2 values): [-128, 128), LSB 6e-8. */
#ifndef RATTLE_REPORT_H
#define RATTLE_REPORT_H

#include <stdint.h>

#include "rattle/advanced/drag.h"
#include "rattle/advanced/estimator.h"
#include "rattle/error.h"
#include "rattle/advanced/fix.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/impact.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Validity bits of rattle_report_t.valid. */
#define RATTLE_REPORT_V_SPEED (1u << 0) /* omega_pinion, delta_omega_pinion, omega_wheel */
#define RATTLE_REPORT_V_DRAG  (1u << 1) /* t_drag, a_w */
#define RATTLE_REPORT_V_FLAG  (1u << 2) /* rattle, a_pinion */
#define RATTLE_REPORT_V_CLASS (1u << 3) /* impact_class */
#define RATTLE_REPORT_V_VD    (1u << 4) /* v_d */
#define RATTLE_REPORT_V_RMS   (1u << 5) /* rms, log2_rms */
#define RATTLE_REPORT_V_INDEX (1u << 6) /* index */
#define RATTLE_REPORT_V_DB    (1u << 7) /* level_db (only when rms > 0) */
#define RATTLE_REPORT_V_ALL   (0xFFu)

/* Status bits of rattle_report_t.status: why something is not valid. */
#define RATTLE_REPORT_S_EST_NOT_VALID (1u << 0) /* estimator not in state VALID */
#define RATTLE_REPORT_S_STATE         (1u << 1) /* transmission state shifting / invalid / unset */
#define RATTLE_REPORT_S_OIL                                                                        \
    (1u << 2) /* drag model: oil temperature invalid, unset or outside -20 .. 120 degC (err        \
                 BELOW_MIN / ABOVE_MAX) */
#define RATTLE_REPORT_S_SPEED_RANGE (1u << 3) /* wheel speed outside the drag envelope */
#define RATTLE_REPORT_S_DRAG_ERR    (1u << 4) /* drag evaluation failed (see err) */
#define RATTLE_REPORT_S_IMPACT_ERR  (1u << 5) /* impact solver failed (see err) */
#define RATTLE_REPORT_S_SATURATED                                                                  \
    (1u << 6)                                         /* a value saturated its format (still exact \
                                                         as a bound: index only) */
#define RATTLE_REPORT_S_NO_RATTLE (1u << 7)           /* valid, A <= a_w: v_d = RMS = 0, no dB */
#define RATTLE_REPORT_S_COEF      ((uint32_t)1u << 8) /* pair coefficients missing or corrupt */
/* valid, but the impact orbit near this operating point is irregular (rebound model): v_d and
 * RMS may be off by more than 10 %; set from rattle_impact_t.uncertain, never clears a validity
 * bit */
#define RATTLE_REPORT_S_UNCERTAIN ((uint32_t)1u << 9)
/* valid, but the measured speed carries harmonics of the firing order (2 n_o, 3 n_o) strong
 * enough that the single-order impact model's severity is off by more than 10 %: the
 * estimator's harmonics ratio h (rattle_est_out_t.harmonics) above RATTLE_REPORT_HARMONICS_MAX
 * (docs/physics.md, "One order"); set together with RATTLE_REPORT_S_UNCERTAIN (its reason),
 * only where that is set for the rebound model (rattle, v_d valid); never clears a validity
 * bit */
#define RATTLE_REPORT_S_HARMONICS ((uint32_t)1u << 10)
/* the reason of a RATTLE_REPORT_S_UNCERTAIN set from the rebound model (irregular orbit), beside
 * RATTLE_REPORT_S_HARMONICS: host readouts name the reason (rattle_codec_uncertain_text()) */
#define RATTLE_REPORT_S_IRREGULAR ((uint32_t)1u << 11)
/* set by rattle_monitor_update (not by rattle_report_update): no sample or edge was pushed since
 * the previous update, the estimate is stale (set with RATTLE_REPORT_S_EST_NOT_VALID) */
#define RATTLE_REPORT_S_STALE ((uint32_t)1u << 12)
/* Largest harmonics ratio h (UQ4.12, as rattle_est_out_t.harmonics) whose severity is not
 * flagged: 0.125 (512), the smallest h at which tools/study/harmonics.py measures a severity
 * error beyond 10 % (docs/physics.md, "One order"). RATTLE_EST_HARMONICS_UNMEASURED (an input
 * that does not measure the harmonics) is not flagged. */
#define RATTLE_REPORT_HARMONICS_MAX 512u

/* One gear pair's severity report. */
typedef struct rattle_report {
    uint32_t valid;                  /* RATTLE_REPORT_V_* */
    uint32_t status;                 /* RATTLE_REPORT_S_* */
    rattle_err_t err;                /* first error met while computing (RATTLE_OK if none) */
    uint8_t pair;                    /* gear pair index */
    uint8_t rattle;                  /* 1 iff A > a_w (Eq. 8) */
    uint8_t impact_class;            /* rattle_impact_class_t */
    uint8_t regime;                  /* kinematic regime (rattle_impact_nd_t); 0 without rattle
                                        and for the paper and rebound models (no solver run) */
    uint32_t cycle;                  /* excitation cycle of the impact after separation */
    rattle_q16_t omega_pinion;       /* mean pinion speed, rad/s Q15.16 */
    rattle_q16_t delta_omega_pinion; /* pinion speed fluctuation amplitude, rad/s Q15.16 */
    rattle_q16_t omega_wheel;        /* mean wheel speed (drag input), rad/s Q15.16 */
    rattle_torque_t t_drag;          /* drag torque on the wheel, N m UQ4.28 */
    rattle_uq32_t a_w;               /* drag deceleration r_bw T_drag / I_w, m/s^2 UQ32.32 */
    rattle_uq32_t a_pinion;          /* A = r_bp dw Omega, m/s^2 UQ32.32 */
    rattle_uq32_t v_d;               /* impact speed, m/s UQ32.32 */
    rattle_uq32_t rms;               /* RMS impact acceleration v_d omega_n g, m/s^2 UQ32.32 */
    rattle_log2_t log2_rms;          /* log2(rms / (m/s^2)), Q7.24 (INT32_MIN when rms = 0) */
    uint32_t index;                  /* rms / RMS_ref, UQ16.16 (saturating) */
    rattle_q16_t level_db;           /* 20 log10(rms / RMS_ref), dB Q15.16 */
} rattle_report_t;

/* Inputs of one pair update besides the coefficients. */
typedef struct rattle_report_in {
    rattle_q16_t omega_m;     /* mean measured shaft speed, rad/s Q15.16 */
    rattle_q16_t delta_omega; /* order amplitude of the measured shaft speed, rad/s Q15.16 */
    uint32_t half_order;      /* 2 n_o (rattle_est_half_order()), 1 .. 32 */
    rattle_q16_t oil_temp;    /* oil temperature, degC Q15.16 */
    uint8_t speed_valid;      /* 1 if omega_m / delta_omega are valid */
    uint8_t oil_valid;        /* 1 if oil_temp is valid */
    uint8_t state_ok;         /* 1 if the transmission state allows an estimate */
    uint8_t harmonics_high;   /* 1 if the speed's harmonics ratio h flags the severity
                                 (rattle_report_harmonics_high() of rattle_est_out_t.harmonics:
                                 RATTLE_REPORT_S_HARMONICS), 0 otherwise */
    uint32_t zeta_q30; /* the pair's zeta, UQ2.30 (rattle_gear_zeta_q30(coef), a constant of the
                          pair the monitor computes once); 0: computed from coef on each call */
} rattle_report_in_t;

/* The one rule of the harmonics flag: 1 if the harmonics ratio h (UQ4.12,
 * rattle_est_out_t.harmonics, 0 .. 0xFFFF) is above RATTLE_REPORT_HARMONICS_MAX and measured
 * (not RATTLE_EST_HARMONICS_UNMEASURED), else 0: rattle_report_in_t.harmonics_high. */
static inline uint8_t rattle_report_harmonics_high(uint16_t h)
{
    return ((h > RATTLE_REPORT_HARMONICS_MAX) && (h != RATTLE_EST_HARMONICS_UNMEASURED)) ? 1u : 0u;
}

/* Full update of one pair: pinion speed = omega_m * ratio, dw_p = delta_omega * ratio,
 * Omega = n_o * omega_m, wheel speed = omega_p r_bp / r_bw, T_drag (rattle_drag_torque_cached,
 * cache may be NULL for an uncached evaluation), a_w, A, flag, class, v_d, RMS, index and dB.
 * oil may be NULL in constant drag mode. Returns RATTLE_OK if every value is valid (or validly
 * "no rattle"), else the first error (also in rep->err); rep is always fully written. */
rattle_err_t rattle_report_update(const rattle_gear_coef_t *coef, const rattle_oil_params_t *oil,
                                  rattle_drag_cache_t *cache, const rattle_report_in_t *in,
                                  rattle_report_t *rep);

/* RMS, index and dB from log2(v_d) (Q7.24) for the coefficients (v_d > 0). Fills rep->rms,
 * log2_rms, index, level_db and their validity bits. Returns RATTLE_OK or RATTLE_ERR_OVERFLOW
 * (RMS >= 2^32 m/s^2: rms saturated, bit clear). */
rattle_err_t rattle_report_severity(const rattle_gear_coef_t *coef, rattle_log2_t log2_v_d,
                                    rattle_report_t *rep);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_REPORT_H */
