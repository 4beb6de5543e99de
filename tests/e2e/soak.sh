#!/usr/bin/env bash
# Soak test of rattlemon's live path (runs where vcan0 exists: inside tests/vm/canvm.sh).
# rmon-gen sends at 3x the nominal frame rate (3 kHz sensor rate: one PinionSpeed per 1 ms) with
# random faults of every kind at random times (CRC, repeat, bursts of 1..300 lost frames, length,
# unknown ID, range, missing samples, error frames, sender pauses); this script takes the
# interface down/up and deletes/re-creates it at random times in between. A recorder
# (rmon-gen --record) keeps what the bus delivered; vm-stall measures, apart from rattlemon, how
# late this machine wakes a sleeping process (VM stalls); rattlemon's RSS and open fds are
# sampled every second. check_e2e.py soak then compares every counter with what was injected.
#
# Everything written while it runs goes to a tmpfs (the guest's /tmp) and is copied to OUT_DIR at
# the end: a write over the VM's 9p share can block for as long as the host is busy, and that
# would be the file system's lateness, not rattlemon's. The loop forks nothing but `ip` (bash
# builtins only: $EPOCHREALTIME, read -t), so the driver itself loads the emulated CPUs little.
# Usage: soak.sh BUILD_DIR OUT_DIR SECONDS [SEED]
set -uo pipefail
build=$(cd "$1" && pwd); out=$2; dur=$3; seed=${4:-1}
src=$(cd "$(dirname "$0")/../.." && pwd)
ifc=${RATTLE_CAN_IFACE:-vcan0}
mon=$build/port/posix/rattlemon
gen=$build/tests/e2e/rmon-gen
probe=$build/tests/e2e/vm-stall
log() { echo "soak: $*" >&2; }
mkdir -p "$out"
fail=0
scratch=$(mktemp -d)
save() { cp -f "$scratch"/* "$out/" 2>/dev/null; rm -rf "$scratch"; }
trap save EXIT
# The gearbox at 3 kHz (3x the nominal frame rate of the contract).
sed 's/^sample_rate *=.*/sample_rate = 3000/' "$src/examples/table1.ini" >"$scratch/soak.ini"
echo "$dur $seed" >"$scratch/params"
RANDOM=$seed
# Every 10 s slot: generator faults in 0.5 .. 4.5 s, one link event at 6 s (1.5 .. 2.3 s out).
slots=$(( dur / 10 ))
faults=()
kinds=(crc repeat lost length unknown range missing errframe pause)
for ((s = 0; s < slots; s++)); do
  for ((j = 0; j < 4; j++)); do
    k=${kinds[$(( RANDOM % ${#kinds[@]} ))]}
    c=$(( (s * 10 + j) * 100 + 50 + RANDOM % 80 )) # hundredths of a second
    printf -v t '%d.%02d' $(( c / 100 )) $(( c % 100 ))
    case $k in
      lost) faults+=(--fault "$t:lost:$(( 1 + RANDOM % 300 ))") ;;
      pause) faults+=(--fault "$t:pause:$(( 1500 + RANDOM % 1000 ))") ;;
      *) faults+=(--fault "$t:$k") ;;
    esac
  done
done
printf '%s\n' "${faults[@]}" | grep -v -- '^--fault$' >"$scratch/faults"
mkfifo "$scratch/.never" && exec 8<>"$scratch/.never" # read -t on it: a sleep without a fork
nap() { read -r -t "$1" -u 8 _ || true; }
now_us() { NOW=${EPOCHREALTIME/./}; }
count() { # count PATTERN FILE -> N (lines containing PATTERN)
  N=0
  local ln
  while IFS= read -r ln; do [[ $ln == *"$1"* ]] && N=$((N + 1)); done <"$2"
}

"$probe" --out "$scratch/stalls.json" 2>"$scratch/stall.err" &
spid=$!
"$gen" -i "$ifc" --record "$scratch/bus.candump" 2>"$scratch/record.err" &
rpid=$!
nap 1
"$mon" -i "$ifc" -c "$scratch/soak.ini" --json --log "$scratch/rattlemon.log" --speed-timeout 1000 \
  --state-timeout 5000 --rcvbuf 33554432 >"$scratch/rattlemon.json" 2>"$scratch/rattlemon.err" &
mpid=$!
N=0
for ((i = 0; i < 50; i++)); do [ -f "$scratch/rattlemon.log" ] && count ' start ' "$scratch/rattlemon.log"; [ "$N" -gt 0 ] && break; nap 0.1; done
# The generator runs until this script stops it (after the last link event), at most 60 s longer.
"$gen" -i "$ifc" --fs 3000 --duration $(( dur + 60 )) --late-log "$scratch/gen_late.json" \
  --skip-late 20 \
  "${faults[@]}" >"$scratch/gen.json" \
  2>"$scratch/gen.err" &
gpid=$!
nap 0.2
kill -0 "$gpid" 2>/dev/null || { log "rmon-gen did not start:"; cat "$scratch/gen.err" >&2; exit 1; }
now_us; t0=$NOW
: >"$scratch/events"
: >"$scratch/resources"
sample() { # t rss_kb fds
  local k v rest rss=""
  while read -r k v rest; do [ "$k" = VmRSS: ] && rss=$v; done <"/proc/$mpid/status"
  local f=("/proc/$mpid/fd/"*)
  echo "$EPOCHREALTIME $rss ${#f[@]}" >>"$scratch/resources"
}
at() { # wait until t0 + $1 s, sampling resources every second
  local until=$(( t0 + $1 * 1000000 ))
  now_us
  while [ "$NOW" -lt "$until" ]; do
    sample
    local left=$(( until - NOW )) w; [ "$left" -gt 1000000 ] && left=1000000
    printf -v w '%d.%06d' $(( left / 1000000 )) $(( left % 1000000 ))
    nap "$w"
    now_us
  done
}
for ((s = 0; s < slots; s++)); do
  at $(( s * 10 + 6 ))
  c=$(( 15 + RANDOM % 9 )) # tenths of a second: 1.5 .. 2.3 s
  printf -v off '%d.%d' $(( c / 10 )) $(( c % 10 ))
  if (( RANDOM % 2 )); then
    ip link set dev "$ifc" down; echo "down $EPOCHREALTIME" >>"$scratch/events"
    nap "$off"
    ip link set dev "$ifc" up; echo "up $EPOCHREALTIME" >>"$scratch/events"
  else
    count 'socket re-created' "$scratch/rattlemon.log"; n0=$N
    count 'recorder re-opened' "$scratch/record.err"; r0=$N
    ip link del dev "$ifc"; echo "del $EPOCHREALTIME" >>"$scratch/events"
    nap "$off"
    ip link add dev "$ifc" type vcan && ip link set dev "$ifc" up
    echo "add $EPOCHREALTIME" >>"$scratch/events"
    # the generator resumes once both receivers are back (a frame only one of them could see
    # would make the recording disagree with rattlemon for a reason outside rattlemon)
    ok=0
    for ((i = 0; i < 200; i++)); do
      count 'socket re-created' "$scratch/rattlemon.log"; n1=$N
      count 'recorder re-opened' "$scratch/record.err"; r1=$N
      [ "$n1" -gt "$n0" ] && [ "$r1" -gt "$r0" ] && { ok=1; break; }
      nap 0.05
    done
    [ "$ok" -eq 1 ] || { log "rattlemon or the recorder did not re-create its socket within 10 s"; fail=1; }
    kill -USR1 "$gpid" || { log "the generator ended before the last link event"; fail=1; }
  fi
done
at "$dur"
kill -TERM "$gpid" 2>/dev/null
wait "$gpid"
nap 0.3
sample
kill -TERM "$mpid"; wait "$mpid"; echo $? >"$scratch/rattlemon.rc"
kill -TERM "$rpid"; wait "$rpid" || { log "the recorder saw kernel drops"; fail=1; }
kill -TERM "$spid"; wait "$spid" || { log "vm-stall failed"; fail=1; }
exit $fail
