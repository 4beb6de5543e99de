/* rattlemon --text: a pair whose status is not valid is printed with its reason (as the live
 * readout gives one for the estimator): an input stale first (the node sends every value invalid
 * then), else the pair report's reason bit (rmon_report_reason_bit: an evaluation bit before the
 * gates), else "no reason in the pair's report". The reports are set by hand on a real app.
 * Usage: test_text_invalid GEARBOX.ini */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/advanced/report.h"
#include "rattle/codec.h"
#include "readout_app.h"
#include "rmon_app.h"
#include "rmon_out.h"

static rattle_conf_gearbox_t g_conf;
static rmon_app_t g_app;

/* The --text pair line of an update whose pair 0 has no valid status, the report's status bits
 * `report` and the staleness given. */
static char *pair_line_seen(uint32_t report, bool speed_stale, bool state_stale, bool speed_seen,
                            bool state_seen)
{
    rmon_status_t st;
    memset(&st, 0, sizeof st);
    st.n_pairs = 1u;
    st.speed_seen = speed_seen;
    st.state_seen = state_seen;
    st.speed_stale = speed_stale;
    st.state_stale = state_stale;
    st.pairs[0].valid = 0u;
    g_app.node.reports[0].status = report;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    rmon_text_status(f, &st, &g_app);
    assert_int_equal(fclose(f), 0);
    fputs(buf, stdout);           /* what a user sees */
    char *nl = strchr(buf, '\n'); /* line 0: the estimator; line 1: the pair */
    assert_non_null(nl);
    char *pl = strstr(nl + 1, "status invalid");
    assert_non_null(pl);
    char *line = strdup(pl);
    free(buf);
    assert_non_null(line);
    return line;
}

static char *pair_line(uint32_t report, bool speed_stale, bool state_stale)
{
    return pair_line_seen(report, speed_stale, state_stale, true, true);
}

static void expect(uint32_t report, bool speed_stale, bool state_stale, const char *want)
{
    char *l = pair_line(report, speed_stale, state_stale);
    assert_string_equal(l, want);
    free(l);
}

static void test_reasons(void **state)
{
    (void)state;
    expect(RATTLE_REPORT_S_EST_NOT_VALID, true, false, "status invalid: speed input stale\n");
    expect(RATTLE_REPORT_S_EST_NOT_VALID, false, true, "status invalid: state input stale\n");
    expect(RATTLE_REPORT_S_EST_NOT_VALID | RATTLE_REPORT_S_STATE, false, false,
           "status invalid: the estimator not in state valid (RATTLE_REPORT_S_EST_NOT_VALID)\n");
    expect(RATTLE_REPORT_S_STATE, false, false,
           "status invalid: transmission state shifting, invalid or not received "
           "(RATTLE_REPORT_S_STATE)\n");
    /* an evaluation bit before a gate bit */
    expect(RATTLE_REPORT_S_STATE | RATTLE_REPORT_S_OIL, false, false,
           "status invalid: oil temperature invalid or not received (RATTLE_REPORT_S_OIL)\n");
    expect(RATTLE_REPORT_S_EST_NOT_VALID | RATTLE_REPORT_S_COEF, false, false,
           "status invalid: pair coefficients missing or corrupt (RATTLE_REPORT_S_COEF)\n");
    /* SATURATED, NO_RATTLE and UNCERTAIN are no reasons */
    expect(RATTLE_REPORT_S_SATURATED | RATTLE_REPORT_S_NO_RATTLE | RATTLE_REPORT_S_UNCERTAIN, false,
           false, "status invalid: no reason in the pair's report\n");
    expect(0u, false, false, "status invalid: no reason in the pair's report\n");
}

/* Output of fn(st) as a string (caller frees). */
static char *printed(void (*fn)(FILE *, const rmon_status_t *, const rmon_app_t *),
                     const rmon_status_t *st)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    fn(f, st, &g_app);
    assert_int_equal(fclose(f), 0);
    fputs(buf, stdout);
    return buf;
}

