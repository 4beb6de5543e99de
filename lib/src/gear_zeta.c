/* zeta of a gear pair recovered from its coefficients (rattle/advanced/gear.h). */
#include <stddef.h>

#include "rattle/advanced/gear.h"
#include "wide.h"

uint32_t rattle_gear_zeta_q30(const rattle_gear_coef_t *c)
{
    if ((c == NULL) || (c->omega_n == 0u)) {
        return 0u;
    }
    /* zeta = c_g omega_n / (2 k) with k = omega_n^2 I_w / r_bw^2 and I_w = r_bw / aw_per_torque:
     * zeta = c_g aw_per_torque r_bw / (2 omega_n) */
    uint64_t p = rattle_mulshr_u64(c->c_g, c->aw_per_torque, 32u); /* UQ32.32 */
    rattle_u128_t n = rattle_u128_shl(rattle_u128_mul(p, c->rb_wheel), 30u);
    uint64_t twice_zeta_e6 = rattle_u128_div_round(n, c->omega_n); /* 2e6 zeta in Q30 */
    return (uint32_t)((twice_zeta_e6 + 1000000u) / 2000000u);
}
