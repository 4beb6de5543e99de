/* Output tests of rattle-sim: the Fig. 9 sweep CSV (structure, and its Eq. 19 column against the
 * analytic values sqrt(f), 1/sqrt(f), g(zeta)/g(0.06)), the candump -L bus log decoded with the
 * library codec against the sensor samples, the fast number formats against snprintf on whole
 * runs (every file byte-identical to --printf), --log /dev/null and a failing log, and the --can
 * error path. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "plant_setup.h"
#include "driveline.h"
#include "sim_drv.h"
#include "sweep.h"

#include "rattle/codec.h"

#define PI 3.14159265358979323846

static char tmpdir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rattle_sim_out_XXXXXX");
    return mkdtemp(tmpdir) != NULL ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static double g_paper(double z)
{
    return sqrt((1.0 - exp(-2.0 * PI * z)) * (1.0 + 4.0 * pow(z, 4.0)) / (4.0 * PI * z));
}

static void test_sweep_csv(void **state)
{
    (void)state;
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    assert_non_null(pl);
    if (!sim_plant_load(RATTLE_SIM_TEST_SCENARIO, pl, err, sizeof err)) {
        fail_msg("%s", err);
    }
    pl->sc.duration = 0.4; /* short runs: the structure and the analytic column are tested */
    pl->sc.settle = 0.15;
    FILE *rep = tmpfile(); /* the printed table: its rows carry the CSV's uncertain flag */
    assert_non_null(rep);
    assert_int_equal(sim_sweep_write(pl, tmpdir, rep, err, sizeof err), 0);
    rewind(rep);
    char rline[512];
    int flagged = 0;
    char path[128];
    snprintf(path, sizeof path, "%s/fig9.csv", tmpdir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "param,factor,value,rms_sim,rms_sim_norm,rms_eq19_norm,rms_kin_norm,"
                              "rms_sim_sem,stable,rms_reb,rms_reb_norm,rms_paper,rms_kin_lib,"
                              "omega_m,dw,order,drag,oil_temp,uncertain\n");
    static const char *const params[4] = {"backlash", "stiffness", "inertia", "damping"};
    const sim_pair_cfg_t *c = &pl->cfg[0];
    double base[4] = {c->half_backlash, c->stiffness, c->inertia_w, 0.06};
    double worst = 0.0;
    double kin_row0 = 0.0, worst_kin = 0.0; /* rms_kin_lib / rms_kin_norm: the Table 1 value */
    int rows = 0;
    for (int p = 0; p < 4; ++p) {
        for (int i = 0; i < 5; ++i) {
            assert_non_null(fgets(line, sizeof line, f));
            char name[32];
            double fac, val, rs, rsn, e19, kin, sem, reb, rebn, pap, kabs;
            int stable;
            assert_int_equal(sscanf(line, "%31[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf,%d,%lf,%lf,%lf,%lf",
                                    name, &fac, &val, &rs, &rsn, &e19, &kin, &sem, &stable, &reb,
                                    &rebn, &pap, &kabs),
                             13);
            /* the kinematic model's absolute RMS (fig9_absolute.png's curve): positive, and
             * rms_kin_norm of it against the Table 1 case's (the middle row of every sweep) */
            assert_true(kabs > 0.0 && isfinite(kabs));
            if (i == 0) {
                kin_row0 = kabs / kin;
            }
            worst_kin = fmax(worst_kin, fabs(kabs / kin / kin_row0 - 1.0));
            assert_string_equal(name, params[p]);
            /* last column: the rebound report's uncertain flag, 0 or 1 */
            const char *last = strrchr(line, ',');
            assert_non_null(last);
            assert_true(strcmp(last, ",0\n") == 0 || strcmp(last, ",1\n") == 0);
            /* the table's row of this case (the next line that starts with its parameter name)
             * names the flag in the readouts' words exactly when the CSV has uncertain = 1 */
            do {
                assert_non_null(fgets(rline, sizeof rline, rep));
            } while (strncmp(rline, params[p], strlen(params[p])) != 0);
            int unc = strcmp(last, ",1\n") == 0;
            assert_int_equal(strstr(rline, "; rebound " RATTLE_CODEC_UNCERTAIN_TEXT "\n") != NULL,
                             unc);
            flagged += unc;
            double expect_fac = p == 3 ? 0.02 * (i + 1) / 0.06 : (i + 1) / 3.0;
            assert_true(fabs(fac - expect_fac) < 1e-5);
            double expect_val = p == 3 ? 0.02 * (i + 1) : base[p] * (i + 1) / 3.0;
            assert_true(fabs(val / expect_val - 1.0) < 1e-5);
            double f19 = p == 0 || p == 1
                             ? sqrt(fac)
                             : (p == 2 ? 1.0 / sqrt(fac) : g_paper(val) / g_paper(0.06));
            worst = fmax(worst, fabs(e19 - f19));
            assert_true(rs > 0.0 && isfinite(rs));
            assert_true(kin > 0.0 && isfinite(kin));
            if ((p < 3 && i == 2) || (p == 3 && i == 2)) {
                assert_true(fabs(rsn - 1.0) < 1e-6);
                assert_true(fabs(kin - 1.0) < 1e-6);
            }
            ++rows;
        }
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    fclose(rep);
    printf("fig9.csv: %d rows (%d flagged uncertain, the table agrees), max |rms_eq19_norm - "
           "analytic| = %.2e; rms_kin_lib / rms_kin_norm the Table 1 case's %.1f m/s^2 within "
           "%.1e\n",
           rows, flagged, worst, kin_row0, worst_kin);
    assert_true(worst_kin < 1e-6); /* 8 significant digits of both columns */
    assert_true(worst < 1e-7);     /* the CSV carries 8 significant digits */
    sim_plant_free(pl);
    free(pl);
}

