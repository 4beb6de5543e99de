/* rattle-sim: plant simulator of the idling gearbox (see docs/simulation.md).
 *
 *   rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE]
 *                  [--trace | --no-trace] [--printf]
 *   rattle-sim sweep --out DIR [--scenario FILE] [--duration S] [--no-plot]
 *   rattle-sim validate --out DIR [--scenario FILE] [--quick]
 *   rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] [--csv F]
 *                       [--min-within10 F] [--max-error F] [--min-class F] [--worst N]
 *   rattle-sim bench [--scenario FILE] [--dir DIR] */
#include <stdio.h>
#include <string.h>

#include "commands.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage:\n"
            "  rattle-sim run SCENARIO --out DIR [--can IFACE] [--realtime] [--log FILE] "
            "[--trace | --no-trace] [--printf]\n"
            "  rattle-sim sweep --out DIR [--scenario FILE] [--duration S] [--no-plot]\n"
            "  rattle-sim validate --out DIR [--scenario FILE] [--quick]\n"
            "  rattle-sim fidelity [--points N] [--seed S] [--jobs J] [--settle P] [--periods P] "
            "[--csv FILE] [--min-within10 F] [--max-error F] [--min-class F] [--worst N]\n"
            "  rattle-sim bench [--scenario FILE] [--dir DIR]\n"
            "default scenario: %s\n",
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
    if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return 0;
    }
    fprintf(stderr, "rattle-sim: unknown command '%s'\n", cmd);
    usage(stderr);
    return 2;
}
