/* rattle-calib: design report of every gear pair of a gearbox file, and const calibration
 * emitter. Host only: the report's figures in double from ref/; the image by the library's
 * rattle_calib_build (fixed point, the path of rattlemon and the ECU build).
 *
 *   rattle-calib [--oil-temp DEGC] [--speed RAD_S] [--delta RAD_S] GEARBOX.ini
 *   rattle-calib --emit-c OUT.c [--symbol NAME] GEARBOX.ini
 *
 *   rattle-calib --version | --help
 *
 * Exit status (as rattlemon and rattle-analyze): 0 success, 2 usage error or invalid gearbox file
 * (the message on stderr names file, line, section, key and reason) or operating point (the value
 * and the bound it violates), 3 the output file cannot be written. */
#include <errno.h>
#include <stdbool.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib_tool.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: rattle-calib [--oil-temp DEGC] [--speed RAD_S] [--delta RAD_S] "
               "GEARBOX.ini\n"
               "       rattle-calib --emit-c OUT.c [--symbol NAME] GEARBOX.ini\n"
               "Prints the design report of every gear pair (coefficients, drag, Eq. 8\n"
               "threshold, impact, sensitivities) or writes a CRC-protected const calibration\n"
               "as C source. --oil-temp/--speed/--delta override the file's operating point\n"
               "([oil] temp, [engine] idle_speed and idle_delta).\n"
               "       rattle-calib --version\n"
               "Exit status: 0 success, 2 usage error or invalid gearbox file or operating point,\n"
               "3 the output cannot be written.\n");
}

static int parse_num(const char *opt, const char *s, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !isfinite(v)) {
        fprintf(stderr, "rattle-calib: %s: '%s' is not a number\n", opt, s);
        return 0;
    }
    *out = v;
    return 1;
}

static int valid_symbol(const char *s)
{
    if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || *s == '_')) {
        return 0;
    }
    for (; *s != '\0'; s++) {
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '_')) {
            return 0;
        }
    }
    return 1;
}

/* The report's operating point against the envelope (speed 0 .. 2000 rad/s, 0 <= delta < speed,
 * oil -20 .. 120 degC): false with a message naming the value, where it came from (the option or
 * the file's key: *_file) and the bound it violates. */
static bool envelope_ok(const calib_op_t *op, bool speed_file, bool delta_file, bool temp_file)
{
    const char *sp = speed_file ? "[engine] idle_speed" : "--speed";
    const char *dl = delta_file ? "[engine] idle_delta" : "--delta";
    const char *tp = temp_file ? "[oil] temp" : "--oil-temp";
    if (!(op->shaft_speed > 0.0 && op->shaft_speed <= 2000.0)) {
        fprintf(stderr, "rattle-calib: %s %g rad/s outside the envelope: 0 < speed <= 2000 rad/s\n",
                sp, op->shaft_speed);
        return false;
    }
    if (!(op->delta >= 0.0 && op->delta < op->shaft_speed)) {
        fprintf(stderr,
                "rattle-calib: %s %g rad/s outside the envelope: 0 <= delta < speed (%s %g "
                "rad/s)\n",
                dl, op->delta, sp, op->shaft_speed);
        return false;
    }
    if (!(op->oil_temp >= -20.0 && op->oil_temp <= 120.0)) {
        fprintf(stderr, "rattle-calib: %s %g degC outside the envelope: oil -20 .. 120 degC\n", tp,
                op->oil_temp);
        return false;
    }
    return true;
}