static int run_sim(const char *args, char *out, size_t outlen)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' %s 2>&1", RATTLE_SIM_TEST_EXE, args);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t n = fread(out, 1, outlen - 1, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_bus_log(void **state)
{
    (void)state;
    char args[512], out[8192];
    snprintf(args, sizeof args, "run '%s' --out '%s/run' --no-trace", RATTLE_SIM_TEST_SCENARIO,
             tmpdir);
    int rc = run_sim(args, out, sizeof out);
    printf("%s", out);
    assert_int_equal(rc, 0);
    char path[160];
    snprintf(path, sizeof path, "%s/run/sensor.csv", tmpdir);
    FILE *fs = fopen(path, "r");
    assert_non_null(fs);
    snprintf(path, sizeof path, "%s/run/bus.log", tmpdir);
    FILE *fl = fopen(path, "r");
    assert_non_null(fl);
    char line[256];
    assert_non_null(fgets(line, sizeof line, fs)); /* header */
    unsigned n_speed = 0, n_state = 0, last_seq = 255;
    double worst = 0.0;
    while (fgets(line, sizeof line, fl) != NULL) {
        double ts;
        char ifc[32], payload[64];
        unsigned id;
        assert_int_equal(sscanf(line, "(%lf) %31s %x#%63s", &ts, ifc, &id, payload), 4);
        assert_string_equal(ifc, "vcan0");
        assert_int_equal(strlen(payload), 16);
        rattle_can_frame_t f;
        f.id = id;
        f.len = 8;
        for (int i = 0; i < 8; ++i) {
            unsigned b;
            assert_int_equal(sscanf(payload + 2 * i, "%2x", &b), 1);
            f.data[i] = (uint8_t)b;
        }
        if (id == RATTLE_CAN_ID_PINION_SPEED) {
            rattle_msg_pinion_speed_t m;
            assert_int_equal(rattle_codec_decode_pinion_speed(&f, &m), RATTLE_OK);
            assert_int_equal(m.seq, (uint8_t)(last_seq + 1u));
            last_seq = m.seq;
            for (int k = 0; k < 3; ++k) {
                char sl[128];
                double t, vt, vm;
                int valid;
                assert_non_null(fgets(sl, sizeof sl, fs));
                assert_int_equal(sscanf(sl, "%lf,%lf,%lf,%d", &t, &vt, &vm, &valid), 4);
                assert_int_equal(valid, 1);
                worst = fmax(worst, fabs((double)m.speed[k] / 65536.0 - vm));
            }
            n_speed++;
        } else if (id == RATTLE_CAN_ID_GEARBOX_STATE) {
            rattle_msg_gearbox_state_t m;
            uint8_t ctr;
            assert_int_equal(rattle_codec_decode_gearbox_state(&f, &m, &ctr), RATTLE_OK);
            assert_int_equal(ctr, n_state & 15u);
            assert_true(m.oil_temp_valid);
            assert_true(fabs((double)m.oil_temp / 65536.0 - 70.0) < 0.051);
            assert_int_equal(m.trans_state, RATTLE_CODEC_TRANS_NEUTRAL);
            n_state++;
        } else {
            fail_msg("unexpected frame id %x", id);
        }
    }
    fclose(fl);
    fclose(fs);
    printf("bus.log: %u PinionSpeed, %u GearboxState frames; max |decoded - sensor| %.2e rad/s\n",
           n_speed, n_state, worst);
    assert_int_equal(n_speed, 333);
    assert_int_equal(n_state, 10);
    assert_true(worst < 1e-4);
}

