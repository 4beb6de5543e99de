#!/bin/sh
# The edge replays' bit-exact check: run the target image under QEMU and compare every line it
# prints that starts with "<prefix> " ("edge ": the edge input, target.edge.bitexact; "node ":
# the edge-fed ECU's frames, target.edge.node) with the host build's run of the same stream.
# usage: edge_compare.sh [--prefix=P] <expected.txt> <qemu command ...> <image.elf>
set -eu
prefix=edge
case "$1" in
--prefix=*) prefix="${1#--prefix=}"; shift ;;
esac
expected="$1"
shift
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
rc=0
"$@" >"$out" 2>&1 || rc=$?
grep -v "^$prefix " "$out" || true
if [ "$rc" -ne 0 ]; then
    echo "edge_compare: the target image exited with $rc"
    exit 1
fi
lines=$(grep -c "^$prefix " "$expected" || true)
if grep "^$prefix " "$out" | diff -u "$expected" - >"$out.diff"; then
    if [ "$prefix" = edge ]; then
        echo "edge_compare: $lines lines, target = host bit for bit ($(grep -c ' VALID ' "$expected") valid outputs)"
    else
        echo "edge_compare: $lines lines, target = host bit for bit ($(grep -c ' 3B0#' "$expected") EstimatorStatus frames)"
    fi
    rm -f "$out.diff"
    exit 0
fi
head -40 "$out.diff"
rm -f "$out.diff"
echo "edge_compare: the target's output differs from the host's ($expected)"
exit 1
