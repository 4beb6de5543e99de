#!/bin/sh
# The edge replay's bit-exact check: run the target image under QEMU and compare every line it
# prints that starts with "edge " with the host build of lib's run of the same stream.
# usage: edge_compare.sh <expected.txt> <qemu command ...> <image.elf>
set -eu
expected="$1"
shift
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
rc=0
"$@" >"$out" 2>&1 || rc=$?
grep -v '^edge ' "$out" || true
if [ "$rc" -ne 0 ]; then
    echo "edge_compare: the target image exited with $rc"
    exit 1
fi
lines=$(grep -c '^edge ' "$expected" || true)
if grep '^edge ' "$out" | diff -u "$expected" - >"$out.diff"; then
    echo "edge_compare: $lines lines, target = host bit for bit ($(grep -c ' VALID ' "$expected") valid outputs)"
    rm -f "$out.diff"
    exit 0
fi
head -40 "$out.diff"
rm -f "$out.diff"
echo "edge_compare: the target's output differs from the host's ($expected)"
exit 1
