/* rattlemon output formatting: JSON status lines, the counter summary, the readable status line.
 * Values printed are the messages the node sent (as a receiver decodes them); invalid values
 * print as null. */
#ifndef RMON_OUT_H
#define RMON_OUT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "rmon_app.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One counter: its name in the summary / JSON and its place in rmon_counters_t. */
typedef struct rmon_counter_desc {
    const char *name; /* e.g. "rej_crc" */
    size_t offset;    /* offsetof(rmon_counters_t, field) */
    const char *what; /* one-line description */
} rmon_counter_desc_t;

/* Resources used by the run (getrusage, CLOCK_MONOTONIC), all over the same interval: from the
 * start of the run (after start-up: options, INI, outputs opened) to its end. */
typedef struct rmon_usage {
    double wall_s;     /* elapsed time of the run, s */
    double cpu_user_s; /* user CPU time, s */
    double cpu_sys_s;  /* system CPU time, s */
} rmon_usage_t;

/* Shortest run whose CPU share the summary prints, s: the CPU times come in scheduler ticks
 * (4 ms at 250 Hz), so a shorter run's share is mostly rounding (50 ticks: +-2 %). */
#define RMON_USAGE_MIN_WALL_S 0.2

/* The table of every counter, in summary order; *n gets its length. */
const rmon_counter_desc_t *rmon_counter_table(size_t *n);

/* Value of counter d in c. */
uint64_t rmon_counter_value(const rmon_counters_t *c, const rmon_counter_desc_t *d);

/* {"type":"status",...} and a newline (schema: docs/daemon.md). names: n_pairs pair names. */
void rmon_json_status(FILE *f, const rmon_status_t *st, const rmon_app_t *app);

/* The published part of an update: "est":{...},"pairs":[...] (no braces around). Used by
 * rattlemon and by tests that decode a candump of its output, so both print identically. */
void rmon_json_wire(FILE *f, const rattle_msg_estimator_status_t *est,
                    const rattle_msg_rattle_status_t *pairs, unsigned n_pairs,
                    const char (*names)[RATTLE_CONF_NAME_LEN]);

/* {"type":"summary","counters":{...},"usage":{...}} and a newline (use may be NULL). */
void rmon_json_summary(FILE *f, const rmon_counters_t *c, const rmon_usage_t *use);

/* The summary as "name value  description" lines, then the resources (use may be NULL). */
void rmon_text_summary(FILE *f, const rmon_counters_t *c, const rmon_usage_t *use);

/* One human-readable line per pair (severity, class, RMS, model, the uncertain note; an invalid
 * status with its reason: an input stale, else the pair report's reason bit) for the terminal. */
void rmon_text_status(FILE *f, const rmon_status_t *st, const rmon_app_t *app);

#define RMON_REPORT_REASONS                                                                        \
    9u /* RATTLE_REPORT_S_* bits 0 .. 8 (EST_NOT_VALID .. COEF): reasons of an invalid update */

/* Report status bit b (< RMON_REPORT_REASONS) as the reason a pair's update is invalid: its
 * meaning, and in *name its macro name (rattle/advanced/report.h); "" for SATURATED and
 * NO_RATTLE, which are no reasons (and for b out of range). */
const char *rmon_report_reason(unsigned b, const char **name);

/* The bit of report status s that explains an invalid update: the lowest evaluation bit (2 ..)
 * first, else the lowest gate bit (0, 1; the library evaluates drag and impact only past the
 * gates, report.c); RMON_REPORT_REASONS if s has none. */
unsigned rmon_report_reason_bit(uint32_t s);

/* Live readout: one header line and one line per pair (severity index and level, class, RMS,
 * model, the uncertain note);
 * clear_eol appends "erase to end of line" for redrawing in place. Returns the lines written. */
unsigned rmon_readout(FILE *f, const rmon_status_t *st, const rmon_app_t *app, bool clear_eol);

/* 1 if a pair's message can say whether its severity is uncertain: a valid status and a valid
 * RMS (the wire's condition for the Uncertain bit); otherwise the flag is unknown (JSON null,
 * an empty updates.csv field). */
int rmon_uncertain_known(const rattle_msg_rattle_status_t *p);

/* The reason's text (rattle_codec_uncertain_text() of the pair's uncertain_why) when the pair's
 * severity is flagged uncertain, else "": the note that --text and the live readout append to a
 * severity (after a space, rmon_uncertain_sep()). */
const char *rmon_uncertain_sep(const rattle_msg_rattle_status_t *p);
const char *rmon_uncertain_note(const rattle_msg_rattle_status_t *p);

/* RMS acceleration in m/s^2 from the wire level (dB re 1 um/s^2, Q15.16). */
double rmon_rms_from_level(int32_t level_q16);

/* Decimals a decoded wire value is printed with in --json and updates.csv: those of its DBC
 * factor (can-dbc/rattle.dbc, docs/bus.md), so the value prints as the wire step it is
 * (12.57, not 12.57001: the decoder's Q15.16 is within 2^-17 of the step). test_wire_format
 * checks each against the DBC's factor and every raw value. */
#define RMON_DP_SPEED     2u /* PinionSpeed SpeedN, OmegaM, DeltaOmega: 0.01 rad/s */
#define RMON_DP_QUALITY   3u /* Quality: 0.004 */
#define RMON_DP_OIL       1u /* OilTemp: 0.1 degC */
#define RMON_DP_RMS_LEVEL 4u /* RmsLevel: 0.0625 dB */
#define RMON_DP_INDEX     2u /* Index: 0.01 (x ref) */
#define RMON_DP_LEVEL_DB  1u /* LevelDb: 0.1 dB */
#define RMON_DP_VD        3u /* Vd: 0.005 m/s */

/* Significant digits of the RMS in m/s^2 derived from RmsLevel: the fewest that tell every
 * 0.0625 dB step (0.72 %) apart, so the printed RMS gives the level back (4 digits round by at
 * most 0.05 %, 0.004 dB). At 1e4 m/s^2 and above, every integer digit (no exponent). */
#define RMON_RMS_DIGITS 4

/* A decoded wire value v (Q15.16) with dp decimals (RMON_DP_*). */
void rmon_put_wire(FILE *f, int32_t v, unsigned dp);

/* The RMS of wire level level_q16 (rmon_rms_from_level), m/s^2, with RMON_RMS_DIGITS
 * significant digits in plain decimal notation. */
void rmon_put_rms(FILE *f, int32_t level_q16);

/* State of an input (PinionSpeed, GearboxState) at an update, for the readouts: why a status
 * the node sends invalid has no fresh input. The bus has no code for it (docs/bus.md). */
typedef enum rmon_input {
    RMON_INPUT_FRESH = 0, /* received within its timeout */
    RMON_INPUT_STALE,     /* received, then not within its timeout */
    RMON_INPUT_NEVER      /* no usable frame received yet (since start or the last restart) */
} rmon_input_t;

/* The state of an input from its seen / stale flags (rmon_status_t speed_seen, speed_stale). */
rmon_input_t rmon_input_of(bool seen, bool stale);

/* Its name in --json ("input") and updates.csv: "fresh", "stale", "never_received". */
const char *rmon_input_name(rmon_input_t in);

/* Names of enumerations ("double", "valid", ...); never NULL. */
const char *rmon_class_name(uint8_t impact_class);
const char *rmon_est_state_name(uint8_t state);
const char *rmon_trans_name(uint8_t trans);

#ifdef __cplusplus
}
#endif

#endif /* RMON_OUT_H */