int main(int argc, char **argv)
{
    const char *emit = NULL;
    const char *symbol = "rattle_calib";
    const char *path = NULL;
    double temp = (double)NAN;
    double speed = (double)NAN;
    double delta = (double)NAN;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has_arg = (i + 1 < argc);
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "-V") == 0 || strcmp(a, "--version") == 0) {
            printf("rattle-calib %s\n", RATTLE_CALIB_TOOL_VERSION);
            return 0;
        } else if (strcmp(a, "--emit-c") == 0 && has_arg) {
            emit = argv[++i];
        } else if (strcmp(a, "--symbol") == 0 && has_arg) {
            symbol = argv[++i];
        } else if (strcmp(a, "--oil-temp") == 0 && has_arg) {
            if (!parse_num(a, argv[++i], &temp)) {
                return 2;
            }
        } else if (strcmp(a, "--speed") == 0 && has_arg) {
            if (!parse_num(a, argv[++i], &speed)) {
                return 2;
            }
        } else if (strcmp(a, "--delta") == 0 && has_arg) {
            if (!parse_num(a, argv[++i], &delta)) {
                return 2;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "rattle-calib: unknown option or missing argument: %s\n", a);
            usage(stderr);
            return 2;
        } else if (path == NULL) {
            path = a;
        } else {
            fprintf(stderr, "rattle-calib: one gearbox file only (got '%s' and '%s')\n", path, a);
            return 2;
        }
    }
    if (path == NULL) {
        usage(stderr);
        return 2;
    }
    if (!valid_symbol(symbol)) {
        fprintf(stderr, "rattle-calib: --symbol: '%s' is not a C identifier\n", symbol);
        return 2;
    }
    static rattle_conf_gearbox_t conf;
    char err[512];
    rattle_err_t e = rattle_conf_load(path, &conf, err, sizeof(err));
    if (e != RATTLE_OK) {
        fprintf(stderr, "rattle-calib: %s (%s)\n", err, rattle_err_str(e));
        return 2;
    }
    static calib_job_t job;
    job.conf = &conf;
    rattle_diag_t diag;
    for (unsigned i = 0u; e == RATTLE_OK && i < conf.n_pairs; i++) {
        rattle_gear_params_t p;
        e = rattle_conf_to_params(&conf, (uint8_t)i, &p, &diag);
        if (e == RATTLE_OK) {
            rattle_ref_gear_from_params(&p, &job.ref[i]); /* the report's double twin */
        }
    }
    if (e == RATTLE_OK) {
        /* the image: the one coefficient path (rattle_calib_build), as rattlemon and the ECU */
        e = rattle_conf_to_calib(&conf, &job.image, &diag);
    }
    if (e != RATTLE_OK) {
        fprintf(stderr, "rattle-calib: %s\n", rattle_conf_diag_str(&conf, &diag, err, sizeof(err)));
        return 2;
    }
    job.op.shaft_speed = isnan(speed) ? conf.idle_speed : speed;
    job.op.delta = isnan(delta) ? conf.idle_delta : delta;
    job.op.order = 2.0 * (double)conf.cylinders / (double)conf.strokes;
    job.op.oil_temp = isnan(temp) ? conf.oil_temp : temp;
    rattle_ref_oil_from_params(&job.image.oil, &job.op.oil);
    if (!envelope_ok(&job.op, isnan(speed), isnan(delta), isnan(temp))) {
        return 2;
    }
    /* the checks the INI's idle point gets (rattle_conf_check_speed, as conf/gearbox_load.c):
     * a point the ECU's estimator cannot measure is refused, not reported */
    if (rattle_conf_check_speed(&conf, job.op.shaft_speed, "--speed", err, sizeof(err)) !=
        RATTLE_CONF_SPEED_OK) {
        fprintf(stderr, "rattle-calib: %s: %s\n", path, err);
        return 2;
    }
    if (emit == NULL) {
        calib_report(stdout, &job);
        errno = 0;
        if (fflush(stdout) != 0 || ferror(stdout) != 0) {
            fprintf(stderr, "rattle-calib: cannot write the report to stdout: %s\n",
                    errno != 0 ? strerror(errno) : "write error");
            return 3;
        }
        return 0;
    }
    const rattle_calib_t *cal = &job.image;
    FILE *f = fopen(emit, "w");
    if (f == NULL) {
        fprintf(stderr, "rattle-calib: %s: cannot write: %s\n", emit, strerror(errno));
        return 3;
    }
    fprintf(
        f,
        "/* Generated by rattle-calib (--emit-c). Do not edit: regenerate from the gearbox file\n"
        " * named below. */\n#include \"rattle/calib.h\"\n\n");
    int rc = rattle_conf_emit_calib(f, &conf, cal, symbol);
    errno = 0;
    bool failed = ferror(f) != 0;
    if (fclose(f) != 0 || rc != 0 || failed) {
        fprintf(stderr, "rattle-calib: %s: write failed: %s\n", emit,
                errno != 0 ? strerror(errno) : "write error");
        return 3;
    }
    printf("rattle-calib: wrote %s (%u gear pairs, CRC-32 0x%08X)\n", emit, (unsigned)cal->n_pairs,
           (unsigned)cal->crc);
    return 0;
}
