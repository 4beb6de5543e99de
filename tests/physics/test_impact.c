/* Impact model: classes and v_d against analytic limits of the free flight (computed here, not
 * from the library), the paper model's closed form, domain errors. */
#include <math.h>
#include <stdlib.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "rattle/advanced/impact.h"
#include "rattle_ref/ref_rebound.h"
#include "rebound_cell.h"

static uint64_t q62(double x)
{
    return (uint64_t)llround(ldexp(x, 62));
}

static uint64_t q40(double x)
{
    return (uint64_t)llround(ldexp(x, 40));
}

static double u_of(const rattle_impact_nd_t *o)
{
    return exp2((double)o->log2_u / 16777216.0);
}

/* Near the threshold (rho -> 1, eps small): with delta = sqrt(2 eps), the lead is
 * d ~ delta^4 (x^3 - x^4/4) / 6 with psi = delta x: maximum 9 delta^4 / 8 at x = 3, return at
 * x = 4 with speed 8 delta^3 / 3 (single-sided when beta is larger than the maximum). */
static void test_single_sided_near_threshold(void **state)
{
    (void)state;
    const double eps_list[] = {1e-3, 1e-4, 1e-6};
    for (size_t i = 0; i < 3; i++) {
        double eps = eps_list[i];
        double delta = sqrt(2.0 * eps);
        rattle_impact_nd_t o;
        assert_int_equal(rattle_impact_solve_nd(q62(eps), q40(1.0), &o), RATTLE_OK);
        assert_int_equal(o.klass, RATTLE_IMPACT_SINGLE);
        assert_int_equal(o.regime, 1);
        double want = 8.0 * delta * delta * delta / 3.0;
        /* next order is O(delta) relative */
        assert_true(fabs(u_of(&o) / want - 1.0) < 2.0 * delta);
    }
}

/* Same limit, double-sided: beta below 9 delta^4 / 8 */
static void test_double_sided_near_threshold(void **state)
{
    (void)state;
    double eps = 1e-4;
    double delta = sqrt(2.0 * eps);
    double dmax = 9.0 * pow(delta, 4) / 8.0;
    rattle_impact_nd_t o;
    assert_int_equal(rattle_impact_solve_nd(q62(eps), q40(0.5 * dmax), &o), RATTLE_OK);
    assert_int_equal(o.klass, RATTLE_IMPACT_DOUBLE);
    assert_int_equal(rattle_impact_solve_nd(q62(eps), q40(1.1 * dmax), &o), RATTLE_OK);
    assert_int_equal(o.klass, RATTLE_IMPACT_SINGLE);
}

/* Small backlash, weak drag (rho -> 0): d ~ c psi^3 / 6 reaches beta at psi = (6 beta / c)^(1/3)
 * with speed c psi^2 / 2. */
static void test_double_sided_small_backlash(void **state)
{
    (void)state;
    double rho = 1e-3;
    double beta = 1e-6;
    double c = sqrt(1.0 - rho * rho);
    rattle_impact_nd_t o;
    assert_int_equal(rattle_impact_solve_nd(q62(1.0 - rho), q40(beta), &o), RATTLE_OK);
    assert_int_equal(o.klass, RATTLE_IMPACT_DOUBLE);
    assert_int_equal(o.cycle, 0u);
    double psi = cbrt(6.0 * beta / c);
    double want = c * psi * psi / 2.0;
    assert_true(fabs(u_of(&o) / want - 1.0) < 0.01);
}

/* A backlash far larger than any lead: single-sided after several cycles; the impact speed is
 * bounded by the envelope: |u| <= 1 + rho + ... and the cycle count is about
 * (1 + c) / (2 pi rho). */
static void test_single_sided_many_cycles(void **state)
{
    (void)state;
    double rho = 0.01;
    rattle_impact_nd_t o;
    assert_int_equal(rattle_impact_solve_nd(q62(1.0 - rho), q40(1e6), &o), RATTLE_OK);
    assert_int_equal(o.klass, RATTLE_IMPACT_SINGLE);
    assert_int_equal(o.regime, 2);
    double c = sqrt(1.0 - rho * rho);
    double cycles = (1.0 + c) / (2.0 * 3.14159265358979 * rho);
    assert_true(fabs((double)o.cycle - cycles) < 3.0);
    assert_true(u_of(&o) > 0.0 && u_of(&o) < 2.1);
}

