#!/usr/bin/env bash
# Main job, the README's first command: the live demo.
#   1. installs what the project needs (scripts/deps.sh) and builds rattlemon, rattle-sim and
#      rattle-analyze (own build folder build/demo, release, no tests);
#   2. gets a real kernel CAN stack: vcan0 on this machine when its kernel has CAN (and we are
#      root), else a Debian kernel under QEMU with this file system shared (tests/vm/canvm.sh);
#   3. runs rattle-sim (the paper's Table 1 gearbox at 800 rpm idle, in real time, ~20 s) on vcan0
#      and rattlemon on the same bus, with a live readout per gear pair (severity, class, RMS),
#      redrawn in place on a terminal, one block per second otherwise (CI, logs, the VM console);
#   4. prints what rattlemon received, rejected and published, and the simulator's own figures;
#   5. ends with rattle-analyze over the bus log rattle-sim recorded (the same monitor), its plot,
#      and the estimate next to the simulator's truth (m/s^2 and x ref): each bus figure's error and
#      resolution, and the monitor's own error against the truth.
# Everything it names stays in build/demo/out/ (replaced by the next run).
# Options: --no-deps (skip scripts/deps.sh), --build-only. Environment: RATTLE_DEMO_SECONDS
# (simulated and monitored seconds, default 20).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
secs=${RATTLE_DEMO_SECONDS:-20}
case "$secs" in ''|*[!0-9]*|0) echo "demo: RATTLE_DEMO_SECONDS=$secs: a whole number of seconds >= 1" >&2; exit 2 ;; esac

# Copies rattle-sim's output (stdin) to stdout and sends SIGINT to process $1 at the line that
# reports the bus frames sent (the last frame is out).
stop_at_bus_line() {
  local l
  while IFS= read -r l; do
    printf '%s\n' "$l"
    case "$l" in "bus: "*) kill -INT "$1" 2>/dev/null || true ;; esac
  done
}

inside() { # runs where vcan0 exists: $1 = build folder, $2 = output folder
  local build=$1 out=$2 ifc=${RATTLE_CAN_IFACE:-vcan0} readout=${RATTLE_DEMO_READOUT:-lines}
  local mon=$build/port/posix/rattlemon sim=$build/host-sim/rattle-sim
  local scen=$out/scenario.ini
  # The demo scenario, $secs s long, its gearbox path made absolute (the copy lives in $out).
  sed -e "s#^duration *=.*#duration = $secs.0        ; s (RATTLE_DEMO_SECONDS)#" \
      -e "s#^gearbox *=.*#gearbox = $root/examples/table1.ini#" \
      "$root/tests/e2e/scenarios/table1-demo.ini" >"$scen"
  echo "demo: rattlemon on $ifc ($RATTLE_CANVM), rattle-sim Table 1 at 800 rpm, real time, $secs s"
  echo "demo: severity = RMS / RMS_ref (x ref) and 20 log10 of it (dB); class: single/double-sided impacts"
  echo
  # Timeouts: 250 ms (default 50 ms) because an emulated VM on a busy host can stall for that long.
  "$mon" -i "$ifc" -c "$root/examples/table1.ini" --readout="$readout" -q --log "$out/rattlemon.log" \
    --speed-timeout 250 --state-timeout 1000 --duration "$(( secs + 10 ))" &
  local mpid=$!
  sleep 0.5
  local rc=0
  # Stop the monitor within its 250 ms speed timeout of the last frame, or it counts the end of
  # the simulation as a stale PinionSpeed (and GearboxState) event. rattle-sim prints its "bus: N
  # frames" line as soon as its last frame is out, before it writes edges.csv (about 1.5 s inside
  # the VM): with its stdout line-buffered, that line stops rattlemon. The second kill covers a
  # simulator that failed before its bus line.
  stdbuf -oL "$sim" run "$scen" --out "$out/sim" --can "$ifc" --realtime --no-trace 2>&1 |
    stop_at_bus_line "$mpid" >"$out/sim.out" || rc=$?
  kill -INT "$mpid" 2>/dev/null || true
  wait "$mpid" || rc=$?
  echo
  echo "=== summary"
  val() { sed -n "s/.* summary  *$1 \([0-9]*\)$/\1/p" "$out/rattlemon.log"; }
  echo "rattlemon: $(val rx_frames) frames received, $(val rx_speed) PinionSpeed and $(val rx_state) GearboxState used;"
  echo "  rejected: length $(val rej_length), unknown id $(val rej_unknown_id), CRC $(val rej_crc)," \
       "sequence $(val rej_sequence), range $(val rej_range); lost $(val lost_frames), stale $(val stale_speed)/$(val stale_state)"
  echo "  published: $(val tx_frames) status frames in $(val ticks) updates (RattleStatus + EstimatorStatus every 100 ms, Diagnostics every 1 s)"
  echo "rattle-sim (the plant, ground truth of the simulation):"
  sed 's/^/  /' "$out/sim.out"
  return "$rc"
}

