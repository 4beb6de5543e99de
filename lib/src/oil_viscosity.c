/* Oil kinematic viscosity against temperature: two-point Walther / ASTM D341 line in the log2
 * domain. log10 log10 Z = A - B log10 T is the same straight line as log2 log2 Z = A' - B log2 T
 * (both axes only scale and shift), so the line through the 40 and 100 degC points is
 * interpolated directly in Q7.24 log2 coordinates. Z = nu + 0.7, nu in mm^2/s. */
#include "drag_internal.h"

#include <stddef.h>

/* Constants, Q7.24 (computed in double, rounded; docs/drag.md). */
#define LOG2_1000_Q24    ((int64_t)167198116)    /* log2(1000) */
#define X40_Q24          ((int64_t)139095034)    /* log2(313.15 K) */
#define DX_Q24           ((int64_t)4242988)      /* log2(373.15 K) - X40 */
#define KELVIN_Q16       ((int64_t)17901158)     /* 273.15 K in Q15.16 */
#define Z_OFFSET_Q32     ((uint64_t)3006477107u) /* 0.7 in UQ32.32 */
#define LOG2Z_MAX_Q24    ((int64_t)0x78000000) /* 120 in Q24; beyond: nu > 2^120 mm^2/s, overflow */
#define LOG2Z_LINEAR_Q24 ((int64_t)0x1F000000) /* 31 in Q24; below: subtract 0.7 in UQ32.32 */

#define NU40_MIN  2000u
#define NU40_MAX  2000000u
#define NU100_MIN 1000u

static rattle_err_t oil_fail(rattle_diag_t *diag, rattle_field_t field, rattle_err_t why)
{
    if (diag != NULL) {
        diag->field = field;
        diag->why = why;
        diag->index = 0;
    }
    return why;
}

rattle_err_t rattle_oil_check(const rattle_oil_params_t *oil, rattle_diag_t *diag)
{
    if (oil == NULL) {
        return oil_fail(diag, RATTLE_FIELD_NONE, RATTLE_ERR_NULL);
    }
    if (oil->nu40 < NU40_MIN) {
        return oil_fail(diag, RATTLE_FIELD_OIL_NU40, RATTLE_ERR_BELOW_MIN);
    }
    if (oil->nu40 > NU40_MAX) {
        return oil_fail(diag, RATTLE_FIELD_OIL_NU40, RATTLE_ERR_ABOVE_MAX);
    }
    if (oil->nu100 < NU100_MIN) {
        return oil_fail(diag, RATTLE_FIELD_OIL_NU100, RATTLE_ERR_BELOW_MIN);
    }
    if (oil->nu100 >= oil->nu40) {
        return oil_fail(diag, RATTLE_FIELD_OIL_NU100, RATTLE_ERR_INCONSISTENT);
    }
    return oil_fail(diag, RATTLE_FIELD_NONE, RATTLE_OK);
}

/* log2(log2(Z)) for Z = nu + 0.7, nu in 1e-3 mm^2/s (>= 1000, so Z >= 1.7, log2 Z > 0.76). */
static rattle_err_t walther_y(uint32_t nu_milli, int64_t *y)
{
    rattle_log2_t lz_raw;
    rattle_err_t err = rattle_log2_uq((uint64_t)nu_milli + 700u, 0u, &lz_raw);
    if (err != RATTLE_OK) {
        return err;
    }
    int64_t lz = (int64_t)lz_raw - LOG2_1000_Q24; /* log2 Z, Q24, > 0 */
    rattle_log2_t yy;
    err = rattle_log2_uq((uint64_t)lz, 24u, &yy);
    *y = yy;
    return err;
}

rattle_err_t rattle_drag_walther_line(const rattle_oil_params_t *oil, int32_t *y40,
                                      int64_t *slope_q32)
{
    int64_t a = 0;
    int64_t b = 0;
    rattle_err_t err = walther_y(oil->nu40, &a);
    if (err == RATTLE_OK) {
        err = walther_y(oil->nu100, &b);
    }
    if (err != RATTLE_OK) {
        return err;
    }
    /* |y100 - y40| < 2^28 (Q24 of < 16), times 2^32: < 2^60, fits int64 */
    *y40 = (int32_t)a;
    *slope_q32 = rattle_drag_div_round((b - a) * (int64_t)0x100000000LL, DX_Q24); /* 2^32 */
    return RATTLE_OK;
}