static void test_domain(void **state)
{
    (void)state;
    rattle_impact_nd_t o;
    assert_int_equal(rattle_impact_solve_nd(0u, q40(1.0), &o), RATTLE_ERR_DOMAIN);
    assert_int_equal(o.klass, RATTLE_IMPACT_NONE);
    assert_int_equal(rattle_impact_solve_nd(q62(1.0), q40(1.0), &o), RATTLE_ERR_DOMAIN);
    assert_int_equal(rattle_impact_solve_nd(q62(0.5), 0u, &o), RATTLE_ERR_DOMAIN);
    assert_int_equal(rattle_impact_solve_nd(q62(0.5), q40(1.0), NULL), RATTLE_ERR_NULL);
}

static uint64_t uq32(double x)
{
    return (uint64_t)llround(ldexp(x, 32));
}

/* Eq. 8 flag and the paper model v_d = sqrt(4 b (A - a_w)) */
static void test_eval_flag_and_paper(void **state)
{
    (void)state;
    rattle_impact_in_t in;
    double v = 0.59;
    double om = 251.3;
    double b = 50e-6;
    in.v_amp = uq32(v);
    in.omega = uq32(om);
    in.backlash_q64 = (uint64_t)llround(ldexp(b, 64));
    rattle_impact_t out;
    /* a_w above A: no rattle */
    in.a_w = uq32(v * om * 1.01);
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_PAPER, &out), RATTLE_OK);
    assert_int_equal(out.rattle, 0);
    assert_int_equal(out.klass, RATTLE_IMPACT_NONE);
    assert_true(out.v_d == 0u);
    /* a_w at 10 % of A */
    double aw = 0.1 * v * om;
    in.a_w = uq32(aw);
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_PAPER, &out), RATTLE_OK);
    assert_int_equal(out.rattle, 1);
    double want = sqrt(4.0 * b * (v * om - aw));
    assert_true(fabs(ldexp((double)out.v_d, -32) / want - 1.0) < 1e-5);
    /* the rebound model needs omega_n (the contact duration) */
    in.zeta_q30 = (uint32_t)llround(0.06 * 1073741824.0);
    in.omega_n = 0u;
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_REBOUND, &out), RATTLE_ERR_DOMAIN);
    assert_int_equal(out.rattle, 1);
    assert_true(out.v_d == 0u);
    in.omega_n = uq32(21371.5);
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_REBOUND, &out), RATTLE_OK);
    assert_true(out.v_d > 0u);
    /* model outside the enum */
    assert_int_equal(rattle_impact_eval(&in, 3u, &out), RATTLE_ERR_ABOVE_MAX);
    assert_int_equal(rattle_impact_eval(NULL, 0u, &out), RATTLE_ERR_NULL);
    /* no pinion fluctuation: no rattle */
    in.v_amp = 0u;
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_KINEMATIC, &out), RATTLE_OK);
    assert_int_equal(out.rattle, 0);
}

static void test_eval_edges(void **state)
{
    (void)state;
    rattle_impact_in_t in;
    memset(&in, 0, sizeof(in));
    rattle_impact_t out;
    assert_int_equal(rattle_impact_eval(&in, 0u, NULL), RATTLE_ERR_NULL);
    /* A = V Omega beyond UQ32.32 */
    in.v_amp = (uint64_t)1 << 63;
    in.omega = (uint64_t)1 << 40;
    in.a_w = 0u;
    in.backlash_q64 = (uint64_t)1 << 50;
    assert_int_equal(rattle_impact_eval(&in, 1u, &out), RATTLE_ERR_OVERFLOW);
    assert_int_equal(out.rattle, 0);
    /* no drag at all: rho = 0 is outside the solver's domain; the flag is set */
    in.v_amp = uq32(1.0);
    in.omega = uq32(100.0);
    assert_int_equal(rattle_impact_eval(&in, 1u, &out), RATTLE_ERR_DOMAIN);
    assert_int_equal(out.rattle, 1);
    assert_int_equal(out.klass, RATTLE_IMPACT_NONE);
    assert_true(out.v_d == 0u);
    /* an excess A - a_w of 1 LSB on A > 2^31 m/s^2: eps rounds to 0 and is taken as 2^-62 */
    in.v_amp = ((uint64_t)1 << 47) + ((uint64_t)1 << 40);
    in.omega = (uint64_t)1 << 48;
    uint64_t a = ((uint64_t)1 << 63) + ((uint64_t)1 << 56);
    in.a_w = a - 1u;
    rattle_err_t e = rattle_impact_eval(&in, 1u, &out);
    assert_int_equal(out.rattle, 1);
    assert_true(e == RATTLE_OK || e == RATTLE_ERR_NO_CONVERGE);
}

