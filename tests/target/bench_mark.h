/* Instruction-count markers for the QEMU trace count (tools/insn_count.py): the instructions
 * executed after entering rattle_mark_start() up to entering rattle_mark_stop() form one window;
 * rattle_mark_phase() separates groups of windows (one group per measured operation). The
 * functions are empty and never inlined; only their addresses matter. */
#ifndef RATTLE_PORT_BENCH_MARK_H
#define RATTLE_PORT_BENCH_MARK_H

#include <stdint.h>

void rattle_mark_start(void);
void rattle_mark_stop(void);
void rattle_mark_phase(void);

/* Start phase n of a bench: rattle_mark_phase() and the line "phase <n> <name>" that
 * insn_count.py takes the phase's name from. */
void rattle_bench_phase(unsigned n, const char *name);

/* Print one figure of a bench: "<name> = <v> <unit>". */
void rattle_bench_figure(const char *name, uint64_t v, const char *unit);

#endif /* RATTLE_PORT_BENCH_MARK_H */