rattle_err_t rattle_drag_walther_eval(int32_t y40, int64_t slope_q32, rattle_q16_t temp_c,
                                      rattle_log2_t *log2_nu)
{
    *log2_nu = INT32_MIN;
    if (temp_c < RATTLE_OIL_TEMP_MIN) {
        return RATTLE_ERR_BELOW_MIN;
    }
    if (temp_c > RATTLE_OIL_TEMP_MAX) {
        return RATTLE_ERR_ABOVE_MAX;
    }
    /* T_K in Q15.16 is 253.15 .. 393.15 K: positive. */
    rattle_log2_t x;
    const int64_t temp_k = (int64_t)temp_c + KELVIN_Q16;
    rattle_err_t err = rattle_log2_uq((uint64_t)temp_k, 16u, &x);
    if (err != RATTLE_OK) {
        return err;
    }
    /* y = y40 + slope (x - x40); |x - x40| < 2^23, |slope| < 2^36 (Q32 of < 16): fits int64 */
    int64_t y = (int64_t)y40 +
                rattle_drag_div_round(slope_q32 * ((int64_t)x - X40_Q24), (int64_t)0x100000000LL);
    if (y >= (int64_t)0x7000000) {  /* 7 in Q24 */
        return RATTLE_ERR_OVERFLOW; /* log2 Z >= 128 */
    }
    uint64_t lz;
    err = rattle_exp2_uq((rattle_log2_t)y, 24u, &lz); /* log2 Z, UQ.24 */
    if (err != RATTLE_OK) {
        return err;
    }
    if ((int64_t)lz > LOG2Z_MAX_Q24) {
        return RATTLE_ERR_OVERFLOW;
    }
    if ((int64_t)lz >= LOG2Z_LINEAR_Q24) {
        /* 0.7 / Z < 2^-31: below 1 LSB of the Q7.24 logarithm. */
        *log2_nu = (rattle_log2_t)lz;
        return RATTLE_OK;
    }
    uint64_t z;
    err = rattle_exp2_uq((rattle_log2_t)lz, 32u, &z); /* Z in UQ32.32, Z < 2^31 */
    if (err != RATTLE_OK) {
        return err;
    }
    if (z <= Z_OFFSET_Q32) {
        return RATTLE_ERR_DOMAIN; /* cannot happen for Z > 1; kept as a guard */
    }
    return rattle_log2_uq(z - Z_OFFSET_Q32, 32u, log2_nu);
}

/* cppcheck-suppress misra-c2012-8.7 ; DEV-005 */
rattle_err_t rattle_oil_log2_viscosity(const rattle_oil_params_t *oil, rattle_q16_t temp_c,
                                       rattle_log2_t *log2_nu)
{
    if (log2_nu == NULL) {
        return RATTLE_ERR_NULL;
    }
    *log2_nu = INT32_MIN;
    rattle_err_t err = rattle_oil_check(oil, NULL);
    if (err != RATTLE_OK) {
        return err;
    }
    int32_t y40;
    int64_t slope;
    err = rattle_drag_walther_line(oil, &y40, &slope);
    if (err != RATTLE_OK) {
        return err;
    }
    err = rattle_drag_walther_eval(y40, slope, temp_c, log2_nu);
    if (err != RATTLE_OK) {
        *log2_nu = INT32_MIN;
    }
    return err;
}

rattle_err_t rattle_oil_viscosity(const rattle_oil_params_t *oil, rattle_q16_t temp_c,
                                  rattle_visc_t *nu)
{
    if (nu == NULL) {
        return RATTLE_ERR_NULL;
    }
    *nu = 0;
    rattle_log2_t ln;
    rattle_err_t err = rattle_oil_log2_viscosity(oil, temp_c, &ln);
    if (err != RATTLE_OK) {
        return err;
    }
    if (ln >= (rattle_log2_t)0x10000000) { /* 16 in Q7.24 */
        *nu = UINT32_MAX;
        return RATTLE_ERR_OVERFLOW;
    }
    uint64_t v;
    err = rattle_exp2_uq(ln, RATTLE_VISC_FRAC, &v);
    if ((err != RATTLE_OK) || (v > UINT32_MAX)) {
        *nu = UINT32_MAX;
        return RATTLE_ERR_OVERFLOW;
    }
    *nu = (rattle_visc_t)v;
    return RATTLE_OK;
}
