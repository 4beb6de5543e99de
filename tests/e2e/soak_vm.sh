#!/usr/bin/env bash
# Soak test of rattlemon's live path in the CAN VM (tests/vm/canvm.sh), then its check.
# Usage: soak_vm.sh BUILD_DIR OUT_DIR [SECONDS [SEED]]   (default 60 s; the long run: 600)
# ctest runs the 60 s version (e2e_soak, label e2e); docs/hardening.md has a 600 s run.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd); out=$2; secs=${3:-60}; seed=${4:-1}
src=$(cd "$here/../.." && pwd)
rm -rf "$out"; mkdir -p "$out/soak"
"$here/../vm/canvm.sh" --timeout $(( secs + 300 )) --rw "$out" -- \
  "$here/soak.sh" "$build" "$out/soak" "$secs" "$seed"
echo $? >"$out/run.rc"
exec python3 "$here/check_e2e.py" soak "$out" "$build" "$src"
