/* A tiny on-target test runner (no cmocka on the target): checks that report through a
 * caller-supplied output (semihosting on the target, stdout on the host), keep counting after a
 * failure, and a runner whose return value is the process exit status (0 = all passed). */
#ifndef RATTLE_TARGET_TEST_H
#define RATTLE_TARGET_TEST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef void (*tt_fn_t)(void);

/* One test case: a name and a function made of TT_* checks. */
typedef struct tt_case {
    const char *name;
    tt_fn_t fn;
} tt_case_t;

/* Record one check; prints file:line and the expression when it fails. Returns `ok`. */
bool tt_check(bool ok, const char *expr, const char *file, int line);

/* Record an equality check of two integers; prints both values (decimal and hex) on failure. */
bool tt_check_eq(int64_t got, int64_t want, const char *expr, const char *file, int line);

/* Same for unsigned 64-bit values. */
bool tt_check_eq_u(uint64_t got, uint64_t want, const char *expr, const char *file, int line);

/* Print a line of free text (an informational figure, e.g. a size). */
void tt_note(const char *label, int64_t value);

/* Run every case, print "PASS"/"FAIL" per case and a summary; returns 0 if all checks passed,
 * 1 otherwise (also 1 if no check at all ran: a test that checks nothing cannot pass). */
int tt_run(const char *suite, const tt_case_t *cases, size_t n);

/* Number of checks executed so far (for tests that verify they ran what they meant to). */
uint32_t tt_checks_run(void);

#define TT_CHECK(cond) ((void)tt_check((cond), #cond, __FILE__, __LINE__))
#define TT_EQ(got, want)                                                                           \
    ((void)tt_check_eq((int64_t)(got), (int64_t)(want), #got " == " #want, __FILE__, __LINE__))
#define TT_EQ_U(got, want)                                                                         \
    ((void)tt_check_eq_u((uint64_t)(got), (uint64_t)(want), #got " == " #want, __FILE__, __LINE__))
#define TT_CASE(fn)                                                                                \
    {                                                                                              \
#fn, fn                                                                                    \
    }

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_TARGET_TEST_H */
