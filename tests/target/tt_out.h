/* Output backend of the on-target test runner: semihosting on the target (tt_out_semihost.c),
 * stdio when the same tests are compiled for the host (tt_out_stdio.c). */
#ifndef RATTLE_TT_OUT_H
#define RATTLE_TT_OUT_H

#include <stdint.h>

void tt_out_puts(const char *s);
void tt_out_put_i64(int64_t v);
void tt_out_put_hex(uint64_t v);

#endif /* RATTLE_TT_OUT_H */
