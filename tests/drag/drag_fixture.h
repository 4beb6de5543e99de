/* The drag tests' shared fixture: the Table 1 example of examples/table1.ini (6206-like bearing,
 * 75W-90 oil) as drag and oil parameters, and the torque format's conversion to N m. Included by
 * tests/drag/test_drag_unit.c, tests/coverage/test_cov_drag.c and tests/bench/bench_drag.c; the
 * parameters themselves are drag_table1.h's, which the libm-free target harness includes too. */
#ifndef RATTLE_TEST_DRAG_FIXTURE_H
#define RATTLE_TEST_DRAG_FIXTURE_H

#include <math.h>

#include "drag_table1.h"
#include "rattle/advanced/drag.h"

#define Q16(x) ((rattle_q16_t)lround((x)*65536.0))

/* Table 1 drag parameters (units as in rattle/advanced/drag.h). */
static inline rattle_drag_params_t table1_drag(void)
{
    const rattle_drag_params_t p = RATTLE_TEST_TABLE1_DRAG;
    return p;
}

/* Table 1 oil: 75W-90, nu40 100 cSt, nu100 15 cSt (Q-formats of rattle_oil_params_t). */
static const rattle_oil_params_t table1_oil = RATTLE_TEST_TABLE1_OIL;

/* A torque in RATTLE_TORQUE_FRAC fixed point, in N m. */
static inline double torque_nm(rattle_torque_t t)
{
    return ldexp((double)t, -(int)RATTLE_TORQUE_FRAC);
}

#endif /* RATTLE_TEST_DRAG_FIXTURE_H */
