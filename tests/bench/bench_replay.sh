#!/usr/bin/env bash
# Host benchmark of rattlemon's frame handling without a bus (figures only, never pass/fail):
# rattle-sim writes a candump -L log of the Table 1 scenario (LEN s of plant time), rattlemon
# --replay processes it: frames per second of CPU, and (valgrind present) instructions per frame
# from callgrind, which do not depend on the machine's load.
# Usage: bench_replay.sh BUILD_DIR OUT_DIR [LEN_S]
set -euo pipefail
build=$(cd "$1" && pwd); out=$2; len=${3:-300}
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
mon=$build/port/posix/rattlemon
sim=$build/host-sim/rattle-sim
sed "s|^gearbox = .*|gearbox = $src/examples/table1.ini|; s|^duration = .*|duration = $len|" \
  "$src/tests/e2e/scenarios/table1-e2e.ini" >"$out/long.ini"
"$sim" run "$out/long.ini" --out "$out/sim" --log "$out/long.log" --no-trace >/dev/null
n=$(wc -l <"$out/long.log")
best=""
for _ in 1 2 3; do
  "$mon" -r "$out/long.log" -c "$src/examples/table1.ini" --json -q >"$out/replay.json"
  cpu=$(jq '.usage.cpu_user_s + .usage.cpu_sys_s' <(grep '"summary"' "$out/replay.json"))
  if [ -z "$best" ] || awk -v a="$cpu" -v b="$best" 'BEGIN{exit !(a < b)}'; then best=$cpu; fi
done
fps=$(awk -v n="$n" -v c="$best" 'BEGIN{printf "%.0f", n / c}')
echo "replay: $n frames ($len s of bus traffic) in $(printf %.3f "$best") s CPU (best of 3) = $fps frames per CPU-second"
echo "        (includes reading and parsing the text log and writing JSON)"
if command -v valgrind >/dev/null; then
  head -n 6866 "$out/long.log" >"$out/20s.log"
  valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" \
    "$mon" -r "$out/20s.log" -c "$src/examples/table1.ini" -q 2>"$out/callgrind.err" >/dev/null ||
    echo "callgrind failed: $(tail -3 "$out/callgrind.err")"
  ir=$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$out/callgrind.err")
  frame=$(callgrind_annotate --inclusive=yes "$out/callgrind.out" 2>/dev/null | awk '/rmon_app_on_frame/ {gsub(",","",$1); print $1; exit}' || true)
  echo "callgrind (20 s of traffic, 6866 frames): $ir instructions in all = $((ir / 6866)) per frame;"
  echo "          rmon_app_on_frame (decode, E2E, estimator), inclusive: ${frame:-?} = $(( ${frame:-0} / 6866 )) per frame"
fi
