/* rattle_conf: every error path of the loader and of the conversions, and the diagnostics text.
 *
 * Each test writes a small gearbox file (a valid base with one change) to a temporary file, loads
 * it and checks the documented result (docs/gearbox-ini.md, rattle_conf/gearbox.h): the error
 * code and the whole message "FILE:LINE: [SECTION] KEY: REASON", the line being counted in the
 * test's own text. The conversions are driven from a loaded file whose SI values are then changed
 * one at a time (the struct is public), and every rejection is checked for its field, reason and
 * pair index, and through rattle_conf_diag_str() for the key, section and line it names.
 *
 * inih's ini_parse_stream is wrapped at link time (-Wl,--wrap=ini_parse_stream) so that one test
 * can make it fail the way it does when it cannot allocate its line buffer; every other test
 * passes straight through to the real parser. */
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

/* ---- inih wrap (signature as in inih's ini.h) ------------------------------------------------ */

typedef char *(*wrap_reader_t)(char *str, int num, void *stream);
typedef int (*wrap_handler_t)(void *user, const char *section, const char *name, const char *value);
int __real_ini_parse_stream(wrap_reader_t reader, void *stream, wrap_handler_t handler, void *user);
int __wrap_ini_parse_stream(wrap_reader_t reader, void *stream, wrap_handler_t handler, void *user);

static int inject_rc;    /* != 0: ini_parse_stream returns this */
static int inject_parse; /* 1: parse for real first, then return inject_rc */

int __wrap_ini_parse_stream(wrap_reader_t reader, void *stream, wrap_handler_t handler, void *user)
{
    if (inject_rc == 0) {
        return __real_ini_parse_stream(reader, stream, handler, user);
    }
    if (inject_parse) {
        (void)__real_ini_parse_stream(reader, stream, handler, user);
    }
    return inject_rc;
}

/* ---- gearbox texts --------------------------------------------------------------------------- */

#define GEARBOX        "[gearbox]\nname = t\n"
#define ENGINE_WITH(x) "[engine]\ncylinders = 4\nstrokes = 4\n" x
#define OIL_WITH(x)    "[oil]\nnu40 = 100e-6\nnu100 = 15e-6\ndensity = 870\n" x
#define SENSOR                                                                                     \
    "[sensor]\nsample_rate = 1000\nspeed_min = 10\nspeed_max = 400\nspeed_step_max = 20\n"         \
    "avg_periods = 8\nsettle_periods = 4\n"
#define GLOBALS GEARBOX ENGINE_WITH("") OIL_WITH("") SENSOR
#define PAIR_CORE                                                                                  \
    "inertia_w = 1.16e-3\nstiffness = 2.4e8\nzeta = 0.06\nhalf_backlash = 50e-6\nrms_ref = 1000\n"
#define RADII      "rb_pinion = 0.047\nrb_wheel = 0.048\n"
#define TEETH      "teeth_pinion = 25\nteeth_wheel = 30\nmodule = 4e-3\npressure_angle = 20\n"
#define CONST_DRAG "drag = constant\ndrag_torque = 0.5\n"
#define MODEL_DRAG                                                                                 \
    "drag = model\nbearing_f0 = 2\nbearing_dm = 46e-3\nbearing_t1 = 1.1e-4\n"                      \
    "churn_area = 6.3e-3\nchurn_depth = 30e-3\nchurn_diameter = 100e-3\noil_volume = 1.5e-3\n"
#define PAIR_WITH(x) "[pair a]\n" PAIR_CORE x
#define VALID        GLOBALS PAIR_WITH(RADII CONST_DRAG)

static rattle_conf_gearbox_t conf;
static char g_path[64]; /* the temporary file of the last load_text() */

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
}

/* Write text to a fresh temporary file (name in g_path) and load it into conf. */
static rattle_err_t load_text(const char *text, char *err, size_t errlen)
{
    (void)snprintf(g_path, sizeof(g_path), "/tmp/rattle_conf_paths_XXXXXX");
    int fd = mkstemp(g_path);
    assert_true(fd >= 0);
    assert_int_equal(close(fd), 0);
    write_file(g_path, text);
    rattle_err_t e = rattle_conf_load(g_path, &conf, err, errlen);
    assert_int_equal(remove(g_path), 0);
    return e;
}

static void load_ok(const char *text)
{
    char err[512];
    rattle_err_t e = load_text(text, err, sizeof(err));
    if (e != RATTLE_OK) {
        fail_msg("expected to load: %s", err);
    }
}

/* 1-based line of the only occurrence of needle in text. */
static unsigned line_of(const char *text, const char *needle)
{
    const char *at = strstr(text, needle);
    assert_non_null(at);
    assert_null(strstr(at + 1, needle));
    unsigned line = 1u;
    for (const char *c = text; c < at; c++) {
        line += (*c == '\n') ? 1u : 0u;
    }
    return line;
}

/* Load text: the code must be `code` and the message exactly "PATH:LINE: want". */
static void expect_fail(const char *text, rattle_err_t code, unsigned line, const char *want)
{
    char err[512];
    rattle_err_t e = load_text(text, err, sizeof(err));
    char full[640];
    (void)snprintf(full, sizeof(full), "%s:%u: %s", g_path, line, want);
    assert_string_equal(err, full);
    assert_int_equal(e, code);
}

/* ---- loader: section headers ----------------------------------------------------------------- */

static void test_section_headers(void **state)
{
    (void)state;
    /* no closing bracket */
    static const char unclosed[] = GEARBOX "[engine\ncylinders = 4\n";
    expect_fail(unclosed, RATTLE_ERR_PARSE, line_of(unclosed, "[engine"),
                "section header without ']'");
    /* text after the header that is not a comment */
    static const char junk[] = GEARBOX "[engine] x = 1\n";
    expect_fail(junk, RATTLE_ERR_PARSE, line_of(junk, "[engine]"),
                "text after section header: 'x = 1'");
    /* "pairs" is not "pair NAME" */
    static const char pairs[] = GLOBALS "[pairs]\n";
    expect_fail(pairs, RATTLE_ERR_PARSE, line_of(pairs, "[pairs]"),
                "[pairs]: unknown section (expected gearbox, engine, oil, sensor, pair NAME)");
    /* a pair name of 32 characters is one too many; 31 is accepted */
    static const char long_name[] = GLOBALS "[pair abcdefghijklmnopqrstuvwxyz012345]\n";
    expect_fail(long_name, RATTLE_ERR_PARSE, line_of(long_name, "[pair "),
                "[pair abcdefghijklmnopqrstuvwxyz012345]: name longer than 31 characters");
    load_ok(GLOBALS "[pair abcdefghijklmnopqrstuvwxyz01234]\n" PAIR_CORE RADII CONST_DRAG);
    assert_string_equal(conf.pairs[0].name, "abcdefghijklmnopqrstuvwxyz01234");
    /* comments after headers, blanks and tabs inside the brackets, a tab after "pair" */
    static const char spaced[] = "[gearbox] ; c\nname = t\n"
                                 "[ \tengine\t ]\t# c\ncylinders = 4\nstrokes = 4\n" OIL_WITH("")
                                     SENSOR "[pair\tfirst gear ]\n" PAIR_CORE RADII CONST_DRAG;
    load_ok(spaced);
    assert_string_equal(conf.pairs[0].name, "first gear");
    assert_int_equal(conf.pairs[0].section_line, line_of(spaced, "[pair\t"));
    assert_int_equal(conf.cylinders, 4);
    assert_int_equal(conf.n_pairs, 1);
}