static void test_solver_limits(void **state)
{
    (void)state;
    rattle_impact_nd_t o;
    /* beta beyond 2^23 is taken as 2^23 */
    assert_int_equal(rattle_impact_solve_nd(q62(0.5), UINT64_MAX, &o), RATTLE_OK);
    rattle_impact_nd_t o2;
    assert_int_equal(rattle_impact_solve_nd(q62(0.5), (uint64_t)1 << 63, &o2), RATTLE_OK);
    assert_int_equal(o.log2_u, o2.log2_u);
    assert_int_equal(o.klass, RATTLE_IMPACT_SINGLE);
    /* rho = 1e-7 and a backlash beyond every maximum: the return would come after more cycles
     * than the kq range holds (about 5e5 turns of free flight) */
    assert_int_equal(rattle_impact_solve_nd(q62(1.0 - 1e-7), (uint64_t)1 << 63, &o),
                     RATTLE_ERR_NO_CONVERGE);
    assert_int_equal(o.klass, RATTLE_IMPACT_NONE);
    assert_int_equal(o.log2_u, INT32_MIN);
}

/* Rebound lookup: argument and domain errors, clamping at the grid's edges (the result at a point
 * beyond an edge equals the edge's), and at a grid node the double reference's orbit over the
 * paper's speed sqrt(2 eps beta) (the stored ratio's definition). */
