/* rattle-sim fidelity: the library's severity against the simulated truth over random operating
 * points of the envelope (docs/physics.md, "Fidelity"). Each point is simulated with the pair
 * simulator (pair.h, truth.h: kinematic drive of one order, constant drag) and evaluated with the
 * library through the daemon's per-pair path (rattle_gear_coef_init + rattle_report_update,
 * lib_models.c) for the rebound model (the default) and the paper model, and by the rebound
 * model's double reference (ref/ref_rebound.c: the orbit itself, without the table). Each point
 * is simulated a second time from a start shifted by FID_DPHASE; where that moves the truth (small
 * zeta: chaotic transients and coexisting orbits, docs/physics.md), the truth is the mean over
 * FID_STARTS starts and the point is counted as start-sensitive. Points are split over --jobs
 * forked workers. Prints the error distributions of the RMS, of v_d and of
 * RMS / v_d separately, the class agreement on steady points, with --worst N the N worst points
 * of the rebound model with their dimensionless numbers, and with --min-within10 / --max-error /
 * --min-class asserts bounds on the library's rebound model. The rebound model's reports carry
 * RATTLE_REPORT_S_UNCERTAIN where the table cell holds an irregular orbit (docs/physics.md): its
 * RMS error is also printed split into the certain and the uncertain points, with how the flag
 * relates to the simulated orbit (steady, cv), and --min-within10-certain / --max-error-certain /
 * --max-flagged assert the certain points' bounds and the share of flagged points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commands.h"
#include "lib_models.h"
#include "plant_setup.h"
#include "rattle_ref/ref_rebound.h"
#include "sensor.h"
#include "truth.h"

#define FID_PI 3.14159265358979323846
#define FID_MODELS                                                                                 \
    3             /* [0] rebound (default), [1] paper: the library; [2] rebound double reference */
#define FID_LIB 2 /* models evaluated by the library */
/* A point is start-sensitive when the drive phase shifted by FID_DPHASE (an initial-condition
 * change, not a parameter change) moves the simulated v_d or RMS by more than FID_SENS; its truth
 * is then the mean over FID_STARTS starts (phase j FID_DPHASE, j = 0 .. FID_STARTS - 1) */
#define FID_DPHASE 1e-4
#define FID_SENS   0.02
#define FID_STARTS 8

typedef struct fid_point {
    double b, k, iw, zeta, wm, dw, torque, order;
} fid_point_t;

typedef struct fid_result {
    fid_point_t pt;
    double rms_sim, vd_sim, vd_cv; /* the truth: one start, or the mean over FID_STARTS starts */
    double rms_one, vd_one;        /* the single start's truth (drive phase 0) */
    double vd_lo, vd_hi;           /* range of v_d over the starts (equal to vd_one if one) */
    int sensitive;                 /* 1 if a start perturbed by 1e-6 rad changed the truth */
    double beta, rho, e, contact;  /* 2 b Omega / V, a_w / A, restitution, contact / period */
    int cls_sim, stable;
    double rms[FID_MODELS], vd[FID_MODELS];
    int cls[FID_MODELS];
    int uncertain; /* the rebound model's report has RATTLE_REPORT_S_UNCERTAIN */
    int ok;
} fid_result_t;

static double log_uniform(sim_rng_t *r, double lo, double hi)
{
    return exp(log(lo) + sim_rng_uniform(r) * (log(hi) - log(lo)));
}

/* Draw the points: half backlash, k, I_w, drag log-uniform; zeta, omega_m, dw uniform; the order
 * uniform over 1.5, 2, ..., 6 (the monitor takes half-integer orders); rattling points only
 * (A > a_w with the pair's base radii). Returns the number of draws rejected as non-rattling. */
static unsigned long fid_draw(const sim_pair_cfg_t *base, unsigned long seed, unsigned n,
                              fid_point_t *pts)
{
    sim_rng_t r;
    sim_rng_seed(&r, seed);
    unsigned long rejected = 0;
    for (unsigned i = 0; i < n;) {
        fid_point_t p;
        p.b = log_uniform(&r, 20e-6, 200e-6);
        p.k = log_uniform(&r, 5e7, 5e8);
        p.iw = log_uniform(&r, 0.3e-3, 5e-3);
        p.zeta = 0.01 + 0.19 * sim_rng_uniform(&r);
        p.wm = 60.0 + 90.0 * sim_rng_uniform(&r);
        p.dw = 3.0 + 27.0 * sim_rng_uniform(&r);
        p.torque = log_uniform(&r, 0.01, 0.3);
        p.order = 1.5 + 0.5 * floor(10.0 * sim_rng_uniform(&r));
        double a = base->rb_pinion * base->pinion_ratio * p.dw * p.order * p.wm;
        double aw = base->rb_wheel * p.torque / p.iw;
        if (a > aw) {
            pts[i++] = p;
        } else {
            rejected++;
        }
    }
    return rejected;
}