/* ---- loader: line length, indentation -------------------------------------------------------- */

static void test_line_length(void **state)
{
    (void)state;
    /* documented limit: 198 characters. A comment of exactly 198 characters (plus '\n') loads. */
    char text[2048];
    char comment[200];
    memset(comment, 'c', sizeof(comment));
    comment[0] = ';';
    comment[198] = '\0';
    assert_int_equal(strlen(comment), 198);
    (void)snprintf(text, sizeof(text), "%s\n%s", comment, VALID);
    load_ok(text);
    assert_int_equal(conf.pairs[0].section_line, 1u + line_of(VALID, "[pair a]"));
    /* 199 characters: rejected on its line; the rest of the line is skipped (the line count
     * stays right: the first error is the long line's, not a fragment's) */
    comment[198] = 'c';
    comment[199] = '\0';
    (void)snprintf(text, sizeof(text), GEARBOX "%s\nzzz = 1\n", comment);
    expect_fail(text, RATTLE_ERR_PARSE, 3u, "line longer than 198 characters");
    /* also as the last line of the file, without a newline */
    (void)snprintf(text, sizeof(text), GEARBOX "%s", comment);
    expect_fail(text, RATTLE_ERR_PARSE, 3u, "line longer than 198 characters");
    /* a tab-indented key is a key of its own, not a continuation of the previous value */
    load_ok(GEARBOX ENGINE_WITH("\tidle_speed = 90\n") OIL_WITH("")
                SENSOR PAIR_WITH(RADII CONST_DRAG));
    assert_true(conf.idle_speed == 90.0);
}

/* ---- loader: numbers, integers, text ----------------------------------------------------------
 */

static void test_real_values(void **state)
{
    (void)state;
    static const struct {
        const char *value;
        const char *why;
    } bad[] = {{"", "empty value"},
               {"abc", "not a decimal number"},
               {"1e999", "magnitude above 1e300"},
               {"-1e999", "magnitude above 1e300"},
               {"1e-320", "magnitude below 1e-300 (write 0 for zero)"},
               {"0x", "hexadecimal is not accepted: write a decimal number"},
               {"0x3E8", "hexadecimal is not accepted: write a decimal number"},
               {"0x1.8p-5", "hexadecimal is not accepted: write a decimal number"},
               {"+0x10", "hexadecimal is not accepted: write a decimal number"},
               {"-0X3E8", "hexadecimal is not accepted: write a decimal number"},
               {"inf", "not a decimal number"},
               {"nan", "not a decimal number"},
               {"1e", "exponent without digits"},
               {"1.5.2", "text after the number"},
               {".", "not a decimal number"}};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        char text[1024];
        (void)snprintf(text, sizeof(text),
                       GLOBALS "[pair a]\ninertia_w = 1.16e-3\nstiffness = %s\n", bad[i].value);
        char want[192];
        (void)snprintf(want, sizeof(want),
                       "[pair a] stiffness: '%s' is not a number: %s (N/m, 5e7 .. 1e9)",
                       bad[i].value, bad[i].why);
        expect_fail(text, RATTLE_ERR_PARSE, line_of(text, "stiffness"), want);
    }
    /* the one decimal syntax: sign, fraction without leading digit, exponent */
    load_ok(GLOBALS PAIR_WITH("rb_pinion = +.046875\nrb_wheel = 4.8E-2\n" CONST_DRAG));
    assert_true(conf.pairs[0].rb_pinion == 0.046875);
}

static void test_uint_values(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "", "-1", "+4", "x4", "4x", "1000001", "99999999999999999999999"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        char text[1024];
        (void)snprintf(text, sizeof(text), GEARBOX "[engine]\ncylinders = %s\n", bad[i]);
        char want[128];
        (void)snprintf(want, sizeof(want), "[engine] cylinders: '%s' is not a non-negative integer",
                       bad[i]);
        expect_fail(text, RATTLE_ERR_PARSE, line_of(text, "cylinders"), want);
    }
    /* the parser's ceiling is 1000000; the range (1 .. 16) is the conversion's */
    load_ok(GEARBOX "[engine]\ncylinders = 1000000\nstrokes = 4\n" OIL_WITH("")
                SENSOR PAIR_WITH(RADII CONST_DRAG));
    assert_int_equal(conf.cylinders, 1000000u);
    rattle_est_config_t est;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_est_config(&conf, &est, &d), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(d.field, RATTLE_FIELD_CYLINDERS);
}

static void test_text_values(void **state)
{
    (void)state;
    static const char empty[] = "[gearbox]\nname =\n";
    expect_fail(empty, RATTLE_ERR_PARSE, 2u, "[gearbox] name: needs 1 .. 31 characters");
    static const char too_long[] = "[gearbox]\nname = abcdefghijklmnopqrstuvwxyz012345\n";
    expect_fail(too_long, RATTLE_ERR_PARSE, 2u, "[gearbox] name: needs 1 .. 31 characters");
    load_ok("[gearbox]\nname = abcdefghijklmnopqrstuvwxyz01234\n" ENGINE_WITH("") OIL_WITH("")
                SENSOR PAIR_WITH(RADII CONST_DRAG));
    assert_string_equal(conf.name, "abcdefghijklmnopqrstuvwxyz01234");
}

/* ---- loader: which error is reported -----------------------------------------------------------
 */

static void test_first_error_kept(void **state)
{
    (void)state;
    /* two of our errors: the first one is reported */
    static const char two[] = GEARBOX "[engine]\ncylindres = 4\nstrokes = 5x\n";
    expect_fail(two, RATTLE_ERR_PARSE, line_of(two, "cylindres"),
                "[engine] cylindres: unknown key");
    /* an inih syntax error before one of ours: the syntax error (the earlier line) */
    static const char syntax_first[] = GEARBOX "this is no key\n[bogus]\n";
    expect_fail(syntax_first, RATTLE_ERR_PARSE, line_of(syntax_first, "this is"),
                "syntax error: expected 'key = value', '[section]' or a comment");
    /* one of ours before a syntax error: ours */
    static const char ours_first[] = GEARBOX "[bogus]\nthis is no key\n";
    expect_fail(ours_first, RATTLE_ERR_PARSE, line_of(ours_first, "[bogus]"),
                "[bogus]: unknown section (expected gearbox, engine, oil, sensor, pair NAME)");
}

/* ---- loader: error buffer handling, I/O ---------------------------------------------------------
 */

