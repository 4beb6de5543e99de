/* Every readout of a severity shows the "severity uncertain" flag, in the same words
 * (RATTLE_CODEC_UNCERTAIN_TEXT): rattlemon's live readout, --text and --json (rmon_out.c),
 * rattle-analyze's updates.csv column, statistics and summary line (ran_updates.c), and
 * rattle-calib's ECU line (calib_report.c). Nothing in the library sets the flag yet, so the
 * messages are made by the codec from fabricated reports: a pair flagged uncertain, the same pair
 * not flagged, a flagged pair whose status is not valid and a flagged pair whose RMS is not
 * available (the codec drops the flag of both), as a receiver decodes them.
 * Usage: test_readout_uncertain GEARBOX.ini OUTDIR (a gearbox with at least 4 pairs). OUTDIR gets
 * two rattle-analyze-like folders for test_demo_compare.sh: flagged/ (summary.txt with 2 of 3
 * updates flagged uncertain, updates.csv, speed.csv) and clear/ (none flagged). */
#define _GNU_SOURCE
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "calib_tool.h"
#include "ran_updates.h"
#include "rattle/codec.h"
#include "readout_app.h"
#include "rmon_app.h"
#include "rmon_out.h"

#define NP 4u /* pairs in the fabricated update */

static rattle_conf_gearbox_t g_conf;
static rmon_app_t g_app;
static const char *g_outdir;

/* RattleStatus_pair as the codec sends it and a receiver decodes it: a rattling, double-sided
 * pair of 1995 m/s^2 (level 186 dB re 1 um/s^2), index 2.0, v_d 0.3 m/s; valid = its validity
 * bits. */
static rattle_msg_rattle_status_t sent_status(uint8_t pair, uint8_t valid, bool uncertain)
{
    rattle_msg_rattle_status_t m = {0};
    m.pair = pair;
    m.valid = valid;
    m.rattle = true;
    m.impact_class = RATTLE_CODEC_IMPACT_DOUBLE;
    m.rms_level = 186 * 65536;
    m.index = 2 * 65536;
    m.level_db = 394264; /* +6.02 dB */
    m.v_d = 19661;       /* 0.3 m/s */
    m.uncertain = uncertain;
    m.uncertain_why = uncertain ? (uint8_t)RATTLE_CODEC_WHY_IRREGULAR : 0u;
    rattle_can_frame_t f;
    rattle_msg_rattle_status_t sent;
    assert_int_equal(rattle_codec_encode_rattle_status_sent(&m, 1u, &f, NULL, &sent), RATTLE_OK);
    return sent;
}

/* An update: pair 0 flagged uncertain (or not: flag0), pair 1 not flagged, pair 2 flagged with
 * an invalid status, pair 3 flagged without an RMS. */
static void fabricate(rmon_status_t *st, bool flag0)
{
    memset(st, 0, sizeof(*st));
    st->seq = 7u;
    st->t_ns = 1700000000u * 1000000000ull;
    st->speed_seen = true;
    st->state_seen = true;
    st->est_was_valid = true;
    st->est.state = RATTLE_CODEC_EST_VALID;
    st->est.valid = RATTLE_CODEC_ES_VALID_ALL;
    st->est.omega_m = 80 * 65536;
    st->est.delta_omega = 10 * 65536;
    st->est.quality = 60000;
    st->gearbox.trans_state = RATTLE_CODEC_TRANS_NEUTRAL;
    st->n_pairs = (uint8_t)NP;
    st->pairs[0] = sent_status(0u, RATTLE_CODEC_RS_VALID_ALL, flag0);
    st->pairs[1] = sent_status(1u, RATTLE_CODEC_RS_VALID_ALL, false);
    st->pairs[2] = sent_status(2u, RATTLE_CODEC_RS_VALID_ALL & ~RATTLE_CODEC_RS_VALID_STATUS, true);
    st->pairs[3] = sent_status(3u, RATTLE_CODEC_RS_VALID_ALL & ~RATTLE_CODEC_RS_VALID_RMS, true);
}

/* Output of a formatter as a string (caller frees). */
typedef struct {
    char *buf;
    size_t len;
    FILE *f;
} mem_t;

static void mem_open(mem_t *m)
{
    m->buf = NULL;
    m->len = 0;
    m->f = open_memstream(&m->buf, &m->len);
    assert_non_null(m->f);
}

static char *mem_close(mem_t *m)
{
    assert_int_equal(fclose(m->f), 0);
    return m->buf;
}

