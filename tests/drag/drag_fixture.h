/* The drag tests' shared fixture: the Table 1 example of examples/table1.ini (6206-like bearing,
 * 75W-90 oil) as drag and oil parameters, and the torque format's conversion to N m. Included by
 * tests/drag/test_drag_unit.c, tests/coverage/test_cov_drag.c and tests/bench/bench_drag.c (one
 * copy of the fixture; the target harness, which has no libm, keeps its own in
 * tests/target/vectors/lib_eval.c). */
#ifndef RATTLE_TEST_DRAG_FIXTURE_H
#define RATTLE_TEST_DRAG_FIXTURE_H

#include <math.h>

#include "rattle/advanced/drag.h"

#define Q16(x) ((rattle_q16_t)lround((x)*65536.0))

/* Table 1 drag parameters (units as in rattle/advanced/drag.h). */
static inline rattle_drag_params_t table1_drag(void)
{
    rattle_drag_params_t p = {
        .mode = RATTLE_DRAG_MODEL,
        .t_const = 0u,
        .f0 = 2000u,
        .dm = 46000u,
        .t1 = 110u,
        .density = 870000u,
        .area = 6300u,
        .depth = 30000u,
        .diameter = 100000u,
        .volume = 1500000u,
        .radius = 50000u,
    };
    return p;
}

/* Table 1 oil: 75W-90, nu40 100 cSt, nu100 15 cSt (Q-formats of rattle_oil_params_t). */
static const rattle_oil_params_t table1_oil = {.nu40 = 100000u, .nu100 = 15000u};

/* A torque in RATTLE_TORQUE_FRAC fixed point, in N m. */
static inline double torque_nm(rattle_torque_t t)
{
    return ldexp((double)t, -(int)RATTLE_TORQUE_FRAC);
}

#endif /* RATTLE_TEST_DRAG_FIXTURE_H */
