#!/bin/sh
# usage: compare.sh RATTLEMON REPLAY_GEN INI LOG OUTPREFIX
# Replays LOG through the host daemon and through the host build of the ECU application and
# requires the same frames at the same times (interface names aside). Exit 1 on any difference.
set -eu
rattlemon=$1 gen=$2 ini=$3 log=$4 out=$5
"$rattlemon" -r "$log" -c "$ini" -w "$out.daemon.log" -q
"$gen" "$ini" "$log" "$out.tables.c" --write "$out.ecu.log"
awk '{print $1, $3}' "$out.daemon.log" > "$out.daemon.frames"
awk '{print $1, $3}' "$out.ecu.log" > "$out.ecu.frames"
n_d=$(wc -l < "$out.daemon.frames")
n_e=$(wc -l < "$out.ecu.frames")
echo "frames sent: daemon $n_d, ECU application (host build) $n_e"
if [ "$n_d" -eq 0 ]; then
    echo "FAIL: the daemon sent nothing"
    exit 1
fi
if ! diff "$out.daemon.frames" "$out.ecu.frames" > "$out.diff"; then
    echo "FAIL: first differences (< daemon, > ECU application):"
    head -20 "$out.diff"
    exit 1
fi
echo "PASS: $n_d frames identical (time, ID and payload)"
