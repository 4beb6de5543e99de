#!/usr/bin/env bash
# The demo stops rattlemon at rattle-sim's "bus: N frames" line (scripts/demo.sh
# stop_at_bus_line), not when rattle-sim exits: the simulator writes edges.csv after its last
# frame (about 1.5 s in the VM), longer than rattlemon's 250 ms speed timeout, which then counted
# the end of the run as stale input (`stale 1/1`). Checked here without a VM: (1) rattle-sim run
# prints its bus line before the lines of what it writes after the last frame (the wheel; the
# demo runs it under stdbuf -oL so that the line is not held in a buffer until exit; not here:
# stdbuf preloads a library, which the sanitize build refuses);
# (2) stop_at_bus_line copies every line and sends SIGINT to the process at the bus line, while
# the writer is still running. The live effect (stale 0/0) is the demo's own summary.
# Usage: test_demo_stop.sh SOURCE_DIR RATTLE_SIM WORK_DIR
set -u
src=$(cd "$1" && pwd) sim=$2 work=$3
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
rm -rf "$work" && mkdir -p "$work"
# (1) the order of rattle-sim's lines: bus before wheel (the demo's scenario, 2 s)
sed -e 's#^duration *=.*#duration = 2.0#' -e "s#^gearbox *=.*#gearbox = $src/examples/table1.ini#" \
  "$src/tests/e2e/scenarios/table1-demo.ini" >"$work/scen.ini"
"$sim" run "$work/scen.ini" --out "$work/sim" --no-trace >"$work/sim.out" 2>&1 || fail "rattle-sim run: status $?"
sed 's/^/  /' "$work/sim.out"
b=$(grep -n '^bus: ' "$work/sim.out" | cut -d: -f1) w=$(grep -n '^wheel: ' "$work/sim.out" | head -1 | cut -d: -f1)
[ -n "$b" ] && [ -n "$w" ] && [ "$b" -lt "$w" ] && echo "ok   rattle-sim prints its bus line (line $b) before the wheel (line $w)" ||
  fail "rattle-sim: no bus line before the wheel line (bus '$b', wheel '$w')"
# (2) a writer that prints the bus line, then takes 3 s more (as rattle-sim writing edges.csv)
# the target handles SIGINT as rattlemon does (a background job of a script ignores it otherwise)
# (ready once its handler is in place, as rattlemon is before rattle-sim starts)
/usr/bin/python3 -c 'import signal, sys, time
signal.signal(signal.SIGINT, lambda *a: sys.exit(0))
open(sys.argv[1], "w").close()
time.sleep(30)' "$work/ready" &
target=$!
for _ in $(seq 1 100); do [ -e "$work/ready" ] && break; sleep 0.05; done
start=$(date +%s.%N)
{ echo "scenario x"; echo "bus: 3 frames (0 saturated, 0 ENOBUFS waits) -> bus.log and vcan0"
  sleep 3; echo "wheel: 7 edges"; } | "$src/scripts/demo.sh" --stop-at-bus-line "$target" >"$work/copy.out" &
reader=$!
# the target must be gone well before the writer's 3 s are over
for _ in $(seq 1 20); do kill -0 "$target" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$target" 2>/dev/null; then
  fail "stop_at_bus_line: the process still runs 2 s after the bus line"
  kill "$target" 2>/dev/null
else
  echo "ok   stop_at_bus_line: SIGINT at the bus line, $(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s after the start (the writer ran 3 s)"
fi
wait "$target" 2>/dev/null
wait "$reader" || fail "stop_at_bus_line: status $?"
[ "$(cat "$work/copy.out")" = "$(printf 'scenario x\nbus: 3 frames (0 saturated, 0 ENOBUFS waits) -> bus.log and vcan0\nwheel: 7 edges')" ] &&
  echo "ok   stop_at_bus_line: every line copied" || fail "stop_at_bus_line: copy differs: $(cat "$work/copy.out")"
[ "$fails" -eq 0 ] || exit 1
