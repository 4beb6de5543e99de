/* Unit tests of the plant simulator (host-sim): free flight, contact phase, convergence,
 * scenario errors, sensor and bus output. Every expected value is computed here from the
 * closed forms of docs/physics (shared/physics.md), never copied from the simulator's output. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "drive.h"
#include "fastmath.h"
#include "lin2.h"
#include "pair.h"
#include "predict.h"
#include "scenario.h"
#include "sensor.h"
#include "truth.h"
#include "wheel.h"

#define PI 3.14159265358979323846

static sim_pair_cfg_t table1(double drag)
{
    sim_pair_cfg_t c;
    memset(&c, 0, sizeof c);
    c.inertia_w = 1.16e-3;
    c.stiffness = 2.4e8;
    c.zeta = 0.06;
    c.half_backlash = 50e-6;
    c.rb_pinion = c.rb_wheel = 0.05 * cos(20.0 * PI / 180.0);
    c.pinion_ratio = 1.0;
    c.drag_torque = drag;
    return c;
}

static sim_drive_t drive1(double wm, double dw)
{
    sim_drive_t d;
    memset(&d, 0, sizeof d);
    d.omega_m = wm;
    d.n = 1;
    d.order[0] = 3.0;
    d.amp[0] = dw;
    return d;
}

/* Free flight with drag T: angular momentum changes by exactly -T t, kinetic energy by -T dtheta;
 * without drag both are conserved. */
static void test_free_flight_momentum_energy(void **state)
{
    (void)state;
    for (int k = 0; k < 2; ++k) {
        double T = k == 0 ? 0.0 : 0.7;
        sim_pair_cfg_t c = table1(T);
        sim_drive_t d = drive1(83.78, 12.57);
        sim_pair_t p;
        assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.0, 0.0, 0.02, SIM_FREE));
        sim_pair_state_t s0 = sim_pair_eval(&p, 0.0);
        double L0 = c.inertia_w * s0.omega_w, E0 = 0.5 * c.inertia_w * s0.omega_w * s0.omega_w;
        double max_dl = 0.0, max_de = 0.0;
        for (int i = 1; i <= 50; ++i) {
            double t = 2e-5 * i; /* stays inside the backlash: |xi| << b */
            sim_pair_state_t s = sim_pair_eval(&p, t);
            assert_true(fabs(s.xi) < c.half_backlash);
            double L = c.inertia_w * s.omega_w, E = 0.5 * c.inertia_w * s.omega_w * s.omega_w;
            /* wheel angle travelled: omega_w0 t - (T / I_w) t^2 / 2 */
            double dth = s0.omega_w * t - 0.5 * T / c.inertia_w * t * t;
            max_dl = fmax(max_dl, fabs((L - L0) - (-T * t)) / L0);
            max_de = fmax(max_de, fabs((E - E0) - (-T * dth)) / E0);
            assert_true(fabs(s.acc_w + c.rb_wheel * T / c.inertia_w) < 1e-9);
            assert_true(s.force == 0.0);
        }
        printf("free flight T=%.1f N m: max rel. momentum error %.2e, energy error %.2e\n", T,
               max_dl, max_de);
        assert_true(max_dl < 1e-12);
        assert_true(max_de < 1e-12);
    }
}

/* Unconditional damping (the paper's Eq. 4 as printed): in free flight at constant pinion speed and
 * no drag, xi' = v0 e^(-2 alpha tau) and xi = xi0 + v0 (1 - e^(-2 alpha tau)) / (2 alpha). */