static void test_error_buffer(void **state)
{
    (void)state;
    static const char bad[] = GEARBOX "[engine]\ncylindres = 4\n";
    /* no buffer, or a zero-length one: the code alone, nothing written */
    assert_int_equal(load_text(bad, NULL, 0), RATTLE_ERR_PARSE);
    char err[256];
    memset(err, 'X', sizeof(err));
    assert_int_equal(load_text(bad, err, 0), RATTLE_ERR_PARSE);
    assert_int_equal(err[0], 'X');
    /* the same for a pair-level error (geometry) and a missing section */
    static const char no_geometry[] = GLOBALS PAIR_WITH(CONST_DRAG);
    assert_int_equal(load_text(no_geometry, NULL, 0), RATTLE_ERR_PARSE);
    assert_int_equal(load_text(no_geometry, err, 0), RATTLE_ERR_PARSE);
    assert_int_equal(err[0], 'X');
    assert_int_equal(load_text(GEARBOX, NULL, 0), RATTLE_ERR_PARSE);
    /* a buffer too short for the "PATH:LINE: " prefix holds the truncated prefix */
    char small[8];
    assert_int_equal(load_text(bad, small, sizeof(small)), RATTLE_ERR_PARSE);
    assert_int_equal(strlen(small), sizeof(small) - 1u);
    assert_memory_equal(small, g_path, sizeof(small) - 1u);
    /* a buffer that holds the prefix but not the reason: a truncated, terminated message */
    size_t cut = strlen("/tmp/rattle_conf_paths_XXXXXX") + 8u; /* "PATH:4: " and "[en" */
    char part[64];
    assert_true(cut < sizeof(part));
    assert_int_equal(load_text(bad, part, cut), RATTLE_ERR_PARSE);
    char full[256];
    (void)snprintf(full, sizeof(full), "%s:4: [engine] cylindres: unknown key", g_path);
    assert_int_equal(strlen(part), cut - 1u);
    assert_int_equal(strncmp(part, full, cut - 1u), 0);
    assert_int_equal(part[cut - 2u], 'n'); /* ...: [en */
    /* truncation of a pair-level message */
    assert_int_equal(load_text(no_geometry, part, 10u), RATTLE_ERR_PARSE);
    assert_int_equal(strlen(part), 9u);
    assert_memory_equal(part, g_path, 9u);
    /* NULL arguments and a missing file without a usable buffer */
    assert_int_equal(rattle_conf_load(NULL, &conf, NULL, 0), RATTLE_ERR_NULL);
    memset(err, 'X', sizeof(err));
    assert_int_equal(rattle_conf_load(NULL, &conf, err, 0), RATTLE_ERR_NULL);
    assert_int_equal(err[0], 'X');
    assert_int_equal(rattle_conf_load("x.ini", NULL, err, sizeof(err)), RATTLE_ERR_NULL);
    assert_string_equal(err, "rattle_conf_load: NULL argument");
    memset(err, 'X', sizeof(err));
    assert_int_equal(rattle_conf_load("/nonexistent/x.ini", &conf, err, 0), RATTLE_ERR_IO);
    assert_int_equal(err[0], 'X');
}

static void test_read_error(void **state)
{
    (void)state;
    /* a directory, a device: refused before reading (a device like /dev/zero never ends) */
    char dir[] = "/tmp/rattle_conf_dir_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[256];
    rattle_err_t e = rattle_conf_load(dir, &conf, err, sizeof(err));
    assert_int_equal(rmdir(dir), 0);
    char want[128];
    (void)snprintf(want, sizeof(want), "%s: is a directory, not a gearbox file", dir);
    assert_string_equal(err, want);
    assert_int_equal(e, RATTLE_ERR_IO);
    assert_int_equal(rattle_conf_load("/dev/zero", &conf, err, sizeof(err)), RATTLE_ERR_IO);
    assert_string_equal(err, "/dev/zero: not a regular file (device, pipe or socket)");
    /* larger than RATTLE_CONF_MAX_BYTES */
    static char big[RATTLE_CONF_MAX_BYTES + 64];
    memset(big, '\n', sizeof(big) - 1u);
    big[sizeof(big) - 1u] = '\0';
    assert_int_equal(load_text(big, err, sizeof(err)), RATTLE_ERR_CAPACITY);
    assert_non_null(strstr(err, ": larger than 65536 bytes"));
}

/* Cross-field checks name both keys; control bytes stop the load at their line; non-printable
 * bytes are escaped in messages. */
static void test_cross_field_and_bytes(void **state)
{
    (void)state;
    char err[512];
    /* 800 rpm typed as rad/s */
    assert_int_equal(load_text(GEARBOX ENGINE_WITH("idle_speed = 800\n") OIL_WITH("")
                                   SENSOR PAIR_WITH(RADII CONST_DRAG),
                               err, sizeof(err)),
                     RATTLE_ERR_INCONSISTENT);
    assert_non_null(strstr(err, "[engine] idle_speed 800 rad/s is outside the sensor range "
                                "[sensor] speed_min 10 .. speed_max 400 rad/s"));
    /* 8 cylinders, 2 strokes: order 8; at 390 rad/s 500 Hz gives 1.0 samples per period */
    assert_int_equal(
        load_text(GEARBOX "[engine]\ncylinders = 8\nstrokes = 2\nidle_speed = 390\n" OIL_WITH(
                      "") "[sensor]\nsample_rate = 500\nspeed_min = 10\nspeed_max = 400\n"
                          "speed_step_max = 20\navg_periods = 8\nsettle_periods = 4\n" PAIR_WITH(
                              RADII CONST_DRAG),
                  err, sizeof(err)),
        RATTLE_ERR_INCONSISTENT);
    assert_non_null(strstr(err, "[sensor] sample_rate 500 Hz gives 1.01 samples per excitation "
                                "period at [engine] idle_speed 390 rad/s (order 8)"));
    /* drag in N mm: 500 N m on 1.16e-3 kg m^2 */
    assert_int_equal(load_text(GLOBALS PAIR_WITH(RADII "drag = constant\ndrag_torque = 500\n"), err,
                               sizeof(err)),
                     RATTLE_ERR_INCONSISTENT);
    assert_non_null(strstr(err, "[pair a] drag_torque 500 N m / inertia_w 0.00116 kg m^2"));
    /* a NUL byte: reported as such, at its line and column; nothing after it is read */
    static const char nul_text[] = GEARBOX "[engine]\ncylinders = 4\0\nzzz\n";
    (void)snprintf(g_path, sizeof(g_path), "/tmp/rattle_conf_paths_XXXXXX");
    int fd = mkstemp(g_path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, nul_text, sizeof(nul_text) - 1u), (ssize_t)(sizeof(nul_text) - 1u));
    assert_int_equal(close(fd), 0);
    assert_int_equal(rattle_conf_load(g_path, &conf, err, sizeof(err)), RATTLE_ERR_PARSE);
    assert_int_equal(remove(g_path), 0);
    assert_non_null(strstr(err, ":4: byte 0x00 (NUL) at column 14: not a text file"));
    /* a control byte */
    assert_int_equal(load_text(GEARBOX "\x1b[31m\n", err, sizeof(err)), RATTLE_ERR_PARSE);
    assert_non_null(strstr(err, ":3: byte 0x1B (control character) at column 1"));
    /* high bytes are escaped in the message */
    assert_int_equal(load_text(GEARBOX "[caf\xc3\xa9]\n", err, sizeof(err)), RATTLE_ERR_PARSE);
    assert_non_null(strstr(err, "[caf\\xC3\\xA9]: unknown section"));
}

/* The cross-field checks judge only values inside their own ranges; a value outside is left to
 * the conversion, whose message names that one key: the load itself succeeds. */
static void test_cross_field_left_to_conversion(void **state)
{
    (void)state;
    load_ok(GEARBOX "[engine]\ncylinders = 4\nstrokes = 3\n" OIL_WITH("")
                SENSOR PAIR_WITH(RADII CONST_DRAG));
    load_ok(GEARBOX "[engine]\ncylinders = 0\nstrokes = 4\n" OIL_WITH("")
                SENSOR PAIR_WITH(RADII CONST_DRAG));
    load_ok(GEARBOX ENGINE_WITH("") OIL_WITH(
        "") "[sensor]\nsample_rate = 100\nspeed_min = 10\nspeed_max = 400\nspeed_step_max = 20\n"
            "avg_periods = 8\nsettle_periods = 4\n" PAIR_WITH(RADII CONST_DRAG));
    load_ok(GEARBOX ENGINE_WITH("") OIL_WITH(
        "") "[sensor]\nsample_rate = 1000\nspeed_min = 400\nspeed_max = 10\nspeed_step_max = 20\n"
            "avg_periods = 8\nsettle_periods = 4\n" PAIR_WITH(RADII CONST_DRAG));
}

