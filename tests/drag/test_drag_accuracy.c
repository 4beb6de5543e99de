/* Accuracy of the fixed-point drag against the double reference (ref/ref_drag.c), over
 * random cases spanning the documented envelope: oils ISO VG 10 .. 1000 class (nu40 10 ..
 * 1000 mm^2/s, nu100/nu40 0.05 .. 0.25), oil -20 .. 120 degC, wheel 0 .. 2000 rad/s (log-spread
 * plus exact 0), and every geometry field over its params.h range.
 * Budget: T_drag within 0.1 % at p99 and 0.5 % at worst (cases with T_drag >= 1e-4 N m; below,
 * within 4 LSB of UQ4.28 + 0.1 %); the Palmgren branch (nu n vs 2000) may differ only within
 * 1e-5 relative of the switch; results >= 16 N m must report RATTLE_ERR_OVERFLOW.
 * Also: viscosity (UQ16.16 where it fits) and the cache's staleness against its bound.
 * Prints max and p99 of every error. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "rattle/advanced/drag.h"
#include "rattle_ref/ref_drag.h"

#define N_CASES 200000

static uint64_t rng = 0x9E3779B97F4A7C15ull;

static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1.0p-53;
}

static double uni(double lo, double hi)
{
    return lo + (hi - lo) * urand();
}

static double logu(double lo, double hi)
{
    return exp(uni(log(lo), log(hi)));
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct stat {
    const char *name;
    double *v;
    size_t n;
} stat_t;

static void stat_add(stat_t *s, double e)
{
    s->v[s->n++] = e;
}

static void stat_print(stat_t *s, double *p99_out, double *max_out)
{
    double p99 = 0.0;
    double mx = 0.0;
    if (s->n > 0u) {
        qsort(s->v, s->n, sizeof(double), cmp);
        p99 = s->v[(size_t)((double)(s->n - 1u) * 0.99)];
        mx = s->v[s->n - 1u];
    }
    printf("%-34s n=%7zu  p99 %.3e  max %.3e\n", s->name, s->n, p99, mx);
    *p99_out = p99;
    *max_out = mx;
}

int main(void)
{
    static double buf_total[N_CASES];
    static double buf_small[N_CASES];
    static double buf_nu[N_CASES];
    static double buf_bear[N_CASES];
    static double buf_churn[N_CASES];
    static double buf_cache[N_CASES];
    stat_t s_total = {"T_drag rel (T >= 1e-4 N m)", buf_total, 0};
    stat_t s_small = {"T_drag abs LSB (T < 1e-4 N m)", buf_small, 0};
    stat_t s_nu = {"viscosity rel (UQ16.16)", buf_nu, 0};
    stat_t s_bear = {"T_bf rel (T_bf >= 1e-4 N m)", buf_bear, 0};
    stat_t s_churn = {"T_ch rel (T_ch >= 1e-4 N m)", buf_churn, 0};
    stat_t s_cache = {"cache staleness / bound", buf_cache, 0};
    int fail = 0;
    long overflow_ok = 0;
    long branch_band = 0;
    const double lsb = ldexp(1.0, -(int)RATTLE_TORQUE_FRAC);
    for (long i = 0; i < N_CASES; i++) {
        rattle_drag_params_t p;
        p.mode = RATTLE_DRAG_MODEL;
        p.t_const = 0u;
        p.f0 = (uint32_t)lround(logu(500.0, 20000.0));
        p.dm = (uint32_t)lround(logu(5000.0, 200000.0));
        p.t1 = (urand() < 0.1) ? 0u : (uint32_t)lround(logu(1.0, 1e6));
        p.density = (uint32_t)lround(uni(600000.0, 1200000.0));
        p.area = (uint32_t)lround(logu(10.0, 200000.0));
        p.diameter = (uint32_t)lround(logu(10000.0, 400000.0));
        double dmax = p.diameter < 300000u ? (double)p.diameter : 300000.0;
        p.depth = (urand() < 0.05) ? 0u : (uint32_t)lround(uni(1.0, dmax));
        p.volume = (uint32_t)lround(logu(1e4, 2e9));
        p.radius = (uint32_t)lround(logu(5000.0, 200000.0));
        rattle_oil_params_t oil;
        double nu40 = logu(10.0, 1000.0);
        double nu100 = nu40 * logu(0.05, 0.25);
        if (nu100 < 1.0) {
            nu100 = 1.0;
        }
        oil.nu40 = (uint32_t)lround(nu40 * 1000.0);
        oil.nu100 = (uint32_t)lround(nu100 * 1000.0);
        rattle_q16_t temp = (rattle_q16_t)lround(uni(-20.0, 120.0) * 65536.0);
        rattle_q16_t w = (urand() < 0.02) ? 0 : (rattle_q16_t)lround(logu(0.1, 2000.0) * 65536.0);
        double wd = (double)w / 65536.0;
        double td = (double)temp / 65536.0;

        rattle_ref_drag_t rp;
        rattle_ref_oil_t ro;
        rattle_ref_drag_from_params(&p, &rp);
        rattle_ref_oil_from_params(&oil, &ro);
        rattle_ref_drag_out_t r;
        rattle_ref_drag_torque(&rp, &ro, wd, td, &r);
        rattle_drag_out_t o;
        rattle_err_t e = rattle_drag_torque(&p, &oil, w, temp, &o);

        rattle_visc_t nu;
        rattle_err_t ev = rattle_oil_viscosity(&oil, temp, &nu);
        if (r.nu < 65535.0) {
            if (ev != RATTLE_OK) {
                printf("FAIL case %ld: viscosity %s for nu %.3f\n", i, rattle_err_str(ev), r.nu);
                fail = 1;
            } else {
                stat_add(&s_nu, fabs((double)nu / 65536.0 - r.nu) / r.nu);
            }
        } else if (r.nu > 65536.5 && ev != RATTLE_ERR_OVERFLOW) {
            printf("FAIL case %ld: viscosity %.1f should overflow UQ16.16\n", i, r.nu);
            fail = 1;
        }

        int near_branch = r.nu_n > 0.0 && fabs(log(r.nu_n / 2000.0)) < 1e-5;
        if (r.total >= 16.0 * (1.0 - 1e-5) || r.bearing >= 16.0 * (1.0 - 1e-5) ||
            r.churn >= 16.0 * (1.0 - 1e-5)) {
            if (r.total > 16.0 * (1.0 + 1e-5) && e != RATTLE_ERR_OVERFLOW) {
                printf("FAIL case %ld: T_ref %.3f N m >= 16 but %s\n", i, r.total,
                       rattle_err_str(e));
                fail = 1;
            }
            overflow_ok++;
            continue;
        }
        if (e != RATTLE_OK) {
            printf("FAIL case %ld: %s for T_ref %.6g N m\n", i, rattle_err_str(e), r.total);
            fail = 1;
            continue;
        }
        if (near_branch) {
            branch_band++;
            continue;
        }
        double t = (double)o.total * lsb;
        if (r.total >= 1e-4) {
            stat_add(&s_total, fabs(t - r.total) / r.total);
        } else {
            double err = fabs(t - r.total);
            stat_add(&s_small, err / lsb);
            if (err > 4.0 * lsb + 1e-3 * r.total) {
                printf("FAIL case %ld: small T %.6g vs %.6g\n", i, t, r.total);
                fail = 1;
            }
        }
        if (r.bearing >= 1e-4) {
            stat_add(&s_bear, fabs((double)o.bearing * lsb - r.bearing) / r.bearing);
        }
        if (r.churn >= 1e-4) {
            stat_add(&s_churn, fabs((double)o.churn * lsb - r.churn) / r.churn);
        }
        if (wd == 0.0 && o.churn != 0u) {
            printf("FAIL case %ld: churning at w = 0\n", i);
            fail = 1;
        }

        /* cache: a first evaluation at (w, temp), then a query moved by up to one step */
        if (i % 4 == 0 && wd > 1.0) {
            rattle_drag_cache_t c;
            rattle_drag_cache_init(&c, RATTLE_DRAG_CACHE_SPEED_STEP, RATTLE_DRAG_CACHE_TEMP_STEP);
            rattle_drag_out_t co;
            rattle_drag_torque_cached(&p, &oil, &c, w, temp, &co);
            rattle_q16_t dw = (rattle_q16_t)lround(uni(-1.0, 1.0) * RATTLE_DRAG_CACHE_SPEED_STEP);
            rattle_q16_t dt = (rattle_q16_t)lround(uni(-1.0, 1.0) * RATTLE_DRAG_CACHE_TEMP_STEP);
            rattle_q16_t w2 = w + dw;
            rattle_q16_t t2 = temp + dt;
            if (w2 <= RATTLE_DRAG_SPEED_MAX && t2 >= RATTLE_OIL_TEMP_MIN &&
                t2 <= RATTLE_OIL_TEMP_MAX) {
                rattle_drag_torque_cached(&p, &oil, &c, w2, t2, &co);
                rattle_drag_out_t fr;
                if (c.evaluations == 1u && rattle_drag_torque(&p, &oil, w2, t2, &fr) == RATTLE_OK) {
                    rattle_ref_drag_out_t r2;
                    rattle_ref_drag_torque(&rp, &ro, (double)w2 / 65536.0, (double)t2 / 65536.0,
                                           &r2);
                    /* bound: T ~ w^(2/3) nu^(2/3) at most, plus the fixed-point error of
                     * two evaluations (2 x 5e-5), plus the Palmgren step (160 vs 2000^(2/3))
                     * if the two points straddle nu n = 2000 */
                    int straddle = (r.nu_n >= 2000.0) != (r2.nu_n >= 2000.0);
                    double bound = (2.0 / 3.0) * fabs(log((double)w2 / (double)w)) +
                                   (2.0 / 3.0) * fabs(log(r2.nu / r.nu)) + 1e-4 +
                                   (straddle ? log(160.0 / pow(2000.0, 2.0 / 3.0)) : 0.0);
                    double stale = fabs(log((double)co.total / (double)fr.total));
                    stat_add(&s_cache, stale / bound);
                    if (stale > bound) {
                        printf("FAIL case %ld: cache staleness %.3e > bound %.3e\n", i, stale,
                               bound);
                        fail = 1;
                    }
                }
            }
        }
    }
    double p99;
    double mx;
    printf("drag accuracy: %d random cases; %ld at/over 16 N m (overflow reported), %ld within "
           "1e-5 of the Palmgren switch\n",
           N_CASES, overflow_ok, branch_band);
    stat_print(&s_total, &p99, &mx);
    if (p99 > 1e-3 || mx > 5e-3) {
        printf("FAIL: T_drag budget 0.1 %% p99 / 0.5 %% max exceeded\n");
        fail = 1;
    }
    if (s_total.n < N_CASES / 2) {
        printf("FAIL: too few cases in the budget (%zu)\n", s_total.n);
        fail = 1;
    }
    stat_print(&s_small, &p99, &mx);
    stat_print(&s_bear, &p99, &mx);
    if (mx > 5e-3) {
        fail = 1;
    }
    stat_print(&s_churn, &p99, &mx);
    if (mx > 5e-3) {
        fail = 1;
    }
    stat_print(&s_nu, &p99, &mx);
    if (mx > 1e-4) {
        printf("FAIL: viscosity above 1e-4 relative\n");
        fail = 1;
    }
    stat_print(&s_cache, &p99, &mx);
    printf("%s\n", fail ? "DRAG ACCURACY FAILED" : "drag accuracy within budget");
    return fail;
}
