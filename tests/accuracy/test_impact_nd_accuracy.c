/* The dimensionless free-flight solver and the RMS factor, over a domain wider than the
 * physical envelope (fixed seed):
 *  1. the double reference against a brute-force scan of the lead d(psi) (step 1e-3, bisection):
 *     validates the algorithm itself (closed-form cycle count, brackets);
 *  2. the fixed-point solver against the reference: 100 000 cases, eps = 1 - rho log-uniform in
 *     [1e-6, 1) and near 1, beta log-uniform in [1e-5, 1e6];
 *  3. g_exact (closed form) against Simpson integration, and the paper's g(zeta) against g_exact.
 * Budgets: v_d / V within 1e-3 at p99 and 5e-3 at worst, class identical outside |margin| <= 1e-6
 * (reference vs brute force: 1e-6 relative). */
#include <math.h>
#include <stdio.h>

#include "acc_stats.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/impact.h"
#include "rattle_ref/ref_gear.h"
#include "rattle_ref/ref_impact.h"

#define N_BRUTE 4000
#define N_FIXED 100000

static void sample(unsigned long long *s, double *eps, double *beta)
{
    *eps = pow(10.0, -6.0 * acc_urand(s));
    if (acc_urand(s) < 0.3) {
        *eps = 1.0 - pow(10.0, -6.0 * acc_urand(s));
    }
    *beta = pow(10.0, -5.0 + 11.0 * acc_urand(s));
}

int main(void)
{
    int fails = 0;
    unsigned long long seed = 4242ULL;
    /* 1. reference vs brute force */
    acc_stat_t sb;
    acc_init(&sb, "ref vs brute: v_d/V", "rel", N_BRUTE, 1e-6, 1e-6);
    long bmis = 0, bcmp = 0;
    for (int i = 0; i < N_BRUTE; i++) {
        double eps;
        double beta;
        sample(&seed, &eps, &beta);
        rattle_ref_impact_nd_t a;
        rattle_ref_impact_nd_t b;
        rattle_ref_impact_solve_nd(eps, beta, &a);
        if (a.psi > 400.0 || a.psi < 0.02) {
            continue; /* scan cost / step resolution */
        }
        rattle_ref_impact_brute_nd(eps, beta, 1e-3, a.psi * 1.5 + 10.0, &b);
        bcmp++;
        if (!a.ok || a.klass != b.klass) {
            if (fabs(a.margin) > 1e-6) {
                bmis++;
                printf("brute mismatch eps %.9g beta %.9g ref class %d brute %d\n", eps, beta,
                       a.klass, b.klass);
            }
            continue;
        }
        acc_add(&sb, fabs(a.u - b.u) / fabs(b.u));
    }
    printf("reference vs brute force: %ld cases compared, class mismatches %ld\n", bcmp, bmis);
    fails += acc_report(&sb) + (bmis != 0);

    /* 2. fixed vs reference */
    acc_stat_t sf;
    acc_init(&sf, "fixed vs ref: v_d/V", "rel", N_FIXED, 1e-3, 5e-3);
    long cmis = 0, errs = 0, iters = 0, maxit = 0, r1 = 0, r2 = 0;
    for (int i = 0; i < N_FIXED; i++) {
        double eps;
        double beta;
        sample(&seed, &eps, &beta);
        uint64_t e62 = (uint64_t)llround(ldexp(eps, 62));
        uint64_t b40 = (uint64_t)llround(fmin(ldexp(beta, 40), 9.2e18));
        double epsq = ldexp((double)e62, -62);
        double betaq = ldexp((double)b40, -40);
        rattle_ref_impact_nd_t r;
        rattle_ref_impact_solve_nd(epsq, betaq, &r);
        rattle_impact_nd_t f;
        rattle_err_t err = rattle_impact_solve_nd(e62, b40, &f);
        if (err != RATTLE_OK) {
            errs++;
            if (errs <= 5) {
                printf("solver error %s eps %.9g beta %.9g\n", rattle_err_str(err), epsq, betaq);
            }
            continue;
        }
        iters += f.iterations;
        if (f.iterations > maxit) {
            maxit = f.iterations;
        }
        if (f.regime == 1) {
            r1++;
        } else {
            r2++;
        }
        if ((int)f.klass != r.klass) {
            if (fabs(r.margin) > 1e-6) {
                cmis++;
                if (cmis <= 5) {
                    printf("class mismatch eps %.9g beta %.9g margin %.3g\n", epsq, betaq,
                           r.margin);
                }
            }
            continue;
        }
        double u = exp2((double)f.log2_u / 16777216.0);
        acc_add(&sf, fabs(u / r.u - 1.0));
    }
    printf("fixed vs reference: %d cases (regime I %ld, II %ld), class mismatches %ld, errors %ld, "
           "iterations mean %.1f max %ld\n",
           N_FIXED, r1, r2, cmis, errs, (double)iters / (double)(r1 + r2), maxit);
    fails += acc_report(&sf) + (cmis != 0) + (errs != 0);

    /* 3. RMS factor */
    double max_num = 0.0;
    double max_fix_e = 0.0;
    double max_fix_a = 0.0;
    double max_diff = 0.0;
    double at_diff = 0.0;
    for (uint32_t zu = RATTLE_GEAR_ZETA_MIN; zu <= RATTLE_GEAR_ZETA_MAX; zu += 1000u) {
        double z = (double)zu * 1e-6;
        double ge = rattle_ref_g_exact(z);
        double gn = rattle_ref_g_numeric(z, 20000);
        double ga = rattle_ref_g_approx(z);
        max_num = fmax(max_num, fabs(ge / gn - 1.0));
        uint32_t fe;
        uint32_t fa;
        (void)rattle_gear_g_exact(zu, &fe);
        (void)rattle_gear_g_approx(zu, &fa);
        max_fix_e = fmax(max_fix_e, fabs(ldexp((double)fe, -30) / ge - 1.0));
        max_fix_a = fmax(max_fix_a, fabs(ldexp((double)fa, -30) / ga - 1.0));
        if (fabs(ga / ge - 1.0) > max_diff) {
            max_diff = fabs(ga / ge - 1.0);
            at_diff = z;
        }
    }
    printf("g_exact closed form vs Simpson (20000 intervals): max rel %.3e\n", max_num);
    printf("g fixed vs ref: exact max rel %.3e, approx max rel %.3e\n", max_fix_e, max_fix_a);
    printf("paper g(zeta) vs exact: max rel difference %.3e at zeta = %.3f (g %.6f vs %.6f)\n",
           max_diff, at_diff, rattle_ref_g_approx(at_diff), rattle_ref_g_exact(at_diff));
    printf("paper g vs exact at zeta = 0.06 (Table 1): %.4e\n",
           rattle_ref_g_approx(0.06) / rattle_ref_g_exact(0.06) - 1.0);
    if (max_num > 1e-9 || max_fix_e > 1e-8 || max_fix_a > 1e-8) {
        fails++;
    }
    printf("%s\n", fails ? "FAIL" : "PASS");
    return fails ? 1 : 0;
}
