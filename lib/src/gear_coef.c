/* Fixed-point initialisation of a gear pair's coefficients from its SI parameters. */
#include <stddef.h>

#include "gear_internal.h"
#include "rattle/advanced/gear.h"
#include "wide.h"

#define ONE60    ((uint64_t)1 << 60)
#define SQRT2_60 ((uint64_t)1630477228166597777u)

static void coef_zero(rattle_gear_coef_t *c)
{
    /* field-by-field so that no padding assumption is made */
    rattle_gear_coef_t z = {0};
    *c = z;
}

static rattle_u128_t u128(uint64_t x)
{
    rattle_u128_t r;
    r.hi = 0u;
    r.lo = x;
    return r;
}

static rattle_log2_t log2_or_min(uint64_t x, unsigned frac)
{
    rattle_log2_t l = (rattle_log2_t)INT32_MIN;
    (void)rattle_log2_uq(x, frac, &l);
    return l;
}

rattle_err_t rattle_gear_coef_init(const rattle_gear_params_t *p, rattle_gear_coef_t *c,
                                   rattle_diag_t *diag)
{
    if (c == NULL) {
        if (diag != NULL) {
            diag->field = RATTLE_FIELD_NONE;
            diag->why = RATTLE_ERR_NULL;
            diag->index = 0u;
        }
        return RATTLE_ERR_NULL;
    }
    coef_zero(c);
    rattle_err_t err = rattle_gear_check(p, diag);
    if (err != RATTLE_OK) {
        return err;
    }
    c->rb_pinion = p->rb_pinion;
    c->rb_wheel = p->rb_wheel;
    c->half_backlash = p->half_backlash;
    c->pinion_ratio = p->pinion_ratio;
    c->rms_ref = p->rms_ref;
    c->impact_model = p->impact_model;
    c->rms_model = p->rms_model;
    c->drag = p->drag;

    /* omega_n = r_bw sqrt(k / (1000 I_n)) with r_bw in um: q = k / (1000 I_n) in UQ4.60 */
    uint64_t q60 = rattle_u128_div_round(rattle_u128_shl(u128(p->stiffness), 60u),
                                         (uint64_t)p->inertia_w * 1000u);
    uint64_t sq60 = rattle_gear_sqrt60(q60);
    c->omega_n = rattle_mulshr_u64(p->rb_wheel, sq60, 28u);
    uint64_t z60 = rattle_gear_zeta60(p->zeta);
    uint64_t s1 = rattle_gear_sqrt60(ONE60 - rattle_mulshr_u64(z60, z60, 60u));
    c->omega_d = rattle_mulshr_u64(c->omega_n, s1, 60u);
    /* c_g = 2 zeta sqrt(1000 k I_n) / r_bw(um) */
    uint64_t ki = (uint64_t)p->stiffness * p->inertia_w * 1000u;
    uint64_t sq32 = rattle_u128_isqrt(rattle_u128_shl(u128(ki), 64u));
    uint64_t two_zeta_sq = rattle_mulshr_u64(sq32, z60, 59u);
    c->c_g = (two_zeta_sq + (p->rb_wheel / 2u)) / p->rb_wheel;
    uint64_t ga = rattle_gear_g_approx60(z60);
    uint64_t ge = rattle_gear_g_exact60(z60);
    c->g_approx = (uint32_t)((ga + ((uint64_t)1 << 29)) >> 30);
    c->g_exact = (uint32_t)((ge + ((uint64_t)1 << 29)) >> 30);
    /* the rebound model's window factor is relative to the exact g */
    uint64_t g = ((p->rms_model == (uint8_t)RATTLE_RMS_EXACT) ||
                  (p->impact_model == (uint8_t)RATTLE_IMPACT_REBOUND))
                     ? ge
                     : ga;
    uint64_t wg = rattle_mulshr_u64(c->omega_n, g, 60u);
    c->c19 = rattle_mulshr_u64(wg, SQRT2_60, 60u);
    /* r_bw / I_w = 1000 r_bw(um) / I_n */
    c->aw_per_torque =
        ((((uint64_t)p->rb_wheel * 1000u) << 32) + (p->inertia_w / 2u)) / p->inertia_w;
    /* r_bw / (r_bp I_w) = 1e9 r_bw / (r_bp I_n) */
    c->crit_per_torque = rattle_u128_div_round(
        rattle_u128_mul((uint64_t)p->rb_wheel * 1000000000u, (uint64_t)1 << 32),
        (uint64_t)p->rb_pinion * p->inertia_w);
    c->rb_pinion_m = (((uint64_t)p->rb_pinion << 32) + 500000u) / 1000000u;
    c->backlash_q64 =
        rattle_u128_div_round(rattle_u128_shl(u128(p->half_backlash), 64u), 1000000000u);
    c->wheel_per_pinion =
        (uint32_t)((((uint64_t)p->rb_pinion << 24) + (p->rb_wheel / 2u)) / p->rb_wheel);
    c->log2_omega_n_g = log2_or_min(wg, 32u);
    c->log2_rms_ref = log2_or_min(rattle_muldiv_u64(p->rms_ref, (uint64_t)1 << 40, 1000u), 40u);
    c->log2_4b = log2_or_min(c->backlash_q64, 62u);
    c->log2_omega_n = log2_or_min(c->omega_n, 32u);
    return RATTLE_OK;
}
