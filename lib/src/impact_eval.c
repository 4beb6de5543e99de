/* One impact evaluation: Eq. 8 flag, class, v_d by the selected model, from SI inputs. */
#include <stddef.h>

#include "rattle/advanced/impact.h"
#include "impact_internal.h"
#include "inline_hint.h"
#include "rattle/advanced/params.h"
#include "wide.h"

#define ONE24 INT64_C(16777216) /* 1 in Q7.24 (log2 values) */

static void impact_zero(rattle_impact_t *out)
{
    out->rattle = 0u;
    out->klass = (uint8_t)RATTLE_IMPACT_NONE;
    out->regime = 0u;
    out->uncertain = 0u;
    out->cycle = 0u;
    out->a_pinion = 0u;
    out->v_d = 0u;
    out->log2_v_d = INT32_MIN;
    out->log2_ratio = 0;
    out->press = 0;
    out->side = 0;
    out->log2_a = INT32_MIN;
    out->log2_a_w = INT32_MIN;
    out->log2_omega_n = INT32_MIN;
}

#if !defined(RATTLE_NO_KINEMATIC)
/* eps = 1 - rho (UQ2.62) and beta = 2 b Omega / V (UQ24.40) exactly, then the kinematic solver. */
static rattle_err_t kinematic_nd(const rattle_impact_in_t *in, uint64_t a, uint64_t diff,
                                 rattle_impact_nd_t *nd)
{
    rattle_u128_t n;
    n.hi = 0u;
    n.lo = diff;
    uint64_t eps = rattle_u128_div_round(rattle_u128_shl(n, 62u), a);
    /* beta in UQ24.40: (b_q64 Omega_q32) 2^-23 / V_q32 */
    rattle_u128_t bo = rattle_u128_mul(in->backlash_q64, in->omega);
    rattle_u128_t bn;
    bn.hi = bo.hi >> 23;
    bn.lo = (bo.lo >> 23) | (bo.hi << 41);
    uint64_t beta = rattle_u128_div_round(bn, in->v_amp); /* saturates for beta >= 2^24 */
    if (eps == 0u) {
        eps = 1u; /* A - a_w below 2^-62 A: the smallest representable excess */
    }
    return rattle_impact_solve_nd(eps, beta, nd);
}
#endif

/* log2 of x (UQ with frac fractional bits) as a value, INT32_MIN for x = 0: each call's output
 * lives in its own scope, so the frame holds one slot for all of them, not one per log. */
static inline RATTLE_ALWAYS_INLINE rattle_log2_t log2_of(uint64_t x, unsigned frac)
{
    rattle_log2_t l = (rattle_log2_t)INT32_MIN;
    (void)rattle_log2_uq(x, frac, &l);
    return l;
}

/* The paper's and the rebound model's v_d (log2 in *lv) and the class, all in the log domain:
 * log2 beta = log2(4 b) - 1 + log2 Omega - log2 V, sqrt(rho) = exp2((log2 a_w - log2 A) / 2). */
static rattle_err_t paper_rebound(const rattle_impact_in_t *in, uint64_t a, uint64_t diff,
                                  uint8_t model, const rattle_log2_t sealed[2],
                                  rattle_impact_t *out, rattle_log2_t *lv)
{
    const rattle_log2_t law = log2_of(in->a_w, 32u); /* INT32_MIN for a_w = 0 */
    const rattle_log2_t la = log2_of(a, 32u);
    const int64_t l_rho = (int64_t)law - la;
    if (l_rho < (-26 * ONE24)) {
        return RATTLE_ERR_DOMAIN; /* rho below 2^-26 (also a_w = 0): the models' common domain */
    }
    uint64_t t31 = 0u;
    (void)rattle_exp2_uq((rattle_log2_t)(l_rho / 2), 31u, &t31); /* rho < 1: no overflow */
    /* the paper's v_d = sqrt(4 b (A - a_w)), also the rebound model's continuous scale */
    const rattle_log2_t ld = log2_of(diff, 32u);
    const rattle_log2_t l4b = (sealed[0] != INT32_MIN) ? sealed[0] : log2_of(in->backlash_q64, 62u);
    *lv = (rattle_log2_t)(((int64_t)ld + l4b) / 2);
    const rattle_log2_t lV = log2_of(in->v_amp, 32u);
    const rattle_log2_t lom = log2_of(in->omega, 32u);
    const rattle_log2_t lb = (rattle_log2_t)(((int64_t)l4b - ONE24) + ((int64_t)lom - lV));
    /* log2 kappa = log2(omega_n / Omega) (the paper model reads only the class) */
    rattle_log2_t lk = 0;
    rattle_log2_t lwn = (rattle_log2_t)INT32_MIN;
    if (in->omega_n != 0u) {
        lwn = (sealed[1] != INT32_MIN) ? sealed[1] : log2_of(in->omega_n, 32u);
        lk = (rattle_log2_t)((int64_t)lwn - lom);
    }
    out->log2_a = la; /* carried for the window factor */
    out->log2_a_w = law;
    out->log2_omega_n = lwn;
    if (model != (uint8_t)RATTLE_IMPACT_REBOUND) {
        out->klass = rattle_impact_class_log((uint32_t)t31, lb); /* the paper model */
    } else {
        rattle_impact_rebound_t rb;
        /* in the lookup's domain: t31 < 2^31 (rho < 1) and lb is finite (b, Omega, V > 0 here) */
        rattle_impact_rebound_at((uint32_t)t31, lb, in->zeta_q30, lk, &rb);
        out->klass = rb.klass;
        out->uncertain = rb.uncertain;
        *lv += rb.log2_ratio;
        out->log2_ratio = rb.log2_ratio;
        out->press = rb.press;
        out->side = rb.side;
    }
    return RATTLE_OK;
}

