#!/usr/bin/env bash
# Memory checking: valgrind (memcheck, full leak check, error exit code) over rattle-sim writing a
# candump -L log of the Table 1 scenario, and over rattlemon processing that log end to end
# (--replay: the same frame handling, monitor and encoder as a live run, without a socket).
# The live SocketCAN path of rattlemon runs under valgrind in phase D (memcheck) of the e2e VM run
# (tests/e2e/run_e2e.sh, checked by the e2e_memcheck test of the host preset).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/host}
[ -d "$build" ] || { cmake --preset host >/dev/null; }
cmake --build "$build" --target rattle-sim rattlemon
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
vg=(valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=all)
echo "=== valgrind rattle-sim run (Table 1, 1 s plant time)"
"${vg[@]}" "$build/host-sim/rattle-sim" run host-sim/scenarios/table1.ini --out "$out" \
  --log "$out/bus.log" --no-trace
echo "=== valgrind rattlemon --replay of that log"
"${vg[@]}" "$build/port/posix/rattlemon" -r "$out/bus.log" -c examples/table1.ini --json \
  >"$out/mon.json"
n=$(grep -c '"type":"status"' "$out/mon.json")
[ "$n" -gt 0 ] || { echo "rattlemon published no status under valgrind"; exit 1; }
echo "valgrind: 0 errors, 0 leaks in rattle-sim and rattlemon ($n status updates)"