static void test_rebound_lookup_edges(void **state)
{
    (void)state;
    rattle_impact_rebound_t r;
    const uint32_t z06 = (uint32_t)llround(0.06 * 1073741824.0);
    const rattle_log2_t k5 = 5 * 16777216; /* kappa = 32 */
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), z06, k5, NULL),
                     RATTLE_ERR_NULL);
    assert_int_equal(rattle_impact_rebound_lookup(0u, q40(0.1), z06, k5, &r), RATTLE_ERR_DOMAIN);
    assert_int_equal(r.log2_ratio, 0);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), 0u, z06, k5, &r), RATTLE_ERR_DOMAIN);
    assert_int_equal(rattle_impact_rebound_lookup(((uint64_t)1 << 62) + 1u, q40(0.1), z06, k5, &r),
                     RATTLE_ERR_DOMAIN);
    rattle_impact_rebound_t a;
    rattle_impact_rebound_t b;
    /* beta below 2^-9 and above 4, zeta below 0.01 and above 0.2, kappa below 4 and above 1024:
     * clamped */
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(1e-4), z06, k5, &a), RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(ldexp(1.0, -9)), z06, k5, &b),
                     RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(a.press, b.press);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(100.0), z06, k5, &a), RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(4.0), z06, k5, &b), RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), 0u, k5, &a), RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), 10737418u, k5, &b),
                     RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), 1073741824u, k5, &a),
                     RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), 214748365u, k5, &b),
                     RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), z06, 0, &a), RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), z06, 2 * 16777216, &b),
                     RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(a.press, b.press);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), z06, 14 * 16777216, &a),
                     RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.5), q40(0.1), z06, 10 * 16777216, &b),
                     RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    /* rho beyond the last node (0.99) takes its value; rho = 0 (eps = 1) is the first node */
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.001), q40(0.1), z06, k5, &a), RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.01), q40(0.1), z06, k5, &b), RATTLE_OK);
    assert_int_equal(a.log2_ratio, b.log2_ratio);
    assert_int_equal(rattle_impact_rebound_lookup((uint64_t)1 << 62, q40(0.1), z06, k5, &a),
                     RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.97), q40(0.1), z06, k5, &b), RATTLE_OK);
    /* the node sqrt(rho) = 0.3, beta = 2^-5, zeta = 0.067, kappa = 32: the orbit's u over
     * sqrt(2 eps beta), to the UQ4.12 step and the Q14 weights' rounding */
    const uint32_t z067 = (uint32_t)llround(0.067 * 1073741824.0);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.91), q40(ldexp(1.0, -5)), z067, k5, &a),
                     RATTLE_OK);
    rattle_ref_rebound_nd_t nd;
    rattle_ref_rebound_nd_contact(0.09, ldexp(1.0, -5), 0.067, 32.0, RATTLE_REF_REBOUND_SETTLE,
                                  RATTLE_REF_REBOUND_PERIODS, &nd);
    double ratio = nd.u / sqrt(2.0 * 0.91 * ldexp(1.0, -5));
    assert_true(fabs(exp2((double)a.log2_ratio / 16777216.0) / ratio - 1.0) < 1e-3);
    assert_true(fabs((double)a.press / 16384.0 - nd.f) < 1e-3);
    /* the dense sqrt(rho) nodes towards the threshold: the node 0.95 against its orbit, and
     * between two nodes (all else on nodes) the interpolation lies between their values */
    rattle_impact_rebound_t n9;
    rattle_impact_rebound_t n95;
    rattle_impact_rebound_t n975;
    const double rho95 = 0.95 * 0.95;
    assert_int_equal(
        rattle_impact_rebound_lookup(q62(1.0 - rho95), q40(ldexp(1.0, -5)), z067, k5, &n95),
        RATTLE_OK);
    rattle_ref_rebound_nd_contact(rho95, ldexp(1.0, -5), 0.067, 32.0, RATTLE_REF_REBOUND_SETTLE,
                                  RATTLE_REF_REBOUND_PERIODS, &nd);
    ratio = nd.u / sqrt(2.0 * (1.0 - rho95) * ldexp(1.0, -5));
    assert_true(fabs(exp2((double)n95.log2_ratio / 16777216.0) / ratio - 1.0) < 2e-3);
    assert_int_equal(rattle_impact_rebound_lookup(q62(0.19), q40(ldexp(1.0, -5)), z067, k5, &n9),
                     RATTLE_OK);
    assert_int_equal(rattle_impact_rebound_lookup(q62(1.0 - 0.975 * 0.975), q40(ldexp(1.0, -5)),
                                                  z067, k5, &n975),
                     RATTLE_OK);
    const double mids[2] = {0.925, 0.9625}; /* inside [0.9, 0.95] and [0.95, 0.975] */
    const rattle_impact_rebound_t *lo[2] = {&n9, &n95};
    const rattle_impact_rebound_t *hi[2] = {&n95, &n975};
    for (int i = 0; i < 2; i++) {
        assert_int_equal(rattle_impact_rebound_lookup(q62(1.0 - mids[i] * mids[i]),
                                                      q40(ldexp(1.0, -5)), z067, k5, &a),
                         RATTLE_OK);
        double rm = exp2((double)a.log2_ratio / 16777216.0);
        double r0 = exp2((double)lo[i]->log2_ratio / 16777216.0);
        double r1 = exp2((double)hi[i]->log2_ratio / 16777216.0);
        assert_true(rm >= fmin(r0, r1) * (1.0 - 1e-6) && rm <= fmax(r0, r1) * (1.0 + 1e-6));
        assert_true(fabs(rm - r0) > 1e-4 * r0 && fabs(rm - r1) > 1e-4 * r1); /* strictly inside */
    }
}

/* The log-domain entry of the lookup: argument and domain errors, and the same corrections and
 * class as the eps / beta entry at points across the grid (the inputs differ only by the
 * rounding of sqrt(rho) and log2 beta: the ratio within 2^-20 in log2, press and side within 1
 * LSB of Q14, the class equal away from its boundary). */
