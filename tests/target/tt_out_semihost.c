/* On-target output of the test runner, through semihosting. */
#include "semihost.h"
#include "tt_out.h"

void tt_out_puts(const char *s)
{
    rattle_semihost_puts(s);
}

void tt_out_put_i64(int64_t v)
{
    rattle_semihost_put_i64(v);
}

void tt_out_put_hex(uint64_t v)
{
    rattle_semihost_put_hex(v, v > 0xFFFFFFFFu ? 16u : 8u);
}
