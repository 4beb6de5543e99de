/* The readouts print every decoded wire value at the wire's resolution (rattlemon --json,
 * rattle-analyze's updates.csv: rmon_put_wire, rmon_put_rms). For each signal, the decimals
 * (RMON_DP_*) are those of its factor in can-dbc/rattle.dbc, and every raw value, encoded and
 * decoded by the library codec as a receiver gets it, prints as exactly raw x factor (no float
 * tail such as 12.57001). The RMS from RmsLevel prints with RMON_RMS_DIGITS significant digits
 * and gives every level of the wire back. Usage: test_wire_format RATTLE.dbc */
#define _GNU_SOURCE
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "rattle/codec.h"
#include "rmon_out.h"

static const char *g_dbc;

enum sig { S_OMEGA_M, S_DELTA, S_QUALITY, S_OIL, S_RMS_LEVEL, S_INDEX, S_LEVEL_DB, S_VD };

typedef struct {
    const char *name; /* the DBC's signal name (first message that has it) */
    unsigned dp;      /* the readouts' decimals */
    long lo, hi;      /* raw range of the DBC ([min|max] / factor) */
} sig_t;

static const sig_t k_sigs[] = {
    [S_OMEGA_M] = {"OmegaM", RMON_DP_SPEED, 0, 65534},
    [S_DELTA] = {"DeltaOmega", RMON_DP_SPEED, 0, 65534},
    [S_QUALITY] = {"Quality", RMON_DP_QUALITY, 0, 250},
    [S_OIL] = {"OilTemp", RMON_DP_OIL, -400, 1500},
    [S_RMS_LEVEL] = {"RmsLevel", RMON_DP_RMS_LEVEL, 0, 4094},
    [S_INDEX] = {"Index", RMON_DP_INDEX, 0, 4094},
    [S_LEVEL_DB] = {"LevelDb", RMON_DP_LEVEL_DB, -2048, 2046},
    [S_VD] = {"Vd", RMON_DP_VD, 0, 2046},
};

/* The factor of signal name in the DBC as text ("0.01"), in buf. */
static void dbc_factor(const char *name, char *buf, size_t len)
{
    FILE *f = fopen(g_dbc, "r");
    assert_non_null(f);
    char line[1024];
    char want[64];
    snprintf(want, sizeof want, " SG_ %s ", name);
    buf[0] = '\0';
    while (fgets(line, sizeof line, f) != NULL) {
        const char *p = strstr(line, want);
        const char *o = p != NULL ? strchr(p, '(') : NULL;
        if (o != NULL) {
            size_t n = strcspn(o + 1, ",");
            assert_true(n < len);
            memcpy(buf, o + 1, n);
            buf[n] = '\0';
            break;
        }
    }
    fclose(f);
    assert_true(buf[0] != '\0');
}

/* Decimals of a factor ("0.0625" -> 4) and the factor as m / 10^dp (m in *m). */
static unsigned factor_dp(const char *fac, long *m)
{
    const char *dot = strchr(fac, '.');
    unsigned dp = 0;
    if (dot != NULL) {
        dp = (unsigned)strlen(dot + 1);
        while (dp > 0u && dot[dp] == '0') {
            dp--;
        }
    }
    *m = lround(strtod(fac, NULL) * pow(10.0, (double)dp));
    return dp;
}

/* raw x m / 10^dp as exact decimal text with dp decimals. */
static void exact(long raw, long m, unsigned dp, char *buf, size_t len)
{
    long v = raw * m;
    long p = 1;
    for (unsigned i = 0; i < dp; i++) {
        p *= 10;
    }
    const long a = labs(v);
    if (dp == 0u) {
        snprintf(buf, len, "%s%ld", v < 0 ? "-" : "", a);
    } else {
        snprintf(buf, len, "%s%ld.%0*ld", v < 0 ? "-" : "", a / p, (int)dp, a % p);
    }
}

/* The decoded Q15.16 value a receiver gets for raw value raw of signal s (the library codec:
 * the value raw x factor, encoded, then decoded). */
