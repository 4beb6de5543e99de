/* Host side of the calibration: build a sealed rattle_calib_t from a gearbox INI file (conf/'s
 * rattle_conf_to_calib, i.e. rattle_calib_build: the path rattlemon and rattle-calib use). The
 * image is written as C by conf/'s rattle_conf_emit_calib, rattle-calib's emitter. */
#ifndef RATTLE_CALIB_INI_H
#define RATTLE_CALIB_INI_H

#include "rattle/calib.h"
#include "rattle_conf/gearbox.h"

/* Load ini_path and fill *calib (sealed); *loaded is the loaded file (static storage, one per
 * process). Returns 0, or -1 with a message on stderr. */
int calib_from_ini(const char *ini_path, rattle_calib_t *calib,
                   const rattle_conf_gearbox_t **loaded);

#endif /* RATTLE_CALIB_INI_H */
