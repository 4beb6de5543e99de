/* rattle-sim bench: real-time factor of the event-driven integrator and a plain RK4 baseline. */
#include <stdio.h>

#include "commands.h"

int sim_cmd_bench(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "rattle-sim bench: not available yet\n");
    return 1;
}