static void test_free_flight_damping_always(void **state)
{
    (void)state;
    sim_pair_cfg_t c = table1(0.0);
    c.damping_always = true;
    sim_drive_t d = drive1(83.78, 0.0);
    double wn = c.rb_wheel * sqrt(c.stiffness / c.inertia_w), al = c.zeta * wn, v0 = 0.05;
    sim_pair_t p;
    assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.0, -0.5 * c.half_backlash, v0, SIM_FREE));
    double worst = 0.0;
    for (int i = 0; i <= 50; ++i) {
        double tau = 2e-4 * i;
        sim_pair_state_t s = sim_pair_eval(&p, tau);
        double e = exp(-2.0 * al * tau);
        double xi = -0.5 * c.half_backlash + v0 * (1.0 - e) / (2.0 * al);
        worst = fmax(worst, fabs(s.xi - xi) / c.half_backlash + fabs(s.xi_dot - v0 * e) / v0);
        assert_true(fabs(s.force - 2.0 * al * c.inertia_w / (c.rb_wheel * c.rb_wheel) * s.xi_dot) <
                    1e-9);
    }
    /* the relative speed decays before the drive flank is reached: no impact */
    sim_event_t ev;
    sim_pair_step(&p, 0.01, &ev);
    printf("damping always: max relative error %.2e, final xi %.3e m (limit %.3e m), event %d\n",
           worst, sim_pair_eval(&p, 0.01).xi, -0.5 * c.half_backlash + v0 / (2.0 * al), ev.kind);
    assert_true(worst < 1e-9);
    assert_int_equal(ev.kind, SIM_EV_NONE);
}

/* Lead of the wheel after separation at phase phs (physics.md). */
static double lead(double V, double W, double aw, double phs, double t)
{
    double ts = phs / W, tau = t - ts;
    return V * cos(phs) * tau - 0.5 * aw * tau * tau - (V / W) * (sin(W * t) - sin(phs));
}

/* Separation from the drive flank at phi_s = asin(a_w / A): the simulated lead b - xi follows the
 * closed form d(t) until the coast-flank impact at d = 2b, whose speed matches. */
static void test_free_flight_kinematics(void **state)
{
    (void)state;
    double T = 2.0;
    sim_pair_cfg_t c = table1(T);
    sim_drive_t d = drive1(83.78, 12.57);
    double V = c.rb_pinion * d.amp[0], W = 3.0 * d.omega_m, A = V * W;
    double aw = c.rb_wheel * T / c.inertia_w;
    double phs = asin(aw / A), ts = phs / W;
    sim_pair_t p;
    assert_true(sim_pair_init_state(&p, &c, &d, NULL, ts, c.half_backlash, 0.0, SIM_FREE));
    sim_event_t ev;
    sim_pair_step(&p, 1.0, &ev);
    assert_int_equal(ev.kind, SIM_EV_IMPACT);
    assert_int_equal(ev.flank, SIM_COAST);
    double max_err = 0.0;
    for (int i = 1; i < 100; ++i) {
        double t = ts + (ev.t - ts) * i / 100.0;
        sim_pair_state_t s = sim_pair_eval(&p, t);
        (void)s;
    }
    /* evaluation after the event uses the new segment: recompute from a fresh run */
    assert_true(sim_pair_init_state(&p, &c, &d, NULL, ts, c.half_backlash, 0.0, SIM_FREE));
    for (int i = 1; i < 100; ++i) {
        double t = ts + (ev.t - ts) * i / 100.0;
        sim_pair_state_t s = sim_pair_eval(&p, t);
        double dl = c.half_backlash - s.xi;
        max_err = fmax(max_err, fabs(dl - lead(V, W, aw, phs, t)));
    }
    /* the closed form reaches 2b at the event */
    double d_ev = lead(V, W, aw, phs, ev.t);
    double v_rel = V * cos(phs) - aw * (ev.t - ts) - V * cos(W * ev.t);
    printf("free flight: max |lead - d(t)| %.2e m, d(t_ev) - 2b %.2e m, v_d %.6f vs %.6f m/s\n",
           max_err, d_ev - 2.0 * c.half_backlash, ev.v_d, v_rel);
    assert_true(max_err < 1e-15);
    assert_true(fabs(d_ev - 2.0 * c.half_backlash) < 1e-13);
    assert_true(fabs(ev.v_d - v_rel) < 1e-9);
}

