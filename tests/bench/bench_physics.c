/* Bench driver: one full per-pair update, fixed point then the double reference (same inputs).
 * Usage: bench_physics kinematic|paper|rebound|model|init <calls>. Inputs sweep the Table 1 pair
 * over idle speeds 70..100 rad/s and fluctuations 4..20 rad/s (every call a different case). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_support.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/report.h"
#include "rattle_ref/ref_report.h"

static void params(rattle_gear_params_t *p, int impact, int model_drag)
{
    memset(p, 0, sizeof(*p));
    p->inertia_w = 1160000u;
    p->stiffness = 240000000u;
    p->zeta = 60000u;
    p->half_backlash = 50000u;
    p->rb_pinion = 46985u;
    p->rb_wheel = 46985u;
    p->pinion_ratio = 65536u;
    p->rms_ref = 1000000u;
    p->impact_model = (uint8_t)impact;
    p->rms_model = 1u;
    p->drag.mode = (uint8_t)model_drag;
    p->drag.t_const = 50000u;
    p->drag.f0 = 2000u;
    p->drag.dm = 40000u;
    p->drag.density = 870000u;
    p->drag.area = 3000u;
    p->drag.depth = 30000u;
    p->drag.diameter = 100000u;
    p->drag.volume = 1000000000u;
    p->drag.radius = 50000u;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s kinematic|paper|rebound|model|init <calls>\n", argv[0]);
        return 2;
    }
    int n = atoi(argv[2]);
    int impact = strcmp(argv[1], "paper") == 0 ? 0 : 1;
    if (strcmp(argv[1], "rebound") == 0) {
        impact = 2; /* the default model */
    }
    int model = strcmp(argv[1], "model") == 0;
    rattle_gear_params_t p;
    params(&p, impact, model);
    rattle_gear_coef_t c;
    rattle_diag_t d;
    if (strcmp(argv[1], "init") == 0) {
        for (int i = 0; i < n; i++) {
            p.zeta = 20000u + (uint32_t)i * 100u;
            (void)rattle_gear_coef_init(&p, &c, &d);
            rattle_bench_sink_u64(c.c19);
        }
        rattle_bench_phase_end();
        for (int i = 0; i < n; i++) {
            p.zeta = 20000u + (uint32_t)i * 100u;
            rattle_ref_gear_t g;
            rattle_ref_gear_from_params(&p, &g);
            rattle_bench_sink_u64((uint64_t)g.c19);
        }
        return 0;
    }
    if (rattle_gear_coef_init(&p, &c, &d) != RATTLE_OK) {
        fprintf(stderr, "coef init failed\n");
        return 1;
    }
    rattle_oil_params_t oil = {100000u, 14000u};
    rattle_drag_cache_t cache;
    (void)rattle_drag_cache_init(&cache, RATTLE_DRAG_CACHE_SPEED_STEP, RATTLE_DRAG_CACHE_TEMP_STEP);
    rattle_report_in_t in;
    memset(&in, 0, sizeof(in));
    in.half_order = 6u;
    in.oil_temp = 70 << 16;
    in.speed_valid = 1u;
    in.oil_valid = 1u;
    in.state_ok = 1u;
    long valid = 0;
    for (int i = 0; i < n; i++) {
        in.omega_m = (rattle_q16_t)((70 << 16) + (i % 31) * 65536);
        in.delta_omega = (rattle_q16_t)((4 << 16) + (i % 17) * 62000);
        rattle_report_t r;
        (void)rattle_report_update(&c, &oil, &cache, &in, &r);
        valid += (r.valid == RATTLE_REPORT_V_ALL);
        rattle_bench_sink_u64(r.rms);
    }
    rattle_bench_phase_end();
    rattle_ref_gear_t g;
    rattle_ref_gear_from_params(&p, &g);
    rattle_ref_oil_t ro;
    rattle_ref_oil_from_params(&oil, &ro);
    for (int i = 0; i < n; i++) {
        rattle_ref_report_in_t ri;
        ri.omega_m = 70.0 + (double)(i % 31);
        ri.delta_omega = 4.0 + (double)(i % 17) * 62000.0 / 65536.0;
        ri.n_o = 3.0;
        ri.oil_temp = 70.0;
        rattle_ref_report_t rr;
        rattle_ref_report_update(&g, &ro, &ri, &rr);
        rattle_bench_sink_u64((uint64_t)rr.rms);
    }
    printf("bench_physics %s: %d updates, %ld fully valid\n", argv[1], n, valid);
    return 0;
}
