/* rattle-calib internals shared by main.c and calib_report.c (the image's C source is
 * rattle_conf_emit_calib, conf/). */
#ifndef RATTLE_CALIB_TOOL_H
#define RATTLE_CALIB_TOOL_H

#include <stdio.h>

#include "calib_eval.h"
#include "rattle/advanced/report.h"
#include "rattle/calib.h"
#include "rattle_conf/gearbox.h"
#include "rattle_ref/ref_gear.h"

/* Everything the report and the emitter need, converted once. */
typedef struct calib_job {
    const rattle_conf_gearbox_t *conf;
    rattle_calib_t image;                         /* rattle_conf_to_calib(conf): sealed */
    rattle_ref_gear_t ref[RATTLE_CONF_MAX_PAIRS]; /* ref/ double twin of each pair */
    calib_op_t op; /* operating point of the report (INI values or command-line overrides) */
} calib_job_t;

void calib_report(FILE *f, const calib_job_t *job);

/* The report's line of what the ECU computes at the operating point: lib's report rep (err its
 * rattle_report_update result) as RMS, its difference to the host's rms_host (m/s^2; <= 0: none
 * printed), and RATTLE_CODEC_UNCERTAIN_TEXT on a line of its own when the report carries
 * RATTLE_REPORT_S_UNCERTAIN. */
void calib_report_ecu_line(FILE *f, rattle_err_t err, const rattle_report_t *rep, double rms_host);

#endif