/* One simulation of the pair c from the start at drive phase `phase` (rad): settle + periods
 * excitation periods of length T, the truth of the last `periods`. */
static bool fid_sim(sim_plant_t *pl, const sim_pair_cfg_t *c, double T, double settle,
                    double periods, double phase, sim_truth_t *tr)
{
    pl->drive.phase[0] = phase;
    sim_pair_t sp;
    if (!sim_pair_init(&sp, c, &pl->drive, NULL, 0.0)) {
        return false;
    }
    sim_run_opts_t o;
    memset(&o, 0, sizeof o);
    o.t_steady = settle * T;
    o.t_end = (settle + periods) * T;
    bool ok = sim_run_pair(&sp, &o, tr);
    pl->drive.phase[0] = 0.0;
    return ok;
}

static void fid_eval(sim_plant_t *pl, const fid_point_t *p, double settle, double periods,
                     fid_result_t *out)
{
    memset(out, 0, sizeof(*out));
    out->pt = *p;
    sim_pair_cfg_t c = pl->cfg[0];
    c.half_backlash = p->b;
    c.stiffness = p->k;
    c.inertia_w = p->iw;
    c.zeta = p->zeta;
    c.drag = NULL;
    c.drag_ctx = NULL;
    c.drag_torque = p->torque;
    c.damping_always = false;
    pl->drive.omega_m = p->wm;
    pl->drive.n = 1;
    pl->drive.order[0] = p->order;
    pl->drive.amp[0] = p->dw;
    pl->drive.phase[0] = 0.0;
    pl->drive.prof_t = NULL;
    pl->drive.prof_n = 0;
    double T = 2.0 * FID_PI / (p->order * p->wm);
    sim_truth_t tr;
    if (!fid_sim(pl, &c, T, settle, periods, 0.0, &tr)) {
        return;
    }
    out->rms_sim = tr.rms_first;
    out->vd_sim = tr.vd_mean;
    out->vd_cv = tr.vd_cv;
    out->cls_sim = tr.regime;
    out->stable = tr.stable;
    out->rms_one = tr.rms_first;
    out->vd_one = tr.vd_mean;
    out->vd_lo = tr.vd_mean;
    out->vd_hi = tr.vd_mean;
    /* the same point from a start shifted by FID_DPHASE: if the truth moves, average the starts */
    sim_truth_t t1;
    if (!fid_sim(pl, &c, T, settle, periods, FID_DPHASE, &t1)) {
        return;
    }
    if (fabs(t1.vd_mean - tr.vd_mean) > FID_SENS * tr.vd_mean ||
        fabs(t1.rms_first - tr.rms_first) > FID_SENS * tr.rms_first) {
        out->sensitive = 1;
        double srms = tr.rms_first + t1.rms_first;
        double svd = tr.vd_mean + t1.vd_mean;
        out->vd_lo = fmin(tr.vd_mean, t1.vd_mean);
        out->vd_hi = fmax(tr.vd_mean, t1.vd_mean);
        for (int j = 2; j < FID_STARTS; j++) {
            if (!fid_sim(pl, &c, T, settle, periods, j * FID_DPHASE, &t1)) {
                return;
            }
            srms += t1.rms_first;
            svd += t1.vd_mean;
            out->vd_lo = fmin(out->vd_lo, t1.vd_mean);
            out->vd_hi = fmax(out->vd_hi, t1.vd_mean);
        }
        out->rms_sim = srms / FID_STARTS;
        out->vd_sim = svd / FID_STARTS;
    }
    static const int models[FID_LIB] = {RATTLE_IMPACT_REBOUND, RATTLE_IMPACT_PAPER};
    char err[256];
    for (int m = 0; m < FID_LIB; m++) {
        sim_lib_eval_t le;
        if (!sim_lib_eval(pl, 0, &c, p->wm, p->dw, models[m], &le, err, sizeof err)) {
            fprintf(stderr, "rattle-sim fidelity: %s\n", err);
            return;
        }
        out->rms[m] = le.rms;
        out->vd[m] = le.v_d;
        out->cls[m] = le.cls;
        if (m == 0) {
            out->uncertain = le.uncertain;
        } else if (le.uncertain) {
            fprintf(stderr, "rattle-sim fidelity: the paper model's report is flagged uncertain\n");
            return;
        }
    }
    /* the double reference's orbit at the same point (no table), and the point's numbers */
    double om = p->order * p->wm;
    double v = c.rb_pinion * c.pinion_ratio * p->dw;
    double aw = c.rb_wheel * p->torque / p->iw;
    double wn = c.rb_wheel * sqrt(p->k / p->iw);
    rattle_ref_rebound_t rr;
    rattle_ref_rebound_eval(v, om, aw, p->b, p->zeta, wn, &rr);
    out->rms[2] = rr.rms;
    out->vd[2] = rr.v_d;
    out->cls[2] = rr.klass;
    out->beta = 2.0 * p->b * om / v;
    out->rho = aw / (v * om);
    out->e = rattle_ref_restitution(p->zeta);
    out->contact = om / (2.0 * wn * sqrt(1.0 - p->zeta * p->zeta));
    out->ok = 1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct fid_dist {
    double median, p90, p99, max, within10, within20;
} fid_dist_t;

/* Distribution of |e| over n values (sorted in place). */
static fid_dist_t fid_stats(double *e, unsigned n)
{
    fid_dist_t d = {0, 0, 0, 0, 0, 0};
    if (n == 0) {
        return d;
    }
    unsigned w10 = 0;
    unsigned w20 = 0;
    for (unsigned i = 0; i < n; i++) {
        e[i] = fabs(e[i]);
        w10 += e[i] <= 0.10;
        w20 += e[i] <= 0.20;
    }
    qsort(e, n, sizeof(double), cmp_double);
    d.median = e[n / 2];
    d.p90 = e[(unsigned)(0.90 * (n - 1) + 0.5)];
    d.p99 = e[(unsigned)(0.99 * (n - 1) + 0.5)];
    d.max = e[n - 1];
    d.within10 = (double)w10 / n;
    d.within20 = (double)w20 / n;
    return d;
}

static void fid_print(const char *what, fid_dist_t d)
{
    printf("  %-28s median %5.1f %%  p90 %5.1f %%  p99 %5.1f %%  max %5.1f %%  within 10 %% "
           "%5.1f %%  within 20 %% %5.1f %%\n",
           what, 100 * d.median, 100 * d.p90, 100 * d.p99, 100 * d.max, 100 * d.within10,
           100 * d.within20);
}

/* The `count` points of largest |RMS error| of the rebound model, with their dimensionless numbers.
 */
static void fid_worst(const fid_result_t *res, unsigned n, unsigned count)
{
    if (count == 0) {
        return;
    }
    unsigned *idx = calloc(n, sizeof *idx);
    unsigned k = 0;
    for (unsigned i = 0; idx != NULL && i < n; i++) {
        if (res[i].ok && res[i].rms_sim > 0.0 && res[i].vd_sim > 0.0 && res[i].vd[0] > 0.0) {
            idx[k++] = i;
        }
    }
    /* selection of the largest errors (count is small) */
    printf("worst %u points of the rebound model (error = model / simulated - 1; contact = "
           "pi / omega_d in excitation periods; cv = simulated period-to-period spread of v_d):\n",
           count < k ? count : k);
    printf("  %8s %8s %8s %8s | %8s %7s %6s %7s %6s %6s %5s %4s\n", "RMS", "v_d", "RMS/v_d",
           "dbl v_d", "beta", "rho", "e", "contact", "cv", "steady", "sens", "flag");
    for (unsigned j = 0; j < count && j < k; j++) {
        unsigned best = j;
        for (unsigned i = j + 1; i < k; i++) {
            const fid_result_t *a = &res[idx[i]];
            const fid_result_t *b = &res[idx[best]];
            if (fabs(a->rms[0] / a->rms_sim - 1.0) > fabs(b->rms[0] / b->rms_sim - 1.0)) {
                best = i;
            }
        }
        unsigned t = idx[j];
        idx[j] = idx[best];
        idx[best] = t;
        const fid_result_t *r = &res[idx[j]];
        printf(
            "  %+7.1f%% %+7.1f%% %+7.1f%% %+7.1f%% | %8.4f %7.4f %6.3f %7.4f %6.3f %6d %5d %4d\n",
            100 * (r->rms[0] / r->rms_sim - 1.0), 100 * (r->vd[0] / r->vd_sim - 1.0),
            100 * ((r->rms[0] / r->vd[0]) / (r->rms_sim / r->vd_sim) - 1.0),
            100 * (r->vd[2] / r->vd_sim - 1.0), r->beta, r->rho, r->e, r->contact, r->vd_cv,
            r->stable, r->sensitive, r->uncertain);
    }
    free(idx);
}

/* The rebound model's RMS error split by its report's uncertain flag (all points, certain,
 * uncertain), and how the flag relates to the simulated orbit: per group the steady points, the
 * median simulated cv and the points whose simulated cv exceeds 0.10 (the table's rule, applied
 * to the truth). Returns the certain points' distribution and the flagged share in *flagged. */
static fid_dist_t fid_split(const fid_result_t *res, unsigned n, double *e, double *flagged)
{
    static const char *names[3] = {"RMS, all", "RMS, certain", "RMS, flagged uncertain"};
    fid_dist_t certain = {0, 0, 0, 0, 0, 0};
    unsigned total = 0;
    unsigned count[3] = {0, 0, 0};
    for (int g = 0; g < 3; g++) {
        unsigned k = 0;
        for (unsigned i = 0; i < n; i++) {
            const fid_result_t *r = &res[i];
            if (!r->ok || !(r->rms_sim > 0.0) || !(r->vd_sim > 0.0) || !(r->vd[0] > 0.0) ||
                (g == 1 && r->uncertain) || (g == 2 && !r->uncertain)) {
                continue;
            }
            e[k++] = r->rms[0] / r->rms_sim - 1.0;
        }
        count[g] = k;
        total = count[0];
        char label[64];
        snprintf(label, sizeof label, "%s (%u, %.1f %%)", names[g], k,
                 total ? 100.0 * k / total : 0.0);
        fid_dist_t d = fid_stats(e, k);
        if (g == 1) {
            certain = d;
        }
        fid_print(label, d);
    }
    *flagged = total ? (double)count[2] / total : 0.0;
    printf("  the flag against the simulated orbit (cv = simulated period-to-period spread of "
           "v_d):\n");
    for (int g = 1; g < 3; g++) {
        unsigned k = 0;
        unsigned steady = 0;
        unsigned irregular = 0;
        for (unsigned i = 0; i < n; i++) {
            const fid_result_t *r = &res[i];
            if (!r->ok || !(r->rms_sim > 0.0) || (r->uncertain != 0) != (g == 2)) {
                continue;
            }
            e[k++] = r->vd_cv;
            steady += (unsigned)r->stable;
            irregular += r->vd_cv > 0.10;
        }
        fid_dist_t d = fid_stats(e, k);
        printf("    %-10s %3u points: steady %3u (%5.1f %%), simulated cv > 0.10 %3u (%5.1f %%), "
               "median cv %.3f, p90 cv %.3f\n",
               g == 1 ? "certain" : "flagged", k, steady, k ? 100.0 * steady / k : 0.0, irregular,
               k ? 100.0 * irregular / k : 0.0, d.median, d.p90);
    }
    return certain;
}

/* The start-sensitive points: how many, how far their single starts spread, and the rebound
 * model against the single start's truth (drive phase 0) instead of the mean over the starts. */
static void fid_sensitive(const fid_result_t *res, unsigned n, double *e)
{
    unsigned k = 0;
    for (unsigned i = 0; i < n; i++) {
        const fid_result_t *r = &res[i];
        if (r->ok && r->sensitive && r->vd_sim > 0.0) {
            e[k++] = 0.5 * (r->vd_hi - r->vd_lo) / r->vd_sim;
        }
    }
    fid_dist_t d = fid_stats(e, k);
    printf("start-sensitive points (the start shifted by %g rad moves the simulated v_d or RMS by "
           "more than %g %%; their truth is the mean over %d starts): %u of %u; half range of "
           "their v_d over the starts: median %.1f %%, max %.1f %% of the mean\n",
           FID_DPHASE, 100 * FID_SENS, FID_STARTS, k, n, 100 * d.median, 100 * d.max);
    k = 0;
    for (unsigned i = 0; i < n; i++) {
        const fid_result_t *r = &res[i];
        if (r->ok && r->rms_one > 0.0 && r->rms[0] > 0.0) {
            e[k++] = r->rms[0] / r->rms_one - 1.0;
        }
    }
    char label[64];
    snprintf(label, sizeof label, "rebound vs one start (%u)", k);
    fid_print(label, fid_stats(e, k));
}

static int fid_run_workers(sim_plant_t *pl, const fid_point_t *pts, unsigned n, unsigned jobs,
                           double settle, double periods, fid_result_t *res)
{
    int fds[64][2];
    pid_t pids[64];
    for (unsigned j = 0; j < jobs; j++) {
        if (pipe(fds[j]) != 0) {
            perror("rattle-sim fidelity: pipe");
            return 1;
        }
        pids[j] = fork();
        if (pids[j] < 0) {
            perror("rattle-sim fidelity: fork");
            return 1;
        }
        if (pids[j] == 0) {
            close(fds[j][0]);
            for (unsigned i = j; i < n; i += jobs) {
                fid_result_t r;
                fid_eval(pl, &pts[i], settle, periods, &r);
                if (write(fds[j][1], &r, sizeof r) != (ssize_t)sizeof r) {
                    _exit(1);
                }
            }
            _exit(0);
        }
        close(fds[j][1]);
    }
    int rc = 0;
    for (unsigned j = 0; j < jobs; j++) {
        for (unsigned i = j; i < n; i += jobs) {
            size_t got = 0;
            char *dst = (char *)&res[i];
            while (got < sizeof res[i]) {
                ssize_t k = read(fds[j][0], dst + got, sizeof res[i] - got);
                if (k <= 0) {
                    fprintf(stderr, "rattle-sim fidelity: worker %u stopped early\n", j);
                    rc = 1;
                    break;
                }
                got += (size_t)k;
            }
            if (rc != 0) {
                break;
            }
        }
        close(fds[j][0]);
        int st = 0;
        waitpid(pids[j], &st, 0);
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            rc = 1;
        }
    }
    return rc;
}