/* Contact with constant pinion speed, no drag: y = (v_d / w_d) e^(-zeta w_n tau) sin(w_d tau),
 * exit after exactly pi / w_d with speed v_d e^(-zeta pi / sqrt(1 - zeta^2)); the window RMS is
 * v_d w_n g_exact(zeta). */
static void test_contact_phase_oscillator(void **state)
{
    (void)state;
    sim_pair_cfg_t c = table1(0.0);
    sim_drive_t d = drive1(83.78, 0.0);
    double vd = 0.1, wn = c.rb_wheel * sqrt(c.stiffness / c.inertia_w);
    double z = c.zeta, wd = wn * sqrt(1.0 - z * z);
    sim_pair_t p;
    assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.0, c.half_backlash, vd, SIM_DRIVE));
    double max_err = 0.0;
    for (int i = 0; i <= 200; ++i) {
        double tau = PI / wd * i / 200.0;
        sim_pair_state_t s = sim_pair_eval(&p, tau);
        double y = vd / wd * exp(-z * wn * tau) * sin(wd * tau);
        max_err = fmax(max_err, fabs((s.xi - c.half_backlash) - y));
    }
    sim_event_t ev;
    sim_pair_step(&p, 1.0, &ev);
    assert_int_equal(ev.kind, SIM_EV_EXIT);
    sim_pair_state_t s = sim_pair_eval(&p, ev.t);
    double v_exit = -vd * exp(-z * PI / sqrt(1.0 - z * z));
    printf("contact: max |y - closed form| %.2e m (amplitude %.2e), exit %.3e s vs pi/w_d "
           "%.3e s, exit speed %.9f vs %.9f\n",
           max_err, vd / wd, ev.t, PI / wd, s.xi_dot, v_exit);
    assert_true(max_err < 1e-12 * vd / wd * 1e3);
    assert_true(fabs(ev.t - PI / wd) < 1e-10);
    assert_true(fabs(s.xi_dot - v_exit) < 1e-9);

    /* window RMS against an independent Simpson integration of the closed form */
    sim_run_opts_t o;
    memset(&o, 0, sizeof o);
    o.t_end = 2.0 * PI / wd;
    o.t_steady = 0.0;
    sim_impact_t *imp = NULL;
    size_t n = 0;
    o.impacts_out = &imp;
    o.n_impacts_out = &n;
    sim_truth_t tr;
    /* start just before a contact: free flight at xi = b - 1e-7 approaching at vd */
    double gap = 1e-7;
    assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.0, c.half_backlash - gap, vd, SIM_FREE));
    assert_true(sim_run_pair(&p, &o, &tr));
    assert_true(n >= 1);
    double expect = vd * wn * sim_g_zeta_exact(z);
    printf("contact: window RMS %.6f vs v_d w_n g_exact %.6f m/s^2 (impact at %.3e s, %.3e "
           "expected)\n",
           imp[0].rms_win, expect, imp[0].t, gap / vd);
    assert_true(fabs(imp[0].t - gap / vd) < 1e-12);
    assert_true(fabs(imp[0].v_d - vd) < 1e-12);
    assert_true(fabs(imp[0].rms_win / expect - 1.0) < 1e-6);
    free(imp);
}

static double lin_drag(const void *ctx, double w);

/* The exact integral of the squared acceleration agrees with Gauss-Legendre quadrature, also with
 * the linear-in-time drag of a speed-dependent drag piece. */
