/* Instruction-count markers for the QEMU trace count (tools/insn_count.py): the instructions
 * executed after entering rattle_mark_start() up to entering rattle_mark_stop() form one window;
 * rattle_mark_phase() separates groups of windows (one group per measured operation). The
 * functions are empty and never inlined; only their addresses matter. */
#ifndef RATTLE_PORT_BENCH_MARK_H
#define RATTLE_PORT_BENCH_MARK_H

void rattle_mark_start(void);
void rattle_mark_stop(void);
void rattle_mark_phase(void);

#endif /* RATTLE_PORT_BENCH_MARK_H */
