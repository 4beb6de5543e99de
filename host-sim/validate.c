/* rattle-sim validate: the library's estimate against the simulated truth (docs/simulation.md). */
#include <stdio.h>

#include "commands.h"

int sim_cmd_validate(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "rattle-sim validate: not available yet\n");
    return 1;
}
