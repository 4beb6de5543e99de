/* Bit-exact: the ARM build of the estimator (over a recorded 8 s sample stream with faults) and
 * of the drag and oil models (over recorded points) gives the host build's results word for
 * word (vectors/lib_vectors_gen.c records them on the host at build time). */
#include <stdint.h>

#include "lib_vectors.h"
#include "target_test.h"

int main(void);

static lv_ctx_t ctx;

static void test_lib_bitexact(void)
{
    uint32_t per_kind[LV_KIND_COUNT] = {0};
    uint32_t bad_kind[LV_KIND_COUNT] = {0};
    lv_init(&ctx);
    for (uint32_t i = 0; i < lv_record_count; i++) {
        const lv_rec_t *r = &lv_records[i];
        uint32_t got[7];
        lv_eval(&ctx, r, got);
        const uint32_t k = r->kind < (uint32_t)LV_KIND_COUNT ? r->kind : 0u;
        per_kind[k]++;
        uint32_t diff = 0u;
        for (unsigned w = 0; w < 7u; w++) {
            diff |= (got[w] != r->out[w]) ? (1u << w) : 0u;
        }
        if (diff != 0u && ++bad_kind[k] <= 2u) {
            tt_note(lv_kind_name(k), (int64_t)i);
            for (unsigned w = 0; w < 7u; w++) {
                TT_EQ_U(got[w], r->out[w]);
            }
        }
    }
    tt_note("records compared", (int64_t)lv_record_count);
    for (uint32_t k = 0; k < (uint32_t)LV_KIND_COUNT; k++) {
        tt_note(lv_kind_name(k), (int64_t)per_kind[k]);
        TT_CHECK(per_kind[k] > 0u);
        TT_EQ(bad_kind[k], 0); /* records of this kind that differ from the host */
    }
    /* the stream must have reached a valid estimate: otherwise it compared zeros */
    rattle_est_out_t o;
    TT_EQ(rattle_est_get(&ctx.est, &o), RATTLE_OK);
    tt_note("estimator outputs in the stream", (int64_t)o.counters.outputs);
    tt_note("estimator resets in the stream", (int64_t)o.counters.resets);
    TT_CHECK(o.counters.outputs >= 10u); /* ~40 blocks/s averaged by 8, minus the resets */
    TT_CHECK(o.counters.resets >= 4u);   /* missing, step, low burst, gap */
}

static const tt_case_t cases[] = {TT_CASE(test_lib_bitexact)};

int main(void)
{
    return tt_run("lib-bitexact", cases, sizeof cases / sizeof cases[0]);
}
