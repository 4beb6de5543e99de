/* Host program, run at build time: converts a candump -L log into the replay test's const
 * tables and records the status frames the HOST build of the ECU application (app/ecu_app.c,
 * the very source the image runs) sends for it.
 *
 * usage: replay_gen <gearbox.ini> <log> <out.c> [--write SENT.log]
 * --write also writes the frames sent as a candump -L log with the task times, in the format of
 * `rattlemon --replay LOG --write SENT.log`, so the two can be compared line by line.
 * Log lines: "(1700000000.123456) can0 0C0#0011223344556677"; classic data frames only (an
 * extended, remote or FD line is an error, as is anything else that does not parse). */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "calib_ini.h"
#include "ecu_app.h"
#include "replay_table.h"

enum { MAX_FRAMES = 200000, MAX_OUT = 200000 };

static rattle_can_frame_t out_frames[MAX_OUT];
static uint32_t out_t_us[MAX_OUT];
static uint32_t n_out;
static rattle_node_t ecu;

static rattle_err_t capture(void *ctx, const rattle_can_frame_t *frame, uint32_t t_us)
{
    (void)ctx;
    if (n_out >= MAX_OUT) {
        return RATTLE_ERR_CAPACITY;
    }
    out_t_us[n_out] = t_us;
    out_frames[n_out++] = *frame;
    return RATTLE_OK;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

/* Parse one log line; returns 0 and fills *t_us (absolute, us) and *f, or -1. */
static int parse_line(const char *line, uint64_t *t_us, rattle_can_frame_t *f)
{
    unsigned long long sec = 0, usec = 0;
    char iface[64];
    char body[128];
    if (sscanf(line, " (%llu.%6llu) %63s %127s", &sec, &usec, iface, body) != 4) {
        return -1;
    }
    *t_us = (uint64_t)sec * 1000000u + usec;
    const char *hash = strchr(body, '#');
    if (hash == NULL || hash - body != 3 || hash[1] == '#' || hash[1] == 'R') {
        return -1; /* only 3-digit (11-bit) data frames */
    }
    uint32_t id = 0;
    for (const char *p = body; p < hash; p++) {
        const int v = hexval(*p);
        if (v < 0) {
            return -1;
        }
        id = id * 16u + (uint32_t)v;
    }
    const char *d = hash + 1;
    const size_t nd = strlen(d);
    if (nd % 2u != 0u || nd > 16u) {
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->id = id;
    f->len = (uint8_t)(nd / 2u);
    for (size_t i = 0; i < f->len; i++) {
        const int hi = hexval(d[2 * i]);
        const int lo = hexval(d[2 * i + 1]);
        if (hi < 0 || lo < 0) {
            return -1;
        }
        f->data[i] = (uint8_t)(hi * 16 + lo);
    }
    return 0;
}

static void emit_frame(FILE *f, const rattle_can_frame_t *fr)
{
    fprintf(f, "{0x%03" PRIx32 "u, %uu, {", fr->id, (unsigned)fr->len);
    for (unsigned i = 0; i < 8u; i++) {
        fprintf(f, "%s0x%02x", i ? ", " : "", i < fr->len ? fr->data[i] : 0u);
    }
    fprintf(f, "}}");
}

static replay_frame_t in_frames[MAX_FRAMES];
static rattle_calib_t calib;

int main(int argc, char **argv)
{
    if (!(argc == 4 || (argc == 6 && strcmp(argv[4], "--write") == 0))) {
        fprintf(stderr, "usage: %s <gearbox.ini> <candump -L log> <out.c> [--write SENT.log]\n",
                argv[0]);
        return 2;
    }
    const char *write_path = argc == 6 ? argv[5] : NULL;
    const rattle_conf_gearbox_t *conf = NULL;
    if (calib_from_ini(argv[1], &calib, &conf) != 0) {
        return 1;
    }
    FILE *in = fopen(argv[2], "r");
    if (in == NULL) {
        fprintf(stderr, "%s: cannot open %s\n", argv[0], argv[2]);
        return 1;
    }
    char line[256];
    uint32_t n_in = 0;
    uint64_t t0 = 0;
    unsigned long lineno = 0;
    while (fgets(line, sizeof line, in) != NULL && n_in < MAX_FRAMES) {
        lineno++;
        if (line[0] == '\n' || line[0] == '#') {
            continue;
        }
        uint64_t t = 0;
        if (parse_line(line, &t, &in_frames[n_in].frame) != 0) {
            fprintf(stderr, "%s:%lu: not a classic candump -L data frame: %s", argv[2], lineno,
                    line);
            fclose(in);
            return 1;
        }
        if (n_in == 0u) {
            t0 = t;
        }
        in_frames[n_in].t_us = (uint32_t)(t - t0);
        n_in++;
    }
    fclose(in);
    if (n_in == 0u) {
        fprintf(stderr, "%s: %s holds no frames\n", argv[0], argv[2]);
        return 1;
    }

    rattle_diag_t d;
    if (rattle_ecu_init(&ecu, &calib, capture, NULL, &d) != RATTLE_OK) {
        fprintf(stderr, "%s: calibration rejected: %s %s\n", argv[0], rattle_field_str(d.field),
                rattle_err_str(d.why));
        return 1;
    }
    for (uint32_t i = 0; i < n_in; i++) {
        rattle_node_run(&ecu, in_frames[i].t_us); /* the tasks due before this frame */
        rattle_node_on_frame(&ecu, &in_frames[i].frame, in_frames[i].t_us);
    }

    FILE *out = fopen(argv[3], "w");
    if (out == NULL) {
        fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[3]);
        return 1;
    }
    const char *base = strrchr(argv[2], '/');
    fprintf(out,
            "/* Generated by replay_gen from %s with %s. Do not edit. */\n"
            "#include \"replay_table.h\"\n\n",
            base ? base + 1 : argv[2], argv[1]);
    if (rattle_conf_emit_calib(out, conf, &calib, "replay_calib") != 0) {
        fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[3]);
        fclose(out);
        return 1;
    }
    fprintf(out, "\nconst char replay_name[] = \"%s\";\n", base ? base + 1 : argv[2]);
    fprintf(out, "\nconst replay_frame_t replay_input[] = {\n");
    for (uint32_t i = 0; i < n_in; i++) {
        fprintf(out, "    {%" PRIu32 "u, ", in_frames[i].t_us);
        emit_frame(out, &in_frames[i].frame);
        fprintf(out, "},\n");
    }
    fprintf(out, "};\nconst uint32_t replay_input_count = %" PRIu32 "u;\n", n_in);
    fprintf(out, "\nconst rattle_can_frame_t replay_expected[] = {\n");
    for (uint32_t i = 0; i < n_out; i++) {
        fprintf(out, "    ");
        emit_frame(out, &out_frames[i]);
        fprintf(out, ",\n");
    }
    if (n_out == 0u) {
        fprintf(out, "    {0u, 0u, {0}},\n"); /* keep the array non-empty; count says 0 */
    }
    fprintf(out, "};\nconst uint32_t replay_expected_count = %" PRIu32 "u;\n", n_out);
    if (fclose(out) != 0) {
        return 1;
    }
    if (write_path != NULL) {
        FILE *w = fopen(write_path, "w");
        if (w == NULL) {
            fprintf(stderr, "%s: cannot write %s\n", argv[0], write_path);
            return 1;
        }
        for (uint32_t i = 0; i < n_out; i++) {
            const uint64_t t = t0 + out_t_us[i]; /* absolute, like the recording */
            fprintf(w, "(%" PRIu64 ".%06" PRIu64 ") replay %03" PRIX32 "#", t / 1000000u,
                    t % 1000000u, out_frames[i].id);
            for (unsigned k = 0; k < out_frames[i].len; k++) {
                fprintf(w, "%02X", out_frames[i].data[k]);
            }
            fprintf(w, "\n");
        }
        if (fclose(w) != 0) {
            return 1;
        }
    }
    printf("replay_gen: %s: %" PRIu32 " frames in, %" PRIu32 " status frames out (%" PRIu32
           " used, %" PRIu32 " rejected)\n",
           base ? base + 1 : argv[2], n_in, n_out, ecu.c.rx_used, n_in - ecu.c.rx_used);
    return 0;
}