static void test_inih_failure(void **state)
{
    (void)state;
    /* inih returns -2 when it cannot allocate its line buffer: RATTLE_ERR_IO, line 0 */
    inject_rc = -2;
    inject_parse = 0;
    char err[256];
    rattle_err_t e = load_text(VALID, err, sizeof(err));
    char want[160];
    (void)snprintf(want, sizeof(want), "%s:0: inih could not allocate or read (-2)", g_path);
    assert_string_equal(err, want);
    assert_int_equal(e, RATTLE_ERR_IO);
    /* a failure after one of our errors keeps ours */
    inject_parse = 1;
    static const char bad[] = GEARBOX "[engine]\ncylindres = 4\n";
    e = load_text(bad, err, sizeof(err));
    inject_rc = 0;
    inject_parse = 0;
    (void)snprintf(want, sizeof(want), "%s:4: [engine] cylindres: unknown key", g_path);
    assert_string_equal(err, want);
    assert_int_equal(e, RATTLE_ERR_PARSE);
    /* the wrap passes through again */
    load_ok(VALID);
}

/* ---- loader: engine and oil ranges checked at load time ----------------------------------------
 */

static void test_engine_oil_ranges(void **state)
{
    (void)state;
    static const struct {
        const char *engine;
        const char *oil;
        const char *key; /* needle for the line */
        rattle_err_t code;
        const char *why;
    } cases[] = {
        {"idle_speed = 0\n", "", "idle_speed", RATTLE_ERR_BELOW_MIN,
         "[engine] idle_speed: outside 0 .. 1000 rad/s"},
        {"idle_speed = -5\n", "", "idle_speed", RATTLE_ERR_BELOW_MIN,
         "[engine] idle_speed: outside 0 .. 1000 rad/s"},
        {"idle_speed = 1000.5\n", "", "idle_speed", RATTLE_ERR_ABOVE_MAX,
         "[engine] idle_speed: outside 0 .. 1000 rad/s"},
        {"idle_delta = -0.1\n", "", "idle_delta", RATTLE_ERR_BELOW_MIN,
         "[engine] idle_delta: outside 0 .. < idle_speed rad/s"},
        {"idle_speed = 50\nidle_delta = 50\n", "", "idle_delta", RATTLE_ERR_ABOVE_MAX,
         "[engine] idle_delta: outside 0 .. < idle_speed rad/s"},
        {"", "temp = -20.5\n", "temp", RATTLE_ERR_BELOW_MIN, "[oil] temp: outside -20 .. 120 degC"},
        {"", "temp = 120.5\n", "temp", RATTLE_ERR_ABOVE_MAX, "[oil] temp: outside -20 .. 120 degC"},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        char text[2048];
        (void)snprintf(text, sizeof(text),
                       GEARBOX
                       "[engine]\ncylinders = 4\nstrokes = 4\n%s"
                       "[oil]\nnu40 = 100e-6\nnu100 = 15e-6\ndensity = 870\n%s" SENSOR PAIR_WITH(
                           RADII CONST_DRAG),
                       cases[i].engine, cases[i].oil);
        expect_fail(text, cases[i].code, line_of(text, cases[i].key), cases[i].why);
    }
    /* the bounds themselves are inside (idle_speed also inside the sensor range) */
    load_ok(GEARBOX ENGINE_WITH("idle_speed = 1000\nidle_delta = 0\n") OIL_WITH(
        "temp = -20\n") "[sensor]\nsample_rate = 5000\nspeed_min = 10\nspeed_max = 1000\n"
                        "speed_step_max = 20\navg_periods = 8\nsettle_periods = 4\n" PAIR_WITH(
                            RADII CONST_DRAG));
    assert_true(conf.idle_speed == 1000.0 && conf.idle_delta == 0.0 && conf.oil_temp == -20.0);
    load_ok(GEARBOX ENGINE_WITH("") OIL_WITH("temp = 120\n") SENSOR PAIR_WITH(RADII CONST_DRAG));
    assert_true(conf.oil_temp == 120.0);
}

/* ---- loader: pair geometry and drag keys -------------------------------------------------------
 */

static void test_geometry(void **state)
{
    (void)state;
    static const char both_msg[] = "give either the base radii or teeth_pinion, teeth_wheel, "
                                   "module, pressure_angle, not both";
    static const char missing_msg[] = "missing required key: give rb_pinion and rb_wheel, or all "
                                      "of teeth_pinion, teeth_wheel, module, pressure_angle";
    char want[256];
    /* rb_wheel (without rb_pinion) together with teeth: inconsistent, at rb_wheel's line */
    static const char wheel_and_teeth[] = GLOBALS PAIR_WITH("rb_wheel = 0.048\n" TEETH CONST_DRAG);
    (void)snprintf(want, sizeof(want), "[pair a] rb_pinion/rb_wheel: %s", both_msg);
    expect_fail(wheel_and_teeth, RATTLE_ERR_INCONSISTENT, line_of(wheel_and_teeth, "rb_wheel"),
                want);
    /* one radius only: missing, at the section line */
    static const char one_radius[] = GLOBALS PAIR_WITH("rb_pinion = 0.047\n" CONST_DRAG);
    (void)snprintf(want, sizeof(want), "[pair a] rb_pinion/rb_wheel: %s", missing_msg);
    expect_fail(one_radius, RATTLE_ERR_PARSE, line_of(one_radius, "[pair a]"), want);
    /* three of the four teeth keys */
    static const char three[] =
        GLOBALS PAIR_WITH("teeth_pinion = 25\nteeth_wheel = 30\nmodule = 4e-3\n" CONST_DRAG);
    (void)snprintf(want, sizeof(want),
                   "[pair a] teeth_pinion/teeth_wheel/module/pressure_angle: %s", missing_msg);
    expect_fail(three, RATTLE_ERR_PARSE, line_of(three, "[pair a]"), want);

    /* teeth counts: whole numbers in 6 .. 400 */
    static const struct {
        const char *zp;
        const char *zw;
        const char *key;
    } teeth[] = {
        {"5", "30", "teeth_pinion"}, {"401", "30", "teeth_pinion"}, {"25.5", "30", "teeth_pinion"},
        {"25", "5", "teeth_wheel"},  {"25", "401", "teeth_wheel"},  {"25", "30.5", "teeth_wheel"},
    };
    for (size_t i = 0; i < sizeof(teeth) / sizeof(teeth[0]); i++) {
        char text[2048];
        (void)snprintf(text, sizeof(text),
                       GLOBALS PAIR_WITH("teeth_pinion = %s\nteeth_wheel = %s\nmodule = 4e-3\n"
                                         "pressure_angle = 20\n" CONST_DRAG),
                       teeth[i].zp, teeth[i].zw);
        (void)snprintf(want, sizeof(want), "[pair a] %s: must be a whole number in 6 .. 400",
                       teeth[i].key);
        char needle[32];
        (void)snprintf(needle, sizeof(needle), "%s =", teeth[i].key);
        expect_fail(text, RATTLE_ERR_PARSE, line_of(text, needle), want);
    }
    /* module 2.5e-4 .. 0.05 m, pressure angle 14 .. 25 degrees */
    static const struct {
        const char *module;
        const char *alpha;
        const char *key;
        rattle_err_t code;
        const char *why;
    } ranges[] = {
        {"2.4e-4", "20", "module", RATTLE_ERR_BELOW_MIN,
         "outside 2.5e-4 .. 0.05 m (module in metres)"},
        {"4", "20", "module", RATTLE_ERR_ABOVE_MAX, "outside 2.5e-4 .. 0.05 m (module in metres)"},
        {"4e-3", "13.9", "pressure_angle", RATTLE_ERR_BELOW_MIN, "outside 14 .. 25 degrees"},
        {"4e-3", "25.1", "pressure_angle", RATTLE_ERR_ABOVE_MAX, "outside 14 .. 25 degrees"},
    };
    for (size_t i = 0; i < sizeof(ranges) / sizeof(ranges[0]); i++) {
        char text[2048];
        (void)snprintf(text, sizeof(text),
                       GLOBALS PAIR_WITH("teeth_pinion = 25\nteeth_wheel = 30\nmodule = %s\n"
                                         "pressure_angle = %s\n" CONST_DRAG),
                       ranges[i].module, ranges[i].alpha);
        (void)snprintf(want, sizeof(want), "[pair a] %s: %s", ranges[i].key, ranges[i].why);
        char needle[32];
        (void)snprintf(needle, sizeof(needle), "%s =", ranges[i].key);
        expect_fail(text, ranges[i].code, line_of(text, needle), want);
    }
    /* the bounds are inside; r_b = m z cos(alpha) / 2 */
    load_ok(GLOBALS PAIR_WITH("teeth_pinion = 6\nteeth_wheel = 400\nmodule = 2.5e-4\n"
                              "pressure_angle = 14\n" CONST_DRAG));
    double c14 = cos(14.0 * 3.14159265358979323846 / 180.0);
    assert_true(fabs(conf.pairs[0].rb_pinion - 0.5 * 2.5e-4 * 6.0 * c14) < 1e-15);
    assert_true(fabs(conf.pairs[0].rb_wheel - 0.5 * 2.5e-4 * 400.0 * c14) < 1e-15);
    load_ok(GLOBALS PAIR_WITH("teeth_pinion = 400\nteeth_wheel = 6\nmodule = 0.05\n"
                              "pressure_angle = 25\n" CONST_DRAG));
    double c25 = cos(25.0 * 3.14159265358979323846 / 180.0);
    assert_true(fabs(conf.pairs[0].rb_pinion - 0.5 * 0.05 * 400.0 * c25) < 1e-12);
}

