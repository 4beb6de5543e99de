/* Coverage of rattle_calib_verify()'s derived-coefficient check: a sealed image whose pair has a
 * zero drag lever (aw_per_torque), pinion base radius in m (rb_pinion_m) or backlash
 * (backlash_q64) is refused as RATTLE_ERR_INCONSISTENT naming RATTLE_FIELD_CALIBRATION and the
 * pair, even though the CRC matches. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/calib.h"

/* The paper's Table 1 gear pair, constant drag 0.05 N m. */
static void table1_params(rattle_gear_params_t *p)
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
    p->impact_model = 1u;
    p->rms_model = 0u;
    p->drag.mode = 0u;
    p->drag.t_const = 50000u;
}

static void build(rattle_calib_t *k)
{
    memset(k, 0, sizeof(*k));
    k->n_pairs = 2u;
    k->est.sample_rate_hz = 1000u;
    k->est.cylinders = 6u;
    k->est.strokes = 4u;
    k->est.speed_min = 20 << 16;
    k->est.speed_max = 400 << 16;
    k->est.step_max = 20 << 16;
    k->est.avg_periods = 8u;
    k->est.settle_periods = 4u;
    k->oil.nu40 = 100000u;
    k->oil.nu100 = 14000u;
    rattle_gear_params_t p;
    rattle_diag_t d;
    table1_params(&p);
    assert_int_equal(rattle_gear_coef_init(&p, &k->pair[0], &d), RATTLE_OK);
    p.half_backlash = 80000u;
    assert_int_equal(rattle_gear_coef_init(&p, &k->pair[1], &d), RATTLE_OK);
    assert_int_equal(rattle_calib_seal(k), RATTLE_OK);
}

static void test_zero_derived_coefficient(void **state)
{
    (void)state;
    rattle_calib_t k;
    rattle_diag_t d;
    build(&k);
    assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_OK);
    for (unsigned which = 0u; which < 3u; which++) {
        build(&k);
        rattle_gear_coef_t *c = &k.pair[1];
        if (which == 0u) {
            c->aw_per_torque = 0u;
        } else if (which == 1u) {
            c->rb_pinion_m = 0u;
        } else {
            c->backlash_q64 = 0u;
        }
        assert_int_equal(rattle_calib_seal(&k), RATTLE_OK); /* CRC matches the bad content */
        d.field = RATTLE_FIELD_NONE;
        d.index = 0u;
        assert_int_equal(rattle_calib_verify(&k, &d), RATTLE_ERR_INCONSISTENT);
        assert_int_equal(d.field, RATTLE_FIELD_CALIBRATION);
        assert_int_equal(d.why, RATTLE_ERR_INCONSISTENT);
        assert_int_equal(d.index, 1u);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_zero_derived_coefficient),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
