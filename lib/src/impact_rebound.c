/* Rebound impact model in fixed point: table lookup of the rebound orbit's corrections and the
 * impact window with the pinion's forced motion superposed (rattle/impact.h, docs/physics.md). */
#include <stddef.h>

#include "impact_rebound_table.h"
#include "rattle/impact.h"
#include "wide.h"

#define Q14        14u
#define ONE14      INT64_C(16384) /* 1 in Q14 */
#define Q28        28u
#define ONE28      INT64_C(268435456)               /* 1 in Q28 */
#define ZETA_LO30  ((int64_t)10737418)              /* 0.01 in Q30 */
#define ZETA_DZ30  ((int64_t)20401094)              /* 0.019 in Q30 */
#define ZETA_DW30  ((int64_t)5368709)               /* 0.005 in Q30 */
#define RHO_LAST62 ((uint64_t)4565569158243114025u) /* 0.99 in UQ2.62 */
#define RHO_NODE62 ((uint64_t)1 << 58)              /* 1/16 */
#define QW_MAX28   INT64_C(536870912) /* |q|, |w| clamp: 2 in Q28 (products stay below 2^62) */
#define W2_MIN28   INT64_C(256)       /* W^2 floor 2^-20 in Q28 */
#define ONE24      INT64_C(16777216)  /* 1 in Q24 (log2 values) */
#define RHO_15_62  ((uint64_t)4323455642275676160u) /* 15/16 in UQ2.62 */

/* Index and Q14 fraction of x on nodes 0, step, 2 step, ... (x >= 0, Q of x and step equal),
 * clamped to the last interval [n - 2, n - 1]. step < 2^49 so that the remainder times 2^14
 * cannot overflow. */
static void node_pos(int64_t x, int64_t step, unsigned n, unsigned *i, int64_t *f)
{
    if (x <= 0) {
        *i = 0u;
        *f = 0;
        return;
    }
    int64_t k = x / step;
    if (k >= (int64_t)n - 1) {
        *i = n - 2u;
        *f = ONE14;
        return;
    }
    *i = (unsigned)k;
    *f = ((x - (k * step)) * ONE14) / step;
}

static int64_t lerp14(int64_t a, int64_t b, int64_t f)
{
    return a + rattle_rshift_round((b - a) * f, Q14);
}

typedef struct rb_pos {
    unsigned z;
    unsigned b;
    unsigned r;
    int64_t fz;
    int64_t fb;
    int64_t fr;
} rb_pos_t;

/* Trilinear interpolation of one table (values Q14). */
static int64_t tri16(const void *tab, int is_signed, const rb_pos_t *p)
{
    int64_t v[2][2][2];
    for (unsigned dz = 0u; dz < 2u; dz++) {
        for (unsigned db = 0u; db < 2u; db++) {
            for (unsigned dr = 0u; dr < 2u; dr++) {
                unsigned z = p->z + dz;
                unsigned b = p->b + db;
                unsigned r = p->r + dr;
                if (is_signed != 0) {
                    const int16_t(*t)[RATTLE_REBOUND_NB][RATTLE_REBOUND_NR] = tab;
                    v[dz][db][dr] = t[z][b][r];
                } else {
                    const uint16_t(*t)[RATTLE_REBOUND_NB][RATTLE_REBOUND_NR] = tab;
                    v[dz][db][dr] = t[z][b][r];
                }
            }
        }
    }
    int64_t w[2];
    for (unsigned dz = 0u; dz < 2u; dz++) {
        int64_t a = lerp14(v[dz][0][0], v[dz][0][1], p->fr);
        int64_t c = lerp14(v[dz][1][0], v[dz][1][1], p->fr);
        w[dz] = lerp14(a, c, p->fb);
    }
    return lerp14(w[0], w[1], p->fz);
}

