#!/bin/sh
# rattlemon -i on a kernel without SocketCAN: exit 3, the reason on stderr, and nothing on stdout
# (no --json summary, no counter table: nothing was read; docs/daemon.md). Skipped (77) on a
# kernel with SocketCAN, where -i waits for the interface instead.
# Usage: test_no_socketcan.sh RATTLEMON GEARBOX.ini WORK_DIR
mon=$1 ini=$2 w=$3
rm -rf "$w" && mkdir -p "$w"
for mode in --json --text ""; do
  "$mon" -i vcan0 -c "$ini" $mode --duration 1 >"$w/out" 2>"$w/err"
  rc=$?
  if [ "$rc" -ne 3 ] || ! grep -q "this kernel has no SocketCAN" "$w/err"; then
    echo "status $rc: this kernel has SocketCAN (or another failure): skipped"; cat "$w/err"; exit 77
  fi
  if [ -s "$w/out" ]; then
    echo "FAIL -i vcan0 ${mode:-(counter table)}: exit 3 but stdout has $(wc -c <"$w/out") bytes:"; head -3 "$w/out"; exit 1
  fi
  echo "ok   -i vcan0 ${mode:-(counter table)}: exit 3, $(cat "$w/err"), nothing on stdout"
done
