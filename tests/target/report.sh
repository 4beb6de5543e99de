#!/usr/bin/env bash
# Target reports of the Cortex-M4 build: purity of lib, flash/RAM of lib and of the images, the
# worst-case stack depth (call graph), the state sizes, and the Thumb-2 instruction counts.
# usage: tests/target/report.sh [<cortex-m4 build dir>]   (default: build/cortex-m4)
# Also run by `cmake --build --preset cortex-m4 --target report`. Exits non-zero if the purity
# check or the stack analysis fails; the goals themselves are reported, not enforced.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
B="$(cd "${1:-$root/build/cortex-m4}" && pwd)"
P="$B/tests/target"
T="${TOOL_PREFIX:-arm-none-eabi-}"
QEMU="${QEMU:-qemu-system-arm}"
rc=0

image="$P/cm_ecu.elf" # the ECU image: what of lib a real application links
[ -f "$image" ] || image=""

echo "# rattle Cortex-M4 target report"
echo "toolchain: $(${T}gcc --version | head -1); $($QEMU --version | head -1)"
echo "build: $B ($(grep -m1 '^CMAKE_BUILD_TYPE' "$B/CMakeCache.txt" | cut -d= -f2))"
echo
# outputs the goal rows at the end read (issue 15)
gdir="$(mktemp -d)"
trap 'rm -rf "$gdir"' EXIT
# lib as the ECU links it: librattle_ecu.a, built without the kinematic model (RATTLE_NO_KINEMATIC)
python3 "$here/tools/lib_report.py" --lib "$B/port/cortex-m/librattle_ecu.a" --tool-prefix "$T" \
    ${image:+--image "$image"} | tee "$gdir/lib.txt" || rc=1
if [ -x "$root/scripts/check-purity.sh" ]; then
    echo
    echo "## scripts/check-purity.sh on the ARM librattle.a"
    "$root/scripts/check-purity.sh" --no-src "$B/lib/librattle.a" || rc=1
fi

echo
echo "## Images (arm-none-eabi-size, bytes; .stack is the reserved main stack)"
for elf in "$P"/cm_*.elf; do
    ${T}size -A "$elf" | awk -v n="$(basename "$elf")" '
        $1 ~ /^\.(isr_vector|text|rodata|rattle_calib|data|bss|stack)$/ { s[$1] = $2 }
        END { printf "%-26s flash %7d (text %6d, rodata %7d, calib %5d, data %3d)  RAM %6d (data %3d, bss %5d, stack %5d)\n",
              n, s[".isr_vector"] + s[".text"] + s[".rodata"] + s[".rattle_calib"] + s[".data"],
              s[".isr_vector"] + s[".text"], s[".rodata"], s[".rattle_calib"], s[".data"],
              s[".data"] + s[".bss"] + s[".stack"], s[".data"], s[".bss"], s[".stack"] }'
done
if [ -n "$image" ]; then
    # the replay recording and its expected frames are test data, not part of an ECU
    rec=$(${T}nm -S -t d --defined-only "$image" |
        awk '$4 ~ /^replay_(input|expected|name)$/ { s += $2 } END { print s + 0 }')
    total=$(${T}size -A "$image" | awk '$1 ~ /^\.(isr_vector|text|rodata|rattle_calib|data)$/ { s += $2 } END { print s }')
    echo "cm_ecu.elf without the replay recording and its expected frames ($rec B of test data):" \
        "flash $((total - rec)) B"
fi

echo
echo "## Stack (static: -fstack-usage frames over the -fcallgraph-info call graph of lib)"
mapfile -t ci < <(find "$P/CMakeFiles/cm_lib_callgraph.dir" -name '*.ci' | sort)
python3 "$here/tools/stack_depth.py" --image "$P/cm_lib_whole.elf" --objdump "${T}objdump" "${ci[@]}" |
    tee "$gdir/stack.txt" || rc=1

if [ -f "$P/cm_bench.elf" ]; then
    echo
    echo "## State sizes and measured stack (printed by cm_bench.elf on the target)"
    "$QEMU" -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$P/cm_bench.elf" 2>&1 |
        grep -v '^phase ' | tee "$gdir/sizes.txt" || rc=1
    echo
    echo "## Thumb-2 instructions per call (QEMU -singlestep -d exec trace, exact count)"
    python3 "$here/tools/insn_count.py" --qemu "$QEMU" --nm "${T}nm" "$P/cm_bench.elf" |
        tee "$gdir/insn.txt" || rc=1
fi
if [ -f "$P/cm_bench_o2.elf" ]; then
    echo
    echo "## The same with lib and the application at -O2 (cm_bench_o2.elf; the build is -Os)"
    python3 "$here/tools/insn_count.py" --qemu "$QEMU" --nm "${T}nm" "$P/cm_bench_o2.elf" || rc=1
    ${T}size -A "$P/cm_bench_o2.elf" | awk '$1 == ".text" { print "cm_bench_o2.elf .text " $2 " B" }'