static void test_acc2_integral(void **state)
{
    (void)state;
    sim_pair_cfg_t c = table1(0.3);
    sim_drive_t d = drive1(83.78, 12.57);
    d.n = 2;
    d.order[1] = 6.0;
    d.amp[1] = 3.0;
    d.phase[1] = 0.4;
    sim_pair_t p;
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) { /* contact / free, damping in contact or always, drag ramp */
        c.damping_always = (k & 1) != 0;
        c.drag = k >= 2 ? lin_drag : NULL;
        assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.01, c.half_backlash, 0.08, SIM_DRIVE));
        assert_true((k >= 2) == (p.a_w1 != 0.0));
        double a = 0.01 + 1e-5, b = a + 3e-4;
        double ex = sim_acc2_integral(&p, a, b);
        p.num.quad_len /= 8.0;
        double gl = sim_acc2_integral_gl(&p, a, b);
        worst = fmax(worst, fabs(ex / gl - 1.0));
        assert_true(sim_pair_init_state(&p, &c, &d, NULL, 0.01, 0.0, 0.08, SIM_FREE));
        assert_true((k >= 2) == (p.a_w1 != 0.0));
        ex = sim_acc2_integral(&p, a, b);
        gl = sim_acc2_integral_gl(&p, a, b);
        worst = fmax(worst, fabs(ex / gl - 1.0));
    }
    printf("exact vs Gauss-Legendre integral of acc^2: max rel. difference %.2e\n", worst);
    assert_true(worst < 1e-10);
}

static void run_table1(const sim_num_t *num, double drag, sim_drag_fn fn, sim_truth_t *tr)
{
    sim_pair_cfg_t c = table1(drag);
    c.drag = fn;
    sim_drive_t d = drive1(83.78, 12.57);
    sim_pair_t p;
    assert_true(sim_pair_init(&p, &c, &d, num, 0.0));
    sim_run_opts_t o;
    memset(&o, 0, sizeof o);
    o.t_end = 0.6;
    o.t_steady = 0.2;
    assert_true(sim_run_pair(&p, &o, tr));
}

static double lin_drag(const void *ctx, double w)
{
    (void)ctx;
    return 0.8 + 0.004 * w; /* N m: speed-dependent, about 1.2 N m at idle */
}

/* The integrals from a segment's start to several ends at once (sim_lin2_int_sq_ends, what the
 * run uses: with one sinusoid term by term, else the general form) agree with Gauss-Legendre
 * quadrature and with sim_lin2_int_sq, for one and two orders, contact and free flight, damping
 * in contact or always, with and without the drag ramp; the shortest end takes the series. */
static void test_acc2_ends(void **state)
{
    (void)state;
    sim_pair_cfg_t c = table1(0.3);
    double worst_gl = 0.0, worst_gen = 0.0;
    int n_at = 0; /* ends whose evaluation kept the sinusoid's factors */
    for (int k = 0; k < 8; ++k) {
        sim_drive_t d = drive1(83.78, 12.57);
        if (k >= 4) {
            d.n = 2;
            d.order[1] = 6.0;
            d.amp[1] = 3.0;
            d.phase[1] = 0.4;
        }
        c.damping_always = (k & 1) != 0;
        c.drag = (k & 2) != 0 ? lin_drag : NULL;
        for (int contact = 0; contact < 2; ++contact) {
            sim_pair_t p;
            double t0 = 0.01;
            assert_true(sim_pair_init_state(&p, &c, &d, NULL, t0, contact ? c.half_backlash : 0.0,
                                            0.08, contact ? SIM_DRIVE : SIM_FREE));
            const double ends[4] = {t0 + 1e-9, t0 + 2e-5, t0 + 1.5e-4, t0 + 3e-4};
            double val[4];
            sim_lin2_int_sq_ends(&p.seg, &p.modes[contact], 4, ends, 2.0 * p.seg.alpha, p.seg.kappa,
                                 -p.a_w, -p.a_w1, val, NULL);
            p.num.quad_len /= 8.0;
            for (int i = 0; i < 4; ++i) {
                double gl = sim_acc2_integral_gl(&p, t0, ends[i]);
                double gen = sim_lin2_int_sq(&p.seg, t0, ends[i], 2.0 * p.seg.alpha, p.seg.kappa,
                                             -p.a_w, -p.a_w1);
                worst_gl = fmax(worst_gl, fabs(val[i] / gl - 1.0));
                worst_gen = fmax(worst_gen, fabs(val[i] / gen - 1.0));
                /* with the factors of an evaluation at the end (what the run passes): the same
                 * bits as computing them again */
                sim_lin2_at_t at;
                double decay = 0.0, with_at = 0.0;
                (void)sim_lin2_eval_at(&p.seg, ends[i], &decay, &at);
                sim_lin2_int_sq_ends(&p.seg, &p.modes[contact], 1, &ends[i], 2.0 * p.seg.alpha,
                                     p.seg.kappa, -p.a_w, -p.a_w1, &with_at, &at);
                assert_true(with_at == val[i]);
                n_at += at.w_ok;
            }
        }
    }
    printf("integral from the segment start to several ends: max rel. difference %.2e from "
           "Gauss-Legendre, %.2e from the general form; with an evaluation's factors identical "
           "(%d ends with the sinusoid's)\n",
           worst_gl, worst_gen, n_at);
    assert_true(n_at > 0);
    assert_true(worst_gl < 1e-10);
    assert_true(worst_gen < 1e-12);
}

