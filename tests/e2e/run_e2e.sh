#!/usr/bin/env bash
# The live half of the rattlemon end-to-end tests: runs where vcan0 exists (inside the VM of
# tests/vm/canvm.sh, or on a host kernel with CAN) and writes artifacts into OUT; the checks
# (check_e2e.py) read them afterwards on the host. One boot runs every phase:
#   A faults   rmon-gen (scripted E2E/length/range/pause faults) + cansend/cangen injections
#   B link     ip link set down/up, ip link del and re-creation while traffic flows
#   C nominal  rattle-sim (Table 1, real time) -> rattlemon live, candump of the whole bus,
#              then canplayer replaying rattle-sim's log -> rattlemon again
#   D memcheck rattlemon live under valgrind memcheck (full leak check), fed by rmon-gen with
#              faults; needs a build without ASan (valgrind cannot run ASan binaries)
# Usage: run_e2e.sh BUILD_DIR OUT_DIR [phase...]
#   phases: faults link nominal memcheck; default $RATTLE_E2E_PHASES, else faults link nominal
set -uo pipefail
build=$(cd "$1" && pwd); out=$2; shift 2
phases=${*:-${RATTLE_E2E_PHASES:-faults link nominal}}
src=$(cd "$(dirname "$0")/../.." && pwd)
ifc=${RATTLE_CAN_IFACE:-vcan0}
ini=$src/examples/table1.ini
pick() { for f in "$@"; do [ -x "$f" ] && { echo "$f"; return; }; done; echo "$1"; }
mon=$(pick "$build/port/posix/rattlemon" "$build/posix/rattlemon")
gen=$(pick "$build/tests/e2e/rmon-gen" "$build/e2e/rmon-gen")
sim=$(pick "$build/host-sim/rattle-sim" "${RATTLE_SIM:-}")
mkdir -p "$out"
# Timeouts of these runs: generous against a slow, emulated VM (an unloaded VM is late by a few
# ms; a loaded host can stall it for 100 ms). The fault script's pauses are far longer.
TO="--speed-timeout 1000 --state-timeout 2500"
log() { echo "e2e: $*" >&2; }
fail=0

for t in "$mon" "$gen" candump cansend cangen canplayer ip; do
  command -v "$t" >/dev/null || [ -x "$t" ] || { log "missing $t"; exit 2; }
done

start_mon() { # dir extra-args... ; sets mpid. MON_WRAP: command prefix (valgrind), MON_WAIT: s
  local d=$1; shift
  ${MON_WRAP:-} "$mon" -i "$ifc" -c "$ini" --json --log "$d/rattlemon.log" $TO --rcvbuf 33554432 "$@" \
    >"$d/rattlemon.json" 2>"$d/rattlemon.err" &
  mpid=$!
  for _ in $(seq $(( ${MON_WAIT:-5} * 10 ))); do
    grep -q ' start ' "$d/rattlemon.log" 2>/dev/null && return 0; sleep 0.1
  done
  log "rattlemon did not start"; cat "$d/rattlemon.err" >&2; return 1
}
stop_mon() { # signal
  kill "-$1" "$mpid" 2>/dev/null
  wait "$mpid"; local rc=$?
  echo "$rc" >"$d/rattlemon.rc"
  [ "$rc" -eq 0 ] || { log "rattlemon exited $rc"; fail=1; }
}

wait_file() { # file seconds
  for _ in $(seq $(( $2 * 10 ))); do [ -e "$1" ] && return 0; sleep 0.1; done
  log "timeout waiting for $1"; return 1
}

