/* The subcommands of rattle-sim (one source file each). Each returns a process exit status:
 * 0 success, 1 runtime failure, 2 usage or configuration error. */
#ifndef RATTLE_SIM_COMMANDS_H
#define RATTLE_SIM_COMMANDS_H

#include <stdbool.h>
#include <stdio.h>

/* rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE]
 * [--trace | --no-trace] [--printf] (the trace is off by default) */
int sim_cmd_run(int argc, char **argv);

/* What `rattle-sim run` does, from parsed arguments (also timed by `rattle-sim bench`). */
typedef struct sim_run_args {
    const char *scen; /* scenario file */
    const char *out;  /* output directory (created) */
    const char *can;  /* SocketCAN interface or NULL */
    const char *log;  /* candump -L log, NULL: OUT/bus.log; the null device: no text built */
    bool realtime;    /* pace the socket in real time */
    bool trace; /* write trace_<i>.csv at the scenario's trace_rate (--trace; off by default) */
    bool ref;   /* numbers of the large files through snprintf (--printf, the reference) */
    FILE *msg;  /* summary lines (stdout), NULL: none */
} sim_run_args_t;

/* Exit status as sim_cmd_run. */
int sim_run_scenario(const sim_run_args_t *a);

/* rattle-sim sweep --out DIR [--scenario FILE] [--duration S (3)] [--no-plot] */
int sim_cmd_sweep(int argc, char **argv);

/* rattle-sim validate --out DIR [--scenario FILE] [--quick] */
int sim_cmd_validate(int argc, char **argv);

/* rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] [--csv FILE]
 * [--min-within10 F] [--max-error F] [--min-class F] [--worst N]: library vs simulated truth
 * (fidelity.c) */
int sim_cmd_fidelity(int argc, char **argv);
/* rattle-sim bench [--scenario FILE] [--dir DIR] */
int sim_cmd_bench(int argc, char **argv);

/* arg asks a subcommand for its usage (-h, --help): it prints it on stdout, exit status 0. */
bool sim_help_arg(const char *arg);

/* Default scenario: host-sim/scenarios/table1.ini of the source tree. */
const char *sim_default_scenario(void);

#endif /* RATTLE_SIM_COMMANDS_H */
