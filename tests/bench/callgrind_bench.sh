#!/usr/bin/env bash
# Runner of rattle_add_callgrind_bench (RattleBench.cmake): one callgrind run of a driver,
# collecting only inside the measured function (and, with --base, the reference function in a
# second phase separated by rattle_bench_phase_end()). Prints instructions per call.
# Usage: callgrind_bench.sh --valgrind V --name N --fn PAT --calls C [--base PAT --base-calls C]
#                           [--build-type T] -- DRIVER [ARGS...]
set -euo pipefail
vg=valgrind name="" fn="" calls="" base="" bcalls="" btype=""
while [ $# -gt 0 ]; do
    case "$1" in
    --valgrind) vg="$2"; shift ;;
    --name) name="$2"; shift ;;
    --fn) fn="$2"; shift ;;
    --calls) calls="$2"; shift ;;
    --base) base="$2"; shift ;;
    --base-calls) bcalls="$2"; shift ;;
    --build-type) btype="$2"; shift ;;
    --) shift; break ;;
    *) echo "callgrind_bench: unknown option $1" >&2; exit 2 ;;
    esac
    shift
done
[ -n "$name" ] && [ -n "$fn" ] && [ -n "$calls" ] && [ $# -ge 1 ] || { echo "usage error" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$tmp/cg.out"
opts=(--tool=callgrind --callgrind-out-file="$out" --toggle-collect="$fn")
if [ -n "$base" ]; then
    opts+=(--toggle-collect="$base" --dump-after=rattle_bench_phase_end)
fi
if ! "$vg" "${opts[@]}" "$@" >"$tmp/driver.log" 2>"$tmp/valgrind.log"; then
    echo "bench $name: driver or valgrind failed" >&2
    cat "$tmp/driver.log" "$tmp/valgrind.log" >&2
    exit 1
fi
total_of() { awk '/^totals:/ { print $2; found = 1 } END { if (!found) print "" }' "$1"; }
per_call() { awk -v t="$1" -v n="$2" 'BEGIN { printf "%.1f", t / n }'; }
if [ -n "$base" ]; then
    # dump 1 = up to the end of rattle_bench_phase_end (fixed point); final dump = the rest
    fixed_file="$out.1"
    [ -f "$fixed_file" ] || { echo "bench $name: driver never called rattle_bench_phase_end()" >&2; exit 1; }
    tf=$(total_of "$fixed_file")
    tb=$(total_of "$out")
else
    tf=$(total_of "$out")
fi
[ -n "$tf" ] || { echo "bench $name: no totals in callgrind output" >&2; exit 1; }
if [ "$tf" -eq 0 ]; then
    echo "bench $name: 0 instructions collected: pattern '$fn' matched nothing" >&2
    exit 1
fi
pf=$(per_call "$tf" "$calls")
line="bench $name [${btype:-?}]: $fn = $pf instructions/call ($tf Ir / $calls calls)"
if [ -n "$base" ]; then
    if [ -z "$tb" ] || [ "$tb" -eq 0 ]; then
        echo "bench $name: 0 instructions collected for baseline '$base'" >&2
        exit 1
    fi
    pb=$(per_call "$tb" "$bcalls")
    ratio=$(awk -v a="$pf" -v b="$pb" 'BEGIN { printf "%.2f", a / b }')
    line="$line; baseline $base = $pb instructions/call; ratio fixed/double = $ratio"
fi
echo "$line"
sed 's/^/    driver: /' "$tmp/driver.log"
