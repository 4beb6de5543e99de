/* Build a calibration image from a gearbox INI file (see calib_ini.h). Host only. */
#include "calib_ini.h"

#include <string.h>

#include "rattle_conf/gearbox.h"

int calib_from_ini(const char *ini_path, rattle_calib_t *calib,
                   const rattle_conf_gearbox_t **loaded)
{
    static rattle_conf_gearbox_t conf; /* large; one per process */
    *loaded = &conf;
    char err[256];
    rattle_diag_t d = {RATTLE_FIELD_NONE, RATTLE_OK, 0u};
    memset(calib, 0, sizeof *calib);
    if (rattle_conf_load(ini_path, &conf, err, sizeof err) != RATTLE_OK) {
        fprintf(stderr, "calib: %s\n", err);
        return -1;
    }
    /* the one coefficient path (rattlemon and rattle-calib build their image with it too) */
    if (rattle_conf_to_calib(&conf, calib, &d) != RATTLE_OK) {
        fprintf(stderr, "calib: %s\n", rattle_conf_diag_str(&conf, &d, err, sizeof err));
        return -1;
    }
    return 0;
}
