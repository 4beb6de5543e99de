/* Seed corpora for the fuzz targets, built with the library's own encoders (the same valid
 * inputs the unit tests use). Usage: fuzz_seeds OUTDIR ->
 * OUTDIR/{codec,estimator,edge,calib,rattlemon}/seed_N. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rattle/codec.h"
#include "rattle/calib.h"
#include "rattle/advanced/estimator.h"
#include "rattle/advanced/gear.h"

/* A seed the library refuses to encode is a broken seed generator: stop. */
static void must(rattle_err_t e)
{
    if (e != RATTLE_OK) {
        fprintf(stderr, "fuzz_seeds: encoding a seed failed: %s\n", rattle_err_str(e));
        exit(1);
    }
}

static int write_file(const char *dir, const char *sub, int n, const uint8_t *buf, size_t len)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s/seed_%03d", dir, sub, n);
    FILE *f = fopen(path, "wb");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    size_t w = fwrite(buf, 1, len, f);
    fclose(f);
    return w == len ? 0 : 1;
}

static size_t put_frame(uint8_t *p, const rattle_can_frame_t *f)
{
    p[0] = (uint8_t)(f->id & 0xFFu);
    p[1] = (uint8_t)(f->id >> 8);
    p[2] = f->len;
    memcpy(&p[3], f->data, 8);
    return 11u;
}

