#!/usr/bin/env bash
# rattlemon benchmarks on vcan0 (inside the VM of tests/vm/canvm.sh where needed). Figures only,
# never pass/fail on timing. Usage: bench.sh BUILD_DIR OUT_DIR
#   1 throughput: rmon-gen --fast sends PinionSpeed (+ GearboxState) as fast as the socket takes
#     them; rattlemon's CPU time per frame gives frames per CPU-second, kernel_drops = 0 says it
#     kept up with the offered rate
#   2 latency: rattlemon --on-update; rmon-gen --latency: kernel receive time of EstimatorStatus
#     minus that of the PinionSpeed frame before it (both seen by one listening socket), p50/p99
#   3 CPU at the nominal rate: 20 s of real-time traffic (333 PinionSpeed/s + 10 GearboxState/s)
set -uo pipefail
build=$(cd "$1" && pwd); out=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
ifc=${RATTLE_CAN_IFACE:-vcan0}
ini=$src/examples/table1.ini
pick() { for f in "$@"; do [ -x "$f" ] && { echo "$f"; return; }; done; echo "$1"; }
mon=$(pick "$build/port/posix/rattlemon" "$build/posix/rattlemon")
gen=$build/tests/e2e/rmon-gen
mkdir -p "$out"
N=${RATTLE_BENCH_FRAMES:-100000}
where=${RATTLE_CANVM:-host}

sum() { jq -c 'select(.type=="summary")' "$1"; }

# 1 throughput
"$mon" -i "$ifc" -c "$ini" --json -q --rcvbuf 268435456 --speed-timeout 60000 \
  --state-timeout 60000 >"$out/tp.json" 2>/dev/null &
mpid=$!; sleep 1
"$gen" -i "$ifc" --fast "$N" >"$out/tp.gen.json" 2>"$out/tp.gen.err"
sent=$(jq '.sent_total' "$out/tp.gen.json")
# rattlemon has caught up when its CPU time stops growing (its queue is empty)
ticks() { awk '{print $14 + $15}' "/proc/$mpid/stat"; }
prev=-1
for _ in $(seq 120); do now=$(ticks); [ "$now" = "$prev" ] && break; prev=$now; sleep 0.5; done
kill -INT "$mpid"; wait "$mpid"
s=$(sum "$out/tp.json")
rx=$(echo "$s" | jq '.counters.rx_frames'); drops=$(echo "$s" | jq '.counters.kernel_drops')
cpu=$(echo "$s" | jq '.usage.cpu_user_s + .usage.cpu_sys_s' | awk '{printf "%.3f", $1}')
offered=$(sed -n 's/.*(\([0-9]*\) frames\/s).*/\1/p' "$out/tp.gen.err")
fps=$(awk -v n="$rx" -v c="$cpu" 'BEGIN{printf "%.0f", (c > 0) ? n / c : 0}')

# 2 latency
"$mon" -i "$ifc" -c "$ini" -q --on-update >"$out/lat.out" 2>/dev/null &
mpid=$!; sleep 1
"$gen" -i "$ifc" --latency --duration 10 >"$out/lat.gen.json" 2>"$out/lat.gen.err"
kill -INT "$mpid"; wait "$mpid"
lat=$(jq -c 'select(.type=="latency")' "$out/lat.gen.json")

# 3 CPU at the nominal rate
"$mon" -i "$ifc" -c "$ini" --json -q >"$out/cpu.json" 2>/dev/null &
mpid=$!; sleep 1
"$gen" -i "$ifc" --duration 20 >"$out/cpu.gen.json" 2>/dev/null
kill -INT "$mpid"; wait "$mpid"
s=$(sum "$out/cpu.json")
pct=$(echo "$s" | jq '100 * (.usage.cpu_user_s + .usage.cpu_sys_s) / .usage.wall_s')
wall=$(echo "$s" | jq '.usage.wall_s')

# 4 the same frame handling without a bus, for the emulation factor: rattlemon --replay of a
# rattle-sim log (compare with bench_replay.sh on the host)
sim=$build/host-sim/rattle-sim
rfps=n/a
if [ -x "$sim" ]; then
  sed "s|^gearbox = .*|gearbox = $src/examples/table1.ini|; s|^duration = .*|duration = 60|" \
    "$src/tests/e2e/scenarios/table1-e2e.ini" >"$out/replay.ini"
  "$sim" run "$out/replay.ini" --out "$out/sim" --log "$out/replay.log" --no-trace >/dev/null
  "$mon" -r "$out/replay.log" -c "$ini" --json -q >"$out/replay.json"
  rn=$(wc -l <"$out/replay.log")
  rcpu=$(jq 'select(.type=="summary") | .usage.cpu_user_s + .usage.cpu_sys_s' "$out/replay.json")
  rfps=$(awk -v n="$rn" -v c="$rcpu" 'BEGIN{printf "%.0f", n / c}')
fi

cat <<REPORT | tee "$out/bench.txt"
rattlemon benchmarks ($where, kernel $(uname -r), $(nproc) CPU)
  throughput : $rx frames processed in $cpu s of CPU = $fps frames per CPU-second
               (offered $offered frames/s by rmon-gen --fast $N; $sent sent; kernel drops $drops)
  latency    : PinionSpeed -> EstimatorStatus (--on-update): $lat
  CPU        : $(printf '%.2f' "$pct") % of one core at the nominal rate (343 frames/s in, 20 frames/s out) over $wall s
  replay     : $rfps frames per CPU-second without a bus (same machine; host figure: bench_replay.sh)
  load       : $(cut -d' ' -f1-3 /proc/loadavg) (load average where this ran; an emulated VM on a busy host inflates every figure)
REPORT
jq -n --argjson fps "$fps" --argjson rx "$rx" --argjson drops "$drops" --argjson lat "$lat" \
  --argjson pct "$pct" --arg where "$where" \
  '{where:$where, frames_per_cpu_s:$fps, frames:$rx, kernel_drops:$drops, latency:$lat, cpu_pct_nominal:$pct}' \
  >"$out/bench.json"
