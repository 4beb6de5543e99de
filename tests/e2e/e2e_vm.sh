#!/usr/bin/env bash
# ctest entry of the e2e run: fresh artifact folder, then ONE boot of the CAN VM (or the host's
# vcan0) running every live phase of run_e2e.sh. The check_e2e.py tests read the artifacts.
# Usage: e2e_vm.sh BUILD_DIR OUT_DIR [SCRIPT]   (default run_e2e.sh here; tests/bench/bench_live.sh)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$1; out=$2; script=${3:-$here/run_e2e.sh}
rm -rf "$out"; mkdir -p "$out"
# The VM is stopped (exit 124, with a message) before ctest's own timeout of 900 s.
exec "$here/../vm/canvm.sh" --timeout 840 --rw "$out" -- "$script" "$build" "$out"