rattle_err_t rattle_impact_rebound_lookup(uint64_t eps_q62, uint64_t beta_q40, uint32_t zeta_q30,
                                          rattle_impact_rebound_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    out->log2_ratio = 0;
    out->press = 0;
    out->side = 0;
    if ((eps_q62 == 0u) || (eps_q62 > ((uint64_t)1 << 62)) || (beta_q40 == 0u)) {
        return RATTLE_ERR_DOMAIN;
    }
    rb_pos_t p;
    node_pos((int64_t)zeta_q30 - ZETA_LO30, ZETA_DZ30, RATTLE_REBOUND_NZ, &p.z, &p.fz);
    rattle_log2_t lb = 0;
    (void)rattle_log2_uq(beta_q40, 40u, &lb);
    /* node b at log2 beta = -10 + b / 2: position 2 (log2 beta + 10) in Q24 */
    node_pos(2 * ((int64_t)lb + (10 * ONE24)), ONE24, RATTLE_REBOUND_NB, &p.b, &p.fb);
    uint64_t rho = ((uint64_t)1 << 62) - eps_q62;
    if (rho < RHO_15_62) {
        /* Q42: the remainder (< 2^38) shifted by 14 stays inside int64 */
        node_pos((int64_t)(rho >> 20), (int64_t)(RHO_NODE62 >> 20), RATTLE_REBOUND_NR, &p.r, &p.fr);
    } else {
        /* last interval: nodes 15/16 and 0.99 */
        p.r = RATTLE_REBOUND_NR - 2u;
        uint64_t d = rho - RHO_15_62;
        uint64_t span = RHO_LAST62 - RHO_15_62;
        p.fr = (d >= span) ? ONE14 : (int64_t)rattle_muldiv_u64(d, (uint64_t)ONE14, span);
    }
    /* every node is >= 16 (0.001, the generator's output), so the interpolation is > 0 */
    int64_t ratio = tri16(rattle_rebound_ratio, 0, &p);
    (void)rattle_log2_uq((uint64_t)ratio, Q14, &out->log2_ratio);
    out->press = (int16_t)tri16(rattle_rebound_press, 1, &p);
    out->side = (int16_t)tri16(rattle_rebound_side, 1, &p);
    return RATTLE_OK;
}

/* m / 2^14 times exp2(l0) in Q28 for a Q14 factor m, clamped to +-QW_MAX28; 0 for m == 0. */
static int64_t signed_ratio28(int64_t m, rattle_log2_t l0)
{
    if (m == 0) {
        return 0;
    }
    uint64_t mag = (uint64_t)((m < 0) ? -m : m);
    rattle_log2_t lm = 0;
    (void)rattle_log2_uq(mag, Q14, &lm);
    int64_t l = (int64_t)lm + l0;
    int64_t v = QW_MAX28;
    if (l < ONE24) { /* below 2 */
        uint64_t e = 0u;
        (void)rattle_exp2_uq((rattle_log2_t)((l < (-60 * ONE24)) ? (-60 * ONE24) : l), Q28, &e);
        v = (e > (uint64_t)QW_MAX28) ? QW_MAX28 : (int64_t)e;
    }
    return (m < 0) ? -v : v;
}

static int64_t mul28(int64_t a, int64_t b)
{
    return rattle_rshift_round(a * b, Q28);
}

rattle_err_t rattle_impact_window(const rattle_impact_window_in_t *in, rattle_log2_t *log2_w)
{
    if ((in == NULL) || (log2_w == NULL)) {
        return RATTLE_ERR_NULL;
    }
    *log2_w = 0;
    if ((in->a_pinion == 0u) || (in->omega_n == 0u)) {
        return RATTLE_ERR_DOMAIN;
    }
    unsigned k = 0u;
    int64_t fk = 0;
    node_pos((int64_t)in->zeta_q30 - ZETA_LO30, ZETA_DW30, RATTLE_REBOUND_NW, &k, &fk);
    int64_t c[5];
    for (unsigned j = 0u; j < 5u; j++) {
        c[j] = lerp14(rattle_rebound_window[k][j], rattle_rebound_window[k + 1u][j], fk);
    }
    /* log2(1 / (v_d omega_n)) */
    rattle_log2_t lwn = 0;
    (void)rattle_log2_uq(in->omega_n, 32u, &lwn);
    rattle_log2_t lden = (rattle_log2_t)(-(int64_t)in->log2_v_d - lwn);
    rattle_log2_t la = 0;
    (void)rattle_log2_uq(in->a_pinion, 32u, &la);
    int64_t q = signed_ratio28(in->press, (rattle_log2_t)((int64_t)la + lden));
    int64_t w = 0;
    if (in->a_w > 0u) {
        rattle_log2_t law = 0;
        (void)rattle_log2_uq(in->a_w, 32u, &law);
        w = signed_ratio28(in->side, (rattle_log2_t)((int64_t)law + lden));
    }
    int64_t w2 = ONE28 + (2 * mul28(q, c[1])) + mul28(mul28(q, q), c[2]) + (2 * mul28(w, c[0])) +
                 (2 * mul28(mul28(q, w), c[3])) + mul28(mul28(w, w), c[4]);
    if (w2 < W2_MIN28) {
        w2 = W2_MIN28;
    }
    rattle_log2_t l2 = 0;
    (void)rattle_log2_uq((uint64_t)w2, Q28, &l2);
    *log2_w = (rattle_log2_t)rattle_rshift_round((int64_t)l2, 1u);
    return RATTLE_OK;
}
