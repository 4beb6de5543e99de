/* The Table 1 drag and oil parameters of examples/table1.ini (6206-like bearing, 75W-90 oil) as
 * initializers, in the units of rattle/advanced/drag.h. No libm: the one copy for the host drag
 * tests (drag_fixture.h), the host bench and the Cortex-M4 harness (tests/target). */
#ifndef RATTLE_TEST_DRAG_TABLE1_H
#define RATTLE_TEST_DRAG_TABLE1_H

#include "rattle/advanced/drag.h"

/* rattle_drag_params_t of Table 1 (drag = model) */
#define RATTLE_TEST_TABLE1_DRAG                                                                    \
    {                                                                                              \
        .mode = RATTLE_DRAG_MODEL, .t_const = 0u, .f0 = 2000u, .dm = 46000u, .t1 = 110u,           \
        .density = 870000u, .area = 6300u, .depth = 30000u, .diameter = 100000u,                   \
        .volume = 1500000u, .radius = 50000u                                                       \
    }

/* rattle_oil_params_t of Table 1: 75W-90, nu40 100 cSt, nu100 15 cSt */
#define RATTLE_TEST_TABLE1_OIL                                                                     \
    {                                                                                              \
        .nu40 = 100000u, .nu100 = 15000u                                                           \
    }

#endif /* RATTLE_TEST_DRAG_TABLE1_H */