/* Bytes of a whole file (malloc'd, caller frees), NULL if it cannot be read. */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    char *b = NULL;
    long n = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    if (n >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        b = malloc((size_t)n + 1u);
        if (b != NULL && fread(b, 1, (size_t)n, f) != (size_t)n) {
            free(b);
            b = NULL;
        }
    }
    fclose(f);
    *len = n >= 0 ? (size_t)n : 0u;
    return b;
}

/* Same bytes in DIR_A/name and DIR_B/name; prints the size. */
static void assert_same_file(const char *a, const char *b, const char *name)
{
    char pa[256], pb[256];
    snprintf(pa, sizeof pa, "%s/%s", a, name);
    snprintf(pb, sizeof pb, "%s/%s", b, name);
    size_t na = 0, nb = 0;
    char *da = slurp(pa, &na), *db = slurp(pb, &nb);
    if (da == NULL || db == NULL) {
        fail_msg("cannot read %s or %s", pa, pb);
    }
    size_t i = 0;
    while (i < na && i < nb && da[i] == db[i]) {
        ++i;
    }
    printf("%s: %zu bytes, %s\n", name, na, i == na && na == nb ? "identical" : "DIFFERENT");
    if (i != na || na != nb) {
        fail_msg("%s and %s differ at byte %zu", pa, pb, i);
    }
    free(da);
    free(db);
}

/* The fast formats write exactly what snprintf writes: a run with the opt-in trace (every
 * conversion of the outputs: %.9f %.6e %.6f %.2f %.6g, the edges' %.10f %lu %u, the candump
 * hex) and the same run with --printf give byte-identical files. The driveline scenario covers
 * the RK4 plant's trace. */
static void test_fast_formats_equal_printf(void **state)
{
    (void)state;
    static const char *const files[] = {"truth.csv",  "impacts_0.csv", "trace_0.csv",
                                        "sensor.csv", "bus.log",       "edges.csv"};
    const char *scen[2] = {RATTLE_SIM_TEST_SCENARIO, RATTLE_SIM_TEST_DRIVELINE};
    for (int k = 0; k < 2; ++k) {
        char a[160], b[160], args[512], out[8192];
        snprintf(a, sizeof a, "%s/fast%d", tmpdir, k);
        snprintf(b, sizeof b, "%s/printf%d", tmpdir, k);
        snprintf(args, sizeof args, "run '%s' --out '%s' --trace", scen[k], a);
        assert_int_equal(run_sim(args, out, sizeof out), 0);
        snprintf(args, sizeof args, "run '%s' --out '%s' --trace --printf", scen[k], b);
        assert_int_equal(run_sim(args, out, sizeof out), 0);
        for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
            assert_same_file(a, b, files[i]);
        }
    }
}

/* --log /dev/null: the frames are still encoded and counted, no text is built, no bus.log. A log
 * that cannot be written (/dev/full) fails the run with a message naming it. */
static void test_log_null_and_full(void **state)
{
    (void)state;
    char args[512], out[8192], path[200];
    snprintf(args, sizeof args, "run '%s' --out '%s/null' --no-trace --log /dev/null",
             RATTLE_SIM_TEST_SCENARIO, tmpdir);
    int rc = run_sim(args, out, sizeof out);
    printf("%s", out);
    assert_int_equal(rc, 0);
    assert_non_null(strstr(out, "bus: 343 frames (0 saturated, 0 ENOBUFS waits) -> /dev/null"));
    snprintf(path, sizeof path, "%s/null/bus.log", tmpdir);
    assert_int_equal(access(path, F_OK), -1);
    snprintf(args, sizeof args, "run '%s' --out '%s/full' --no-trace --log /dev/full",
             RATTLE_SIM_TEST_SCENARIO, tmpdir);
    rc = run_sim(args, out, sizeof out);
    printf("%s", out);
    assert_int_equal(rc, 1);
    assert_non_null(strstr(out, "cannot write /dev/full"));
}