# rms_ref of [pair NAME] in an INI file.
rms_ref() { awk -v s="[pair $2]" '$0 == s { p = 1; next } /^\[/ { p = 0 } p && $1 == "rms_ref" { print $3; exit }' "$1"; }

# After the live part: rattle-analyze over the bus log rattle-sim recorded, and estimate vs truth.
analyze() { # $1 = build folder, $2 = output folder
  local build=$1 out=$2 ini=$root/examples/table1.ini rc=0
  echo
  echo "=== rattle-analyze over the recorded bus log (the same codec, E2E checks and monitor)"
  "$build/port/posix/analyze/rattle-analyze" -c "$ini" --log "$out/sim/bus.log" --out "$out/analysis" \
    >"$out/analyze.out" || rc=$?
  sed 's/^/  /' "$out/analyze.out"
  [ "$rc" -eq 0 ] || { echo "demo: rattle-analyze exit status $rc" >&2; return "$rc"; }
  compare "$out" "$ini"
  echo
  echo "outputs (kept): $out/"
  echo "  bus log $out/sim/bus.log, truth $out/sim/truth.csv, updates $out/analysis/updates.csv"
  if [ -f "$out/analysis/analysis.png" ]; then
    echo "plot: $out/analysis/analysis.png"
  fi
}