static void test_rebound_lookup_log(void **state)
{
    (void)state;
    rattle_impact_rebound_t r;
    const uint32_t z = (uint32_t)llround(0.05 * 1073741824.0);
    const rattle_log2_t k = 6 * 16777216;
    assert_int_equal(rattle_impact_rebound_lookup_log(1u << 30, 0, z, k, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_impact_rebound_lookup_log((1u << 31) + 1u, 0, z, k, &r),
                     RATTLE_ERR_DOMAIN);
    assert_int_equal(r.klass, RATTLE_IMPACT_NONE);
    assert_int_equal(rattle_impact_rebound_lookup_log(1u << 30, INT32_MIN, z, k, &r),
                     RATTLE_ERR_DOMAIN);
    unsigned n = 0u;
    for (int i = 1; i < 20; i++) {
        for (int j = 0; j < 24; j++) {
            const double s = 0.05 * i - 0.013;
            const double beta = ldexp(1.0, -9) * pow(2.0, 0.5 * j + 0.11);
            rattle_impact_rebound_t a;
            rattle_impact_rebound_t b;
            assert_int_equal(rattle_impact_rebound_lookup(q62(1.0 - s * s), q40(beta), z, k, &a),
                             RATTLE_OK);
            const uint32_t t31 = (uint32_t)llround(s * 2147483648.0);
            const rattle_log2_t lb = (rattle_log2_t)llround(log2(beta) * 16777216.0);
            assert_int_equal(rattle_impact_rebound_lookup_log(t31, lb, z, k, &b), RATTLE_OK);
            assert_true(abs(a.log2_ratio - b.log2_ratio) <= 16);
            assert_true(abs(a.press - b.press) <= 1 && abs(a.side - b.side) <= 1);
            assert_int_equal(a.klass, b.klass);
            n += (b.klass == RATTLE_IMPACT_SINGLE);
        }
    }
    assert_true(n > 0u && n < 19u * 24u); /* both classes met */
}

/* sqrt(rho) of the table's node r (impact_rebound_table.h) */
static double node_sqrt_rho(int r)
{
    static const double high[3] = {0.95, 0.975, 0.99498743710662};
    return (r < 10) ? 0.1 * r : high[r - 10];
}

/* The lookup's "uncertain" bit: at the centre of every cell of the grid it is the committed bit
 * of that cell (the generator's OR of its corners); beyond each end of an axis it is the end
 * cell's; both values occur; on a domain error it is 0. */
static void test_rebound_lookup_uncertain(void **state)
{
    (void)state;
    unsigned flagged = 0u;
    unsigned cells = 0u;
    for (int k = 0; k < RATTLE_REF_REBOUND_NK - 1; k++) {
        for (int z = 0; z < RATTLE_REF_REBOUND_NZ - 1; z++) {
            for (int b = 0; b < RATTLE_REF_REBOUND_NB - 1; b++) {
                for (int r = 0; r < RATTLE_REF_REBOUND_NR - 1; r++) {
                    const double lk = 2.5 + k;
                    const double zeta = 0.01 + 0.019 * (z + 0.5);
                    const double lb = -9.0 + 0.5 * (b + 0.5);
                    const double s = 0.5 * (node_sqrt_rho(r) + node_sqrt_rho(r + 1));
                    double edge = 0.0;
                    const int want = rebound_cell_bit(s * s, exp2(lb), zeta, exp2(lk), &edge);
                    assert_true(edge > 0.49); /* the centre: the double selection agrees */
                    rattle_impact_rebound_t o;
                    assert_int_equal(rattle_impact_rebound_lookup_log(
                                         (uint32_t)llround(s * 2147483648.0),
                                         (rattle_log2_t)llround(lb * 16777216.0),
                                         (uint32_t)llround(zeta * 1073741824.0),
                                         (rattle_log2_t)llround(lk * 16777216.0), &o),
                                     RATTLE_OK);
                    assert_int_equal(o.uncertain, want);
                    flagged += o.uncertain;
                    cells++;
                }
            }
        }
    }
    print_message("rebound table: %u of %u cells uncertain\n", flagged, cells);
    assert_true(flagged > 0u && flagged < cells);
    /* beyond the ends: kappa 2^1 / 2^12, zeta 0.001 / 0.5, beta 2^-12 / 16 are in the end cells */
    const double ends[2][3] = {{2.0, 0.001, ldexp(1.0, -12)}, {4096.0, 0.5, 16.0}};
    for (int e = 0; e < 2; e++) {
        for (int r = 0; r < 2; r++) {
            const double s = (r == 0) ? 0.05 : 0.999;
            rattle_impact_rebound_t o;
            assert_int_equal(rattle_impact_rebound_lookup(
                                 q62(1.0 - s * s), q40(ends[e][2]),
                                 (uint32_t)llround(ends[e][1] * 1073741824.0),
                                 (rattle_log2_t)llround(log2(ends[e][0]) * 16777216.0), &o),
                             RATTLE_OK);
            assert_int_equal(o.uncertain,
                             rebound_cell_bit(s * s, ends[e][2], ends[e][1], ends[e][0], NULL));
        }
    }
    /* a domain error zeroes it (a flagged cell first, so that a stale 1 would show) */
    rattle_impact_rebound_t o;
    unsigned found = 0u;
    for (int b = 0; (b < 22) && (found == 0u); b++) {
        const double beta = exp2(-9.0 + 0.5 * (b + 0.5));
        found = (unsigned)rebound_cell_bit(0.0225, beta, 0.0195, exp2(6.5), NULL);
        if (found != 0u) {
            assert_int_equal(
                rattle_impact_rebound_lookup(q62(0.9775), q40(beta), 20937965u, 109051904, &o),
                RATTLE_OK);
            assert_int_equal(o.uncertain, 1);
        }
    }
    assert_true(found != 0u);
    assert_int_equal(rattle_impact_rebound_lookup(0u, q40(0.1), 20937965u, 6 * 16777216, &o),
                     RATTLE_ERR_DOMAIN);
    assert_int_equal(o.uncertain, 0);
}

/* rattle_impact_eval: the rebound model carries the cell's bit into rattle_impact_t.uncertain;
 * the paper model leaves it 0 at the same points, and so does a point without rattle. */
static void test_eval_uncertain(void **state)
{
    (void)state;
    unsigned seen[2] = {0u, 0u};
    const double v = 0.5;    /* m/s */
    const double om = 300.0; /* rad/s */
    for (int i = 0; i < 400; i++) {
        /* a lattice over the envelope's dimensionless numbers, off the cell faces */
        const double s = 0.02 + 0.9 * (double)(i % 7) / 7.0;
        const double beta = exp2(-8.7 + 10.0 * (double)((i / 7) % 9) / 9.0);
        const double zeta = 0.013 + 0.18 * (double)((i / 63) % 3) / 3.0;
        const double kappa = exp2(2.3 + 7.0 * (double)(i % 5) / 5.0);
        rattle_impact_in_t in;
        in.v_amp = uq32(v);
        in.omega = uq32(om);
        in.a_w = uq32(s * s * v * om);
        in.backlash_q64 = (uint64_t)llround(ldexp(beta * v / (2.0 * om), 64));
        in.zeta_q30 = (uint32_t)llround(zeta * 1073741824.0);
        in.omega_n = uq32(kappa * om);
        rattle_impact_t out;
        assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_REBOUND, &out), RATTLE_OK);
        double edge = 0.0;
        const int want = rebound_cell_bit(s * s, beta, zeta, kappa, &edge);
        if (edge > 1e-3) {
            assert_int_equal(out.uncertain, want);
        }
        seen[out.uncertain]++;
        assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_PAPER, &out), RATTLE_OK);
        assert_int_equal(out.uncertain, 0);
    }
    assert_true(seen[0] > 0u && seen[1] > 0u);
    /* no rattle (A <= a_w): nothing evaluated, nothing flagged */
    rattle_impact_in_t in;
    in.v_amp = uq32(v);
    in.omega = uq32(om);
    in.a_w = uq32(2.0 * v * om);
    in.backlash_q64 = (uint64_t)1 << 50;
    in.zeta_q30 = 20937965u;
    in.omega_n = uq32(64.0 * om);
    rattle_impact_t out;
    assert_int_equal(rattle_impact_eval(&in, RATTLE_IMPACT_REBOUND, &out), RATTLE_OK);
    assert_int_equal(out.rattle, 0);
    assert_int_equal(out.uncertain, 0);
}