/* Tightening the event tolerance, the minimum search step and the drag refresh step changes every
 * reported RMS by less than 0.1 %. The check needs a periodic (stable) rattle regime: in the
 * irregular regime at low drag, round-off alone moves the finite-time averages by ~0.5 %
 * (docs/simulation.md). */
static void test_convergence(void **state)
{
    (void)state;
    for (int k = 0; k < 2; ++k) {
        sim_drag_fn fn = k == 0 ? NULL : lin_drag;
        sim_num_t n1 = {0.0, 0.0, 0.0, 0.0, 0.0};
        sim_truth_t a, b;
        run_table1(&n1, 1.0, fn, &a);
        sim_num_t n2 = {1e-15, 1e-10, 0.0, 0.0, 0.0};
        sim_pair_cfg_t c = table1(1.0);
        sim_drive_t d = drive1(83.78, 12.57);
        sim_num_defaults(&n1, &c, &d);
        n2.drag_dt = n1.drag_dt / 4.0;
        n2.drag_tol = n1.drag_tol / 16.0;
        run_table1(&n2, 1.0, fn, &b);
        double e1 = fabs(b.rms_first / a.rms_first - 1.0);
        double e2 = fabs(b.rms_overall / a.rms_overall - 1.0);
        printf("convergence (%s drag): rms_first %.6g -> %.6g (%.2e), rms_overall %.6g -> %.6g "
               "(%.2e)\n",
               fn ? "speed-dependent" : "constant", a.rms_first, b.rms_first, e1, a.rms_overall,
               b.rms_overall, e2);
        assert_true(a.periods_impact > 10);
        assert_true(a.stable && b.stable);
        assert_true(e1 < 1e-3);
        assert_true(e2 < 1e-3);
    }
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* Bad scenario files get errors naming the section and the key. */
static void test_bad_scenarios(void **state)
{
    (void)state;
    static const struct {
        const char *text, *expect;
    } cases[] = {
        {"[scenario]\ngearbox = g.ini\n[drive]\nomega_m = abc\n", "[drive] omega_m"},
        {"[scenario]\ngearbox = g.ini\n[drive]\nomega_m = -5\n", "[drive] omega_m"},
        {"[scenario]\ngearbox = g.ini\n[plant]\ndamping = sometimes\n", "[plant] damping"},
        {"[scenario]\ngearbox = g.ini\n[plant]\nfoo = 1\n", "[plant] foo: unknown key"},
        {"[scenario]\ngearbox = g.ini\n[weird]\nx = 1\n", "[weird] x: unknown section"},
        {"[scenario]\ngearbox = g.ini\n[wheel]\nteeh = 60\n", "[wheel] teeh: unknown key"},
        {"[scenario]\nduration = 1\n", "[scenario] gearbox: missing"},
        {"[scenario]\ngearbox = g.ini\nduration = 1\nsettle = 2\n", "[scenario] settle"},
        {"[scenario]\ngearbox = g.ini\n[drive]\namp2 = 3\n", "[drive] order1: missing"},
        {"[scenario]\ngearbox = g.ini\n[plant]\ndrag = constant\n", "[plant] drag_torque"},
        {"[scenario]\ngearbox = g.ini\n[sensor]\nmissing = 1.5\n", "[sensor] missing"},
        {"[scenario]\ngearbox = g.ini\n[drive]\nmode = driveline\n", "[drive] clutch_stiffness"},
        {"[scenario]\ngearbox = g.ini\n[sensor]\nidle = yes\n", "[sensor] idle"},
    };
    char path[] = "/tmp/rattle_sim_test_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        write_file(path, cases[i].text);
        sim_scenario_t s;
        char err[512] = "";
        bool ok = sim_scenario_load(path, &s, err, sizeof err);
        printf("  -> %s\n", err);
        assert_false(ok);
        assert_non_null(strstr(err, cases[i].expect));
        assert_non_null(strstr(err, path));
        sim_scenario_free(&s);
    }
    /* a good file loads, with the gearbox resolved next to it */
    write_file(path, "[scenario]\ngearbox = g.ini\n[drive]\nomega_m = 90\norder1 = 3\namp1 = 5\n");
    sim_scenario_t s;
    char err[512] = "";
    assert_true(sim_scenario_load(path, &s, err, sizeof err));
    assert_string_equal(s.gearbox, "/tmp/g.ini");
    assert_true(s.drive.omega_m == 90.0 && s.drive.n == 1 && s.drive.amp[0] == 5.0);
    sim_scenario_free(&s);
    unlink(path);
}

