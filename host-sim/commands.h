/* The subcommands of rattle-sim (one source file each). Each returns a process exit status:
 * 0 success, 1 runtime failure, 2 usage or configuration error. */
#ifndef RATTLE_SIM_COMMANDS_H
#define RATTLE_SIM_COMMANDS_H

/* rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE] */
int sim_cmd_run(int argc, char **argv);

/* rattle-sim sweep --out DIR [--scenario FILE] [--duration S (3)] [--no-plot] */
int sim_cmd_sweep(int argc, char **argv);

/* rattle-sim validate --out DIR [--scenario FILE] [--quick] */
int sim_cmd_validate(int argc, char **argv);

/* rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] [--csv FILE]
 * [--min-within10 F] [--max-error F] [--min-class F] [--worst N]: library vs simulated truth
 * (fidelity.c) */
int sim_cmd_fidelity(int argc, char **argv);
/* rattle-sim bench [--scenario FILE] */
int sim_cmd_bench(int argc, char **argv);

/* Default scenario: host-sim/scenarios/table1.ini of the source tree. */
const char *sim_default_scenario(void);

#endif /* RATTLE_SIM_COMMANDS_H */
