/* Study of the rebound table's grid (docs/physics.md section 3, "What limits the table"): for
 * every point of a fidelity CSV (`rattle-sim fidelity ... --csv FILE`), interpolate the double
 * orbit's correction ratio u / sqrt(2 (1 - rho) beta) multilinearly between the nodes of a
 * candidate grid (the orbit computed at each corner, as the table generator does) and compare the
 * resulting RMS with the simulated truth:
 *   RMS_grid = rms_ref * ratio_grid / ratio_point   (rms_ref: the double orbit at the point)
 * The window factor is taken from the point, so this isolates the impact speed's interpolation.
 * Usage: grid_study FILE GRID, GRID letters (combinable; default the committed table's grid):
 *   k  log2 kappa in steps of 1/2 (table: 1)      q  log2 kappa in steps of 1/4
 *   z  zeta on a log grid 0.01 * 2^(j/2) and 0.2   (table: 0.01 + 0.019 j)
 *   b  log2 beta in steps of 1/4 (table: 1/2)     B  log2 beta in steps of 1/8
 *   r  sqrt(rho) nodes 0, 0.025, 0.05, 0.075 below 0.1 (table: 0, 0.1, ...)
 *   Z  zeta exact (not interpolated)              K  kappa exact: a per-pair table's best case
 * Prints the share of points within 10 % and the largest error. About 2 min per 400 points on
 * one core for a 4-D grid (16 orbits per point), a quarter of that with Z and K.
 * It also prints the library's own error (the CSV's rms_rebound against the truth) split by the
 * largest cv (period-to-period spread of the dominant impact speed) of the grid's corner orbits:
 * the points a per-node "irregular orbit" flag of the table would mark as uncertain. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rattle_ref/ref_rebound.h"

#define AX_MAX 128

typedef struct {
    double n[AX_MAX];
    int m;
    int exact;
} axis_t;

static double ratio_cv(double rho, double beta, double zeta, double kappa, double *cv)
{
    rattle_ref_rebound_nd_t o;
    rattle_ref_rebound_nd_contact(rho < 1e-6 ? 1e-6 : rho, beta, zeta, kappa,
                                  RATTLE_REF_REBOUND_SETTLE, RATTLE_REF_REBOUND_PERIODS, &o);
    *cv = o.cv;
    return o.u / sqrt(2.0 * (1.0 - rho) * beta);
}

static double ratio(double rho, double beta, double zeta, double kappa)
{
    double cv;
    return ratio_cv(rho, beta, zeta, kappa, &cv);
}

#define N_CV 4
static const double cv_thr[N_CV] = {0.02, 0.05, 0.1, 0.15};

static void uniform(axis_t *a, double lo, double hi, double step)
{
    a->m = 0;
    a->exact = 0;
    for (int j = 0; a->m < AX_MAX && lo + j * step <= hi + 1e-9; j++) {
        a->n[a->m++] = lo + j * step;
    }
}

/* node index i and fraction f of x on the axis (clamped to its ends) */
static void locate(const axis_t *a, double x, int *i, double *f)
{
    if (x <= a->n[0]) {
        *i = 0;
        *f = 0.0;
    } else if (x >= a->n[a->m - 1]) {
        *i = a->m - 2;
        *f = 1.0;
    } else {
        int k = 0;
        while (a->n[k + 1] < x) {
            k++;
        }
        *i = k;
        *f = (x - a->n[k]) / (a->n[k + 1] - a->n[k]);
    }
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: grid_study FIDELITY.csv GRID (letters kqzbBrZK, or -)\n");
        return 2;
    }
    const char *g = argv[2];
    axis_t ax[4]; /* sqrt rho, log2 beta, zeta, log2 kappa */
    ax[0].m = 0;
    ax[0].exact = 0;
    if (strchr(g, 'r') != NULL) {
        for (int i = 0; i < 4; i++) {
            ax[0].n[ax[0].m++] = 0.025 * i;
        }
        for (int i = 1; i <= 9; i++) {
            ax[0].n[ax[0].m++] = 0.1 * i;
        }
    } else {
        for (int i = 0; i <= 9; i++) {
            ax[0].n[ax[0].m++] = 0.1 * i;
        }
    }
    ax[0].n[ax[0].m++] = 0.95;
    ax[0].n[ax[0].m++] = 0.975;
    ax[0].n[ax[0].m++] = sqrt(0.99);
    uniform(&ax[1], -9.0, 2.0, strchr(g, 'B') ? 0.125 : (strchr(g, 'b') ? 0.25 : 0.5));
    uniform(&ax[2], 0.01, 0.2, 0.019);
    if (strchr(g, 'z') != NULL) {
        ax[2].m = 0;
        for (int j = 0; j <= 8; j++) {
            ax[2].n[ax[2].m++] = 0.01 * pow(2.0, j / 2.0);
        }
        ax[2].n[ax[2].m++] = 0.2;
    }
    uniform(&ax[3], 2.0, 10.0, strchr(g, 'q') ? 0.25 : (strchr(g, 'k') ? 0.5 : 1.0));
    ax[2].exact = strchr(g, 'Z') != NULL;
    ax[3].exact = strchr(g, 'K') != NULL;
    FILE *f = fopen(argv[1], "r");
    char line[4096];
    if (f == NULL || fgets(line, sizeof line, f) == NULL) {
        fprintf(stderr, "grid_study: cannot read %s\n", argv[1]);
        return 1;
    }
    int n = 0, within = 0;
    double worst = 0.0;
    int flagged[N_CV] = {0}, ok_within[N_CV] = {0};
    double ok_worst[N_CV] = {0.0};
    while (fgets(line, sizeof line, f) != NULL) {
        double v[40];
        int c = 0;
        char *p = line;
        while (c < 40) {
            v[c++] = strtod(p, &p);
            if (*p != ',') {
                break;
            }
            p++;
        }
        if (c < 25) {
            continue;
        }
        /* columns of host-sim/fidelity.c's CSV */
        const double zeta = v[3], rms_sim = v[8], rms_lib = v[13], rms_ref = v[19], beta = v[21],
                     rho = v[22], contact = v[24];
        if (!(rms_sim > 0.0) || !(rms_ref > 0.0) || !(rho < 1.0)) {
            continue;
        }
        const double kappa = 1.0 / (2.0 * contact * sqrt(1.0 - zeta * zeta));
        const double x[4] = {sqrt(rho), log2(beta), zeta, log2(kappa)};
        int id[4];
        double fr[4];
        for (int d = 0; d < 4; d++) {
            if (ax[d].exact) {
                id[d] = -1;
                fr[d] = 0.0;
            } else {
                locate(&ax[d], x[d], &id[d], &fr[d]);
            }
        }
        double acc = 0.0, cv_max = 0.0;
        for (int corner = 0; corner < 16; corner++) {
            double w = 1.0, y[4];
            int skip = 0;
            for (int d = 0; d < 4; d++) {
                const int bit = (corner >> d) & 1;
                if (id[d] < 0) {
                    skip |= bit;
                    y[d] = x[d];
                } else {
                    w *= bit ? fr[d] : 1.0 - fr[d];
                    y[d] = ax[d].n[id[d] + bit];
                }
            }
            if (!skip && w > 0.0) {
                double cv;
                acc += w * ratio_cv(y[0] * y[0], pow(2.0, y[1]), y[2], pow(2.0, y[3]), &cv);
                cv_max = cv > cv_max ? cv : cv_max;
            }
        }
        const double err = fabs(rms_ref / rms_sim * acc / ratio(rho, beta, zeta, kappa) - 1.0);
        n++;
        within += err <= 0.1;
        worst = err > worst ? err : worst;
        const double err_lib = fabs(rms_lib / rms_sim - 1.0);
        for (int t = 0; t < N_CV; t++) {
            if (cv_max > cv_thr[t]) {
                flagged[t]++;
            } else {
                ok_within[t] += err_lib <= 0.1;
                ok_worst[t] = err_lib > ok_worst[t] ? err_lib : ok_worst[t];
            }
        }
    }
    fclose(f);
    printf("grid %s: %d points, within 10 %% %.1f %%, max %.1f %%\n", g, n,
           n ? 100.0 * within / n : 0.0, 100.0 * worst);
    for (int t = 0; t < N_CV; t++) {
        const int ok = n - flagged[t];
        printf("library, points whose corner orbits all have cv <= %.2f: %d (%.1f %% flagged "
               "otherwise), within 10 %% %.1f %%, max %.1f %%\n",
               cv_thr[t], ok, n ? 100.0 * flagged[t] / n : 0.0,
               ok ? 100.0 * ok_within[t] / ok : 0.0, 100.0 * ok_worst[t]);
    }
    return 0;
}