static void test_drag_and_inertia_keys(void **state)
{
    (void)state;
    /* drag = constant needs drag_torque: reported at the drag line */
    static const char no_torque[] = GLOBALS PAIR_WITH(RADII "drag = constant\n");
    expect_fail(no_torque, RATTLE_ERR_PARSE, line_of(no_torque, "drag ="),
                "[pair a] drag_torque: missing required key (drag = constant needs it, N m)");
    /* drag = model needs its keys; churn_radius defaults to churn_diameter / 2 */
    load_ok(GLOBALS PAIR_WITH(RADII MODEL_DRAG));
    assert_true(conf.pairs[0].churn_radius == 0.05);
    assert_int_equal(conf.pairs[0].drag_mode, RATTLE_DRAG_MODEL);
    /* inertia_p must be > 0; by default 6 inertia_w */
    static const char *const bad_ip[] = {"0", "-1e-3"};
    for (size_t i = 0; i < 2u; i++) {
        char text[2048];
        (void)snprintf(text, sizeof(text), GLOBALS PAIR_WITH(RADII CONST_DRAG "inertia_p = %s\n"),
                       bad_ip[i]);
        expect_fail(text, RATTLE_ERR_BELOW_MIN, line_of(text, "inertia_p"),
                    "[pair a] inertia_p: must be > 0 kg m^2");
    }
    load_ok(VALID);
    assert_true(conf.pairs[0].inertia_p == 6.0 * 1.16e-3);
    load_ok(GLOBALS PAIR_WITH(RADII CONST_DRAG "inertia_p = 7e-3\n"));
    assert_true(conf.pairs[0].inertia_p == 7e-3);
}

/* ---- conversions ------------------------------------------------------------------------------
 */

/* Two pairs: "a" (radii, constant drag, no pinion_ratio: defaulted) and "b" (teeth, model drag). */
#define TWO_PAIRS GLOBALS PAIR_WITH(RADII CONST_DRAG) "[pair b]\n" PAIR_CORE TEETH MODEL_DRAG
static const char two_pairs[] = TWO_PAIRS;

static void expect_params(uint8_t pair, rattle_err_t code, rattle_field_t field)
{
    rattle_gear_params_t g;
    rattle_diag_t d = {RATTLE_FIELD_NONE, RATTLE_OK, 99u};
    assert_int_equal(rattle_conf_to_params(&conf, pair, &g, &d), code);
    assert_int_equal(d.field, field);
    assert_int_equal(d.why, code);
    assert_int_equal(d.index, pair);
    /* without a diagnostic: the same code */
    assert_int_equal(rattle_conf_to_params(&conf, pair, &g, NULL), code);
}