/* Sensor: quantisation to 0.01 rad/s, missing-sample rate, reproducible noise. */
static void test_sensor(void **state)
{
    (void)state;
    sim_sensor_t s;
    sim_sensor_init(&s, 1000.0, 0.0, 0.0, 0.01, 7);
    double v;
    assert_true(sim_sensor_sample(&s, 83.78449, &v));
    assert_true(fabs(v - 83.78) < 1e-9);
    assert_true(sim_sensor_sample(&s, 83.78551, &v));
    assert_true(fabs(v - 83.79) < 1e-9);
    sim_sensor_init(&s, 1000.0, 0.5, 0.1, 0.01, 7);
    double sum = 0.0, sum2 = 0.0;
    unsigned long n = 0;
    for (int i = 0; i < 20000; ++i) {
        if (sim_sensor_sample(&s, 100.0, &v)) {
            sum += v - 100.0;
            sum2 += (v - 100.0) * (v - 100.0);
            ++n;
        }
    }
    double miss = (double)s.n_missing / (double)s.n, sd = sqrt(sum2 / (double)n);
    printf("sensor: missing fraction %.4f (0.1), noise sd %.4f (0.5), mean %.4f\n", miss, sd,
           sum / (double)n);
    assert_true(fabs(miss - 0.1) < 0.01);
    assert_true(fabs(sd - 0.5) < 0.02);
    assert_true(fabs(sum / (double)n) < 0.02);
}

/* A speed profile sampled from the sinusoidal drive (piecewise linear, 20 us steps) gives the
 * same truth as the closed-form sinusoidal drive. */
static void test_profile_drive(void **state)
{
    (void)state;
    sim_truth_t a, b;
    sim_num_t num = {0.0, 0.0, 0.0, 0.0, 0.0};
    run_table1(&num, 1.0, NULL, &a);
    size_t n = 30001;
    double *t = malloc(n * sizeof *t), *w = malloc(n * sizeof *w);
    assert_non_null(t);
    assert_non_null(w);
    for (size_t i = 0; i < n; ++i) {
        t[i] = 20e-6 * (double)i;
        w[i] = 83.78 + 12.57 * cos(3.0 * 83.78 * t[i]);
    }
    sim_drive_t d = drive1(83.78, 12.57);
    d.prof_t = t;
    d.prof_w = w;
    d.prof_n = n;
    sim_pair_cfg_t c = table1(1.0);
    sim_pair_t p;
    assert_true(sim_pair_init(&p, &c, &d, NULL, 0.0));
    sim_run_opts_t o;
    memset(&o, 0, sizeof o);
    o.t_end = 0.6;
    o.t_steady = 0.2;
    assert_true(sim_run_pair(&p, &o, &b));
    double e = b.rms_first / a.rms_first - 1.0, ev = b.vd_mean / a.vd_mean - 1.0;
    printf("profile drive: rms_first %.6g vs sinusoid %.6g (%+.2e), v_d %+.2e\n", b.rms_first,
           a.rms_first, e, ev);
    assert_true(a.stable && b.stable);
    assert_true(fabs(e) < 1e-3);
    assert_true(fabs(ev) < 1e-3);
    free(t);
    free(w);
}