/* The window factor from an evaluation's carried logs equals the one from its inputs. */
static void test_window_of(void **state)
{
    (void)state;
    rattle_impact_in_t in;
    memset(&in, 0, sizeof(in));
    in.backlash_q64 = (uint64_t)llround(ldexp(60e-6, 64));
    in.zeta_q30 = (uint32_t)llround(0.05 * 1073741824.0);
    in.omega_n = uq32(9000.0);
    rattle_impact_t im;
    rattle_log2_t lw = 7;
    assert_int_equal(rattle_impact_window_of(NULL, in.zeta_q30, &lw), RATTLE_ERR_NULL);
    assert_int_equal(rattle_impact_window_of(&im, in.zeta_q30, NULL), RATTLE_ERR_NULL);
    unsigned n = 0u;
    for (int i = 0; i < 40; i++) {
        in.v_amp = uq32(0.05 + 0.04 * i);
        in.omega = uq32(150.0 + 9.0 * i);
        in.a_w = uq32(2.0 + 3.0 * (i % 7));
        for (uint8_t model = 0u; model <= (uint8_t)RATTLE_IMPACT_REBOUND; model += 2u) {
            if ((rattle_impact_eval(&in, model, &im) != RATTLE_OK) || !im.rattle) {
                continue;
            }
            rattle_impact_window_in_t wi;
            wi.zeta_q30 = in.zeta_q30;
            wi.log2_v_d = im.log2_v_d;
            wi.omega_n = in.omega_n;
            wi.a_pinion = im.a_pinion;
            wi.a_w = in.a_w;
            wi.press = im.press;
            wi.side = im.side;
            rattle_log2_t l1 = 1;
            rattle_log2_t l2 = 2;
            assert_int_equal(rattle_impact_window(&wi, &l1), RATTLE_OK);
            assert_int_equal(rattle_impact_window_of(&im, in.zeta_q30, &l2), RATTLE_OK);
            assert_int_equal(l1, l2);
            n++;
        }
    }
    assert_true(n > 40u); /* both models, most points with rattle */
    /* no logs: the kinematic model's result, no rattle, and the paper model without omega_n */
    assert_int_equal(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_KINEMATIC, &im), RATTLE_OK);
    assert_int_equal(rattle_impact_window_of(&im, in.zeta_q30, &lw), RATTLE_ERR_DOMAIN);
    assert_int_equal(lw, 0);
    in.a_w = uq32(1e5);
    assert_int_equal(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_REBOUND, &im), RATTLE_OK);
    assert_int_equal(im.rattle, 0);
    assert_int_equal(rattle_impact_window_of(&im, in.zeta_q30, &lw), RATTLE_ERR_DOMAIN);
    in.a_w = uq32(2.0);
    in.omega_n = 0u;
    assert_int_equal(rattle_impact_eval(&in, (uint8_t)RATTLE_IMPACT_PAPER, &im), RATTLE_OK);
    assert_int_equal(im.rattle, 1);
    assert_int_equal(rattle_impact_window_of(&im, in.zeta_q30, &lw), RATTLE_ERR_DOMAIN);
}