static int32_t decoded(enum sig s, double phys)
{
    const int32_t q = (int32_t)lround(phys * 65536.0);
    rattle_can_frame_t fr;
    uint8_t ctr;
    if (s == S_OMEGA_M || s == S_DELTA || s == S_QUALITY) {
        rattle_msg_estimator_status_t e = {0};
        e.state = RATTLE_CODEC_EST_VALID;
        e.valid = RATTLE_CODEC_ES_VALID_ALL;
        e.omega_m = s == S_OMEGA_M ? q : 0;
        e.delta_omega = s == S_DELTA ? q : 0;
        e.quality = s == S_QUALITY ? q : 0;
        assert_int_equal(rattle_codec_encode_estimator_status(&e, 1u, &fr, NULL), RATTLE_OK);
        assert_int_equal(rattle_codec_decode_estimator_status(&fr, &e, &ctr), RATTLE_OK);
        return s == S_OMEGA_M ? e.omega_m : (s == S_DELTA ? e.delta_omega : e.quality);
    }
    if (s == S_OIL) {
        rattle_msg_gearbox_state_t g = {0};
        g.oil_temp = q;
        g.oil_temp_valid = true;
        g.trans_state = RATTLE_CODEC_TRANS_NEUTRAL;
        assert_int_equal(rattle_codec_encode_gearbox_state(&g, 1u, &fr, NULL), RATTLE_OK);
        assert_int_equal(rattle_codec_decode_gearbox_state(&fr, &g, &ctr), RATTLE_OK);
        return g.oil_temp;
    }
    rattle_msg_rattle_status_t r = {0};
    r.valid = RATTLE_CODEC_RS_VALID_ALL;
    r.rattle = true;
    r.impact_class = RATTLE_CODEC_IMPACT_DOUBLE;
    r.rms_level = s == S_RMS_LEVEL ? q : 100 * 65536;
    r.index = s == S_INDEX ? q : 65536;
    r.level_db = s == S_LEVEL_DB ? q : 0;
    r.v_d = s == S_VD ? q : 0;
    assert_int_equal(rattle_codec_encode_rattle_status(&r, 1u, &fr, NULL), RATTLE_OK);
    assert_int_equal(rattle_codec_decode_rattle_status(&fr, &r, &ctr), RATTLE_OK);
    return s == S_RMS_LEVEL ? r.rms_level
                            : (s == S_INDEX ? r.index : (s == S_LEVEL_DB ? r.level_db : r.v_d));
}

static char *put_wire(int32_t v, unsigned dp)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    rmon_put_wire(f, v, dp);
    assert_int_equal(fclose(f), 0);
    return buf;
}

static void test_wire_values(void **state)
{
    (void)state;
    for (unsigned s = 0; s < sizeof k_sigs / sizeof k_sigs[0]; s++) {
        const sig_t *g = &k_sigs[s];
        char fac[32];
        long m;
        dbc_factor(g->name, fac, sizeof fac);
        const unsigned dp = factor_dp(fac, &m);
        printf("%-10s factor %-7s: %u decimals in the DBC, %u in the readouts", g->name, fac, dp,
               g->dp);
        assert_int_equal(g->dp, dp);
        unsigned n = 0;
        for (long raw = g->lo; raw <= g->hi; raw++) {
            char want[32];
            exact(raw, m, dp, want, sizeof want);
            char *got = put_wire(decoded((enum sig)s, strtod(want, NULL)), g->dp);
            if (strcmp(got, want) != 0) {
                fail_msg("%s raw %ld: printed %s, the wire value is %s", g->name, raw, got, want);
            }
            free(got);
            n++;
        }
        printf(", %u raw values print as raw x factor exactly\n", n);
    }
}

/* Significant digits of a plain decimal number. */
static unsigned sig_digits(const char *s)
{
    unsigned n = 0;
    bool lead = true;
    for (const char *p = s; *p != '\0'; p++) {
        if (*p >= '0' && *p <= '9') {
            if (*p != '0') {
                lead = false;
            }
            n += lead ? 0u : 1u;
        }
    }
    return n;
}

static void test_rms_digits(void **state)
{
    (void)state;
    char prev[64] = "";
    unsigned n = 0;
    for (int32_t raw = 0; raw <= 4094; raw++) {
        const int32_t level = decoded(S_RMS_LEVEL, (double)raw * 0.0625);
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        assert_non_null(f);
        rmon_put_rms(f, level);
        assert_int_equal(fclose(f), 0);
        assert_null(strpbrk(buf, "eE")); /* plain decimal notation */
        const double x = strtod(buf, NULL);
        /* 4 significant digits below 1e4 m/s^2, every integer digit above */
        const unsigned want = x < 1e4 ? (unsigned)RMON_RMS_DIGITS : (unsigned)strlen(buf);
        if (sig_digits(buf) != want && !(x >= 1e4 && strchr(buf, '.') == NULL)) {
            fail_msg("level raw %d: %s has %u significant digits", raw, buf, sig_digits(buf));
        }
        /* the level back from the printed RMS */
        const long back = lround(20.0 * log10(x / 1e-6) / 0.0625);
        if (back != raw || strcmp(buf, prev) == 0) {
            fail_msg("level raw %d: RMS %s gives level %ld back", raw, buf, back);
        }
        snprintf(prev, sizeof prev, "%s", buf);
        free(buf);
        n++;
    }
    printf("RmsLevel: %u levels, each RMS printed with %d significant digits (all integer digits "
           "from 1e4 m/s^2), distinct, the level back from every one; the last %s m/s^2\n",
           n, RMON_RMS_DIGITS, prev);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_wire_format RATTLE.dbc\n");
        return 2;
    }
    g_dbc = argv[1];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wire_values),
        cmocka_unit_test(test_rms_digits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