/* |a - b| in units of the last place of b (b != 0) */
static double ulps(double a, double b)
{
    double u = nextafter(fabs(b), HUGE_VAL) - fabs(b);
    return fabs(a - b) / u;
}

/* The inline sin, cos and exp (fastmath.h) against libm over the integrator's argument ranges
 * (segment phases up to 3e4 rad, damped oscillator decays down to -700) and the fallback beyond:
 * at most 1 ulp, or 1.2e-16 absolute where the result is below 1e-3 (near a zero of sin/cos,
 * where ulps of the result measure the argument's rounding, not the function's). */
static void test_fastmath(void **state)
{
    (void)state;
    uint64_t r = 0x9E3779B97F4A7C15ull;
    double worst_sc = 0.0, worst_abs = 0.0, worst_exp = 0.0;
    static const double range[4] = {0.78, 4.0, 300.0, 3e4};
    for (int i = 0; i < 400000; ++i) {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        double u = (double)(r >> 11) * 0x1p-53; /* [0, 1) */
        double x = (2.0 * u - 1.0) * range[i & 3];
        double s, c;
        sim_sincos(x, &s, &c);
        double ls = sin(x), lc = cos(x);
        worst_abs = fmax(worst_abs, fmax(fabs(s - ls), fabs(c - lc)));
        if (fabs(ls) > 1e-3) {
            worst_sc = fmax(worst_sc, ulps(s, ls));
        }
        if (fabs(lc) > 1e-3) {
            worst_sc = fmax(worst_sc, ulps(c, lc));
        }
        double y = (i & 1) ? -700.0 * u : 2.0 * u - 1.0;
        worst_exp = fmax(worst_exp, ulps(sim_exp(y), exp(y)));
    }
    double s, c;
    sim_sincos(1e7, &s, &c); /* beyond the fast range: libm */
    printf("fastmath: sin/cos max %.2f ulp (max abs %.3g), exp max %.2f ulp; fallback sin(1e7) "
           "%.17g vs %.17g\n",
           worst_sc, worst_abs, worst_exp, s, sin(1e7));
    assert_true(worst_sc <= 1.0);
    assert_true(worst_abs <= 1.2e-16);
    assert_true(worst_exp <= 1.0);
    assert_true(s == sin(1e7) && c == cos(1e7));
    assert_true(sim_exp(-800.0) == exp(-800.0));
    /* sim_llround is llround: halfway cases and their neighbours, both signs, random values of
     * every magnitude, the edges of the inline range */
    unsigned long n_round = 0, bad_round = 0;
    for (int i = 0; i < 20000; ++i) {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        double h = (double)(r % 4000000u) * 0.5 - 1e6, v[4];
        v[0] = h;
        v[1] = nextafter(h, HUGE_VAL);
        v[2] = nextafter(h, -HUGE_VAL);
        v[3] = ldexp((double)(r >> 11) * 0x1p-53, (int)(r % 130u) - 66) * ((r & 1u) ? -1.0 : 1.0);
        for (int k = 0; k < 4; ++k, ++n_round) {
            bad_round += sim_llround(v[k]) != llround(v[k]) ? 1u : 0u;
        }
    }
    static const double edge[6] = {0x1p62, -0x1p62, 0x1.fffffffffffffp61, 0x1p52 + 1.0, 0.5, -0.5};
    for (int k = 0; k < 6; ++k, ++n_round) {
        bad_round += sim_llround(edge[k]) != llround(edge[k]) ? 1u : 0u;
    }
    printf("fastmath: llround %lu values, %lu different from libm\n", n_round, bad_round);
    assert_int_equal(bad_round, 0);
}

