/* Cortex-M4 startup interface shared by the image and the on-target tests. */
#ifndef RATTLE_PORT_STARTUP_H
#define RATTLE_PORT_STARTUP_H

/* Exit status of a run that ended in a fault handler (distinct from test failures, which exit 1).
 */
#define RATTLE_EXIT_FAULT 3u

/* Reset entry point (the ELF entry): initialises .data/.bss and calls main(). */
void rattle_reset_handler(void);

/* PendSV handler (weak in startup.c: a test or an image that uses PendSV as an interrupt source,
 * e.g. the stand-in for a receive or capture interrupt under QEMU, defines it). */
void rattle_pendsv_handler(void);

/* Set PendSV pending and wait for it: with interrupts enabled the handler has run on return. */
void rattle_pendsv_trigger(void);

#endif /* RATTLE_PORT_STARTUP_H */
