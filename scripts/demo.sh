#!/usr/bin/env bash
# Main job, the README's first command: the live demo.
#   1. installs what the project needs (scripts/deps.sh) and builds rattlemon and rattle-sim
#      (own build folder build/demo, release, no tests);
#   2. gets a real kernel CAN stack: vcan0 on this machine when its kernel has CAN (and we are
#      root), else a Debian kernel under QEMU with this file system shared (tests/vm/canvm.sh);
#   3. runs rattle-sim (the paper's Table 1 gearbox at 800 rpm idle, in real time, ~20 s) on vcan0
#      and rattlemon on the same bus, with a live readout per gear pair (severity, class, RMS),
#      redrawn in place on a terminal, one block per second otherwise (CI, logs, the VM console);
#   4. ends with a summary: what rattlemon received, rejected and published, and the final
#      severity next to the simulator's own (true) figures.
# Options: --no-deps (skip scripts/deps.sh), --build-only. Environment: RATTLE_DEMO_SECONDS.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

inside() { # runs where vcan0 exists: $1 = build folder
  local build=$1 ifc=${RATTLE_CAN_IFACE:-vcan0} readout=${RATTLE_DEMO_READOUT:-lines}
  local mon=$build/port/posix/rattlemon sim=$build/host-sim/rattle-sim
  local tmp; tmp=$(mktemp -d)
  local scen=$root/tests/e2e/scenarios/table1-demo.ini
  echo "demo: rattlemon on $ifc ($RATTLE_CANVM), rattle-sim Table 1 at 800 rpm, real time"
  echo "demo: severity = RMS / RMS_ref (x ref) and 20 log10 of it (dB); class: single/double-sided impacts"
  echo
  # Timeouts: 250 ms (default 50 ms) because an emulated VM on a busy host can stall for that long.
  "$mon" -i "$ifc" -c "$root/examples/table1.ini" --readout="$readout" -q --log "$tmp/mon.log" \
    --speed-timeout 250 --state-timeout 1000 \
    --duration "$(( ${RATTLE_DEMO_SECONDS:-20} + 10 ))" &
  local mpid=$!
  sleep 0.5
  local rc=0
  "$sim" run "$scen" --out "$tmp/sim" --can "$ifc" --realtime --no-trace >"$tmp/sim.out" 2>&1 || rc=$?
  sleep 0.3
  kill -INT "$mpid" 2>/dev/null || true
  wait "$mpid" || rc=$?
  echo
  echo "=== summary"
  val() { sed -n "s/.* summary  *$1 \([0-9]*\)$/\1/p" "$tmp/mon.log"; }
  echo "rattlemon: $(val rx_frames) frames received, $(val rx_speed) PinionSpeed and $(val rx_state) GearboxState used;"
  echo "  rejected: length $(val rej_length), unknown id $(val rej_unknown_id), CRC $(val rej_crc)," \
       "sequence $(val rej_sequence), range $(val rej_range); lost $(val lost_frames), stale $(val stale_speed)/$(val stale_state)"
  echo "  published: $(val tx_frames) status frames in $(val ticks) updates (RattleStatus + EstimatorStatus every 100 ms, Diagnostics every 1 s)"
  echo "rattle-sim (the plant, ground truth of the simulation):"
  sed 's/^/  /' "$tmp/sim.out"
  rm -rf "$tmp"
  return "$rc"
}

if [ "${1:-}" = "--inside" ]; then
  inside "$2"
  exit
fi

deps=1 build_only=0
for a in "$@"; do
  case "$a" in
    --no-deps) deps=0 ;;
    --build-only) build_only=1 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "demo: unknown option $a" >&2; exit 2 ;;
  esac
done
[ "$deps" -eq 0 ] || ./scripts/deps.sh
build=$root/build/demo
echo "demo: building rattlemon and rattle-sim in $build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRATTLE_TESTS=OFF -DRATTLE_BENCH=OFF >/dev/null
cmake --build "$build" -j2 --target rattlemon rattle-sim >/dev/null
[ "$build_only" -eq 0 ] || exit 0
readout=lines
[ -t 1 ] && readout=tty
export RATTLE_DEMO_READOUT=$readout
exec tests/vm/canvm.sh -- "$root/scripts/demo.sh" --inside "$build"