static double drive_speed_cb(const void *ctx, double t)
{
    return sim_drive_speed(ctx, t);
}

typedef struct angle_ctx {
    const sim_drive_t *d;
    double th0;
} angle_ctx_t;

static double drive_angle_cb(const void *ctx, double t, double *omega)
{
    const angle_ctx_t *a = ctx;
    return sim_drive_angle(a->d, t, omega) - a->th0;
}

/* The toothed wheel's edges by Newton on the orders drive's exact angle (what rattle-sim run
 * uses) against the integrated speed (Simpson steps of 20 us, Hermite crossings, used for the
 * driveline and profile drives): the same edges, teeth and timer counts, true times within
 * 2e-11 s (the integral's error at this large fluctuation), over 2 s, with runout and jitter. A
 * speed that can reach 0 is refused (the wheel then integrates). */
static void test_wheel_angle(void **state)
{
    (void)state;
    sim_drive_t d;
    memset(&d, 0, sizeof d);
    d.omega_m = 83.78;
    d.n = 2;
    d.order[0] = 3.0;
    d.amp[0] = 25.0;
    d.phase[0] = 0.3;
    d.order[1] = 1.5;
    d.amp[1] = 4.0;
    d.phase[1] = -1.0;
    angle_ctx_t ac = {&d, 0.0};
    double w0 = 0.0;
    ac.th0 = sim_drive_angle(&d, 0.0, &w0);
    static sim_wheel_t a, b;
    sim_wheel_init(&a, 60, 2, 0.05, 0.002, 1e6, 2e-7, 4294000000u, 7, drive_speed_cb, &d);
    sim_wheel_init(&b, 60, 2, 0.05, 0.002, 1e6, 2e-7, 4294000000u, 7, drive_speed_cb, &d);
    assert_false(sim_wheel_use_angle(&b, drive_angle_cb, &ac, 0.0));
    assert_true(sim_wheel_use_angle(&b, drive_angle_cb, &ac, sim_drive_speed_min(&d)));
    assert_true(sim_drive_speed_min(&d) > 0.0);
    unsigned long n = 0, count_diff = 0;
    double worst = 0.0;
    for (;;) {
        double ta, ma, tb, mb;
        uint32_t ca, cb;
        unsigned ka, kb;
        bool oka = sim_wheel_next(&a, 2.0, &ta, &ma, &ca, &ka);
        bool okb = sim_wheel_next(&b, 2.0, &tb, &mb, &cb, &kb);
        assert_int_equal(oka, okb);
        if (!oka) {
            break;
        }
        assert_int_equal(ka, kb);
        worst = fmax(worst, fabs(ta - tb));
        count_diff += ca != cb;
        n++;
    }
    printf("wheel: %lu edges over 2 s, exact angle vs integrated speed: max |t_true| difference "
           "%.3g s, %lu timer counts different\n",
           n, worst, count_diff);
    assert_true(n > 1500);
    assert_true(worst < 2e-11); /* the Simpson integral's error at this fluctuation */
    assert_int_equal(count_diff, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_flight_momentum_energy),
        cmocka_unit_test(test_free_flight_damping_always),
        cmocka_unit_test(test_free_flight_kinematics),
        cmocka_unit_test(test_contact_phase_oscillator),
        cmocka_unit_test(test_acc2_integral),
        cmocka_unit_test(test_acc2_ends),
        cmocka_unit_test(test_convergence),
        cmocka_unit_test(test_bad_scenarios),
        cmocka_unit_test(test_sensor),
        cmocka_unit_test(test_profile_drive),
        cmocka_unit_test(test_fastmath),
        cmocka_unit_test(test_wheel_angle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