/* Line k (0..) of text, copied into line (cap bytes). */
static void line_of(const char *text, unsigned k, char *line, size_t cap)
{
    const char *p = text;
    for (unsigned i = 0; i < k; i++) {
        p = strchr(p, '\n');
        assert_non_null(p);
        p++;
    }
    size_t n = strcspn(p, "\n");
    assert_true(n < cap);
    memcpy(line, p, n);
    line[n] = '\0';
}

/* The text appears in line exactly `want` times. */
static void count_in(const char *line, const char *text, unsigned want)
{
    unsigned n = 0;
    for (const char *p = strstr(line, text); p != NULL; p = strstr(p + 1, text)) {
        n++;
    }
    if (n != want) {
        fail_msg("'%s' %u times (want %u) in: %s", text, n, want, line);
    }
}

static void check_pair_lines(const char *text, unsigned first_pair_line)
{
    char line[1024];
    for (unsigned i = 0; i < NP; i++) {
        line_of(text, first_pair_line + i, line, sizeof line);
        count_in(line, RATTLE_CODEC_UNCERTAIN_TEXT, i == 0u ? 1u : 0u);
    }
}

/* The codec keeps the flag of pair 0 only (the other two lack a valid status or RMS). */
static void test_codec_sends_flag(void **state)
{
    (void)state;
    rmon_status_t st;
    fabricate(&st, true);
    assert_true(st.pairs[0].uncertain);
    assert_false(st.pairs[1].uncertain);
    assert_false(st.pairs[2].uncertain);
    assert_false(st.pairs[3].uncertain);
    assert_int_equal(rmon_uncertain_known(&st.pairs[0]), 1);
    assert_int_equal(rmon_uncertain_known(&st.pairs[2]), 0);
    assert_int_equal(rmon_uncertain_known(&st.pairs[3]), 0);
    assert_string_equal(rmon_uncertain_note(&st.pairs[0]), RATTLE_CODEC_UNCERTAIN_TEXT);
    assert_string_equal(rmon_uncertain_sep(&st.pairs[0]), " ");
    assert_string_equal(rmon_uncertain_sep(&st.pairs[1]), "");
    assert_string_equal(rmon_uncertain_note(&st.pairs[1]), "");
}

static void test_live_readout(void **state)
{
    (void)state;
    rmon_status_t st;
    fabricate(&st, true);
    mem_t m;
    mem_open(&m);
    assert_int_equal(rmon_readout(m.f, &st, &g_app, false), 1u + NP);
    char *text = mem_close(&m);
    fputs(text, stdout); /* what a user sees */
    check_pair_lines(text, 1u);
    char line[1024];
    line_of(text, 1u, line, sizeof line);
    count_in(line, "severity   2.00 x ref", 1u); /* the flagged value is still shown */
    free(text);
}

static void test_text_status(void **state)
{
    (void)state;
    rmon_status_t st;
    fabricate(&st, true);
    mem_t m;
    mem_open(&m);
    rmon_text_status(m.f, &st, &g_app);
    char *text = mem_close(&m);
    fputs(text, stdout);
    check_pair_lines(text, 1u);
    /* at the wire's resolution, as --json prints them (RmsLevel 186 dB: 1995.26 m/s^2, 4
     * significant digits), each with its unit */
    char line[1024];
    line_of(text, 0u, line, sizeof line);
    count_in(line, "t=1700000000.000 s ", 1u);
    line_of(text, 1u, line, sizeof line);
    count_in(line, " RMS=1995 m/s^2 index=2.00 x ref ", 1u);
    line_of(text, 4u, line, sizeof line);
    count_in(line, " RMS=--- m/s^2 index=2.00 x ref ", 1u);
    free(text);
}

static void test_json_status(void **state)
{
    (void)state;
    rmon_status_t st;
    fabricate(&st, true);
    mem_t m;
    mem_open(&m);
    rmon_json_status(m.f, &st, &g_app);
    char *text = mem_close(&m);
    /* one "uncertain" per pair object, in pair order: true, false, null (status), null (RMS),
     * each with its reason (null unless flagged) */
    const char *want[NP] = {
        "\"uncertain\":true,\"reason\":\"irregular\"}", "\"uncertain\":false,\"reason\":null}",
        "\"uncertain\":null,\"reason\":null}", "\"uncertain\":null,\"reason\":null}"};
    const char *p = text;
    for (unsigned i = 0; i < NP; i++) {
        char key[32];
        snprintf(key, sizeof key, "{\"pair\":%u,", i);
        p = strstr(p, key);
        assert_non_null(p);
        const char *end = strchr(p, '}');
        assert_non_null(end);
        const char *u = strstr(p, "\"uncertain\":");
        assert_true(u != NULL && u < end);
        assert_memory_equal(u, want[i], strlen(want[i]));
        p = end;
    }
    count_in(text, "\"uncertain\":", NP);
    free(text);
}

