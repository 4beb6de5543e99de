/* The double twin (ref/ref_edge.c) against the fixed-point edge input on the fault paths that
 * the accuracy test does not take: rattle_edge_lost() / rattle_ref_edge_lost() (edges lost before
 * the next one, e.g. a full capture ring) before any edge, while settling, on a valid output and
 * twice in a row, on a 60-2 wheel and one without a gap. After every call both must agree on the
 * state, the fault and every counter, and a valid output on delta_omega within the phase table's
 * 0.5 %, omega_m within 0.01 % and the harmonics ratio within 0.005; the edges after a hole start
 * anew in both (no interval across it). Prints the largest differences. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "edge_wheel.h"
#include "rattle/edge.h"
#include "rattle_ref/edge.h"

static void wheel(ew_t *g, unsigned gap)
{
    memset(g, 0, sizeof(*g));
    g->rng.s = 0xC0FFEEu + gap;
    g->order = 3.0;
    g->w0 = 83.78;
    g->dw = 12.57;
    g->phi0 = 1.1;
    g->teeth = 60u;
    g->gap = gap;
    g->clock = 8e6;
    g->count0 = 0xFFC00000u;
    for (unsigned k = 0; k < 60u; k++) {
        g->pitch[k] = 0.05 * EW_TWO_PI / 360.0 * (2.0 * ew_urand(&g->rng) - 1.0);
    }
    ew_start(g, 0.3);
}

typedef struct {
    double dw_max, wm_max, h_max;
    unsigned valid, compared;
} diff_t;

/* Both agree on state, fault and counters; valid outputs within the bounds. */
static void agree(const rattle_edge_t *e, const rattle_ref_edge_t *r, diff_t *d)
{
    rattle_edge_counters_t k;
    assert_int_equal(rattle_edge_counters(e, &k), RATTLE_OK);
    assert_int_equal(k.last_fault, r->counters.last_fault);
    assert_int_equal(k.lost, r->counters.lost);
    assert_int_equal(k.resets, r->counters.resets);
    assert_int_equal(k.edges, r->counters.edges);
    assert_int_equal(k.blocks, r->counters.blocks);
    assert_int_equal(k.outputs, r->counters.outputs);
    assert_int_equal(k.syncs, r->counters.syncs);
    assert_int_equal(k.duplicate + k.backwards + k.extra + k.gap_missing + k.low + k.high,
                     r->counters.duplicate + r->counters.backwards + r->counters.extra +
                         r->counters.gap_missing + r->counters.low + r->counters.high);
    rattle_est_out_t o, ro;
    const rattle_err_t err = rattle_edge_get(e, &o);
    const int rv = rattle_ref_edge_get(r, &ro);
    assert_int_equal(o.state, ro.state);
    assert_int_equal(err == RATTLE_OK, rv == 0);
    d->compared++;
    if (err == RATTLE_OK) {
        const double dw = o.delta_omega / 65536.0, rdw = ro.delta_omega / 65536.0;
        const double wm = o.omega_m / 65536.0, rwm = ro.omega_m / 65536.0;
        d->dw_max = fmax(d->dw_max, fabs(dw - rdw) / rdw);
        d->wm_max = fmax(d->wm_max, fabs(wm - rwm) / rwm);
        d->valid++;
        assert_true(fabs(dw - rdw) <= 0.005 * rdw);
        assert_true(fabs(wm - rwm) <= 1e-4 * rwm);
        /* the harmonics ratio (60 teeth: measured by both), within the budget of 0.005 */
        assert_true(o.harmonics <= RATTLE_EST_HARMONICS_MAX);
        assert_true(ro.harmonics <= RATTLE_EST_HARMONICS_MAX);
        const double dh = fabs((double)o.harmonics - (double)ro.harmonics) / 4096.0;
        d->h_max = fmax(d->h_max, dh);
        assert_true(dh <= 0.005);
    }
}

/* Feed n edges to both, checking after each. */
static void feed(rattle_edge_t *e, rattle_ref_edge_t *r, ew_t *g, unsigned n, diff_t *d)
{
    for (unsigned i = 0; i < n; i++) {
        double t;
        uint32_t c;
        (void)ew_next(g, &t, &c);
        assert_int_equal(rattle_edge_push(e, &c, 1u), RATTLE_OK);
        rattle_ref_edge_push(r, &c, 1u);
        agree(e, r, d);
    }
}

/* A hole: `skip` edges never reach either input, then both are told. */
static void hole(rattle_edge_t *e, rattle_ref_edge_t *r, ew_t *g, unsigned skip, diff_t *d)
{
    for (unsigned i = 0; i < skip; i++) {
        double t;
        uint32_t c;
        (void)ew_next(g, &t, &c);
    }
    assert_int_equal(rattle_edge_lost(e), RATTLE_OK);
    rattle_ref_edge_lost(r);
    agree(e, r, d);
}

static void run(unsigned gap)
{
    static rattle_edge_t e;
    static rattle_ref_edge_t r;
    ew_t g;
    wheel(&g, gap);
    const rattle_edge_config_t c = ew_edge_config(&g, 6u, 0u);
    assert_int_equal(rattle_edge_init(&e, &c, NULL), RATTLE_OK);
    assert_int_equal(rattle_ref_edge_init(&r, &c), 0);
    diff_t d = {0};
    hole(&e, &r, &g, 0u, &d); /* before any edge */
    feed(&e, &r, &g, 300u, &d);
    hole(&e, &r, &g, 3u, &d); /* while settling */
    feed(&e, &r, &g, 2000u, &d);
    const unsigned valid_before = d.valid;
    assert_true(valid_before > 0u);
    hole(&e, &r, &g, 1u, &d); /* on a valid output */
    hole(&e, &r, &g, 2u, &d); /* twice in a row */
    rattle_est_out_t o;
    assert_int_equal(rattle_edge_get(&e, &o), RATTLE_ERR_NOT_READY);
    assert_int_equal(o.state, RATTLE_EST_GAP);
    feed(&e, &r, &g, 2000u, &d);
    assert_true(d.valid > valid_before);   /* both recovered */
    assert_int_equal(e.counters.lost, 4u); /* the holes only: no interval across them */
    print_message("twin, gap %u: %u steps compared, %u of them with a valid output; max |fixed - "
                  "double| dw %.4f "
                  "%%, omega_m %.5f %%, h %.5f\n",
                  gap, d.compared, d.valid, 100 * d.dw_max, 100 * d.wm_max, d.h_max);
}

static void test_lost_twin_gap(void **state)
{
    (void)state;
    run(2u);
}

static void test_lost_twin_nogap(void **state)
{
    (void)state;
    run(0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lost_twin_gap),
        cmocka_unit_test(test_lost_twin_nogap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
