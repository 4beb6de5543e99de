/* libFuzzer target: rattlemon's frame handling (the daemon's application logic without the
 * socket), on the Table 1 gearbox. Input: records {dt, id_lo, id_hi, len, data[8]} (12 bytes);
 * dt is the time since the previous frame in 0.1 ms (0 .. 25.5 ms), or in 10 ms (0 .. 2.55 s,
 * for timeouts) when the five unused high bits of id_hi are all set. The app ticks at its status
 * cycle (100 ms) as time advances; a fine time step keeps the ticks per input (the costly part)
 * close to a real bus, where a status cycle spans about 30 speed frames. Invariants: no crash;
 * every frame is either used, counted as foreign, or counted in exactly one rejection counter; a
 * published status never marks a value valid while the speed input is stale. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rmon_app.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static rattle_conf_gearbox_t g_conf;
static int g_loaded;

static uint64_t rejected(const rmon_counters_t *c)
{
    return c->rej_length + c->rej_unknown_id + c->rej_crc + c->rej_sequence + c->rej_range +
           c->rx_foreign;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!g_loaded) {
        char err[512];
        const char *ini = getenv("RATTLE_FUZZ_GEARBOX");
        if (rattle_conf_load(ini != NULL ? ini : RATTLE_FUZZ_DEFAULT_GEARBOX, &g_conf, err,
                             sizeof err) != RATTLE_OK) {
            abort();
        }
        g_loaded = 1;
    }
    static rmon_app_t app;
    rmon_app_options_t opt;
    rmon_app_default_options(&opt);
    char err[512];
    if (rmon_app_init(&app, &g_conf, &opt, err, sizeof err) != 0) {
        abort();
    }
    uint64_t t = 1000000000ull;
    uint64_t next_tick = t;
    for (size_t off = 0; off + 12u <= size; off += 12u) {
        const bool long_gap = (data[off + 2] & 0xF8u) == 0xF8u;
        t += (uint64_t)data[off] * (long_gap ? 10000000ull : 100000ull);
        rattle_can_frame_t f;
        f.id = ((uint32_t)data[off + 1] | ((uint32_t)data[off + 2] << 8)) & 0x7FFu;
        f.len = data[off + 3] % 9u;
        memcpy(f.data, &data[off + 4], 8);
        uint64_t before = rejected(&app.c) + app.c.rx_used;
        rmon_app_on_frame(&app, &f, t);
        if (rejected(&app.c) + app.c.rx_used != before + 1u) {
            abort();
        }
        rmon_app_check_stale(&app, t);
        while (next_tick <= t) {
            rattle_can_frame_t out[RMON_TX_MAX];
            rmon_status_t st;
            (void)rmon_app_tick(&app, next_tick, out, &st);
            if (st.speed_stale) {
                if (st.est.valid != 0u) {
                    abort();
                }
                for (unsigned i = 0; i < st.n_pairs; i++) {
                    if ((st.pairs[i].valid & ~RATTLE_CODEC_RS_VALID_STATUS) != 0u) {
                        abort();
                    }
                }
            }
            next_tick += 100000000ull;
        }
    }
    return 0;
}
