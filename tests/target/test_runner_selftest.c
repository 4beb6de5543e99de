/* Self-test of the on-target runner and the exit path: built twice. With RATTLE_SELFTEST_FAIL=0
 * every check holds and the image must exit 0; with 1 one check fails on purpose and the image
 * must exit non-zero (ctest WILL_FAIL), proving that a failing on-target assertion fails ctest.
 * With 2 the image takes a fault (an undefined instruction) and must exit non-zero too. */
#include <stdint.h>

#include "target_test.h"

#ifndef RATTLE_SELFTEST_FAIL
#error "define RATTLE_SELFTEST_FAIL to 0, 1 or 2"
#endif

int main(void);

static volatile int32_t opaque = 41; /* volatile: the compiler cannot fold the checks away */

static void test_arith(void)
{
    TT_EQ(opaque + 1, 42);
    TT_EQ_U((uint64_t)(uint32_t)opaque << 33, 0x5200000000ull);
    TT_CHECK(opaque > 0);
#if RATTLE_SELFTEST_FAIL == 1
    TT_EQ(opaque, 42); /* deliberate failure */
#endif
}

static void test_fault(void)
{
    TT_CHECK(1);
#if RATTLE_SELFTEST_FAIL == 2
    __asm__ volatile(".inst.w 0xf7f0a000"); /* permanently undefined: UsageFault -> HardFault */
#endif
}

static const tt_case_t cases[] = {TT_CASE(test_arith), TT_CASE(test_fault)};

int main(void)
{
    return tt_run("runner-selftest", cases, sizeof cases / sizeof cases[0]);
}
