#!/usr/bin/env bash
# Where the instructions of `rattle-sim run` go, counted by callgrind (deterministic): the
# default Table 1 scenario with its default outputs and with the opt-in --trace. Prints the
# whole run's instructions and, inclusive, those of the integrator (its closed-form evaluations,
# segment starts with the drag lookups, exact integrals and the inline sin/cos), the toothed wheel's edges, the trace
# rows, the number formats of the text outputs, the candump log and the plant load (functions
# the optimiser inlined are not listed). Usage: callgrind_sim.sh RATTLE_SIM [SCENARIO]
set -euo pipefail
sim=$1
scen=$(realpath "${2:-$(dirname "$0")/../../host-sim/scenarios/table1.ini}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fns='sim_plant_load|sim_drv_run|sim_pair_step|sim_lin2_eval|sim_lin2_eval_d|build_seg|sim_lin2_start|sim_drag_model|on_interval|sim_lin2_int_sq|sim_lin2_int_sq_ends|sim_sincos|sim_pair_eval|sim_wheel_next|sim_wheel_write|sim_trace_row|sim_out_fixed|sim_out_exp|sim_out_gen|sim_bus_pinion_speed|sim_bus_gearbox_state|emit|fprintf|__printf_fp'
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
                f = $0; sub(/^.*:/, "", f); sub(/ .*$/, "", f)
                if (f ~ fns && !(f in seen)) {
                    seen[f] = 1
                    printf "  %-24s %11d  %5.1f %%\n", f, n, 100.0 * n / total
                }
            }'
    rm -rf "$tmp/out" "$tmp/cg"
done
