/* Host side of the calibration: build a sealed rattle_calib_t from a gearbox INI file (conf/'s
 * rattle_conf_to_calib, i.e. rattle_calib_build: the path rattlemon and rattle-calib use), and
 * write it as a C initializer. */
#ifndef RATTLE_CALIB_EMIT_H
#define RATTLE_CALIB_EMIT_H

#include <stdio.h>

#include "rattle/calib.h"

/* Load ini_path and fill *calib (sealed). Returns 0, or -1 with a message on stderr. */
int calib_from_ini(const char *ini_path, rattle_calib_t *calib);

/* Write `const rattle_calib_t <name> = {...};` (every field, in declaration order) to f, in the
 * section .rattle_calib. */
void calib_emit_c(FILE *f, const rattle_calib_t *calib, const char *name);

#endif /* RATTLE_CALIB_EMIT_H */
