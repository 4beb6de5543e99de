#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs dependencies, builds every preset that has
# tests, runs them. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/deps.sh
fail=0
run() { echo "=== $*"; "$@" || { echo "FAILED: $*"; fail=1; }; }
for p in host sanitize cortex-m4; do
  run cmake --preset "$p" >/dev/null
  run cmake --build --preset "$p"
  run ctest --preset "$p"
done
for check in coverage format fuzz purity static valgrind; do
  run "scripts/check-$check.sh"
done
[ "$fail" -eq 0 ] && echo "ALL TEST STAGES PASSED" || echo "SOME TEST STAGES FAILED"
exit "$fail"