phase_faults() {
  d=$out/faults; mkdir -p "$d"; log "phase A: faults"
  start_mon "$d" || return 1
  # Scripted faults (the generator counts what it injected, see rmon_gen.c). The pauses: 1800 ms
  # makes PinionSpeed stale (timeout 1000 ms) but not GearboxState (2500 ms); 3500 ms both.
  "$gen" -i "$ifc" --duration 120 --done-file "$d/gen.done" \
    --fault 2.0:crc --fault 2.3:repeat --fault 2.6:lost:2 --fault 2.9:jump:6 \
    --fault 3.2:length --fault 3.5:unknown --fault 3.8:range --fault 4.1:missing \
    --fault 4.4:errframe --fault 4.7:repeat --fault 4.8:crc --fault 5.0:lost:3 \
    --fault 6.0:pause:1800 --fault 10.0:pause:3500 >"$d/gen.json" 2>"$d/gen.err" &
  local gpid=$!
  # Injected from outside by can-utils while the generator runs (counts in shell.json):
  # PinionSpeed with a wrong CRC (byte 0 differs from CRC8H2F of bytes 1..7 + DataID[counter];
  # check_e2e.py re-verifies), wrong lengths, unknown IDs in the input block, a flood of them,
  # and traffic that is not ours (other IDs, an extended frame), which must not count at all.
  for f in 0C0#0000000000000000 0C0#AA01112233445566 0C0#5503C0DEC0DEC0DE; do cansend "$ifc" "$f"; done
  cansend "$ifc" 0C0#1122; cansend "$ifc" 0C0#11223344556677; cansend "$ifc" 0C1#00
  cansend "$ifc" 0C7#0011223344556677; cansend "$ifc" 0CF#
  cangen "$ifc" -I 0C9 -L 8 -D i -n 5000 -g 0 -p 20
  cangen "$ifc" -I 123 -L 8 -n 1000 -g 0 -p 20
  cansend "$ifc" 000000C0#0011223344556677
  cat >"$d/shell.json" <<'EOF'
{"type":"shell","rej_crc":3,"rej_length":3,"rej_unknown_id":5002,"foreign":1001,"crc_frames":["0C0#0000000000000000","0C0#AA01112233445566","0C0#5503C0DEC0DEC0DE"]}
EOF
  wait_file "$d/gen.done" 90 || fail=1
  sleep 1.5 # the generator keeps sending: nothing is stale when rattlemon stops
  stop_mon INT
  kill -TERM "$gpid"; wait "$gpid"
}

phase_link() {
  d=$out/link; mkdir -p "$d"; log "phase B: link down/up, delete/re-create"
  # A second receiver records what was delivered on vcan0 (frames echoed while a link changes
  # can be dropped by the kernel after send() succeeded): check_e2e.py runs its own E2E receiver
  # over the recording to know what rattlemon must have counted. candump ends on ENETDOWN, so
  # the recorder is rmon-gen --record, which keeps reading and re-opens like rattlemon.
  local scratch; scratch=$(mktemp -d)
  "$gen" -i "$ifc" --record "$scratch/bus.candump" 2>"$d/record.err" &
  local c1=$!
  sleep 1 # the recorder is bound before the first frame (exec is slow in an emulated VM)
  start_mon "$d" || return 1
  "$gen" -i "$ifc" --duration 120 >"$d/gen.json" 2>"$d/gen.err" &
  local gpid=$!
  sleep 3; ip link set dev "$ifc" down; echo "down $(date +%s.%N)" >>"$d/events"
  sleep 3; ip link set dev "$ifc" up; echo "up $(date +%s.%N)" >>"$d/events"
  sleep 3; ip link del dev "$ifc"; echo "del $(date +%s.%N)" >>"$d/events"
  sleep 3; ip link add dev "$ifc" type vcan && ip link set dev "$ifc" up
  echo "add $(date +%s.%N)" >>"$d/events"
  sleep 1
  local ok=0
  for _ in $(seq 50); do grep -q 'socket re-created' "$d/rattlemon.log" && { ok=1; break; }; sleep 0.1; done
  [ "$ok" -eq 1 ] || { log "rattlemon did not re-create its socket within 5 s"; fail=1; }
  kill -USR1 "$gpid" # the generator re-opens now: every frame it sends reaches the new socket
  sleep 4 # traffic again: the estimator settles and the status is valid again
  kill -TERM "$gpid"; wait "$gpid"
  sleep 0.3 # rattlemon reads what is queued; far below the 1000 ms timeout
  stop_mon TERM
  kill -TERM "$c1"; wait "$c1" || { log "the recorder saw kernel drops"; fail=1; }
  cp "$scratch/bus.candump" "$d/bus.candump"; rm -rf "$scratch"
}

