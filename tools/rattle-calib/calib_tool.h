/* rattle-calib internals shared by main.c, calib_report.c and calib_emit.c. */
#ifndef RATTLE_CALIB_TOOL_H
#define RATTLE_CALIB_TOOL_H

#include <stdio.h>

#include "calib_model.h"
#include "rattle/calib.h"
#include "rattle_conf/gearbox.h"

/* Everything the report and the emitter need, converted once. */
typedef struct calib_job {
    const rattle_conf_gearbox_t *conf;
    rattle_gear_params_t params[RATTLE_CONF_MAX_PAIRS];
    calib_pair_si_t si[RATTLE_CONF_MAX_PAIRS];
    rattle_est_config_t est;
    rattle_oil_params_t oil;
    calib_op_t op; /* operating point of the report (INI values or command-line overrides) */
} calib_job_t;

void calib_report(FILE *f, const calib_job_t *job);

/* Fill a calibration image from the job (coefficients in double, rounded), with its CRC. */
void calib_build(const calib_job_t *job, rattle_calib_t *out);
/* CRC-32/ISO-HDLC over the serialization documented in rattle/calib.h (independent of the
 * library's implementation, so that tests/calib cross-checks both). */
uint32_t calib_crc(const rattle_calib_t *c);
/* Write the image as C source defining `const rattle_calib_t symbol`. Returns 0 on success. */
int calib_emit_c(FILE *f, const calib_job_t *job, const rattle_calib_t *c, const char *symbol);

#endif
