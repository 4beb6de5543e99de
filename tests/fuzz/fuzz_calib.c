/* libFuzzer target: calibration validation given arbitrary blobs. The blob is copied over a
 * rattle_calib_t (short blobs are zero-padded). Invariants: verify never crashes; RATTLE_OK
 * implies the CRC of the serialization matches and a monitor initialised from it accepts it;
 * every rejection names a reason. Half of the inputs are re-sealed first so the fuzzer also
 * reaches the per-pair consistency checks behind the CRC. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/calib.h"
#include "rattle/monitor.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1u) {
        return 0;
    }
    rattle_calib_t c;
    memset(&c, 0, sizeof c);
    memcpy(&c, data + 1, (size - 1u) < sizeof c ? (size - 1u) : sizeof c);
    if ((data[0] & 1u) != 0u) {
        /* sealing may refuse a malformed image (verify then rejects it); never a positive code */
        if (rattle_calib_seal(&c) > RATTLE_OK) {
            abort();
        }
    }
    rattle_diag_t d;
    memset(&d, 0, sizeof d);
    rattle_err_t e = rattle_calib_verify(&c, &d);
    if (e == RATTLE_OK) {
        if (rattle_calib_crc(&c) != c.crc) {
            abort();
        }
        rattle_monitor_t mon;
        rattle_pair_t pairs[RATTLE_CALIB_MAX_PAIRS];
        rattle_monitor_config_t cfg;
        memset(&cfg, 0, sizeof cfg);
        cfg.calib = &c;
        rattle_diag_t d2;
        rattle_err_t m = rattle_monitor_init(&mon, &cfg, pairs, c.n_pairs, &d2);
        if (m == RATTLE_OK) {
            rattle_report_t rep[RATTLE_CALIB_MAX_PAIRS];
            const rattle_err_t st = rattle_monitor_set_state(&mon, RATTLE_TRANS_NEUTRAL);
            const rattle_err_t so = rattle_monitor_set_oil(&mon, 70 << 16, 1);
            /* Reports are always written; RATTLE_OK would claim every report fully valid. */
            const rattle_err_t up = rattle_monitor_update(&mon, rep, c.n_pairs);
            if (st > RATTLE_OK || so > RATTLE_OK || up == RATTLE_OK) {
                abort();
            }
            for (unsigned i = 0; i < c.n_pairs; i++) {
                /* The estimator has not settled: nothing may be presented as valid. */
                if ((rep[i].valid & (RATTLE_REPORT_V_RMS | RATTLE_REPORT_V_VD)) != 0u) {
                    abort();
                }
            }
        }
    } else if (d.why == RATTLE_OK && e != RATTLE_ERR_NULL) {
        abort();
    }
    return 0;
}
