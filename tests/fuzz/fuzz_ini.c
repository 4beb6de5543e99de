/* libFuzzer target: the gearbox INI loader and its conversions to library parameters. The input
 * is written to a file in /dev/shm (the loader's interface is a path) and loaded. Invariants:
 * no crash; an error always comes with a message; a successful load converts every pair either
 * to parameters accepted by the library or to a diagnostic naming the field. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rattle/advanced/gear.h"
#include "rattle_conf/gearbox.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char path[64];
    if (path[0] == '\0') {
        snprintf(path, sizeof path, "/dev/shm/rattle-fuzz-ini-%d.ini", (int)getpid());
    }
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        abort();
    }
    if (size > 0u && fwrite(data, 1, size, f) != size) {
        abort();
    }
    fclose(f);
    static rattle_conf_gearbox_t conf;
    char err[512];
    err[0] = '\0';
    rattle_err_t e = rattle_conf_load(path, &conf, err, sizeof err);
    if (e != RATTLE_OK) {
        if (err[0] == '\0') {
            abort();
        }
        return 0;
    }
    if (conf.n_pairs < 1u || conf.n_pairs > RATTLE_CONF_MAX_PAIRS) {
        abort();
    }
    for (uint8_t i = 0; i < conf.n_pairs; i++) {
        rattle_gear_params_t p;
        rattle_diag_t d;
        rattle_err_t c = rattle_conf_to_params(&conf, i, &p, &d);
        if (c == RATTLE_OK) {
            rattle_diag_t d2;
            if (rattle_gear_check(&p, &d2) != RATTLE_OK) {
                abort();
            }
        } else if (d.field == RATTLE_FIELD_NONE && c != RATTLE_ERR_NULL) {
            abort();
        }
    }
    rattle_est_config_t ec;
    rattle_diag_t d;
    (void)rattle_conf_to_est_config(&conf, &ec, &d);
    rattle_oil_params_t oil;
    (void)rattle_conf_to_oil(&conf, &oil, &d);
    return 0;
}