static void test_params_conversion(void **state)
{
    (void)state;
    load_ok(two_pairs);
    assert_int_equal(conf.n_pairs, 2);
    rattle_gear_params_t g;
    rattle_diag_t d;
    expect_params(0, RATTLE_OK, RATTLE_FIELD_NONE);
    expect_params(1, RATTLE_OK, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_conf_to_params(&conf, 0, &g, &d), RATTLE_OK);
    assert_int_equal(g.rb_pinion, 47000u); /* 1e-6 m */
    assert_int_equal(g.rb_wheel, 48000u);
    assert_int_equal(g.pinion_ratio, 65536u); /* default 1 */
    assert_int_equal(g.drag.mode, RATTLE_DRAG_CONSTANT);
    assert_int_equal(g.drag.t_const, 500000u); /* 1e-6 N m */
    assert_int_equal(rattle_conf_to_params(&conf, 1, &g, &d), RATTLE_OK);
    assert_int_equal(g.drag.mode, RATTLE_DRAG_MODEL);
    assert_int_equal(g.drag.radius, 50000u); /* default churn_diameter / 2, 1e-6 m */
    assert_int_equal(g.drag.density, 870000u);

    /* NULL arguments: the diagnostic names no field, carries the pair index */
    assert_int_equal(rattle_conf_to_params(&conf, 1, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    assert_int_equal(d.why, RATTLE_ERR_NULL);
    assert_int_equal(d.index, 1);
    assert_int_equal(rattle_conf_to_params(NULL, 0, &g, NULL), RATTLE_ERR_NULL);
    /* a pair that does not exist */
    expect_params(2, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_PAIR_COUNT);

    /* values that do not fit uint32 at all, both ways */
    conf.pairs[1].rms_ref = 5e6; /* 5e9 1e-3 m/s^2 > UINT32_MAX */
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_RMS_REF);
    conf.pairs[1].rms_ref = 4e6; /* the documented maximum is inside */
    expect_params(1, RATTLE_OK, RATTLE_FIELD_NONE);
    conf.pairs[1].rms_ref = 4.000001e6; /* 4e9 + 1000: fits uint32, above the range */
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_RMS_REF);
    conf.pairs[1].rms_ref = 1000.0;
    conf.pairs[1].stiffness = (double)NAN; /* never from the loader; not a value */
    expect_params(1, RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_STIFFNESS);
    conf.pairs[1].stiffness = 2.4e8;

    /* drag values: conversion (sign, uint32) and the library's drag check; index = pair */
    conf.pairs[0].drag_torque = -0.5;
    expect_params(0, RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_DRAG_CONST);
    conf.pairs[0].drag_torque = 5.5;
    expect_params(0, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_DRAG_CONST);
    conf.pairs[0].drag_torque = 0.5;
    conf.pairs[1].bearing_f0 = -2.0;
    expect_params(1, RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_BEARING_F0);
    conf.pairs[1].bearing_f0 = 2.0;
    conf.density = 1e7; /* 1e10 1e-3 kg/m^3 */
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_CHURN_DENSITY);
    conf.density = 1300.0; /* fits, above the drag range */
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_CHURN_DENSITY);
    conf.density = 870.0;
    conf.pairs[1].churn_depth = 0.2; /* deeper than the 0.1 m diameter */
    expect_params(1, RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_CHURN_DEPTH);
    conf.pairs[1].churn_depth = 30e-3;
    conf.pairs[1].drag_mode = 2; /* neither constant nor model */
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_DRAG_MODE);
    conf.pairs[1].drag_mode = (int)RATTLE_DRAG_MODEL;

    /* enum values outside the library's: the library's gear check; index = pair */
    conf.pairs[1].impact_model = 3;
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_IMPACT_MODEL);
    conf.pairs[1].impact_model = (int)RATTLE_IMPACT_KINEMATIC;
    conf.pairs[1].rms_model = 2;
    expect_params(1, RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_RMS_MODEL);
    conf.pairs[1].rms_model = (int)RATTLE_RMS_EXACT;
    expect_params(1, RATTLE_OK, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_conf_to_params(&conf, 1, &g, &d), RATTLE_OK);
    assert_int_equal(g.impact_model, RATTLE_IMPACT_KINEMATIC);
    assert_int_equal(g.rms_model, RATTLE_RMS_EXACT);

    /* the conversion's own ranges (params.h), field by field, at pair 1 */
    static const struct {
        size_t off;
        double below;
        double above;
        rattle_field_t field;
    } ranges[] = {
        {offsetof(rattle_conf_pair_t, inertia_w), 0.99e-4, 1.01e-2, RATTLE_FIELD_INERTIA_W},
        {offsetof(rattle_conf_pair_t, stiffness), 4.9e7, 1.01e9, RATTLE_FIELD_STIFFNESS},
        {offsetof(rattle_conf_pair_t, zeta), 0.0099, 0.201, RATTLE_FIELD_ZETA},
        {offsetof(rattle_conf_pair_t, half_backlash), 4.9e-6, 3.01e-4, RATTLE_FIELD_HALF_BACKLASH},
        {offsetof(rattle_conf_pair_t, rb_pinion), 0.0099, 0.1501, RATTLE_FIELD_RB_PINION},
        {offsetof(rattle_conf_pair_t, rb_wheel), 0.0099, 0.1501, RATTLE_FIELD_RB_WHEEL},
        {offsetof(rattle_conf_pair_t, pinion_ratio), 0.0999, 10.001, RATTLE_FIELD_PINION_RATIO},
        {offsetof(rattle_conf_pair_t, rms_ref), 0.0004, 4.01e6, RATTLE_FIELD_RMS_REF},
    };
    for (size_t i = 0; i < sizeof(ranges) / sizeof(ranges[0]); i++) {
        double *v = (double *)(void *)((char *)&conf.pairs[1] + ranges[i].off);
        double keep = *v;
        *v = ranges[i].below;
        expect_params(1, RATTLE_ERR_BELOW_MIN, ranges[i].field);
        *v = ranges[i].above;
        expect_params(1, RATTLE_ERR_ABOVE_MAX, ranges[i].field);
        *v = keep;
    }
    expect_params(1, RATTLE_OK, RATTLE_FIELD_NONE);
}

static void expect_oil(rattle_err_t code, rattle_field_t field)
{
    rattle_oil_params_t o;
    rattle_diag_t d = {RATTLE_FIELD_NONE, RATTLE_OK, 99u};
    assert_int_equal(rattle_conf_to_oil(&conf, &o, &d), code);
    assert_int_equal(d.field, field);
    assert_int_equal(d.why, code);
    assert_int_equal(d.index, 0);
    assert_int_equal(rattle_conf_to_oil(&conf, &o, NULL), code);
}

static void test_oil_conversion(void **state)
{
    (void)state;
    load_ok(VALID);
    expect_oil(RATTLE_OK, RATTLE_FIELD_NONE);
    rattle_oil_params_t o;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_oil(&conf, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_conf_to_oil(NULL, &o, NULL), RATTLE_ERR_NULL);
    conf.nu40 = -1e-6; /* cannot be represented: below */
    expect_oil(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_OIL_NU40);
    conf.nu40 = 1.9e-6; /* the library's range 2e-6 .. 2e-3 */
    expect_oil(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_OIL_NU40);
    conf.nu40 = 2.1e-3;
    expect_oil(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_OIL_NU40);
    conf.nu40 = 100e-6;
    conf.nu100 = 10.0; /* 1e10 1e-3 mm^2/s: does not fit */
    expect_oil(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_OIL_NU100);
    conf.nu100 = 0.9e-6;
    expect_oil(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_OIL_NU100);
    conf.nu100 = 100e-6; /* not below nu40 */
    expect_oil(RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_OIL_NU100);
    conf.nu100 = 15e-6;
    assert_int_equal(rattle_conf_to_oil(&conf, &o, &d), RATTLE_OK);
    assert_int_equal(o.nu40, 100000u); /* 1e-3 mm^2/s */
    assert_int_equal(o.nu100, 15000u);
}

static void expect_est(rattle_err_t code, rattle_field_t field)
{
    rattle_est_config_t e;
    rattle_diag_t d = {RATTLE_FIELD_NONE, RATTLE_OK, 99u};
    assert_int_equal(rattle_conf_to_est_config(&conf, &e, &d), code);
    assert_int_equal(d.field, field);
    assert_int_equal(d.why, code);
    assert_int_equal(d.index, 0);
    assert_int_equal(rattle_conf_to_est_config(&conf, &e, NULL), code);
}

