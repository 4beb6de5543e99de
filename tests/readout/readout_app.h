/* Shared set-up of the readout tests: a gearbox INI loaded (conf/) and rattlemon's application
 * initialised on it with the default options, as rattlemon does at start. */
#ifndef READOUT_APP_H
#define READOUT_APP_H

#include "rattle_conf/gearbox.h"
#include "rmon_app.h"

/* Load ini into *conf and initialise *app on it (rmon_app_default_options()). min_pairs: the
 * fewest gear pairs the test needs (0: any). On failure prints "who: ini: reason" on stderr and
 * returns 2 (the tests' usage/configuration exit status); 0 when ready. */
int readout_app_load(const char *who, const char *ini, unsigned min_pairs,
                     rattle_conf_gearbox_t *conf, rmon_app_t *app);

#endif /* READOUT_APP_H */