static bool parse_num(const char *opt, const char *v, double lo, double hi, double *out)
{
    char *end;
    double x = strtod(v, &end);
    if (*end != '\0' || !(x >= lo && x <= hi)) {
        fprintf(stderr, "rattle-sim fidelity: %s: a number in [%g, %g] expected, got '%s'\n", opt,
                lo, hi, v);
        return false;
    }
    *out = x;
    return true;
}

int sim_cmd_fidelity(int argc, char **argv)
{
    double points = 200, seed = 1, jobs = 2, settle = 10, periods = 20;
    double min_within10 = -1.0, max_err = -1.0, min_class = -1.0, worst = 0;
    double min_within10_certain = -1.0, max_err_certain = -1.0, max_flagged = -1.0;
    const char *csv = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        bool ok = true;
        if (i + 1 >= argc && strncmp(a, "--", 2) == 0) {
            fprintf(stderr, "rattle-sim fidelity: %s needs a value\n", a);
            return 2;
        }
        if (strcmp(a, "--points") == 0) {
            ok = parse_num(a, argv[++i], 1, 100000, &points);
        } else if (strcmp(a, "--seed") == 0) {
            ok = parse_num(a, argv[++i], 0, 4294967295.0, &seed);
        } else if (strcmp(a, "--jobs") == 0) {
            ok = parse_num(a, argv[++i], 1, 64, &jobs);
        } else if (strcmp(a, "--settle") == 0) {
            ok = parse_num(a, argv[++i], 1, 100000, &settle);
        } else if (strcmp(a, "--periods") == 0) {
            ok = parse_num(a, argv[++i], 1, 100000, &periods);
        } else if (strcmp(a, "--min-within10") == 0) {
            ok = parse_num(a, argv[++i], 0, 1, &min_within10);
        } else if (strcmp(a, "--max-error") == 0) {
            ok = parse_num(a, argv[++i], 0, 100, &max_err);
        } else if (strcmp(a, "--min-within10-certain") == 0) {
            ok = parse_num(a, argv[++i], 0, 1, &min_within10_certain);
        } else if (strcmp(a, "--max-error-certain") == 0) {
            ok = parse_num(a, argv[++i], 0, 100, &max_err_certain);
        } else if (strcmp(a, "--max-flagged") == 0) {
            ok = parse_num(a, argv[++i], 0, 1, &max_flagged);
        } else if (strcmp(a, "--min-class") == 0) {
            ok = parse_num(a, argv[++i], 0, 1, &min_class);
        } else if (strcmp(a, "--worst") == 0) {
            ok = parse_num(a, argv[++i], 0, 1000, &worst);
        } else if (strcmp(a, "--csv") == 0) {
            csv = argv[++i];
        } else {
            fprintf(stderr, "rattle-sim fidelity: unexpected argument '%s'\n", a);
            return 2;
        }
        if (!ok) {
            return 2;
        }
    }
    sim_plant_t *pl = calloc(1, sizeof *pl);
    char err[1024];
    if (pl == NULL) {
        return 1;
    }
    if (!sim_plant_load(sim_default_scenario(), pl, err, sizeof err)) {
        fprintf(stderr, "rattle-sim: %s\n", err);
        free(pl);
        return 2;
    }
    unsigned n = (unsigned)points;
    fid_point_t *pts = calloc(n, sizeof *pts);
    fid_result_t *res = calloc(n, sizeof *res);
    double *e = calloc(n, sizeof *e);
    int rc = (pts == NULL || res == NULL || e == NULL) ? 1 : 0;
    unsigned long rejected = 0;
    if (rc == 0) {
        rejected = fid_draw(&pl->cfg[0], (unsigned long)seed, n, pts);
        rc = fid_run_workers(pl, pts, n, (unsigned)jobs, settle, periods, res);
    }
    if (rc == 0) {
        printf("fidelity: %u rattling operating points (seed %lu, %lu non-rattling draws "
               "skipped), %g settling + %g measured excitation periods each, %u jobs\n",
               n, (unsigned long)seed, rejected, settle, periods, (unsigned)jobs);
        printf("envelope: b 20-200 um, k_g 5e7-5e8 N/m, I_w 0.3e-3-5e-3 kg m^2 (log-uniform), "
               "zeta 0.01-0.2, omega_m 60-150 rad/s, dw 3-30 rad/s, constant drag 0.01-0.3 N m "
               "(log-uniform), order 1.5-6 (steps of 0.5); Table 1 radii\n");
        printf("library: %s; error = model / simulated - 1 of the first-impact-window RMS\n",
               sim_lib_models_source());
        unsigned bad = 0;
        for (unsigned i = 0; i < n; i++) {
            bad += !res[i].ok || !(res[i].rms_sim > 0.0);
        }
        if (bad > 0) {
            printf("  %u point(s) without a simulated impact or a library value\n", bad);
        }
        static const char *names[FID_MODELS] = {"rebound (default)", "paper",
                                                "rebound double reference (orbit, no table)"};
        fid_dist_t rms_d[FID_MODELS];
        unsigned steady = 0;
        unsigned agree[FID_MODELS] = {0, 0, 0};
        for (unsigned i = 0; i < n; i++) {
            if (res[i].ok && res[i].stable) {
                steady++;
                for (int m = 0; m < FID_MODELS; m++) {
                    agree[m] += res[i].cls[m] == res[i].cls_sim;
                }
            }
        }
        for (int m = 0; m < FID_MODELS; m++) {
            printf("%s model:\n", names[m]);
            char label[64];
            for (int part = 0; part < 3; part++) {
                unsigned k = 0;
                for (unsigned i = 0; i < n; i++) {
                    const fid_result_t *r = &res[i];
                    if (!r->ok || !(r->rms_sim > 0.0) || !(r->vd_sim > 0.0) || !(r->vd[m] > 0.0)) {
                        continue;
                    }
                    double x = r->rms[m] / r->rms_sim - 1.0;
                    if (part == 1) {
                        x = r->vd[m] / r->vd_sim - 1.0;
                    } else if (part == 2) {
                        x = (r->rms[m] / r->vd[m]) / (r->rms_sim / r->vd_sim) - 1.0;
                    }
                    e[k++] = x;
                }
                snprintf(label, sizeof label, "%s (%u)",
                         part == 0 ? "RMS" : (part == 1 ? "v_d" : "RMS / v_d"), k);
                fid_dist_t d = fid_stats(e, k);
                if (part == 0) {
                    rms_d[m] = d;
                }
                fid_print(label, d);
            }
            printf("  class agreement on %u steady points: %u (%.1f %%)\n", steady, agree[m],
                   steady ? 100.0 * agree[m] / steady : 0.0);
        }
        double flagged = 0.0;
        printf("rebound (default) model, split by the report's uncertain flag "
               "(RATTLE_REPORT_S_UNCERTAIN):\n");
        const fid_dist_t certain = fid_split(res, n, e, &flagged);
        fid_sensitive(res, n, e);
        fid_worst(res, n, (unsigned)worst);
        if (csv != NULL) {
            FILE *f = fopen(csv, "w");
            if (f == NULL) {
                fprintf(stderr, "rattle-sim fidelity: cannot create %s\n", csv);
                rc = 1;
            } else {
                fprintf(
                    f,
                    "b,k,iw,zeta,omega_m,dw,drag,order,rms_sim,vd_sim,vd_cv,class_sim,"
                    "stable,rms_rebound,vd_rebound,class_rebound,rms_paper,vd_paper,"
                    "class_paper,rms_ref,vd_ref,beta,rho,e,contact,sensitive,rms_one,vd_one,vd_lo,"
                    "vd_hi,uncertain\n");
                for (unsigned i = 0; i < n; i++) {
                    const fid_result_t *r = &res[i];
                    fprintf(f,
                            "%.6g,%.6g,%.6g,%.5f,%.4f,%.4f,%.5f,%.1f,%.6g,%.6g,%.4f,%d,%d,"
                            "%.6g,%.6g,%d,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.5f,%.5f,%d,%.6g,"
                            "%.6g,%.6g,%.6g,%d\n",
                            r->pt.b, r->pt.k, r->pt.iw, r->pt.zeta, r->pt.wm, r->pt.dw,
                            r->pt.torque, r->pt.order, r->rms_sim, r->vd_sim, r->vd_cv, r->cls_sim,
                            r->stable, r->rms[0], r->vd[0], r->cls[0], r->rms[1], r->vd[1],
                            r->cls[1], r->rms[2], r->vd[2], r->beta, r->rho, r->e, r->contact,
                            r->sensitive, r->rms_one, r->vd_one, r->vd_lo, r->vd_hi, r->uncertain);
                }
                fclose(f);
            }
        }
        if (bad > 0 && (min_within10 >= 0 || max_err >= 0 || min_within10_certain >= 0 ||
                        max_err_certain >= 0 || max_flagged >= 0)) {
            printf("FAIL: %u point(s) could not be evaluated\n", bad);
            rc = 1;
        }
        if (min_within10 >= 0 && rms_d[0].within10 < min_within10) {
            printf("FAIL: rebound within 10 %% on %.1f %% of the points, below %.1f %%\n",
                   100 * rms_d[0].within10, 100 * min_within10);
            rc = 1;
        }
        if (max_err >= 0 && rms_d[0].max > max_err) {
            printf("FAIL: rebound largest error %.1f %% above %.1f %%\n", 100 * rms_d[0].max,
                   100 * max_err);
            rc = 1;
        }
        if (min_within10_certain >= 0 && certain.within10 < min_within10_certain) {
            printf("FAIL: rebound within 10 %% on %.1f %% of the certain points, below %.1f %%\n",
                   100 * certain.within10, 100 * min_within10_certain);
            rc = 1;
        }
        if (max_err_certain >= 0 && certain.max > max_err_certain) {
            printf("FAIL: rebound largest error on the certain points %.1f %% above %.1f %%\n",
                   100 * certain.max, 100 * max_err_certain);
            rc = 1;
        }
        if (max_flagged >= 0) {
            printf("flagged uncertain: %.1f %% of the points (ceiling %.1f %%)\n", 100 * flagged,
                   100 * max_flagged);
            if (flagged > max_flagged) {
                printf("FAIL: %.1f %% of the points flagged uncertain, above %.1f %%\n",
                       100 * flagged, 100 * max_flagged);
                rc = 1;
            }
        }
        if (min_class >= 0 && steady > 0 && (double)agree[0] / steady < min_class) {
            printf("FAIL: rebound class agreement %.1f %% below %.1f %%\n",
                   100.0 * agree[0] / steady, 100 * min_class);
            rc = 1;
        }
        if (rc == 0 && (min_within10 >= 0 || max_err >= 0 || min_class >= 0 ||
                        min_within10_certain >= 0 || max_err_certain >= 0 || max_flagged >= 0)) {
            printf("PASS\n");
        }
    }
    free(pts);
    free(res);
    free(e);
    sim_plant_free(pl);
    free(pl);
    return rc;
}