fi
# --- edge input (issue 14, port/cortex-m edge_hal.h): its own section, kept apart from the goals
if [ -f "$P/cm_bench_edge.elf" ]; then
    echo
    echo "## Edge input: state sizes and the recorded 60-2 stream (printed by cm_bench_edge.elf)"
    "$QEMU" -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$P/cm_bench_edge.elf" 2>&1 |
        grep -v '^phase ' || rc=1
    echo
    echo "## Edge input: Thumb-2 instructions per edge (same trace count; the worst call closes a block)"
    python3 "$here/tools/insn_count.py" --qemu "$QEMU" --nm "${T}nm" "$P/cm_bench_edge.elf" || rc=1
    if [ -n "$image" ] && [ -f "$P/cm_edge_replay.elf" ]; then
        echo
        echo "## Edge input: flash growth of the ECU image (symbols of the edge replay image not in cm_ecu.elf, harness excluded)"
        # the replay's own objects, and the board's startup (its PendSV trigger is the harness's)
        mapfile -t harness < <(find "$P/CMakeFiles/cm_edge_replay.dir" \
            "$B/port/cortex-m/CMakeFiles/rattle_cm_board.dir" -name '*.obj' | sort)
        python3 "$here/tools/flash_growth.py" --nm "${T}nm" --base "$image" \
            --image "$P/cm_edge_replay.elf" --exclude "${harness[@]}" || rc=1
    fi
fi

# --- goal rows of issue 15 (lean ECU): each measured figure above against its goal -----------
echo
echo "## Goals of issue 15 (measured above; met = measured <= goal)"
goal() { # goal NAME MEASURED GOAL UNIT
    awk -v n="$1" -v m="$2" -v g="$3" -v u="$4" 'BEGIN {
        if (m == "") { printf "%-66s %10s   goal <= %6s %-13s NOT MEASURED\n", n, "-", g, u; exit }
        printf "%-66s %10s   goal <= %6s %-13s %s\n", n, m, g, u, (m + 0 <= g + 0) ? "met" : "not met" }'
}
insn_mean() { # mean of a phase of cm_bench.elf, by the start of its name
    awk -v p="$1" 'index($0, p) == 1 && NF >= 4 && $(NF - 3) ~ /^[0-9]+$/ { print $(NF - 1); exit }' \
        "$gdir/insn.txt" 2>/dev/null
}
lib_in_image=$(awk '/^lib linked into/ { gsub(/,/, ""); for (i = 1; i <= NF; i++) {
    if ($i == "code") c = $(i + 1); if ($i == "const") k = $(i + 1) } print c + k }' "$gdir/lib.txt")
goal "lib linked into the ECU image (code + constants, cm_ecu.elf)" "$lib_in_image" 12288 "B"
goal "full update of one gear pair, Thumb-2 instructions (mean)" \
    "$(insn_mean "rattle_monitor_update, 1 pair")" 3000 "instructions"
goal "full update of 8 gear pairs, Thumb-2 instructions (mean)" \
    "$(insn_mean "rattle_monitor_update, 8 pairs")" 24000 "instructions"
goal "stack bound of lib (static call graph, worst case)" \
    "$(awk '/^worst case:/ { print $3 }' "$gdir/stack.txt")" 512 "B"
est1=$(insn_mean "rattle_est_push, 1 sample per call")
est3=$(insn_mean "rattle_est_push, 3 samples per call")
goal "estimator per sample, 1 sample per call (mean, period work incl.)" "$est1" 100 "instructions"
goal "estimator per sample, one 3-sample frame per call (mean / 3)" \
    "$(awk -v m="$est3" 'BEGIN { if (m != "") printf "%.1f", m / 3 }')" 100 "instructions"
# the worst single call is stated, not a goal: the call that closes an output window (the
# period's fit, the cycle window's and the output's divisions, the square root)
insn_max() { # max of a phase of cm_bench.elf, by the start of its name
    awk -v p="$1" 'index($0, p) == 1 && NF >= 4 && $(NF - 3) ~ /^[0-9]+$/ { print $NF; exit }' \
        "$gdir/insn.txt" 2>/dev/null
}
printf "%-66s %10s   (stated, no goal)\n" \
    "estimator worst single call, 1 sample per call (window close)" \
    "$(insn_max "rattle_est_push, 1 sample per call")"
if [ -n "$image" ]; then
    # the calibration image is a fixed rattle_calib_t with RATTLE_CALIB_MAX_PAIRS pair slots;
    # per pair = its size over the pairs this image uses (n_pairs, the byte at offset 6)
    ${T}objcopy -O binary -j .rattle_calib "$image" "$gdir/calib.bin"
    cal=$(stat -c %s "$gdir/calib.bin")
    npairs=$(od -An -tu1 -j6 -N1 "$gdir/calib.bin" | tr -d ' ')
    goal "calibration image per used pair ($cal B, n_pairs $npairs, cm_ecu.elf)" \
        "$(awk -v c="$cal" -v n="$npairs" 'BEGIN { if (n > 0) printf "%.0f", c / n }')" 1536 "B"
fi

# --- the first target's RAM goals (docs/target.md, "Goals"), from the sizes cm_bench.elf printed
echo
echo "## RAM goals of docs/target.md (state per gear pair and per estimator; met = measured <= goal)"
state_size() { # the "sizeof(TYPE) = N B" line of cm_bench.elf
    awk -v t="sizeof($1)" 'index($0, t " = ") == 1 { print $3; exit }' "$gdir/sizes.txt" 2>/dev/null
}
goal "RAM per gear pair, sizeof(rattle_pair_t)" "$(state_size rattle_pair_t)" 64 "B"
goal "RAM per estimator, sizeof(rattle_est_t)" "$(state_size rattle_est_t)" 256 "B"
exit "$rc"