/* --can on a missing interface (or a kernel without CAN) fails with a clear message. */
static void test_can_error(void **state)
{
    (void)state;
    char args[512], out[8192];
    snprintf(args, sizeof args, "run '%s' --out '%s/can' --no-trace --can rattle_nosuch0",
             RATTLE_SIM_TEST_SCENARIO, tmpdir);
    int rc = run_sim(args, out, sizeof out);
    printf("%s", out);
    assert_int_equal(rc, 1);
    assert_non_null(strstr(out, "--can rattle_nosuch0"));
}

static void test_bad_gearbox_named(void **state)
{
    (void)state;
    char path[128], args[512], out[8192];
    snprintf(path, sizeof path, "%s/bad.ini", tmpdir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "[scenario]\ngearbox = %s\n[drive]\nphase1 = x\n", RATTLE_SIM_TEST_SCENARIO);
    fclose(f);
    snprintf(args, sizeof args, "run '%s' --out '%s/bad'", path, tmpdir);
    int rc = run_sim(args, out, sizeof out);
    printf("%s", out);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(out, "[drive] phase1"));
}

/* The Table 1 test scenario's plant (calloc'd). */
static sim_plant_t *load_test_plant(void)
{
    sim_plant_t *p = calloc(1, sizeof *p);
    char why[1024];
    assert_non_null(p);
    if (!sim_plant_load(RATTLE_SIM_TEST_SCENARIO, p, why, sizeof why)) {
        fail_msg("%s", why);
    }
    return p;
}

/* The drag table's points (sim_drag_model_prepared: ref/'s rattle_ref_drag_eval with the factors
 * of rattle_ref_drag_prepare computed once per plant) are ref/'s rattle_ref_drag_torque bit for
 * bit: over the speeds below and above the bearing's nu n = 2000 switch, both signs and 0, at four
 * oil temperatures, with and without churning, and in constant mode. */
static void test_drag_prepared_equals_ref(void **state)
{
    (void)state;
    sim_plant_t *pl = load_test_plant();
    sim_drag_ctx_t *c = &pl->drag[0];
    assert_true(c->tab_step > 0.0); /* Table 1: the speed-dependent drag */
    static const double temps[4] = {-20.0, 20.0, 70.0, 130.0};
    unsigned long n = 0, diff = 0, switched = 0;
    for (int variant = 0; variant < 3; ++variant) {
        if (variant == 1) {
            c->drag.depth = 0.0; /* no churning */
        } else if (variant == 2) {
            c->drag.mode = (int)RATTLE_DRAG_CONSTANT;
        }
        for (unsigned it = 0; it < 4; ++it) {
            c->temp_c = temps[it];
            rattle_ref_drag_prepare(&c->drag, &c->oil, c->temp_c, &c->prep);
            for (int k = -400; k <= 4000; ++k) {
                double w = 0.37 * (double)k + 1e-3 * (double)(k % 7);
                double a = sim_drag_model_prepared(c, w), b = sim_drag_model_direct(c, w);
                switched += c->prep.nu * fabs(w) * 60.0 / (2.0 * PI) >= 2000.0 ? 1u : 0u;
                diff += memcmp(&a, &b, sizeof a) != 0 ? 1u : 0u;
                ++n;
            }
        }
    }
    printf("drag table points vs ref/: %lu speeds, %lu differ (%lu above nu n = 2000)\n", n, diff,
           switched);
    assert_int_equal(diff, 0);
    assert_true(switched > 0 && switched < n);
    sim_plant_free(pl);
    free(pl);
}

/* Driveline drive with a very stiff, damped clutch and a very heavy shaft: the pinion follows
 * the flywheel, so the RK4 driveline plant must reproduce the event-driven kinematic truth. */
