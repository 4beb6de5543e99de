/* Minimal Arm semihosting output for the on-target image and tests (QEMU: -semihosting-config
 * enable=on,target=native). Text (SYS_WRITE0) goes to QEMU's stderr; rattle_semihost_exit() ends
 * QEMU with the given process exit status, so ctest sees a failing run. No stdio, no heap. */
#ifndef RATTLE_PORT_SEMIHOST_H
#define RATTLE_PORT_SEMIHOST_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write a NUL-terminated string (SYS_WRITE0). */
void rattle_semihost_puts(const char *s);

/* Write a signed decimal integer. */
void rattle_semihost_put_i64(int64_t v);

/* Write an unsigned decimal integer. */
void rattle_semihost_put_u64(uint64_t v);

/* Write v as 0x-prefixed hexadecimal with `digits` digits (1..16). */
void rattle_semihost_put_hex(uint64_t v, unsigned digits);

/* End the program: SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit and `status`
 * (QEMU exits with that status, 0..255). Never returns. */
_Noreturn void rattle_semihost_exit(uint32_t status);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_PORT_SEMIHOST_H */
