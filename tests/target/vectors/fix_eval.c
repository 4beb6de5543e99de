/* Evaluate fixed-point vectors through lib (see fix_eval.h). */
#include "fix_eval.h"

#include "rattle/advanced/fix.h"

/* Two's complement reinterpretation without implementation-defined conversions. */
static int64_t as_i64(uint64_t u)
{
    return (u <= (uint64_t)INT64_MAX) ? (int64_t)u : -(int64_t)(~u) - 1;
}

static int32_t as_i32(uint64_t u)
{
    const uint32_t v = (uint32_t)u;
    return (v <= (uint32_t)INT32_MAX) ? (int32_t)v : -(int32_t)(~v) - 1;
}

static uint64_t bits_i64(int64_t v)
{
    return (uint64_t)v;
}

static uint64_t bits_i32(int32_t v)
{
    return (uint64_t)(uint32_t)v;
}

void fv_eval(const fv_in_t *in, fv_out_t *out)
{
    int32_t r32 = 0;
    uint64_t r64 = 0u;
    rattle_q31_t s = 0;
    rattle_q31_t c = 0;
    out->r0 = 0u;
    out->r1 = 0u;
    out->err = RATTLE_OK;
    switch ((fv_fn_t)in->fn) {
    case FV_SAT32:
        out->r0 = bits_i32(rattle_sat32(as_i64(in->a)));
        break;
    case FV_RSHIFT_ROUND:
        out->r0 = bits_i64(rattle_rshift_round(as_i64(in->a), in->k));
        break;
    case FV_Q16_ADD_SAT:
        out->r0 = bits_i32(rattle_q16_add_sat(as_i32(in->a), as_i32(in->b)));
        break;
    case FV_Q16_SUB_SAT:
        out->r0 = bits_i32(rattle_q16_sub_sat(as_i32(in->a), as_i32(in->b)));
        break;
    case FV_Q16_MUL:
        out->r0 = bits_i32(rattle_q16_mul(as_i32(in->a), as_i32(in->b)));
        break;
    case FV_Q31_MUL:
        out->r0 = bits_i32(rattle_q31_mul(as_i32(in->a), as_i32(in->b)));
        break;
    case FV_Q30_MUL:
        out->r0 = bits_i32(rattle_q30_mul(as_i32(in->a), as_i32(in->b)));
        break;
    case FV_DIV_Q:
        out->err = rattle_div_q(as_i64(in->a), as_i64(in->b), in->k, &r32);
        out->r0 = bits_i32(r32);
        break;
    case FV_UDIV_Q64:
        out->err = rattle_udiv_q64(in->a, in->b, in->k, &r64);
        out->r0 = r64;
        break;
    case FV_ISQRT64:
        out->r0 = rattle_isqrt64(in->a);
        break;
    case FV_SQRT_UQ:
        out->r0 = rattle_sqrt_uq((uint32_t)in->a, in->k);
        break;
    case FV_LOG2_UQ:
        out->err = rattle_log2_uq(in->a, in->k, &r32);
        out->r0 = bits_i32(r32);
        break;
    case FV_EXP2_UQ:
        out->err = rattle_exp2_uq(as_i32(in->a), in->k, &r64);
        out->r0 = r64;
        break;
    case FV_EXP_NEG_Q16:
        out->err = rattle_exp_neg_q16(as_i32(in->a), &r32);
        out->r0 = bits_i32(r32);
        break;
    case FV_SINCOS_Q31:
        rattle_sincos_q31((rattle_angle_t)in->a, &s, &c);
        out->r0 = bits_i32(s);
        out->r1 = bits_i32(c);
        break;
    case FV_SINCOS_FAST_Q31:
        rattle_sincos_fast_q31((rattle_angle_t)in->a, &s, &c);
        out->r0 = bits_i32(s);
        out->r1 = bits_i32(c);
        break;
    case FV_ASIN_Q30:
        out->err = rattle_asin_q30(as_i32(in->a), &r32);
        out->r0 = bits_i32(r32);
        break;
    case FV_FN_COUNT:
    default:
        out->err = RATTLE_ERR_STATE;
        break;
    }
}

const char *fv_fn_name(uint8_t fn)
{
    static const char *const names[FV_FN_COUNT] = {
        "sat32",   "rshift_round", "q16_add_sat", "q16_sub_sat", "q16_mul",        "q31_mul",
        "q30_mul", "div_q",        "udiv_q64",    "isqrt64",     "sqrt_uq",        "log2_uq",
        "exp2_uq", "exp_neg_q16",  "sincos_q31",  "asin_q30",    "sincos_fast_q31"};
    return (fn < (uint8_t)FV_FN_COUNT) ? names[fn] : "?";
}
