/* Bit-exact: every fixed-point result of the ARM build of lib equals the host build's, on the
 * recorded vector set (generated at build time by vectors/fix_vectors_gen.c on the host). */
#include <stdint.h>

#include "fix_vectors.h"
#include "target_test.h"

int main(void);

static void test_fix_bitexact(void)
{
    uint32_t per_fn[FV_FN_COUNT] = {0};
    uint32_t bad_fn[FV_FN_COUNT] = {0};
    for (uint32_t i = 0; i < fv_vector_count; i++) {
        const fv_vector_t *v = &fv_vectors[i];
        fv_out_t got;
        fv_eval(&v->in, &got);
        const uint8_t fn = v->in.fn < (uint8_t)FV_FN_COUNT ? v->in.fn : 0u;
        per_fn[fn]++;
        const int same = got.r0 == v->want.r0 && got.r1 == v->want.r1 && got.err == v->want.err;
        if (!same && ++bad_fn[fn] <= 2u) { /* show the first differences of each function */
            tt_note(fv_fn_name(fn), (int64_t)i);
            TT_EQ_U(got.r0, v->want.r0);
            TT_EQ_U(got.r1, v->want.r1);
            TT_EQ(got.err, v->want.err);
        }
    }
    tt_note("vectors compared", (int64_t)fv_vector_count);
    TT_CHECK(fv_vector_count >= (uint32_t)FV_FN_COUNT * 100u);
    for (uint8_t fn = 0; fn < (uint8_t)FV_FN_COUNT; fn++) {
        tt_note(fv_fn_name(fn), (int64_t)per_fn[fn]);
        TT_CHECK(per_fn[fn] > 0u); /* every function was exercised */
        TT_EQ(bad_fn[fn], 0);      /* mismatches of this function, host vs target */
    }
}

static const tt_case_t cases[] = {TT_CASE(test_fix_bitexact)};

int main(void)
{
    return tt_run("fix-bitexact", cases, sizeof cases / sizeof cases[0]);
}
