/* Analytic models: Eq. 18-19 and exact free-flight kinematics (see predict.h, physics.md). */
#include "predict.h"

#include <math.h>

#define PI 3.14159265358979323846

double sim_g_zeta(double z)
{
    return sqrt((1.0 - exp(-2.0 * PI * z)) * (1.0 + 4.0 * z * z * z * z) / (4.0 * PI * z));
}

double sim_g_zeta_exact(double z)
{
    /* acc / (v_d wn) = -e^(-z x / sqrt(1-z^2)) [(1-2z^2)/sqrt(1-z^2) sin x + 2 z cos x], x = wd
     * tau, x in [0, pi]; mean square by composite Simpson with 2000 panels (error < 1e-12) */
    double s1 = sqrt(1.0 - z * z), sum = 0.0;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
        double x = PI * (double)i / (double)n;
        double a = exp(-z * x / s1) * ((1.0 - 2.0 * z * z) / s1 * sin(x) + 2.0 * z * cos(x));
        double w = (i == 0 || i == n) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
        sum += w * a * a;
    }
    return sqrt(sum / (3.0 * (double)n));
}

/* Lead of the wheel over the pinion after separation at t_s (physics.md). */
static double lead(double V, double W, double aw, double phs, double tau)
{
    double t = phs / W + tau;
    return V * cos(phs) * tau - 0.5 * aw * tau * tau - (V / W) * (sin(W * t) - sin(phs));
}

void sim_predict(const sim_pred_in_t *in, sim_pred_out_t *o)
{
    double V = in->rb_pinion * in->dw_pinion, W = in->omega_exc;
    double b = in->half_backlash;
    o->A = V * W;
    o->a_w = in->rb_wheel * in->drag_torque / in->inertia_w;
    o->wn = in->rb_wheel * sqrt(in->stiffness / in->inertia_w);
    o->cls = 0;
    o->vd_eq19 = o->vd_kin = o->rms_eq19 = o->rms_kin = o->rms_kin_exact = 0.0;
    if (!(o->A > o->a_w)) {
        return;
    }
    double g = sim_g_zeta(in->zeta);
    o->vd_eq19 = sqrt(4.0 * b * (o->A - o->a_w));
    o->rms_eq19 = o->vd_eq19 * o->wn * g;
    double phs = asin(o->a_w / o->A);
    double T = 2.0 * PI / W, dt = T / 4000.0;
    double lo = 0.0, hi = 0.0;
    int hit = 0;
    /* d(tau) grows like tau^3 from 0: march until it reaches 2b or falls back below 0 */
    for (int i = 1; i <= 4000; ++i) {
        double tau = dt * (double)i, d = lead(V, W, o->a_w, phs, tau);
        if (d >= 2.0 * b) {
            hit = 2;
        } else if (d < 0.0 && i > 1) {
            hit = 1;
        }
        if (hit) {
            lo = tau - dt;
            hi = tau;
            break;
        }
    }
    if (!hit) {
        return;
    }
    double target = hit == 2 ? 2.0 * b : 0.0;
    for (int it = 0; it < 200; ++it) {
        double mid = 0.5 * (lo + hi);
        double d = lead(V, W, o->a_w, phs, mid) - target;
        if ((hit == 2) == (d >= 0.0)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    double tau = 0.5 * (lo + hi), t = phs / W + tau;
    double vrel = V * cos(phs) - o->a_w * tau - V * cos(W * t);
    o->cls = hit;
    o->vd_kin = fabs(vrel);
    o->rms_kin = o->vd_kin * o->wn * g;
    o->rms_kin_exact = o->vd_kin * o->wn * sim_g_zeta_exact(in->zeta);
}