# Estimate vs truth per pair, from rattle-analyze's $1/analysis/summary.txt and rattle-sim's
# $1/sim/truth.csv; $2 = the gearbox INI (RMS_ref). tests/analyze/test_demo_compare.sh runs it
# (demo.sh --compare) on a summary with updates flagged uncertain.
compare() {
  local out=$1 ini=$2
  echo
  echo "=== estimate vs truth (steady state; monitor: mean of the valid updates; truth: rattle-sim rms_first)"
  local name model est idx ref truth unc
  while IFS=, read -r _ name truth _; do
    model=$(sed -n "s/^pair $name (impact model \([^)]*\)).*/\1/p" "$out/analysis/summary.txt")
    est=$(sed -n "s/^pair $name .*; RMS \([0-9.]*\) m\/s^2.*/\1/p" "$out/analysis/summary.txt")
    idx=$(sed -n "s/^pair $name .*, \([0-9.]*\) x ref.*/\1/p" "$out/analysis/summary.txt")
    # the updates flagged uncertain, in rattle-analyze's words (RATTLE_CODEC_UNCERTAIN_TEXT):
    # "uncertain (...) in N of M updates with a valid RMS"; empty when none was
    unc=$(sed -n "s/^pair $name .*; \(uncertain (.*) in \([1-9][0-9]*\) of [0-9]* updates\) with a valid RMS$/\1/p" \
      "$out/analysis/summary.txt")
    ref=$(rms_ref "$ini" "$name")
    if [ -z "$est" ]; then
      echo "pair $name (impact model $model): no valid estimate; truth rms_first $truth m/s^2"
      continue
    fi
    # RMS and index travel as separate bus signals, each rounded to its own step (RmsLevel
    # 0.0625 dB = +-0.36 %, Index 0.01): each bus figure differs from the truth by the monitor's
    # own error plus its rounding, so the two can differ. The monitor's value before the bus lies
    # where both figures' rounding intervals overlap (widened by the summary's printed digits,
    # 0.05 m/s^2 and 0.0005); that range against the truth is the monitor's error.
    awk -v n="$name" -v m="$model" -v e="$est" -v i="$idx" -v t="$truth" -v r="$ref" '
    function pct(x) { x = sprintf("%.1f", 100 * (x - t) / t) + 0; if (x == 0) x = 0; return x }
    BEGIN {
      q = 10 ^ (0.0625 / 40)
      printf "pair %s, impact model %s (RMS_ref %g m/s^2):\n", n, m, r
      printf "                      RMS (RmsLevel)     x ref (Index)\n"
      printf "  monitor, on the bus %9.1f m/s^2    %6.3f\n", e, i
      printf "  bus resolution      0.0625 dB steps    0.01 steps\n"
      printf "                      (+- %.2f %%)        (+- %.2f %% at %.2f)\n", 100 * (q - 1), 100 * 0.005 / i, i
      printf "  simulator truth     %9.1f m/s^2    %6.3f\n", t, t / r
      printf "  bus figure - truth  %+8.1f %%          %+6.1f %%\n", pct(e), pct(i * r)
      lo = (e - 0.05) / q; hi = (e + 0.05) * q
      ilo = (i - 0.0055) * r; ihi = (i + 0.0055) * r
      if (ilo > lo) lo = ilo; if (ihi < hi) hi = ihi
      if (lo <= hi)
        printf "  monitor - truth     %+.1f .. %+.1f %% (its value before the bus, %.1f .. %.1f m/s^2, is where both figures%s steps overlap)\n", pct(lo), pct(hi), lo, hi, "\047"
      else
        printf "  monitor - truth     the two bus figures disagree beyond their steps\n" }'
    if [ -n "$unc" ]; then
      echo "  estimate $unc"
    fi
  done < <(tail -n +2 "$out/sim/truth.csv")
}

if [ "${1:-}" = "--inside" ]; then
  inside "$2" "$3"
  exit
fi
if [ "${1:-}" = "--stop-at-bus-line" ]; then # internal (tests/readout/test_demo_stop.sh): $2 = PID
  stop_at_bus_line "$2"
  exit
fi
if [ "${1:-}" = "--compare" ]; then # internal: $2 = output folder, $3 = gearbox INI
  compare "$2" "$3"
  exit
fi

deps=1 build_only=0
for a in "$@"; do
  case "$a" in
    --no-deps) deps=0 ;;
    --build-only) build_only=1 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "demo: unknown option $a" >&2; exit 2 ;;
  esac
done
[ "$deps" -eq 0 ] || ./scripts/deps.sh
build=$root/build/demo
echo "demo: building rattlemon, rattle-sim and rattle-analyze in $build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DRATTLE_TESTS=OFF -DRATTLE_BENCH=OFF >/dev/null
cmake --build "$build" -j2 --target rattlemon rattle-sim rattle-analyze rattle-calib >/dev/null
[ "$build_only" -eq 0 ] || exit 0
readout=lines
[ -t 1 ] && readout=tty
export RATTLE_DEMO_READOUT=$readout
out=$build/out
rm -rf "$out" && mkdir -p "$out"
rc=0
tests/vm/canvm.sh --rw "$out" -- "$root/scripts/demo.sh" --inside "$build" "$out" || rc=$?
[ "$rc" -eq 0 ] || { echo "demo: the live run failed (exit status $rc); its files are in $out/" >&2; exit "$rc"; }
analyze "$build" "$out"
