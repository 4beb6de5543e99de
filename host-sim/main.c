/* rattle-sim: plant simulator of the idling gearbox (see docs/simulation.md).
 *
 *   rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE]
 *                  [--trace | --no-trace] [--printf]
 *   rattle-sim sweep --out DIR [--scenario FILE] [--duration S] [--no-plot]
 *   rattle-sim validate --out DIR [--scenario FILE] [--quick]
 *   rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] [--csv F]
 *                       [--min-within10 F] [--max-error F] [--min-class F] [--worst N]
 *   rattle-sim bench [--scenario FILE] [--dir DIR]
 *   rattle-sim --version | --help
 * Exit status: 0 success, 1 runtime failure, 2 usage error or invalid scenario / gearbox file. */
#include <stdio.h>
#include <string.h>

#include "commands.h"

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage:\n"
        "  rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE] "
        "[--trace | --no-trace] [--printf]\n"
        "  rattle-sim sweep --out DIR [--scenario FILE] [--duration S] [--no-plot]\n"
        "  rattle-sim validate --out DIR [--scenario FILE] [--quick]\n"
        "  rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] "
        "[--csv FILE] [--min-within10 F] [--max-error F] [--min-class F] [--worst N]\n"
        "  rattle-sim bench [--scenario FILE] [--dir DIR]\n"
        "  rattle-sim --version | --help\n"
        "default scenario: %s\n"
        "\n"
        "run: simulate SCENARIO into DIR: truth.csv, impacts_<i>.csv, sensor.csv, edges.csv and\n"
        "  the bus log (DIR/bus.log)\n"
        "  --can IFACE        also send the frames on SocketCAN interface IFACE\n"
        "  --realtime         pace the frames in real time (with --can)\n"
        "  --log FILE         the candump -L log here instead of DIR/bus.log\n"
        "  --trace, --no-trace  write trace_<i>.csv at the scenario's trace_rate (off)\n"
        "  --printf           format the large files with snprintf (slower; the reference\n"
        "                     the fast number formatting is checked against)\n"
        "sweep: the paper's Fig. 9 (b, k_g, I_w at 1/3 .. 5/3, zeta 0.02 .. 0.10)\n"
        "  --scenario FILE    operating point (default above); --duration S plant time per\n"
        "                     case (3); --no-plot no PNGs\n"
        "validate: the library's estimate against the truth over a grid (--quick: fewer)\n"
        "fidelity: the library against the truth at random operating points\n"
        "  --points N, --seed S, --jobs J   points (200), seed (1), worker processes (2)\n"
        "  --settle P, --periods P          excitation periods skipped (10), then averaged "
        "(20)\n"
        "  --csv FILE                       one row per point\n"
        "  --min-within10 F, --max-error F, --min-class F (also --min-within10-certain,\n"
        "    --max-error-certain, --max-flagged): gates as fractions (0.95 = 95 %%), exit 1\n"
        "    when the rebound model misses one\n"
        "  --worst N                        print the N worst points\n"
        "bench: speed and accuracy figures (--dir DIR: where the runs write)\n"
        "Each subcommand's --help prints its own usage.\n"
        "exit status: 0 success; 1 runtime failure (an output cannot be written, a fidelity\n"
        "gate missed); 2 usage error or invalid scenario or gearbox file (the message names\n"
        "file, line, section and key)\n",
        sim_default_scenario());
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "run") == 0) {
        return sim_cmd_run(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "sweep") == 0) {
        return sim_cmd_sweep(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "validate") == 0) {
        return sim_cmd_validate(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "fidelity") == 0) {
        return sim_cmd_fidelity(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "bench") == 0) {
        return sim_cmd_bench(argc - 2, argv + 2);
    }
    if (strcmp(cmd, "-V") == 0 || strcmp(cmd, "--version") == 0) {
        printf("rattle-sim %s\n", RATTLE_SIM_VERSION);
        return 0;
    }
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return 0;
    }
    fprintf(stderr, "rattle-sim: unknown command '%s'\n", cmd);
    usage(stderr);
    return 2;
}
