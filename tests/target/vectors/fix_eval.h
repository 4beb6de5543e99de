/* One fixed-point vector: which lib function, its arguments, and its results as raw bit patterns.
 * fix_eval.c evaluates a vector by calling lib; the SAME file is compiled into the host generator
 * (host build of lib -> expected results) and into the on-target test (ARM build of lib -> results
 * compared bit for bit). Host-compilable, freestanding. */
#ifndef RATTLE_FIX_EVAL_H
#define RATTLE_FIX_EVAL_H

#include <stdint.h>

/* Functions of lib/include/rattle/advanced/fix.h under test. */
typedef enum fv_fn {
    FV_SAT32 = 0,       /* a: int64 x */
    FV_RSHIFT_ROUND,    /* a: int64 x, k: sh */
    FV_Q16_ADD_SAT,     /* a, b: Q15.16 */
    FV_Q16_SUB_SAT,     /* a, b: Q15.16 */
    FV_Q16_MUL,         /* a, b: Q15.16 */
    FV_Q31_MUL,         /* a, b: Q0.31 */
    FV_Q30_MUL,         /* a, b: Q1.30 */
    FV_DIV_Q,           /* a: int64 num, b: int64 den, k: frac */
    FV_UDIV_Q64,        /* a: uint64 num, b: uint64 den, k: frac */
    FV_ISQRT64,         /* a: uint64 x */
    FV_SQRT_UQ,         /* a: uint32 x, k: frac */
    FV_LOG2_UQ,         /* a: uint64 x, k: frac */
    FV_EXP2_UQ,         /* a: Q7.24 y, k: frac */
    FV_EXP_NEG_Q16,     /* a: Q15.16 x */
    FV_SINCOS_Q31,      /* a: phase */
    FV_ASIN_Q30,        /* a: Q1.30 x */
    FV_SINCOS_FAST_Q31, /* a: phase */
    FV_FN_COUNT
} fv_fn_t;

/* Arguments: raw 64-bit patterns (narrowed to the parameter type by fix_eval.c). */
typedef struct fv_in {
    uint64_t a;
    uint64_t b;
    uint8_t fn; /* fv_fn_t */
    uint8_t k;  /* shift / fractional-bit count where the function takes one */
} fv_in_t;

/* Results: r0 is the main result, r1 the second (cosine for sincos), err the rattle_err_t. */
typedef struct fv_out {
    uint64_t r0;
    uint64_t r1;
    int32_t err;
} fv_out_t;

/* Evaluate one vector through lib. Unknown fn: err = RATTLE_ERR_STATE, results 0. */
void fv_eval(const fv_in_t *in, fv_out_t *out);

/* Short name of a function id, for reports. */
const char *fv_fn_name(uint8_t fn);

#endif /* RATTLE_FIX_EVAL_H */
