/* Bench driver (callgrind, label bench): instructions per drag evaluation, fixed point against
 * the double reference in the same run. Modes: "torque" (rattle_drag_torque: check, prepare,
 * evaluate), "prep" (rattle_drag_torque_prep: evaluation from prepared parameters, what the
 * cache does on a miss), "hit" (rattle_drag_torque_cached returning the cached result). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../drag/drag_fixture.h"
#include "bench_support.h"
#include "rattle/advanced/drag.h"
#include "rattle_ref/ref_drag.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: bench_drag torque|prep|hit N\n");
        return 2;
    }
    const char *mode = argv[1];
    long n = strtol(argv[2], NULL, 10);
    const rattle_drag_params_t p = table1_drag(); /* examples/table1.ini */
    const rattle_oil_params_t oil = table1_oil;
    rattle_drag_out_t out;
    rattle_drag_prep_t prep;
    rattle_drag_cache_t cache;
    if (rattle_drag_prepare(&p, &oil, &prep, NULL) != RATTLE_OK ||
        rattle_drag_cache_init(&cache, RATTLE_DRAG_CACHE_SPEED_STEP, RATTLE_DRAG_CACHE_TEMP_STEP) !=
            RATTLE_OK) {
        return 1;
    }
    (void)rattle_drag_torque_cached(&p, &oil, &cache, 5490000, 70 * 65536, &out);
    for (long i = 0; i < n; i++) {
        rattle_q16_t w = (rattle_q16_t)(5490000 + 7919 * i);   /* 83.8 rad/s upwards */
        rattle_q16_t t = (rattle_q16_t)(70 * 65536 + 977 * i); /* 70 degC upwards */
        rattle_err_t e;
        if (strcmp(mode, "prep") == 0) {
            e = rattle_drag_torque_prep(&prep, w, t, &out);
        } else if (strcmp(mode, "hit") == 0) {
            e = rattle_drag_torque_cached(&p, &oil, &cache, 5490000 + (rattle_q16_t)(i & 1),
                                          70 * 65536, &out);
        } else {
            e = rattle_drag_torque(&p, &oil, w, t, &out);
        }
        if (e != RATTLE_OK) {
            return 1;
        }
        rattle_bench_sink_u64(out.total);
    }
    rattle_bench_phase_end();
    rattle_ref_drag_t rp;
    rattle_ref_oil_t ro;
    rattle_ref_drag_from_params(&p, &rp);
    rattle_ref_oil_from_params(&oil, &ro);
    rattle_ref_drag_out_t r;
    for (long i = 0; i < n; i++) {
        rattle_ref_drag_torque(&rp, &ro, (5490000.0 + 7919.0 * (double)i) / 65536.0,
                               (70.0 * 65536.0 + 977.0 * (double)i) / 65536.0, &r);
        rattle_bench_sink_u64((uint64_t)(r.total * 1e9));
    }
    return 0;
}