phase_nominal() {
  d=$out/nominal; mkdir -p "$d"; log "phase C: nominal (rattle-sim), interop (candump, canplayer)"
  # The whole bus (input and output), with a large buffer (as root) so nothing is dropped, into
  # local scratch (candump writes every frame at once: a 9p share is too slow for that).
  local scratch; scratch=$(mktemp -d)
  candump -L -d -r 33554432 "$ifc" >"$scratch/bus.candump" 2>"$d/candump.err" &
  local cpid=$!
  start_mon "$d" -w "$d/tx.log" || return 1
  if [ -x "$sim" ]; then
    echo rattle-sim >"$d/source"
    "$sim" run "$src/tests/e2e/scenarios/table1-e2e.ini" --out "$d/sim" --can "$ifc" --realtime \
      --log "$d/sim.log" --no-trace >"$d/sim.out" 2>&1 || { log "rattle-sim failed"; cat "$d/sim.out" >&2; fail=1; }
  else
    echo rmon-gen >"$d/source" # until rattle-sim exists: the test generator, recorded by candump
    "$gen" -i "$ifc" --duration 12 >"$d/gen.json" 2>"$d/gen.err"
  fi
  sleep 0.5
  stop_mon INT
  sleep 0.2; kill "$cpid" 2>/dev/null; wait "$cpid" 2>/dev/null
  cp "$scratch/bus.candump" "$d/bus.candump"; rm -rf "$scratch"
  [ -s "$d/sim.log" ] || grep -E ' 0C[01]#' "$d/bus.candump" >"$d/sim.log"
  # canplayer replays the simulator's log on the bus; a second rattlemon listens.
  d=$out/player; mkdir -p "$d"
  start_mon "$d" || return 1
  canplayer -I "$out/nominal/sim.log" "$ifc=$(awk 'NR==1{print $2; exit}' "$out/nominal/sim.log")" \
    2>"$d/canplayer.err" || { log "canplayer failed"; fail=1; }
  sleep 0.5
  stop_mon INT
}

phase_memcheck() {
  d=$out/memcheck; mkdir -p "$d"; log "phase D: rattlemon live under valgrind memcheck"
  command -v valgrind >/dev/null || { log "missing valgrind"; return 1; }
  if nm "$mon" 2>/dev/null | grep -q '__asan_init'; then
    log "$mon is built with ASan: valgrind cannot run it (use a build without sanitizers)"; return 1
  fi
  # Same options as scripts/check-valgrind.sh; the exit status 99 marks a memcheck error or leak.
  MON_WRAP="valgrind --error-exitcode=99 --leak-check=full --show-leak-kinds=all
    --errors-for-leak-kinds=all --vgdb=no --log-file=$d/valgrind.txt" MON_WAIT=60 \
    start_mon "$d" --speed-timeout 60000 --state-timeout 60000 || return 1
  # Every fault kind of phase A once (counts in gen.json) and a pause. The timeouts are 60 s: a
  # rattlemon that lags seconds behind the bus under valgrind must not see its input as stale.
  # The first fault comes at 2 s: the estimator is valid from about 0.8 s, so about 12 status
  # updates carry a valid estimate before the faults (at 1 s there were only ~2, and a loaded
  # machine could publish none of them in time).
  "$gen" -i "$ifc" --duration 60 --done-file "$d/gen.done" \
    --fault 2.0:crc --fault 2.3:repeat --fault 2.6:lost:2 --fault 2.9:jump:6 \
    --fault 3.2:length --fault 3.5:unknown --fault 3.8:range --fault 4.1:missing \
    --fault 4.4:errframe --fault 5.0:pause:1800 >"$d/gen.json" 2>"$d/gen.err" &
  local gpid=$!
  wait_file "$d/gen.done" 60 || fail=1
  kill -TERM "$gpid"; wait "$gpid"
  # Under valgrind in an emulated VM rattlemon handles only ~50 frames/s: it drains its socket
  # queue long after the generator stops. Wait until it is idle (under 30 % of a CPU for 1 s).
  local hz prev now; hz=$(getconf CLK_TCK)
  prev=$(awk '{print $14 + $15}' "/proc/$mpid/stat")
  for _ in $(seq 120); do
    sleep 1; now=$(awk '{print $14 + $15}' "/proc/$mpid/stat")
    [ $(( now - prev )) -lt $(( hz * 3 / 10 )) ] && break; prev=$now
  done
  stop_mon INT
}

for p in $phases; do
  case "$p" in
    faults) phase_faults || fail=1 ;;
    link) phase_link || fail=1 ;;
    nominal) phase_nominal || fail=1 ;;
    memcheck) phase_memcheck || fail=1 ;;
    *) log "unknown phase $p"; fail=1 ;;
  esac
done
echo "$fail" >"$out/run.rc"
log "done (fail=$fail)"
exit "$fail"
