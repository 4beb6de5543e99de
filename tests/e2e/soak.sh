#!/usr/bin/env bash
# Soak test of rattlemon's live path (runs where vcan0 exists: inside tests/vm/canvm.sh).
# rmon-gen sends at 3x the nominal frame rate (3 kHz sensor rate: one PinionSpeed per 1 ms) with
# random faults of every kind at random times (CRC, repeat, bursts of 1..300 lost frames, length,
# unknown ID, range, missing samples, error frames, sender pauses); this script takes the
# interface down/up and deletes/re-creates it at random times in between. A recorder
# (rmon-gen --record) keeps what the bus delivered; rattlemon's RSS and open fds are sampled
# every second. check_e2e.py soak then compares every counter with what was injected.
# Usage: soak.sh BUILD_DIR OUT_DIR SECONDS [SEED]
set -uo pipefail
build=$(cd "$1" && pwd); out=$2; dur=$3; seed=${4:-1}
src=$(cd "$(dirname "$0")/../.." && pwd)
ifc=${RATTLE_CAN_IFACE:-vcan0}
mon=$build/port/posix/rattlemon
gen=$build/tests/e2e/rmon-gen
log() { echo "soak: $*" >&2; }
mkdir -p "$out"
fail=0
# The gearbox at 3 kHz (3x the nominal frame rate of the contract).
sed 's/^sample_rate *=.*/sample_rate = 3000/' "$src/examples/table1.ini" >"$out/soak.ini"
echo "$dur $seed" >"$out/params"
RANDOM=$seed
# Every 10 s slot: generator faults in 0.5 .. 4.5 s, one link event at 6 s (1.5 .. 2.3 s out).
slots=$(( dur / 10 ))
faults=()
kinds=(crc repeat lost length unknown range missing errframe pause)
for ((s = 0; s < slots; s++)); do
  for ((j = 0; j < 4; j++)); do
    k=${kinds[$(( RANDOM % ${#kinds[@]} ))]}
    t=$(awk -v s="$s" -v j="$j" -v r="$RANDOM" 'BEGIN{printf "%.2f", s*10 + 0.5 + j + (r % 80)/100}')
    case $k in
      lost) faults+=(--fault "$t:lost:$(( 1 + RANDOM % 300 ))") ;;
      pause) faults+=(--fault "$t:pause:$(( 1500 + RANDOM % 1000 ))") ;;
      *) faults+=(--fault "$t:$k") ;;
    esac
  done
done
printf '%s\n' "${faults[@]}" | grep -v -- '^--fault$' >"$out/faults"
scratch=$(mktemp -d)
"$gen" -i "$ifc" --record "$scratch/bus.candump" 2>"$out/record.err" &
rpid=$!
sleep 1
"$mon" -i "$ifc" -c "$out/soak.ini" --json --log "$out/rattlemon.log" --speed-timeout 1000 \
  --state-timeout 5000 --rcvbuf 33554432 >"$out/rattlemon.json" 2>"$out/rattlemon.err" &
mpid=$!
for _ in $(seq 50); do grep -q ' start ' "$out/rattlemon.log" 2>/dev/null && break; sleep 0.1; done
"$gen" -i "$ifc" --fs 3000 --duration "$dur" "${faults[@]}" >"$out/gen.json" 2>"$out/gen.err" &
gpid=$!
t0=$(date +%s.%N)
: >"$out/events"
sample() { # t rss_kb fds
  local rss fds
  rss=$(awk '/^VmRSS/{print $2}' "/proc/$mpid/status" 2>/dev/null)
  fds=$(ls "/proc/$mpid/fd" 2>/dev/null | wc -l)
  echo "$(date +%s.%N) $rss $fds" >>"$out/resources"
}
at() { # wait until t0 + $1 s, sampling resources every second
  local until; until=$(awk -v a="$t0" -v b="$1" 'BEGIN{printf "%.3f", a + b}')
  while awk -v u="$until" -v n="$(date +%s.%N)" 'BEGIN{exit !(n < u)}'; do
    sample; sleep 1
  done
}
for ((s = 0; s < slots; s++)); do
  at $(( s * 10 + 6 ))
  off=$(awk -v r="$RANDOM" 'BEGIN{printf "%.1f", 1.5 + (r % 9)/10}')
  if (( RANDOM % 2 )); then
    ip link set dev "$ifc" down; echo "down $(date +%s.%N)" >>"$out/events"
    sleep "$off"
    ip link set dev "$ifc" up; echo "up $(date +%s.%N)" >>"$out/events"
  else
    n0=$(grep -c 'socket re-created' "$out/rattlemon.log")
    ip link del dev "$ifc"; echo "del $(date +%s.%N)" >>"$out/events"
    sleep "$off"
    ip link add dev "$ifc" type vcan && ip link set dev "$ifc" up
    echo "add $(date +%s.%N)" >>"$out/events"
    ok=0
    for _ in $(seq 100); do
      [ "$(grep -c 'socket re-created' "$out/rattlemon.log")" -gt "$n0" ] && { ok=1; break; }
      sleep 0.1
    done
    [ "$ok" -eq 1 ] || { log "rattlemon did not re-create its socket within 10 s"; fail=1; }
    kill -USR1 "$gpid" # the generator re-opens too
  fi
done
at "$dur"
wait "$gpid"
sleep 0.5
sample
kill -TERM "$mpid"; wait "$mpid"; echo $? >"$out/rattlemon.rc"
kill -TERM "$rpid"; wait "$rpid" || { log "the recorder saw kernel drops"; fail=1; }
cp "$scratch/bus.candump" "$out/bus.candump"; rm -rf "$scratch"
exit $fail
