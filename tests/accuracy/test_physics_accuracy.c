/* Accuracy of the fixed-point physics (gear coefficients, Eq. 8 flag, impact class, v_d, RMS,
 * index, dB) against the double reference, over the documented envelope, 120 000 random cases
 * (fixed seed). Both sides get the same integer parameters and the same Q15.16 speeds.
 * Envelope (log-uniform where wide): I_w 1e-4..1e-2 kg m^2, k_g 5e7..1e9 N/m, zeta 0.01..0.2,
 * b 5..300 um, r_bp and r_bw 10..150 mm, omega_m 50..300 rad/s, dw 0..50 rad/s (uniform),
 * orders 1..6, T_drag 1e-3..5 N m (constant mode), both impact and both RMS models.
 * Budgets: C19, v_d, RMS relative error <= 1e-3 at p99 and <= 5e-3 at worst; flag and class
 * identical outside a 1e-3 relative band around the threshold A = a_w and around the
 * single/double boundary (largest lead maximum = beta). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "acc_stats.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/report.h"
#include "rattle_ref/ref_gear.h"
#include "rattle_ref/ref_impact.h"
#include "rattle_ref/ref_report.h"

#define N_CASES 120000
#define BAND    1e-3

static double logu(unsigned long long *s, double lo, double hi)
{
    return lo * pow(hi / lo, acc_urand(s));
}

static double uq32(uint64_t x)
{
    return ldexp((double)x, -32);
}

static double relerr(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

int main(void)
{
    unsigned long long seed = 20261213ULL;
    acc_stat_t s_c19, s_wn, s_g, s_aw, s_vd_p, s_vd_k, s_rms, s_idx, s_db, s_a;
    acc_init(&s_c19, "C19", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_wn, "omega_n", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_g, "g(zeta) (selected)", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_aw, "a_w", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_a, "A (pinion decel.)", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_vd_p, "v_d paper model", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_vd_k, "v_d kinematic model", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_rms, "RMS", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_idx, "index RMS/RMS_ref", "rel", N_CASES, 1e-3, 5e-3);
    acc_init(&s_db, "level dB", "dB", N_CASES, 0.0, 0.0);
    long n_rattle = 0, n_single = 0, n_double = 0, n_band_thr = 0, n_band_cls = 0;
    long flag_mismatch = 0, class_mismatch = 0, errors = 0, skipped_sat = 0;
    long regime[3] = {0, 0, 0};
    int fails = 0;

    for (long i = 0; i < N_CASES; i++) {
        rattle_gear_params_t p;
        memset(&p, 0, sizeof(p));
        p.inertia_w = (uint32_t)lround(logu(&seed, 1e-4, 1e-2) * 1e9);
        p.stiffness = (uint32_t)lround(logu(&seed, 5e7, 1e9));
        p.zeta = (uint32_t)lround(logu(&seed, 0.01, 0.2) * 1e6);
        p.half_backlash = (uint32_t)lround(logu(&seed, 5e-6, 300e-6) * 1e9);
        p.rb_pinion = (uint32_t)lround(logu(&seed, 0.010, 0.150) * 1e6);
        p.rb_wheel = (uint32_t)lround(logu(&seed, 0.010, 0.150) * 1e6);
        p.pinion_ratio = 65536u;
        p.rms_ref = (uint32_t)lround(logu(&seed, 1.0, 1e5) * 1e3);
        p.impact_model = (uint8_t)(acc_urand(&seed) < 0.5 ? 0 : 1);
        p.rms_model = (uint8_t)(acc_urand(&seed) < 0.5 ? 0 : 1);
        p.drag.mode = 0u;
        p.drag.t_const = (uint32_t)lround(logu(&seed, 1e-3, 5.0) * 1e6);
        double wm = 50.0 + 250.0 * acc_urand(&seed);
        double dw = 50.0 * acc_urand(&seed);
        int order = 1 + (int)(6.0 * acc_urand(&seed));

        rattle_gear_coef_t c;
        rattle_diag_t d;
        if (rattle_gear_coef_init(&p, &c, &d) != RATTLE_OK) {
            printf("case %ld: coef init failed (field %s, %s)\n", i, rattle_field_str(d.field),
                   rattle_err_str(d.why));
            return 1;
        }
        rattle_ref_gear_t g;
        rattle_ref_gear_from_params(&p, &g);
        acc_add(&s_c19, relerr(uq32(c.c19), g.c19));
        acc_add(&s_wn, relerr(uq32(c.omega_n), g.omega_n));
        acc_add(&s_g, relerr(ldexp((double)(p.rms_model ? c.g_exact : c.g_approx), -30), g.g));

        rattle_report_in_t in;
        memset(&in, 0, sizeof(in));
        in.omega_m = (rattle_q16_t)lround(wm * 65536.0);
        in.delta_omega = (rattle_q16_t)lround(dw * 65536.0);
        in.half_order = (uint32_t)(2 * order);
        in.oil_temp = 70 << 16;
        in.speed_valid = 1u;
        in.oil_valid = 1u;
        in.state_ok = 1u;
        rattle_report_t r;
        rattle_err_t err = rattle_report_update(&c, NULL, NULL, &in, &r);

        rattle_ref_report_in_t ri;
        ri.omega_m = (double)in.omega_m / 65536.0;
        ri.delta_omega = (double)in.delta_omega / 65536.0;
        ri.n_o = (double)order;
        ri.oil_temp = 70.0;
        rattle_ref_report_t rr;
        rattle_ref_report_update(&g, NULL, &ri, &rr);

        if (err != RATTLE_OK) {
            if (err == RATTLE_ERR_OVERFLOW && rr.rms >= 4294967296.0) {
                skipped_sat++; /* RMS beyond UQ32.32: flagged invalid, correctly */
                continue;
            }
            errors++;
            if (errors <= 5) {
                printf("case %ld: update error %s (status 0x%x), ref rattle %d class %d\n", i,
                       rattle_err_str(err), r.status, rr.rattle, rr.klass);
            }
            continue;
        }
        acc_add(&s_aw, relerr(uq32(r.a_w), rr.a_w));
        if (rr.a_pinion > 0.0) {
            acc_add(&s_a, relerr(uq32(r.a_pinion), rr.a_pinion));
        }
        int in_thr_band = fabs(rr.a_pinion - rr.a_w) <= BAND * rr.a_w;
        if (in_thr_band) {
            n_band_thr++;
        }
        if ((int)r.rattle != rr.rattle) {
            if (!in_thr_band) {
                flag_mismatch++;
                if (flag_mismatch <= 5) {
                    printf("flag mismatch case %ld: A %.9g a_w %.9g fixed %d\n", i, rr.a_pinion,
                           rr.a_w, r.rattle);
                }
            }
            continue;
        }
        if (!rr.rattle) {
            if (r.rms != 0u || r.v_d != 0u || r.impact_class != 0u) {
                printf("case %ld: no rattle but nonzero outputs\n", i);
                fails++;
            }
            continue;
        }
        n_rattle++;
        regime[rr.regime]++;
        int in_cls_band = fabs(rr.margin) <= BAND;
        if (in_cls_band) {
            n_band_cls++;
        }
        if ((int)r.impact_class != rr.klass) {
            if (!in_thr_band && !in_cls_band) {
                class_mismatch++;
                if (class_mismatch <= 5) {
                    printf(
                        "class mismatch case %ld: rho %.9g beta %.9g margin %.3g ref %d fix %d\n",
                        i, rr.rho, rr.beta, rr.margin, rr.klass, r.impact_class);
                }
            }
            continue;
        }
        if (rr.klass == 1) {
            n_single++;
        } else {
            n_double++;
        }
        double evd = relerr(uq32(r.v_d), rr.v_d);
        if (rr.v_d < 1e-6) {
            /* UQ32.32 resolution 2.3e-10 m/s: compare the exact log2 value instead */
            evd = fabs(exp2((double)r.log2_rms / 16777216.0) / rr.rms - 1.0);
        }
        acc_add(p.impact_model ? &s_vd_k : &s_vd_p, evd);
        double erms = (rr.rms >= 1e-3) ? relerr(uq32(r.rms), rr.rms)
                                       : fabs(exp2((double)r.log2_rms / 16777216.0) / rr.rms - 1.0);
        acc_add(&s_rms, erms);
        if (r.valid & RATTLE_REPORT_V_INDEX) {
            double eidx =
                (rr.index >= 0.01)
                    ? relerr((double)r.index / 65536.0, rr.index)
                    : fabs(exp2((double)(r.log2_rms - c.log2_rms_ref) / 16777216.0) / rr.index -
                           1.0);
            acc_add(&s_idx, eidx);
        }
        acc_add(&s_db, fabs((double)r.level_db / 65536.0 - rr.level_db));
    }
    printf("physics accuracy: %d cases, seed 20261213; rattle %ld (single %ld, double %ld; "
           "regime I %ld, II %ld)\n",
           N_CASES, n_rattle, n_single, n_double, regime[1], regime[2]);
    printf("bands excluded from flag/class comparison: threshold %ld, single/double %ld; "
           "RMS saturated (>= 2^32 m/s^2, reported invalid) %ld\n",
           n_band_thr, n_band_cls, skipped_sat);
    fails += acc_report(&s_c19);
    fails += acc_report(&s_wn);
    fails += acc_report(&s_g);
    fails += acc_report(&s_aw);
    fails += acc_report(&s_a);
    fails += acc_report(&s_vd_p);
    fails += acc_report(&s_vd_k);
    fails += acc_report(&s_rms);
    fails += acc_report(&s_idx);
    fails += acc_report(&s_db);
    printf("flag mismatches outside band: %ld, class mismatches outside bands: %ld, "
           "update errors: %ld\n",
           flag_mismatch, class_mismatch, errors);
    if (flag_mismatch || class_mismatch || errors) {
        fails++;
    }
    printf("%s\n", fails ? "FAIL" : "PASS");
    return fails ? 1 : 0;
}
