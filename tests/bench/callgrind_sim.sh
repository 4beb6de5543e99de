#!/usr/bin/env bash
# Where the instructions of `rattle-sim run` go, counted by callgrind (deterministic): the
# default Table 1 scenario with its default outputs and with the opt-in --trace. Prints the
# whole run's instructions and, inclusive, those of the integrator (sim_pair_step: its search,
# closed-form evaluations, roots and segment starts, inlined into it; the drag lookups; the exact
# integrals of the truth), the toothed wheel's edges (its closed-form angle), the sensor and bus
# output (emit_bus, the candump lines), the impacts file, the trace rows, the number formats and
# the plant load (functions the optimiser inlined are not listed; a clone's suffix such as
# .constprop.0 is dropped), and what lies outside main (the process's start-up and exit). Usage: callgrind_sim.sh RATTLE_SIM [SCENARIO]
set -euo pipefail
sim=$1
scen=$(realpath "${2:-$(dirname "$0")/../../host-sim/scenarios/table1.ini}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fns='sim_plant_load|sim_drv_run|sim_pair_step|sim_lin2_eval|build_seg|sim_lin2_start|sim_drag_model3|rattle_ref_drag_torque|on_interval|sim_lin2_int_sq_ends|sim_pair_eval|sim_wheel_write|kin_angle|emit_bus|emit|write_impacts|sim_trace_row|sim_out_fixed|sim_out_exp|sim_out_gen|fprintf|__printf_fp'
for mode in default --trace; do
    args=(run "$scen" --out "$tmp/out")
    [ "$mode" = default ] || args+=("$mode")
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$sim" "${args[@]}" >/dev/null 2>"$tmp/vg"
    total=$(sed -n 's/.*Collected : *//p; s/.*I *refs: *//p' "$tmp/vg" | tr -d , | head -1)
    echo "callgrind: rattle-sim ${args[*]/$tmp\/out/DIR}: $total instructions in all, inclusive:"
    callgrind_annotate --inclusive=yes "$tmp/cg" 2>/dev/null |
        awk -v fns="^($fns)\$" -v total="$total" '
            /^ *[0-9,]+ +\(/ {
                n = $1; gsub(",", "", n)
                f = $0; sub(/^.*:/, "", f); sub(/ .*$/, "", f); sub(/\..*$/, "", f)
                if (f == "main" && main == "") {
                    main = n
                }
                if (f ~ fns && !(f in seen)) {
                    seen[f] = 1
                    printf "  %-24s %11d  %5.1f %%\n", f, n, 100.0 * n / total
                }
            }
            END {
                if (main != "") {
                    printf "  %-24s %11d  %5.1f %%  (process start-up and exit: loader, libc)\n",
                        "outside main", total - main, 100.0 * (total - main) / total
                }
            }'
    rm -rf "$tmp/out" "$tmp/cg"
done
