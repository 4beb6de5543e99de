/* Every error code and every configuration field has its own name (no "unknown" for a defined
 * value, no two values with one name), and undefined values map to the fallback names. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/error.h"

static void test_err_names_unique(void **state)
{
    (void)state;
    const char *seen[32];
    int n = 0;
    for (int e = 0; e >= -22; e--) {
        const char *s = rattle_err_str((rattle_err_t)e);
        assert_non_null(s);
        assert_string_not_equal(s, "RATTLE_ERR_UNKNOWN");
        assert_int_equal(strncmp(s, "RATTLE_", 7), 0);
        for (int i = 0; i < n; i++) {
            assert_string_not_equal(seen[i], s);
        }
        seen[n++] = s;
    }
    assert_string_equal(rattle_err_str(RATTLE_ERR_CRC), "RATTLE_ERR_CRC");
    assert_string_equal(rattle_err_str((rattle_err_t)-23), "RATTLE_ERR_UNKNOWN");
    assert_string_equal(rattle_err_str((rattle_err_t)1), "RATTLE_ERR_UNKNOWN");
}

static const rattle_field_t k_fields[] = {
    RATTLE_FIELD_NONE,         RATTLE_FIELD_INERTIA_W,      RATTLE_FIELD_STIFFNESS,
    RATTLE_FIELD_ZETA,         RATTLE_FIELD_HALF_BACKLASH,  RATTLE_FIELD_RB_PINION,
    RATTLE_FIELD_RB_WHEEL,     RATTLE_FIELD_PINION_RATIO,   RATTLE_FIELD_RMS_REF,
    RATTLE_FIELD_TEETH,        RATTLE_FIELD_MODULE,         RATTLE_FIELD_PRESSURE_ANGLE,
    RATTLE_FIELD_IMPACT_MODEL, RATTLE_FIELD_RMS_MODEL,      RATTLE_FIELD_DRAG_MODE,
    RATTLE_FIELD_DRAG_CONST,   RATTLE_FIELD_BEARING_F0,     RATTLE_FIELD_BEARING_DM,
    RATTLE_FIELD_BEARING_T1,   RATTLE_FIELD_CHURN_DENSITY,  RATTLE_FIELD_CHURN_AREA,
    RATTLE_FIELD_CHURN_DEPTH,  RATTLE_FIELD_CHURN_DIAMETER, RATTLE_FIELD_CHURN_VOLUME,
    RATTLE_FIELD_CHURN_RADIUS, RATTLE_FIELD_OIL_NU40,       RATTLE_FIELD_OIL_NU100,
    RATTLE_FIELD_OIL_TEMP,     RATTLE_FIELD_CYLINDERS,      RATTLE_FIELD_STROKES,
    RATTLE_FIELD_SAMPLE_RATE,  RATTLE_FIELD_SPEED_MIN,      RATTLE_FIELD_SPEED_MAX,
    RATTLE_FIELD_SPEED_STEP,   RATTLE_FIELD_AVERAGING,      RATTLE_FIELD_SETTLE,
    RATTLE_FIELD_PAIR_COUNT,   RATTLE_FIELD_CALIBRATION,    RATTLE_FIELD_TIMEOUT,
    RATTLE_FIELD_EDGE_CLOCK,   RATTLE_FIELD_EDGE_TEETH,     RATTLE_FIELD_EDGE_GAP,
    RATTLE_FIELD_EDGE_LEARN,
};

static void test_field_names_unique(void **state)
{
    (void)state;
    size_t n = sizeof k_fields / sizeof k_fields[0];
    for (size_t i = 0; i < n; i++) {
        const char *s = rattle_field_str(k_fields[i]);
        assert_non_null(s);
        assert_string_not_equal(s, "unknown");
        for (size_t j = 0; j < i; j++) {
            assert_string_not_equal(rattle_field_str(k_fields[j]), s);
        }
    }
    assert_string_equal(rattle_field_str(RATTLE_FIELD_ZETA), "zeta");
    assert_string_equal(rattle_field_str((rattle_field_t)250), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_err_names_unique),
        cmocka_unit_test(test_field_names_unique),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