static void test_est_conversion(void **state)
{
    (void)state;
    load_ok(VALID);
    expect_est(RATTLE_OK, RATTLE_FIELD_NONE);
    rattle_est_config_t e;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_est_config(&conf, NULL, &d), RATTLE_ERR_NULL);
    assert_int_equal(d.field, RATTLE_FIELD_NONE);
    assert_int_equal(rattle_conf_to_est_config(NULL, &e, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_conf_to_est_config(&conf, &e, &d), RATTLE_OK);
    assert_int_equal(e.sample_rate_hz, 1000);
    assert_int_equal(e.speed_min, 10 * 65536);
    assert_int_equal(e.step_max, 20 * 65536);

    /* sample_rate: whole number in 500 .. 5000 */
    conf.sample_rate = 499.0;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SAMPLE_RATE);
    conf.sample_rate = 1000.5;
    expect_est(RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_SAMPLE_RATE);
    conf.sample_rate = 5001.0;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SAMPLE_RATE);
    conf.sample_rate = 5000.0;
    expect_est(RATTLE_OK, RATTLE_FIELD_NONE);
    conf.sample_rate = 1000.0;
    /* cylinders 1 .. 16, strokes 2 or 4 */
    conf.cylinders = 0;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_CYLINDERS);
    conf.cylinders = 17;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_CYLINDERS);
    conf.cylinders = 4;
    conf.strokes = 3;
    expect_est(RATTLE_ERR_NOT_ALLOWED, RATTLE_FIELD_STROKES);
    conf.cylinders = 2; /* two-stroke twin: n_o = 2 as for the four-stroke four */
    conf.strokes = 2;
    expect_est(RATTLE_OK, RATTLE_FIELD_NONE);
    conf.cylinders = 4;
    conf.strokes = 4;
    /* speed_min: >= 0 here (Q15.16 must hold it), >= 1 rad/s by the estimator's check */
    conf.speed_min = -0.5;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_MIN);
    conf.speed_min = -1e6; /* below INT32_MIN in Q15.16 */
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_MIN);
    conf.speed_min = (double)NAN;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_MIN);
    conf.speed_min = 1e6; /* above INT32_MAX in Q15.16 */
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SPEED_MIN);
    conf.speed_min = 0.5;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_MIN);
    conf.speed_min = 10.0;
    /* speed_max: <= 1000, above speed_min */
    conf.speed_max = 1000.5;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SPEED_MAX);
    conf.speed_max = 1e6;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SPEED_MAX);
    conf.speed_max = -1e6;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_MAX);
    conf.speed_max = 10.0; /* equal to speed_min */
    expect_est(RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_SPEED_MAX);
    conf.speed_max = 5.0;
    expect_est(RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_SPEED_MAX);
    conf.speed_max = 400.0;
    /* speed_step_max: > 0 after rounding, <= speed_max - speed_min */
    conf.speed_step_max = 0.0;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_STEP);
    conf.speed_step_max = 1e-6; /* rounds to 0 LSB */
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_STEP);
    conf.speed_step_max = -1e6;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SPEED_STEP);
    conf.speed_step_max = 1e6;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SPEED_STEP);
    conf.speed_step_max = 391.0; /* the estimator's check: more than the 390 rad/s span */
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SPEED_STEP);
    conf.speed_step_max = 20.0;
    /* periods 1 .. 64 */
    conf.avg_periods = 0;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_AVERAGING);
    conf.avg_periods = 65;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_AVERAGING);
    conf.avg_periods = 64;
    conf.settle_periods = 0;
    expect_est(RATTLE_ERR_BELOW_MIN, RATTLE_FIELD_SETTLE);
    conf.settle_periods = 65;
    expect_est(RATTLE_ERR_ABOVE_MAX, RATTLE_FIELD_SETTLE);
    conf.settle_periods = 64;
    expect_est(RATTLE_OK, RATTLE_FIELD_NONE);
    /* the estimator's sampling check: 16 cylinders two-stroke (n_o = 16) at 400 rad/s need
     * 16 * 400 / (2 pi) = 1019 Hz <= fs / 4, not met at 500 Hz */
    conf.cylinders = 16;
    conf.strokes = 2;
    conf.sample_rate = 500.0;
    expect_est(RATTLE_ERR_INCONSISTENT, RATTLE_FIELD_SPEED_MAX);
}

/* ---- diagnostics text -------------------------------------------------------------------------
 */

static const char *diag_str(rattle_field_t field, rattle_err_t why, uint8_t index, char *buf,
                            size_t len)
{
    const rattle_diag_t d = {field, why, index};
    return rattle_conf_diag_str(&conf, &d, buf, len);
}

static void expect_diag(rattle_field_t field, rattle_err_t why, uint8_t index, unsigned line,
                        const char *rest)
{
    char buf[512];
    char want[512];
    (void)snprintf(want, sizeof(want), "%s:%u: %s", conf.path, line, rest);
    assert_ptr_equal(diag_str(field, why, index, buf, sizeof(buf)), buf);
    assert_string_equal(buf, want);
}

