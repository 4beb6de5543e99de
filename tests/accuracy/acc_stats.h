/* Small statistics helper for the accuracy tests: collect errors, print max / p99 / p50. */
#ifndef ACC_STATS_H
#define ACC_STATS_H

#include <stdio.h>
#include <stdlib.h>

typedef struct acc_stat {
    const char *name;
    const char *unit; /* "rel" or an absolute unit */
    double *v;
    size_t n;
    size_t cap;
    double budget_p99; /* 0: report only */
    double budget_max; /* 0: report only */
} acc_stat_t;

static inline void acc_init(acc_stat_t *s, const char *name, const char *unit, size_t cap,
                            double p99, double mx)
{
    s->name = name;
    s->unit = unit;
    s->v = (double *)calloc(cap, sizeof(double));
    s->n = 0;
    s->cap = cap;
    s->budget_p99 = p99;
    s->budget_max = mx;
}

static inline void acc_add(acc_stat_t *s, double e)
{
    if (s->n < s->cap) {
        s->v[s->n++] = e;
    }
}

static inline int acc_cmp(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? -1 : (x > y);
}

/* Prints one line; returns 1 if over budget. */
static inline int acc_report(acc_stat_t *s)
{
    if (s->n == 0) {
        printf("%-26s n=0\n", s->name);
        free(s->v);
        return s->budget_p99 > 0.0; /* a budgeted quantity must have been measured */
    }
    qsort(s->v, s->n, sizeof(double), acc_cmp);
    double mx = s->v[s->n - 1];
    double p99 = s->v[(size_t)((double)(s->n - 1) * 0.99)];
    double p50 = s->v[(s->n - 1) / 2];
    int fail =
        (s->budget_p99 > 0.0 && p99 > s->budget_p99) || (s->budget_max > 0.0 && mx > s->budget_max);
    printf("%-26s n=%7zu  max=%.3e  p99=%.3e  p50=%.3e %s", s->name, s->n, mx, p99, p50, s->unit);
    if (s->budget_p99 > 0.0) {
        printf("  (budget p99 %.1e, max %.1e) %s", s->budget_p99, s->budget_max,
               fail ? "FAIL" : "ok");
    }
    printf("\n");
    free(s->v);
    return fail;
}

/* Deterministic generator (PCG-style LCG), uniform in [0, 1). */
static inline double acc_urand(unsigned long long *st)
{
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*st >> 11) / 9007199254740992.0;
}

#endif /* ACC_STATS_H */
