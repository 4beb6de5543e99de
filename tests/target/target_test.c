/* The on-target test runner. Output goes through tt_out_puts(), provided by tt_out_*.c. */
#include "target_test.h"

#include "tt_out.h"

/* The runner is the single owner of its counters: one test image runs one suite. */
static uint32_t checks_run;
static uint32_t checks_failed;
static uint32_t failures_printed;

enum { TT_MAX_PRINTED_FAILURES = 20 };

static void put_location(const char *expr, const char *file, int line)
{
    tt_out_puts("  FAILED ");
    tt_out_puts(file);
    tt_out_puts(":");
    tt_out_put_i64(line);
    tt_out_puts(": ");
    tt_out_puts(expr);
}

bool tt_check(bool ok, const char *expr, const char *file, int line)
{
    checks_run++;
    if (!ok) {
        checks_failed++;
        if (failures_printed++ < TT_MAX_PRINTED_FAILURES) {
            put_location(expr, file, line);
            tt_out_puts("\n");
        }
    }
    return ok;
}

bool tt_check_eq(int64_t got, int64_t want, const char *expr, const char *file, int line)
{
    const bool ok = got == want;
    checks_run++;
    if (!ok) {
        checks_failed++;
        if (failures_printed++ < TT_MAX_PRINTED_FAILURES) {
            put_location(expr, file, line);
            tt_out_puts(": got ");
            tt_out_put_i64(got);
            tt_out_puts(" (");
            tt_out_put_hex((uint64_t)got);
            tt_out_puts("), want ");
            tt_out_put_i64(want);
            tt_out_puts(" (");
            tt_out_put_hex((uint64_t)want);
            tt_out_puts(")\n");
        }
    }
    return ok;
}

bool tt_check_eq_u(uint64_t got, uint64_t want, const char *expr, const char *file, int line)
{
    const bool ok = got == want;
    checks_run++;
    if (!ok) {
        checks_failed++;
        if (failures_printed++ < TT_MAX_PRINTED_FAILURES) {
            put_location(expr, file, line);
            tt_out_puts(": got ");
            tt_out_put_hex(got);
            tt_out_puts(", want ");
            tt_out_put_hex(want);
            tt_out_puts("\n");
        }
    }
    return ok;
}

void tt_note(const char *label, int64_t value)
{
    tt_out_puts("  ");
    tt_out_puts(label);
    tt_out_puts(" = ");
    tt_out_put_i64(value);
    tt_out_puts("\n");
}

uint32_t tt_checks_run(void)
{
    return checks_run;
}

int tt_run(const char *suite, const tt_case_t *cases, size_t n)
{
    uint32_t cases_failed = 0u;
    tt_out_puts("suite ");
    tt_out_puts(suite);
    tt_out_puts("\n");
    for (size_t i = 0u; i < n; i++) {
        const uint32_t before_run = checks_run;
        const uint32_t before_failed = checks_failed;
        cases[i].fn();
        const uint32_t ran = checks_run - before_run;
        const bool ok = (checks_failed == before_failed) && ran > 0u;
        if (!ok) {
            cases_failed++;
        }
        tt_out_puts(ok ? "PASS " : "FAIL ");
        tt_out_puts(cases[i].name);
        tt_out_puts(" (");
        tt_out_put_i64(ran);
        tt_out_puts(ran == 0u ? " checks: a case that checks nothing fails)\n" : " checks)\n");
    }
    tt_out_puts(suite);
    tt_out_puts(": ");
    tt_out_put_i64((int64_t)(n - cases_failed));
    tt_out_puts("/");
    tt_out_put_i64((int64_t)n);
    tt_out_puts(" cases passed, ");
    tt_out_put_i64(checks_run);
    tt_out_puts(" checks, ");
    tt_out_put_i64(checks_failed);
    tt_out_puts(" failed\n");
    return (cases_failed == 0u && checks_run > 0u) ? 0 : 1;
}