static int codec_seeds(const char *dir)
{
    uint8_t buf[11 * 64];
    int n = 0, rc = 0;
    /* A stream of pinion speed frames with consecutive counters, with a gearbox state. */
    size_t len = 0;
    for (unsigned k = 0; k < 40u; k++) {
        rattle_msg_pinion_speed_t ps = {(uint8_t)k, {0, 0, 0}};
        for (unsigned i = 0; i < 3u; i++) {
            ps.speed[i] = (rattle_q16_t)((84 + (int)((k * 3u + i) % 13u)) * 65536);
        }
        rattle_can_frame_t f;
        must(rattle_codec_encode_pinion_speed(&ps, &f, NULL));
        len += put_frame(&buf[len], &f);
        if (k % 10u == 0u) {
            rattle_msg_gearbox_state_t gs = {70 * 65536, true, RATTLE_CODEC_TRANS_NEUTRAL, true,
                                             true};
            must(rattle_codec_encode_gearbox_state(&gs, (uint8_t)(k / 10u), &f, NULL));
            len += put_frame(&buf[len], &f);
        }
    }
    rc |= write_file(dir, "codec", n++, buf, len);
    /* One frame of every status message (odd pairs with the severity flagged uncertain). */
    for (uint8_t p = 0; p < 8u; p++) {
        rattle_msg_rattle_status_t rs = {
            p, RATTLE_CODEC_RS_VALID_ALL, true, 2, 120 * 65536, 65536, 0, 65536 / 4, (p & 1u) != 0u,
            0u};
        rattle_can_frame_t f;
        must(rattle_codec_encode_rattle_status(&rs, p, &f, NULL));
        rc |= write_file(dir, "codec", n++, buf, put_frame(buf, &f));
    }
    rattle_msg_estimator_status_t es = {1, RATTLE_CODEC_ES_VALID_ALL, 84 * 65536, 12 * 65536, 60000,
                                        30};
    rattle_can_frame_t f;
    must(rattle_codec_encode_estimator_status(&es, 3, &f, NULL));
    rc |= write_file(dir, "codec", n++, buf, put_frame(buf, &f));
    rattle_msg_diagnostics_t dg = {1, 2, 3, 4, 5, 6, 7};
    must(rattle_codec_encode_diagnostics(&dg, 4, &f, NULL));
    rc |= write_file(dir, "codec", n++, buf, put_frame(buf, &f));
    return rc;
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static int estimator_seeds(const char *dir)
{
    static uint8_t buf[16 + 5 * 800];
    int rc = 0;
    /* Table 1: 1 kHz, 6 cylinders, 4 strokes, 10..400 rad/s, step 50 rad/s, 8/4 periods;
     * then a 40 Hz sinusoid of 12.57 rad/s around 83.78 rad/s (integer triangle approximation
     * of a sine keeps this file free of libm). */
    for (int variant = 0; variant < 3; variant++) {
        memset(buf, 0, sizeof buf);
        buf[0] = (uint8_t)(1000 & 0xFF);
        buf[1] = (uint8_t)(1000 >> 8);
        buf[2] = 6;
        buf[3] = 4;
        put32(&buf[4], 10u * 65536u);
        put32(&buf[8], 400u * 65536u);
        buf[12] = 50;
        buf[13] = 0;
        buf[14] = 8;
        buf[15] = 4;
        size_t len = 16;
        for (int k = 0; k < 800; k++) {
            int ph = k % 25;                               /* 25 samples per period */
            int tri = ph < 13 ? ph * 2 - 12 : 38 - ph * 2; /* -12..12 */
            int32_t v = 84 * 65536 + tri * 65536;
            uint8_t op = (uint8_t)(2 * (k % 50)); /* even: raw sample */
            if (variant == 1 && k == 400) {
                op = 0xF0; /* gap */
            }
            if (variant == 2 && k % 100 == 99) {
                op = 0xF2; /* get */
            }
            buf[len] = op;
            put32(&buf[len + 1], (uint32_t)v);
            len += 5;
        }
        char name[32];
        snprintf(name, sizeof name, "estimator");
        rc |= write_file(dir, name, variant, buf, len);
    }
    return rc;
}

/* Edge seeds (fuzz_edge.c's format): a 16 MHz timer, 20 .. 300 rad/s, 6 cylinders, 4 strokes,
 * windows of 2 blocks, settle 3, learning gain 2^-4, a fluctuation of +-40/2048 of the pitch;
 * 60-2, 36 teeth without a gap, and 60-2 with a lost edge, a reset and learning switched on;
 * 1600 records each (13 blocks of 60 teeth) with a get every 200. */
static int edge_seeds(const char *dir)
{
    static uint8_t buf[16 + 5 * 1600];
    int rc = 0;
    for (int variant = 0; variant < 3; variant++) {
        memset(buf, 0, sizeof buf);
        put32(&buf[0], 15000000u); /* even first byte: clock 1 MHz + this */
        buf[4] = (variant == 1) ? 36 : 60;
        buf[5] = (variant == 1) ? 0 : 2;
        buf[6] = 6;
        buf[7] = 0;  /* 4 strokes */
        buf[8] = 19; /* speed_min 20 rad/s */
        buf[10] = (uint8_t)(279 & 0xFF);
        buf[11] = (uint8_t)(279 >> 8); /* speed_max 300 rad/s */
        buf[12] = 2;
        buf[13] = 3;
        buf[14] = 4;
        buf[15] = 40;
        size_t len = 16;
        for (int k = 0; k < 1600; k++) {
            uint8_t op = (uint8_t)(k % 16); /* a wheel edge, no jitter */
            if (k % 200 == 199) {
                op = 0xFF; /* get */
            }
            if (variant == 2 && k == 600) {
                op = 0xF2; /* lost */
            }
            if (variant == 2 && k == 900) {
                op = 0xF1; /* reset */
            }
            if (variant == 2 && k == 10) {
                op = 0xF3; /* learn on */
            }
            buf[len] = op;
            put32(&buf[len + 1], (variant == 2 && k == 10) ? 1u : 0u);
            len += 5;
        }
        rc |= write_file(dir, "edge", variant, buf, len);
    }
    return rc;
}

/* Calibration seeds: the paper's Table 1 pair (constant drag 0.02 N m) initialised by the
 * library and sealed, once as a 1-pair and once as a 3-pair image; first byte 0 = no re-seal. */
static int calib_seeds(const char *dir)
{
    rattle_gear_params_t p;
    memset(&p, 0, sizeof p);
    p.inertia_w = 1160000u;   /* 1.16e-3 kg m^2 */
    p.stiffness = 240000000u; /* 2.4e8 N/m */
    p.zeta = 60000u;          /* 0.06 */
    p.half_backlash = 50000u; /* 50 um */
    p.rb_pinion = 46985u;     /* 46.985 mm */
    p.rb_wheel = 46985u;
    p.pinion_ratio = 65536u; /* 1 */
    p.rms_ref = 1000000u;    /* 1000 m/s^2 */
    p.impact_model = RATTLE_IMPACT_KINEMATIC;
    p.rms_model = RATTLE_RMS_EXACT;
    p.drag.mode = RATTLE_DRAG_CONSTANT;
    p.drag.t_const = 20000u; /* 0.02 N m */
    static rattle_calib_t c;
    static uint8_t buf[1 + sizeof(rattle_calib_t)];
    int rc = 0;
    for (int n = 1; n <= 3; n += 2) {
        memset(&c, 0, sizeof c);
        c.n_pairs = (uint8_t)n;
        c.est.sample_rate_hz = 1000;
        c.est.cylinders = 6;
        c.est.strokes = 4;
        c.est.speed_min = 10 * 65536;
        c.est.speed_max = 400 * 65536;
        c.est.step_max = 50 * 65536;
        c.est.avg_periods = 8;
        c.est.settle_periods = 4;
        c.oil.nu40 = 68000u;
        c.oil.nu100 = 8800u;
        rattle_diag_t d;
        for (int i = 0; i < n; i++) {
            if (rattle_gear_coef_init(&p, &c.pair[i], &d) != RATTLE_OK) {
                fprintf(stderr, "seeds: coef init failed (%s)\n", rattle_err_str(d.why));
                return 1;
            }
        }
        if (rattle_calib_seal(&c) != RATTLE_OK || rattle_calib_verify(&c, &d) != RATTLE_OK) {
            fprintf(stderr, "seeds: calibration does not verify\n");
            return 1;
        }
        buf[0] = 0;
        memcpy(&buf[1], &c, sizeof c);
        rc |= write_file(dir, "calib", n, buf, sizeof buf);
    }
    return rc;
}

/* rattlemon seeds: the codec stream of codec_seeds as {dt, id, len, data} records (dt in 0.1 ms,
 * see fuzz_rattlemon.c): a speed frame every 3 ms, a gearbox state every 33 frames. */
static int rattlemon_seeds(const char *dir)
{
    static uint8_t buf[12 * 400];
    size_t len = 0;
    for (unsigned k = 0; k < 390u; k++) {
        rattle_can_frame_t f;
        if (k % 33u == 0u) {
            rattle_msg_gearbox_state_t gs = {70 * 65536, true, RATTLE_CODEC_TRANS_NEUTRAL, true,
                                             true};
            must(rattle_codec_encode_gearbox_state(&gs, (uint8_t)((k / 33u) & 15u), &f, NULL));
            buf[len] = 0;
        } else {
            rattle_msg_pinion_speed_t ps = {(uint8_t)k, {0, 0, 0}};
            for (unsigned i = 0; i < 3u; i++) {
                unsigned ph = (k * 3u + i) % 25u;
                int tri = ph < 13u ? (int)ph * 2 - 12 : 38 - (int)ph * 2;
                ps.speed[i] = (rattle_q16_t)(84 * 65536 + tri * 65536);
            }
            must(rattle_codec_encode_pinion_speed(&ps, &f, NULL));
            buf[len] = 30;
        }
        buf[len + 1] = (uint8_t)(f.id & 0xFFu);
        buf[len + 2] = (uint8_t)(f.id >> 8);
        buf[len + 3] = f.len;
        memcpy(&buf[len + 4], f.data, 8);
        len += 12u;
    }
    return write_file(dir, "rattlemon", 0, buf, len);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUTDIR (with its sub-folders present)\n", argv[0]);
        return 2;
    }
    int rc = codec_seeds(argv[1]) | estimator_seeds(argv[1]) | edge_seeds(argv[1]);
    rc |= calib_seeds(argv[1]) | rattlemon_seeds(argv[1]);
    return rc;
}