/* Three updates, pair 0 flagged in the first two: updates.csv, statistics, summary line. */
static void run_updates(bool flagged, ran_updates_t *u, char **csv, char **speed)
{
    mem_t upd, spd;
    mem_open(&upd);
    mem_open(&spd);
    ran_updates_init(u, upd.f, spd.f, &g_app, 1000u, 0u);
    rmon_feed_sink_t sink = ran_updates_sink(u);
    for (unsigned k = 0; k < 3u; k++) {
        rmon_status_t st;
        fabricate(&st, flagged && k < 2u);
        st.t_ns = (uint64_t)k * 100000000u; /* one update per 100 ms from t = 0 */
        sink.status(sink.ctx, &st);
    }
    *csv = mem_close(&upd);
    *speed = mem_close(&spd);
}

/* Write text to OUTDIR/dir/analysis/file. */
static void put_file(const char *dir, const char *file, const char *text)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/analysis/%s", g_outdir, dir, file);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

static void test_updates_csv(void **state)
{
    (void)state;
    ran_updates_t *u = calloc(1, sizeof(*u));
    assert_non_null(u);
    char *csv, *speed;
    run_updates(true, u, &csv, &speed);
    free(speed);
    /* header: the column of every pair */
    char line[2048];
    line_of(csv, 0u, line, sizeof line);
    for (unsigned i = 0; i < g_app.n_pairs; i++) {
        char col[80];
        snprintf(col, sizeof col, ",%s_uncertain", g_app.pair_name[i]);
        count_in(line, col, 1u);
    }
    /* rows: 7 columns (t, estimator, inputs), then 7 per pair: impact model, rattle, class, RMS,
     * index, uncertain, why */
    const char *want0[3] = {"1", "1", "0"};
    for (unsigned k = 0; k < 3u; k++) {
        line_of(csv, 1u + k, line, sizeof line);
        char *f[64];
        unsigned n = 0;
        char *s = line; /* split keeping empty fields */
        while (s != NULL && n < 64u) {
            f[n++] = strsep(&s, ",");
        }
        assert_int_equal(n, 7u + 7u * g_app.n_pairs);
        assert_string_equal(f[5], "fresh"); /* speed_input */
        assert_string_equal(f[6], "fresh"); /* state_input */
        assert_string_equal(f[7 + 0],
                            rattle_impact_model_name(g_app.node.pairs[0].coef.impact_model));
        assert_string_equal(f[7 + 5], want0[k]);                                /* pair 0 */
        assert_string_equal(f[7 + 6], (want0[k][0] == '1') ? "irregular" : ""); /* its reason */
        assert_string_equal(f[14 + 5], "0"); /* pair 1: not flagged */
        assert_string_equal(f[14 + 6], "");  /* ... no reason */
        assert_string_equal(f[21 + 5], "");  /* pair 2: status invalid: unknown */
        assert_string_equal(f[28 + 5], "");  /* pair 3: no RMS: unknown */
        assert_string_equal(f[28 + 3], "");  /* ... like its RMS */
    }
    free(csv);
    assert_int_equal(u->pair[0].n_uncertain, 2u);
    assert_int_equal(u->pair[0].n_rms, 3u);
    assert_int_equal(u->pair[1].n_uncertain, 0u);
    assert_int_equal(u->pair[2].n_uncertain, 0u);
    assert_int_equal(u->pair[3].n_uncertain, 0u);
    mem_t m;
    mem_open(&m);
    ran_pair_summary(m.f, g_app.pair_name[0], "rebound", &u->pair[0]);
    char *sum = mem_close(&m);
    count_in(sum, "; " RATTLE_CODEC_UNCERTAIN_TEXT " in 2 of 3 updates with a valid RMS\n", 1u);
    free(sum);
    mem_open(&m);
    ran_pair_summary(m.f, g_app.pair_name[1], "rebound", &u->pair[1]);
    sum = mem_close(&m);
    count_in(sum, "; uncertain in 0 of 3 updates with a valid RMS\n", 1u);
    free(sum);
    free(u);
}

/* OUTDIR/NAME/analysis/: summary.txt (pair 0's summary line after three updates), updates.csv
 * and speed.csv (for the plot script). */