rattle_err_t rattle_impact_eval(const rattle_impact_in_t *in, uint8_t model, rattle_impact_t *out)
{
    return rattle_impact_eval_b(in, model, (rattle_log2_t)INT32_MIN, (rattle_log2_t)INT32_MIN, out);
}

rattle_err_t rattle_impact_eval_b(const rattle_impact_in_t *in, uint8_t model,
                                  rattle_log2_t log2_4b, rattle_log2_t log2_omega_n,
                                  rattle_impact_t *out)
{
    if (out == NULL) {
        return RATTLE_ERR_NULL;
    }
    impact_zero(out);
    if (in == NULL) {
        return RATTLE_ERR_NULL;
    }
    if (model > (uint8_t)RATTLE_IMPACT_REBOUND) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    uint64_t a = rattle_mulshr_u64(in->v_amp, in->omega, 32u);
    out->a_pinion = a;
    if (a == UINT64_MAX) {
        return RATTLE_ERR_OVERFLOW;
    }
    if (a <= in->a_w) {
        return RATTLE_OK; /* no rattle: the wheel follows the pinion */
    }
    out->rattle = 1u;
    uint64_t diff = a - in->a_w;
    if ((model == (uint8_t)RATTLE_IMPACT_REBOUND) && (in->omega_n == 0u)) {
        return RATTLE_ERR_DOMAIN; /* the contact duration needs the mesh frequency */
    }
    rattle_err_t err = RATTLE_OK;
    rattle_log2_t lv = 0;
    if (model == (uint8_t)RATTLE_IMPACT_KINEMATIC) {
#if defined(RATTLE_NO_KINEMATIC)
        return RATTLE_ERR_NOT_BUILT; /* left out of this build (docs/porting.md) */
#else
        rattle_impact_nd_t nd;
        err = kinematic_nd(in, a, diff, &nd);
        if (err != RATTLE_OK) {
            return err;
        }
        out->klass = nd.klass;
        out->regime = nd.regime;
        out->cycle = nd.cycle;
        rattle_log2_t lV;
        (void)rattle_log2_uq(in->v_amp, 32u, &lV);
        lv = lV + nd.log2_u;
#endif
    } else {
        const rattle_log2_t sealed[2] = {log2_4b, log2_omega_n};
        err = paper_rebound(in, a, diff, model, sealed, out, &lv);
        if (err != RATTLE_OK) {
            return err;
        }
    }
    out->log2_v_d = lv;
    uint64_t v = 0u;
    err = rattle_exp2_uq(lv, 32u, &v);
    out->v_d = v;
    if (err != RATTLE_OK) {
        out->klass = (uint8_t)RATTLE_IMPACT_NONE;
        out->v_d = 0u;
        out->log2_v_d = INT32_MIN;
        return err;
    }
    return RATTLE_OK;
}

const char *rattle_impact_model_name(uint8_t model)
{
    if (model == (uint8_t)RATTLE_IMPACT_PAPER) {
        return "paper";
    }
    if (model == (uint8_t)RATTLE_IMPACT_KINEMATIC) {
        return "kinematic";
    }
    if (model == (uint8_t)RATTLE_IMPACT_REBOUND) {
        return "rebound";
    }
    return "?";
}