/* fn(st) prints want (and no speed tag while the speed input is fresh). */
static void prints(void (*fn)(FILE *, const rmon_status_t *, const rmon_app_t *),
                   const rmon_status_t *st, const char *want)
{
    char *t = printed(fn, st);
    assert_non_null(strstr(t, want));
    if (st->speed_seen && !st->speed_stale) {
        assert_null(strstr(t, "[speed"));
    }
    free(t);
}

static void readout(FILE *f, const rmon_status_t *st, const rmon_app_t *app)
{
    (void)rmon_readout(f, st, app, false);
}

/* An input never received is told apart from one that timed out (the node marks both stale; the
 * bus has no code for it): --text's pair reason and header tag, the live readout, --json's
 * "input" object. Before the first GearboxState the node reports RATTLE_REPORT_S_STATE. */
static void test_never_received(void **state)
{
    (void)state;
    char *l = pair_line_seen(RATTLE_REPORT_S_STATE, false, true, true, false);
    assert_string_equal(l, "status invalid: state input never received (no GearboxState frame "
                           "yet)\n");
    free(l);
    l = pair_line_seen(RATTLE_REPORT_S_EST_NOT_VALID, true, true, false, false);
    assert_string_equal(l, "status invalid: speed input never received (no PinionSpeed frame "
                           "yet)\n");
    free(l);
    assert_int_equal(rmon_input_of(false, true), RMON_INPUT_NEVER);
    assert_int_equal(rmon_input_of(true, true), RMON_INPUT_STALE);
    assert_int_equal(rmon_input_of(true, false), RMON_INPUT_FRESH);
    rmon_status_t st;
    memset(&st, 0, sizeof st);
    st.n_pairs = 1u;
    st.speed_seen = true;
    st.speed_stale = false;
    st.state_seen = false; /* PinionSpeed flowing, no GearboxState yet */
    st.state_stale = true;
    /* the three readouts of each case: --text header, live readout, --json */
    static const char *const k_want[2][3] = {
        {" [state never received]\n", "  [waiting for input: GearboxState never received]\n",
         "\"input\":{\"speed\":\"fresh\",\"state\":\"never_received\"}"},
        {" [state stale]\n", "  [state input stale]\n",
         "\"input\":{\"speed\":\"fresh\",\"state\":\"stale\"}"}};
    for (unsigned k = 0; k < 2u; k++) {
        st.state_seen = k == 1u; /* 1: received, then timed out */
        prints(rmon_text_status, &st, k_want[k][0]);
        prints(readout, &st, k_want[k][1]);
        prints(rmon_json_status, &st, k_want[k][2]);
    }
    st.speed_seen = false;
    st.state_seen = false;
    prints(readout, &st, "[waiting for input: PinionSpeed and GearboxState never received]");
}

static void test_reason_table(void **state)
{
    (void)state;
    const char *name = NULL;
    assert_string_equal(rmon_report_reason(4u, &name), "drag evaluation failed");
    assert_string_equal(name, "RATTLE_REPORT_S_DRAG_ERR");
    assert_string_equal(rmon_report_reason(6u, &name), ""); /* SATURATED */
    assert_string_equal(rmon_report_reason(RMON_REPORT_REASONS, &name), "");
    assert_string_equal(name, "");
    assert_int_equal(rmon_report_reason_bit(RATTLE_REPORT_S_SPEED_RANGE | 1u), 3u);
    assert_int_equal(rmon_report_reason_bit(RATTLE_REPORT_S_NO_RATTLE), RMON_REPORT_REASONS);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_text_invalid GEARBOX.ini\n");
        return 2;
    }
    if (readout_app_load("test_text_invalid", argv[1], 1u, &g_conf, &g_app) != 0) {
        return 2;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reasons),
        cmocka_unit_test(test_reason_table),
        cmocka_unit_test(test_never_received),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
