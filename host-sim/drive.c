/* Prescribed shaft speed (see drive.h). */
#include "drive.h"

#include <math.h>

#include "fastmath.h"

double sim_drive_speed(const sim_drive_t *d, double t)
{
    if (d->prof_t != NULL) {
        size_t i = sim_drive_piece(d, t, 0);
        if (t <= d->prof_t[0]) {
            return d->prof_w[0];
        }
        if (t >= d->prof_t[d->prof_n - 1]) {
            return d->prof_w[d->prof_n - 1];
        }
        double f = (t - d->prof_t[i]) / (d->prof_t[i + 1] - d->prof_t[i]);
        return d->prof_w[i] + f * (d->prof_w[i + 1] - d->prof_w[i]);
    }
    double w = d->omega_m;
    for (unsigned k = 0; k < d->n; ++k) {
        double sn, cs;
        sim_sincos(d->order[k] * d->omega_m * t + d->phase[k], &sn, &cs);
        w += d->amp[k] * cs;
    }
    return w;
}

double sim_drive_angle(const sim_drive_t *d, double t, double *omega)
{
    if (d->prof_t != NULL) {
        *omega = sim_drive_speed(d, t);
        return (double)NAN;
    }
    double th = d->omega_m * t, w = d->omega_m;
    for (unsigned k = 0; k < d->n; ++k) {
        double wk = d->order[k] * d->omega_m, sn, cs;
        sim_sincos(wk * t + d->phase[k], &sn, &cs);
        th += d->amp[k] / wk * sn;
        w += d->amp[k] * cs;
    }
    *omega = w;
    return th;
}

double sim_drive_speed_min(const sim_drive_t *d)
{
    double w = d->omega_m;
    if (d->prof_t != NULL) {
        w = d->prof_w[0];
        for (size_t i = 1; i < d->prof_n; ++i) {
            w = d->prof_w[i] < w ? d->prof_w[i] : w;
        }
        return w;
    }
    for (unsigned k = 0; k < d->n; ++k) {
        w -= fabs(d->amp[k]);
    }
    return w;
}

double sim_drive_accel(const sim_drive_t *d, double t)
{
    if (d->prof_t != NULL) {
        return sim_drive_piece_accel(d, sim_drive_piece(d, t, 0), t);
    }
    double a = 0.0;
    for (unsigned k = 0; k < d->n; ++k) {
        double w = d->order[k] * d->omega_m, sn, cs;
        sim_sincos(w * t + d->phase[k], &sn, &cs);
        a -= d->amp[k] * w * sn;
    }
    return a;
}

double sim_drive_speed_accel(const sim_drive_t *d, double t, double *accel)
{
    if (d->prof_t != NULL) {
        *accel = sim_drive_accel(d, t);
        return sim_drive_speed(d, t);
    }
    double w = d->omega_m, a = 0.0;
    for (unsigned k = 0; k < d->n; ++k) {
        double wk = d->order[k] * d->omega_m, sn, cs;
        sim_sincos(wk * t + d->phase[k], &sn, &cs);
        w += d->amp[k] * cs;
        a -= d->amp[k] * wk * sn;
    }
    *accel = a;
    return w;
}

double sim_drive_speed_accel_sc(const sim_drive_t *d, double t, double *accel, double *sn,
                                double *cs)
{
    if (d->prof_t != NULL) {
        return sim_drive_speed_accel(d, t, accel);
    }
    double w = d->omega_m, a = 0.0;
    for (unsigned k = 0; k < d->n; ++k) {
        double wk = d->order[k] * d->omega_m;
        sim_sincos(wk * t + d->phase[k], &sn[k], &cs[k]);
        w += d->amp[k] * cs[k];
        a -= d->amp[k] * wk * sn[k];
    }
    *accel = a;
    return w;
}

size_t sim_drive_piece(const sim_drive_t *d, double t, size_t hint)
{
    if (d->prof_t == NULL || d->prof_n < 2) {
        return 0;
    }
    size_t last = d->prof_n - 2;
    size_t i = hint <= last ? hint : 0;
    if (d->prof_t[i] > t) {
        i = 0;
    }
    while (i < last && d->prof_t[i + 1] <= t) {
        ++i;
    }
    return i;
}

double sim_drive_piece_accel(const sim_drive_t *d, size_t i, double t)
{
    if (d->prof_t == NULL || t < d->prof_t[0] || t >= d->prof_t[d->prof_n - 1]) {
        return 0.0;
    }
    return (d->prof_w[i + 1] - d->prof_w[i]) / (d->prof_t[i + 1] - d->prof_t[i]);
}

double sim_drive_piece_end(const sim_drive_t *d, size_t i, double t)
{
    if (d->prof_t == NULL || t >= d->prof_t[d->prof_n - 1]) {
        return HUGE_VAL;
    }
    if (t < d->prof_t[0]) {
        return d->prof_t[0];
    }
    return d->prof_t[i + 1];
}

double sim_drive_excitation(const sim_drive_t *d)
{
    double order = d->n > 0 ? d->order[0] : 1.0;
    return order * d->omega_m;
}