static void write_summary(const char *name, bool flagged)
{
    ran_updates_t *u = calloc(1, sizeof(*u));
    assert_non_null(u);
    char *csv, *speed;
    run_updates(flagged, u, &csv, &speed);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", g_outdir, name);
    mkdir(path, 0777);
    snprintf(path, sizeof path, "%s/%s/analysis", g_outdir, name);
    mkdir(path, 0777);
    snprintf(path, sizeof path, "%s/%s/analysis/summary.txt", g_outdir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    ran_pair_summary(f, g_app.pair_name[0], "rebound", &u->pair[0]);
    assert_int_equal(fclose(f), 0);
    put_file(name, "updates.csv", csv);
    put_file(name, "speed.csv", speed);
    free(csv);
    free(speed);
    free(u);
}

static void test_summaries_for_demo(void **state)
{
    (void)state;
    mkdir(g_outdir, 0777);
    write_summary("flagged", true);
    write_summary("clear", false);
}

/* rattle-calib's ECU line: the wording on a line of its own when the report carries the flag. */
static void test_calib_ecu_line(void **state)
{
    (void)state;
    rattle_report_t rep;
    memset(&rep, 0, sizeof rep);
    rep.valid = RATTLE_REPORT_V_ALL;
    rep.rms = (rattle_uq32_t)2000u << 32; /* 2000 m/s^2 */
    for (unsigned k = 0; k < 2u; k++) {
        rep.status = k == 0u ? RATTLE_REPORT_S_UNCERTAIN : 0u;
        mem_t m;
        mem_open(&m);
        calib_report_ecu_line(m.f, RATTLE_OK, &rep, 2000.0);
        char *text = mem_close(&m);
        count_in(text, "ECU (lib, fixed point, as the ECU evaluates it): 2000.0 m/s^2", 1u);
        count_in(text, RATTLE_CODEC_UNCERTAIN_TEXT, k == 0u ? 1u : 0u);
        count_in(text, "\n", k == 0u ? 2u : 1u);
        free(text);
    }
    /* no valid RMS: no severity, no flag */
    rep.status = RATTLE_REPORT_S_UNCERTAIN;
    rep.valid = 0u;
    mem_t m;
    mem_open(&m);
    calib_report_ecu_line(m.f, RATTLE_ERR_DOMAIN, &rep, 0.0);
    char *text = mem_close(&m);
    count_in(text, RATTLE_CODEC_UNCERTAIN_TEXT, 0u);
    count_in(text, "no valid RMS", 1u);
    free(text);
}

/* rattle-analyze's summary of a pair without any valid update: the most frequent reason of the
 * library's reports, an evaluation reason (bits 2 ..) before the gates (estimator, state). */
static char *summary_of(const ran_pair_stats_t *p)
{
    mem_t m;
    mem_open(&m);
    ran_pair_summary(m.f, "main", "rebound", p);
    return mem_close(&m);
}

static void test_no_valid_reason(void **state)
{
    (void)state;
    ran_pair_stats_t p;
    memset(&p, 0, sizeof p);
    char *t = summary_of(&p); /* no update at all: no reason to name */
    assert_string_equal(t, "pair main (impact model rebound): no valid update\n");
    free(t);
    p.n_invalid = 9u;
    p.n_reason[0] = 7u; /* RATTLE_REPORT_S_EST_NOT_VALID */
    p.n_reason[1] = 8u; /* RATTLE_REPORT_S_STATE */
    t = summary_of(&p);
    assert_string_equal(t, "pair main (impact model rebound): no valid update: transmission state "
                           "shifting, invalid or not received (RATTLE_REPORT_S_STATE) in 8 of 9 "
                           "updates\n");
    free(t);
    p.n_reason[2] = 1u; /* RATTLE_REPORT_S_OIL, oil not valid on the bus */
    p.n_reason[3] = 1u; /* tie with SPEED_RANGE: the lower bit */
    p.oil_c = (double)NAN;
    t = summary_of(&p);
    assert_string_equal(t, "pair main (impact model rebound): no valid update: oil temperature "
                           "invalid or not received (RATTLE_REPORT_S_OIL) in 1 of 9 updates; "
                           "transmission state shifting, invalid or not received "
                           "(RATTLE_REPORT_S_STATE) in 8\n");
    free(t);
    p.n_reason[8] = 2u; /* RATTLE_REPORT_S_COEF, more often */
    t = summary_of(&p);
    count_in(t, ": pair coefficients missing or corrupt (RATTLE_REPORT_S_COEF) in 2 of 9", 1u);
    free(t);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: test_readout_uncertain GEARBOX.ini OUTDIR\n");
        return 2;
    }
    if (readout_app_load("test_readout_uncertain", argv[1], NP, &g_conf, &g_app) != 0) {
        return 2;
    }
    g_outdir = argv[2];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_codec_sends_flag), cmocka_unit_test(test_live_readout),
        cmocka_unit_test(test_text_status),      cmocka_unit_test(test_json_status),
        cmocka_unit_test(test_updates_csv),      cmocka_unit_test(test_summaries_for_demo),
        cmocka_unit_test(test_calib_ecu_line),   cmocka_unit_test(test_no_valid_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