static void test_driveline_stiff_equals_kinematic(void **state)
{
    (void)state;
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    assert_non_null(pl);
    if (!sim_plant_load(RATTLE_SIM_TEST_SCENARIO, pl, err, sizeof err)) {
        fail_msg("%s", err);
    }
    pl->sc.duration = 0.6;
    pl->sc.settle = 0.2;
    pl->sc.trace_rate = 0.0;
    /* a robustly periodic regime (1 N m drag): at the file's low drag the bounce sequence is
     * sensitive to any perturbation, e.g. the clutch mode (docs/simulation.md) */
    pl->sc.drag = SIM_DRAG_CONSTANT;
    pl->sc.drag_torque = 1.0;
    assert_true(sim_plant_apply(pl, err, sizeof err));
    sim_truth_t kin;
    assert_true(sim_drv_run_pair(pl, &pl->cfg[0], &pl->num, &kin));
    pl->sc.drive_mode = SIM_DRIVE_DRIVELINE;
    pl->sc.clutch_k = 1e9;
    pl->sc.clutch_c = 2e4; /* about 0.3 of critical: the start transient dies out */
    pl->sc.inertia_shaft = 1.0;
    sim_drv_result_t res[SIM_MAX_PAIRS];
    sim_shaft_trace_t sh = {0.0, NULL, 0};
    if (!sim_drv_run(pl, NULL, &sh, res, err, sizeof err)) {
        fail_msg("%s", err);
    }
    double e = res[0].truth.rms_first / kin.rms_first - 1.0;
    double wmax = 0.0;
    for (size_t i = 0; i < sh.n; ++i) {
        wmax = fmax(wmax, fabs(sh.w[i] - sim_drive_speed(&pl->drive, sh.dt * (double)i)));
    }
    printf("driveline (stiff clutch): rms_first %.6g vs kinematic %.6g (%+.2e), max |w_s - "
           "w_flywheel| %.2e rad/s, %lu vs %lu impacts\n",
           res[0].truth.rms_first, kin.rms_first, e, wmax, res[0].truth.n_impacts, kin.n_impacts);
    assert_true(kin.stable && res[0].truth.stable);
    assert_true(fabs(e) < 1e-3);
    assert_true(wmax < 0.01);
    free(res[0].impacts);
    sim_shaft_free(&sh);
    sim_plant_free(pl);
    free(pl);
}

/* Independent cross-check of the closed forms: a fixed-step RK4 with event location (200 steps
 * per natural period) on the same kinematic plant gives the same truth. */
static void test_rk4_cross_check(void **state)
{
    (void)state;
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    assert_non_null(pl);
    if (!sim_plant_load(RATTLE_SIM_TEST_SCENARIO, pl, err, sizeof err)) {
        fail_msg("%s", err);
    }
    pl->sc.duration = 0.5;
    pl->sc.settle = 0.2;
    pl->sc.trace_rate = 0.0;
    sim_truth_t ev;
    assert_true(sim_drv_run_pair(pl, &pl->cfg[0], &pl->num, &ev));
    sim_rk4_opts_t o;
    memset(&o, 0, sizeof o);
    o.kinematic = true;
    o.locate_events = true;
    o.steps_per_tn = 200.0;
    sim_drv_result_t res[SIM_MAX_PAIRS];
    if (!sim_rk4_run(pl, &o, NULL, NULL, res, err, sizeof err)) {
        fail_msg("%s", err);
    }
    double e1 = res[0].truth.rms_first / ev.rms_first - 1.0;
    double e2 = res[0].truth.rms_overall / ev.rms_overall - 1.0;
    printf("RK4 cross-check: rms_first %.7g vs %.7g (%+.2e), rms_overall %.7g vs %.7g (%+.2e), "
           "%lu vs %lu impacts\n",
           res[0].truth.rms_first, ev.rms_first, e1, res[0].truth.rms_overall, ev.rms_overall, e2,
           res[0].truth.n_impacts, ev.n_impacts);
    assert_true(ev.stable);
    assert_true(fabs(e1) < 1e-3 && fabs(e2) < 1e-3);
    assert_int_equal(res[0].truth.n_impacts, ev.n_impacts);
    free(res[0].impacts);
    sim_plant_free(pl);
    free(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_csv),
        cmocka_unit_test(test_bus_log),
        cmocka_unit_test(test_fast_formats_equal_printf),
        cmocka_unit_test(test_log_null_and_full),
        cmocka_unit_test(test_can_error),
        cmocka_unit_test(test_bad_gearbox_named),
        cmocka_unit_test(test_drag_prepared_equals_ref),
        cmocka_unit_test(test_driveline_stiff_equals_kinematic),
        cmocka_unit_test(test_rk4_cross_check),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