static void test_diag_str(void **state)
{
    (void)state;
    load_ok(two_pairs);
    char buf[512];
    char want[512];
    /* no buffer: returned as is, nothing written */
    assert_null(diag_str(RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 0, NULL, 10));
    buf[0] = 'Z';
    assert_ptr_equal(diag_str(RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 0, buf, 0), buf);
    assert_int_equal(buf[0], 'Z');
    /* no configuration or no diagnostic */
    rattle_diag_t d = {RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 0};
    assert_string_equal(rattle_conf_diag_str(NULL, &d, buf, sizeof(buf)), "(no diagnostic)");
    assert_string_equal(rattle_conf_diag_str(&conf, NULL, buf, sizeof(buf)), "(no diagnostic)");

    /* fields without a key: "PATH: FIELD: REASON (CODE)" */
    (void)snprintf(want, sizeof(want), "%s: none: missing argument (RATTLE_ERR_NULL)", conf.path);
    assert_string_equal(diag_str(RATTLE_FIELD_NONE, RATTLE_ERR_NULL, 0, buf, sizeof(buf)), want);
    rattle_gear_params_t g;
    assert_int_equal(rattle_conf_to_params(&conf, 5, &g, &d), RATTLE_ERR_ABOVE_MAX);
    (void)snprintf(want, sizeof(want), "%s: pairs: above the maximum (RATTLE_ERR_ABOVE_MAX)",
                   conf.path);
    assert_string_equal(rattle_conf_diag_str(&conf, &d, buf, sizeof(buf)), want);
    (void)snprintf(want, sizeof(want), "%s: timeout: rejected (RATTLE_ERR_STALE)", conf.path);
    assert_string_equal(diag_str(RATTLE_FIELD_TIMEOUT, RATTLE_ERR_STALE, 0, buf, sizeof(buf)),
                        want);

    /* global keys: their section and line */
    expect_diag(RATTLE_FIELD_SPEED_MIN, RATTLE_ERR_BELOW_MIN, 0, line_of(two_pairs, "speed_min"),
                "[sensor] speed_min: below the minimum (RATTLE_ERR_BELOW_MIN; allowed: rad/s, 1 .. "
                "< speed_max)");
    /* a value outside a discrete set: named as such, not as a contradiction */
    expect_diag(RATTLE_FIELD_STROKES, RATTLE_ERR_NOT_ALLOWED, 0, line_of(two_pairs, "strokes"),
                "[engine] strokes: not one of the allowed values (RATTLE_ERR_NOT_ALLOWED; "
                "allowed: 2 or 4)");
    /* a cross-field rule the estimator checks: the message states the rule */
    expect_diag(RATTLE_FIELD_SPEED_MAX, RATTLE_ERR_INCONSISTENT, 0, line_of(two_pairs, "speed_max"),
                "[sensor] speed_max: inconsistent with related values (RATTLE_ERR_INCONSISTENT; "
                "allowed: rad/s, <= 1000, and n_o speed_max / (2 pi) <= sample_rate / 4 (n_o = 2 "
                "cylinders / strokes))");
    expect_diag(RATTLE_FIELD_SPEED_STEP, RATTLE_ERR_ABOVE_MAX, 0,
                line_of(two_pairs, "speed_step_max"),
                "[sensor] speed_step_max: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: rad/s "
                "per sample, > 0 .. speed_max - speed_min)");
    expect_diag(RATTLE_FIELD_OIL_NU100, RATTLE_ERR_INCONSISTENT, 0, line_of(two_pairs, "nu100"),
                "[oil] nu100: inconsistent with related values (RATTLE_ERR_INCONSISTENT; allowed: "
                "m^2/s, 1e-6 .. < nu40)");
    expect_diag(RATTLE_FIELD_CYLINDERS, RATTLE_ERR_NULL, 0, line_of(two_pairs, "cylinders"),
                "[engine] cylinders: missing argument (RATTLE_ERR_NULL; allowed: 1 .. 16)");
    /* the churning density is the [oil] density key */
    expect_diag(RATTLE_FIELD_CHURN_DENSITY, RATTLE_ERR_ABOVE_MAX, 1, line_of(two_pairs, "density"),
                "[oil] density: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: kg/m^3, 600 .. "
                "1200)");
    /* a reason without a sentence of its own */
    expect_diag(RATTLE_FIELD_SAMPLE_RATE, RATTLE_ERR_OVERFLOW, 0, line_of(two_pairs, "sample_rate"),
                "[sensor] sample_rate: rejected (RATTLE_ERR_OVERFLOW; allowed: Hz, whole number, "
                "500 .. 5000)");

    /* pair keys: the pair's section and the key's own line */
    unsigned b_line = line_of(two_pairs, "[pair b]");
    unsigned zeta_b = b_line + 3u; /* PAIR_CORE: inertia_w, stiffness, zeta */
    assert_int_equal(conf.pairs[1].line[RATTLE_CONF_K_ZETA], zeta_b);
    expect_diag(RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 1, zeta_b,
                "[pair b] zeta: below the minimum (RATTLE_ERR_BELOW_MIN; allowed: 1, 0.01 .. 0.2)");
    expect_diag(RATTLE_FIELD_RB_WHEEL, RATTLE_ERR_ABOVE_MAX, 0, line_of(two_pairs, "rb_wheel"),
                "[pair a] rb_wheel: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: m, 0.01 .. "
                "0.15)");
    /* a radius derived from teeth and module: at the module line */
    expect_diag(RATTLE_FIELD_RB_PINION, RATTLE_ERR_ABOVE_MAX, 1, line_of(two_pairs, "module"),
                "[pair b] rb_pinion (from teeth_pinion, module): above the maximum "
                "(RATTLE_ERR_ABOVE_MAX; allowed: m, 0.01 .. 0.15)");
    expect_diag(RATTLE_FIELD_RB_WHEEL, RATTLE_ERR_BELOW_MIN, 1, line_of(two_pairs, "module"),
                "[pair b] rb_wheel (from teeth_wheel, module): below the minimum "
                "(RATTLE_ERR_BELOW_MIN; allowed: m, 0.01 .. 0.15)");
    /* a defaulted key (pinion_ratio is not in the file): at the section line */
    expect_diag(RATTLE_FIELD_PINION_RATIO, RATTLE_ERR_ABOVE_MAX, 0, line_of(two_pairs, "[pair a]"),
                "[pair a] pinion_ratio: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: 1, 0.1 "
                ".. 10)");
    /* the whole chain: a real rejection from the conversion */
    conf.pairs[1].churn_depth = 0.2;
    assert_int_equal(rattle_conf_to_params(&conf, 1, &g, &d), RATTLE_ERR_INCONSISTENT);
    expect_diag(d.field, d.why, d.index, line_of(two_pairs, "churn_depth"),
                "[pair b] churn_depth: inconsistent with related values (RATTLE_ERR_INCONSISTENT; "
                "allowed: m, 0 .. 0.3 and <= churn_diameter)");
    conf.pairs[1].churn_depth = 30e-3;
    /* a pair field with an index of no loaded pair (e.g. a diagnostic of another file): no line,
     * and never a line of another key */
    expect_diag(RATTLE_FIELD_CHURN_RADIUS, RATTLE_ERR_ABOVE_MAX, 7, 0u,
                "[pair] churn_radius: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: m, 0.005 "
                ".. 0.2)");
    expect_diag(RATTLE_FIELD_STIFFNESS, RATTLE_ERR_ABOVE_MAX, 2, 0u,
                "[pair] stiffness: above the maximum (RATTLE_ERR_ABOVE_MAX; allowed: N/m, 5e7 .. "
                "1e9)");

    /* truncation: a prefix of the full text, terminated */
    char full[512];
    (void)diag_str(RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 1, full, sizeof(full));
    for (size_t len = 1u; len < 40u; len += 7u) {
        char small[40];
        memset(small, 'X', sizeof(small));
        assert_ptr_equal(diag_str(RATTLE_FIELD_ZETA, RATTLE_ERR_BELOW_MIN, 1, small, len), small);
        assert_int_equal(strlen(small), len - 1u);
        assert_int_equal(strncmp(small, full, len - 1u), 0);
    }
    char tiny[6];
    (void)diag_str(RATTLE_FIELD_PAIR_COUNT, RATTLE_ERR_ABOVE_MAX, 0, tiny, sizeof(tiny));
    assert_int_equal(strlen(tiny), 5);
    (void)rattle_conf_diag_str(NULL, &d, tiny, sizeof(tiny));
    assert_string_equal(tiny, "(no d");
}

/* ---- the calibration image as C source ---------------------------------------------------- */

/* rattle_conf_emit_calib: the definition in its section, and a failed write reported (a stream
 * opened for reading refuses every write). What the emitted image holds is checked by
 * test_calib_emit (compiled and verified byte for byte). */
static void test_emit_calib(void **state)
{
    (void)state;
    load_ok(VALID);
    rattle_calib_t c;
    rattle_diag_t d;
    assert_int_equal(rattle_conf_to_calib(&conf, &c, &d), RATTLE_OK);
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(rattle_conf_emit_calib(f, &conf, &c, "my_calib"), 0);
    long n = ftell(f);
    assert_true(n > 0 && n < 8192);
    char text[8192];
    rewind(f);
    size_t got = fread(text, 1u, sizeof(text) - 1u, f);
    text[got] = '\0';
    assert_int_equal(fclose(f), 0);
    assert_non_null(strstr(text, "RATTLE_CALIB_SECTION const rattle_calib_t my_calib = {"));
    assert_non_null(strstr(text, "section(\".rattle_calib\")"));
    FILE *ro = fopen("/dev/null", "r");
    assert_non_null(ro);
    assert_int_equal(rattle_conf_emit_calib(ro, &conf, &c, "my_calib"), -1);
    assert_int_equal(fclose(ro), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_section_headers),
        cmocka_unit_test(test_line_length),
        cmocka_unit_test(test_real_values),
        cmocka_unit_test(test_uint_values),
        cmocka_unit_test(test_text_values),
        cmocka_unit_test(test_first_error_kept),
        cmocka_unit_test(test_error_buffer),
        cmocka_unit_test(test_read_error),
        cmocka_unit_test(test_inih_failure),
        cmocka_unit_test(test_engine_oil_ranges),
        cmocka_unit_test(test_cross_field_and_bytes),
        cmocka_unit_test(test_cross_field_left_to_conversion),
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_drag_and_inertia_keys),
        cmocka_unit_test(test_params_conversion),
        cmocka_unit_test(test_oil_conversion),
        cmocka_unit_test(test_est_conversion),
        cmocka_unit_test(test_diag_str),
        cmocka_unit_test(test_emit_calib),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