static void test_window_edges(void **state)
{
    (void)state;
    rattle_impact_window_in_t in;
    memset(&in, 0, sizeof in);
    rattle_log2_t lw = 7;
    assert_int_equal(rattle_impact_window(NULL, &lw), RATTLE_ERR_NULL);
    assert_int_equal(rattle_impact_window(&in, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_ERR_DOMAIN);
    assert_int_equal(lw, 0);
    in.zeta_q30 = (uint32_t)llround(0.06 * 1073741824.0);
    in.omega_n = (uint64_t)20000 << 32;
    in.a_pinion = (uint64_t)100 << 32;
    in.log2_v_d = 0; /* 1 m/s */
    /* no pressing and no drag: W = 1 exactly (log2 0) */
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_OK);
    assert_int_equal(lw, 0);
    /* pressing raises W, pulling lowers it */
    in.press = 16384;
    in.a_pinion = (uint64_t)2000 << 32; /* q = 0.1 */
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_OK);
    assert_true(lw > 0);
    in.press = -16384;
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_OK);
    assert_true(lw < 0);
    /* huge q (v_d tiny): clamped to 8, W^2 clamped from below, no overflow */
    in.log2_v_d = -40 * 16777216;
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_OK);
    in.press = 16384;
    in.a_w = (uint64_t)1 << 32;
    in.side = -16384;
    assert_int_equal(rattle_impact_window(&in, &lw), RATTLE_OK);
    assert_true(lw > 0);
    /* a model name for every value */
    assert_string_equal(rattle_impact_model_name(RATTLE_IMPACT_PAPER), "paper");
    assert_string_equal(rattle_impact_model_name(RATTLE_IMPACT_KINEMATIC), "kinematic");
    assert_string_equal(rattle_impact_model_name(RATTLE_IMPACT_REBOUND), "rebound");
    assert_string_equal(rattle_impact_model_name(3u), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_sided_near_threshold),
        cmocka_unit_test(test_double_sided_near_threshold),
        cmocka_unit_test(test_double_sided_small_backlash),
        cmocka_unit_test(test_single_sided_many_cycles),
        cmocka_unit_test(test_domain),
        cmocka_unit_test(test_eval_flag_and_paper),
        cmocka_unit_test(test_eval_edges),
        cmocka_unit_test(test_solver_limits),
        cmocka_unit_test(test_rebound_lookup_edges),
        cmocka_unit_test(test_rebound_lookup_log),
        cmocka_unit_test(test_rebound_lookup_uncertain),
        cmocka_unit_test(test_eval_uncertain),
        cmocka_unit_test(test_window_edges),
        cmocka_unit_test(test_window_of),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
