/* rattle_conf loader: the shipped examples load with the values written in them, defaults apply,
 * conversions produce the library's units, and diagnostics name file, line, section and key. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>
#include <stdlib.h>
#include <unistd.h>

#include "rattle_conf/gearbox.h"

static rattle_conf_gearbox_t conf;

static void test_table1(void **state)
{
    (void)state;
    char err[256];
    assert_int_equal(rattle_conf_load(RATTLE_EXAMPLES_DIR "/table1.ini", &conf, err, sizeof(err)),
                     RATTLE_OK);
    assert_string_equal(conf.name, "paper-table-1");
    assert_int_equal(conf.cylinders, 6);
    assert_int_equal(conf.strokes, 4);
    assert_int_equal(conf.n_pairs, 1);
    const rattle_conf_pair_t *p = &conf.pairs[0];
    assert_string_equal(p->name, "main");
    /* r_b = m z cos(alpha) / 2 = 4 mm * 25 * cos 20 deg / 2 */
    double rb = 0.5 * 4e-3 * 25.0 * cos(20.0 * 3.14159265358979323846 / 180.0);
    assert_true(fabs(p->rb_pinion - rb) < 1e-12 && fabs(p->rb_wheel - rb) < 1e-12);
    assert_true(p->inertia_w == 1.16e-3 && p->stiffness == 2.4e8 && p->zeta == 0.06);
    assert_true(p->half_backlash == 50e-6 && p->inertia_p == 7.0e-3);
    assert_int_equal(p->drag_mode, RATTLE_DRAG_MODEL);
    rattle_gear_params_t g;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_params(&conf, 0, &g, &d), RATTLE_OK);
    assert_int_equal(g.inertia_w, 1160000u);   /* 1e-9 kg m^2 */
    assert_int_equal(g.stiffness, 240000000u); /* N/m */
    assert_int_equal(g.zeta, 60000u);          /* 1e-6 */
    assert_int_equal(g.half_backlash, 50000u); /* 1e-9 m */
    assert_int_equal(g.rb_pinion, 46985u);     /* 1e-6 m: 46.9846 mm rounded */
    assert_int_equal(g.pinion_ratio, 65536u);
    assert_int_equal(g.rms_ref, 1000000u);
    assert_int_equal(g.drag.f0, 2000u);
    assert_int_equal(g.drag.dm, 46000u);
    assert_int_equal(g.drag.t1, 110u);
    assert_int_equal(g.drag.density, 870000u);
    assert_int_equal(g.drag.area, 6300u);      /* mm^2 */
    assert_int_equal(g.drag.volume, 1500000u); /* mm^3 */
    assert_int_equal(g.drag.radius, 50000u);
    rattle_oil_params_t o;
    assert_int_equal(rattle_conf_to_oil(&conf, &o, &d), RATTLE_OK);
    assert_int_equal(o.nu40, 100000u);
    assert_int_equal(o.nu100, 15000u);
    rattle_est_config_t e;
    assert_int_equal(rattle_conf_to_est_config(&conf, &e, &d), RATTLE_OK);
    assert_int_equal(e.sample_rate_hz, 1000);
    assert_int_equal(e.speed_max, 400 * 65536);
    assert_int_equal(rattle_conf_to_params(&conf, 1, &g, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_PAIR_COUNT);
}

static void test_five_speed_defaults(void **state)
{
    (void)state;
    char err[256];
    assert_int_equal(
        rattle_conf_load(RATTLE_EXAMPLES_DIR "/five-speed.ini", &conf, err, sizeof(err)),
        RATTLE_OK);
    assert_int_equal(conf.n_pairs, 5);
    const char *names[5] = {"first", "second", "third", "fourth", "fifth"};
    for (unsigned i = 0; i < 5; i++) {
        const rattle_conf_pair_t *p = &conf.pairs[i];
        assert_string_equal(p->name, names[i]);
        assert_true(p->churn_radius == 0.5 * p->churn_diameter); /* default */
        assert_true(p->inertia_p == 6.0 * p->inertia_w);         /* default */
        assert_int_equal(p->line[RATTLE_CONF_K_CHURN_RADIUS], 0);
        assert_int_equal(p->impact_model, RATTLE_IMPACT_REBOUND);
        rattle_gear_params_t g;
        rattle_diag_t d;
        assert_int_equal(rattle_conf_to_params(&conf, (uint8_t)i, &g, &d), RATTLE_OK);
        assert_int_equal(g.pinion_ratio, (uint32_t)lround(0.567568 * 65536.0));
    }
}

