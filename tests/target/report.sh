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
python3 "$here/tools/lib_report.py" --lib "$B/lib/librattle.a" --tool-prefix "$T" \
    ${image:+--image "$image"} || rc=1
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
python3 "$here/tools/stack_depth.py" --image "$P/cm_lib_whole.elf" --objdump "${T}objdump" "${ci[@]}" || rc=1

if [ -f "$P/cm_bench.elf" ]; then
    echo
    echo "## State sizes and measured stack (printed by cm_bench.elf on the target)"
    "$QEMU" -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$P/cm_bench.elf" 2>&1 |
        grep -v '^phase ' || rc=1
    echo
    echo "## Thumb-2 instructions per call (QEMU -singlestep -d exec trace, exact count)"
    python3 "$here/tools/insn_count.py" --qemu "$QEMU" --nm "${T}nm" "$P/cm_bench.elf" || rc=1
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
exit "$rc"
