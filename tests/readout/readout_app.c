/* Shared set-up of the readout tests (see readout_app.h). */
#include "readout_app.h"

#include <stdio.h>

int readout_app_load(const char *who, const char *ini, unsigned min_pairs,
                     rattle_conf_gearbox_t *conf, rmon_app_t *app)
{
    char err[512];
    if (rattle_conf_load(ini, conf, err, sizeof err) != RATTLE_OK) {
        fprintf(stderr, "%s: %s\n", who, err);
        return 2;
    }
    rmon_app_options_t opt;
    rmon_app_default_options(&opt);
    if (rmon_app_init(app, conf, &opt, err, sizeof err) != 0) {
        fprintf(stderr, "%s: %s: %s\n", who, ini, err);
        return 2;
    }
    if (app->n_pairs < min_pairs) {
        fprintf(stderr, "%s: %s: %u gear pairs, the test needs %u\n", who, ini,
                (unsigned)app->n_pairs, min_pairs);
        return 2;
    }
    return 0;
}