static void test_diag_names_line_and_key(void **state)
{
    (void)state;
    char err[256];
    assert_int_equal(rattle_conf_load(RATTLE_EXAMPLES_DIR "/table1.ini", &conf, err, sizeof(err)),
                     RATTLE_OK);
    unsigned line = conf.pairs[0].line[RATTLE_CONF_K_HALF_BACKLASH];
    assert_true(line > 0);
    conf.pairs[0].half_backlash = 1e-3; /* above 300 um */
    rattle_gear_params_t g;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_params(&conf, 0, &g, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_HALF_BACKLASH);
    assert_int_equal(d.index, 0);
    char buf[256];
    char want[128];
    snprintf(want, sizeof(want), "table1.ini:%u: [pair main] half_backlash: above the maximum",
             line);
    rattle_conf_diag_str(&conf, &d, buf, sizeof(buf));
    assert_non_null(strstr(buf, want));
    /* a negative value cannot be represented: below the minimum, never wrapped */
    conf.pairs[0].half_backlash = -50e-6;
    assert_int_equal(rattle_conf_to_params(&conf, 0, &g, &d), RATTLE_ERR_BELOW_MIN);
    assert_int_equal(d.field, RATTLE_FIELD_HALF_BACKLASH);
    /* radii derived from teeth point at the module line */
    conf.pairs[0].half_backlash = 50e-6;
    conf.pairs[0].rb_wheel = 0.2;
    assert_int_equal(rattle_conf_to_params(&conf, 0, &g, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_RB_WHEEL);
    rattle_conf_diag_str(&conf, &d, buf, sizeof(buf));
    snprintf(want, sizeof(want), ":%u: [pair main] rb_wheel (from teeth_wheel, module)",
             conf.pairs[0].line[RATTLE_CONF_K_MODULE]);
    assert_non_null(strstr(buf, want));
}

static void test_null_and_io(void **state)
{
    (void)state;
    char err[256];
    assert_int_equal(rattle_conf_load(NULL, &conf, err, sizeof(err)), RATTLE_ERR_NULL);
    assert_int_equal(rattle_conf_load("x.ini", NULL, err, sizeof(err)), RATTLE_ERR_NULL);
    assert_int_equal(rattle_conf_load("/nonexistent/x.ini", &conf, err, sizeof(err)),
                     RATTLE_ERR_IO);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
    /* no error buffer is fine */
    assert_int_equal(rattle_conf_load("/nonexistent/x.ini", &conf, NULL, 0), RATTLE_ERR_IO);
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_params(NULL, 0, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_conf_to_oil(NULL, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(rattle_conf_to_est_config(NULL, NULL, &d), RATTLE_ERR_NULL);
}

/* Indentation, CRLF line ends and a UTF-8 BOM are accepted; an indented line is a key of its
 * own (never glued onto the previous key as an inih continuation). */
static void test_indent_crlf_bom(void **state)
{
    (void)state;
    char path[] = "/tmp/rattle_conf_test_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    FILE *src = fopen(RATTLE_EXAMPLES_DIR "/table1.ini", "r");
    assert_non_null(src);
    fputs("\xEF\xBB\xBF", f);
    char line[256];
    while (fgets(line, sizeof(line), src) != NULL) {
        size_t n = strlen(line);
        if (n > 0 && line[n - 1] == '\n') {
            line[n - 1] = '\0';
        }
        fprintf(f, "   %s\r\n", line);
    }
    fclose(src);
    fclose(f);
    char err[256];
    rattle_err_t e = rattle_conf_load(path, &conf, err, sizeof(err));
    remove(path);
    if (e != RATTLE_OK) {
        fail_msg("%s", err);
    }
    assert_string_equal(conf.name, "paper-table-1");
    assert_true(conf.pairs[0].zeta == 0.06);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table1),
        cmocka_unit_test(test_five_speed_defaults),
        cmocka_unit_test(test_diag_names_line_and_key),
        cmocka_unit_test(test_null_and_io),
        cmocka_unit_test(test_indent_crlf_bom),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
