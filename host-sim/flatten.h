/* SIM_FLATTEN: inline every call inside the marked function (GCC and clang; with link-time
 * optimisation across the simulator's files too), and keep the function itself out of line (so
 * that callgrind still names it: tests/bench/callgrind_sim.sh). For the few inner loops (the
 * integrator's search, the output writers), where the calls' register spills and argument
 * passing cost more than the code they call, and constant arguments (the outputs' decimals)
 * specialise the callee. Changes no result: the same operations in the same order. */
#ifndef RATTLE_SIM_FLATTEN_H
#define RATTLE_SIM_FLATTEN_H

#if defined(__GNUC__)
#define SIM_FLATTEN __attribute__((flatten, noinline))
#else
#define SIM_FLATTEN
#endif

#endif /* RATTLE_SIM_FLATTEN_H */
