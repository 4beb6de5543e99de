#!/usr/bin/env bash
# Coverage gate: builds the `coverage` preset, runs its tests (unit + accuracy; e2e excluded, the
# VM runs foreign binaries), and measures lib/ (lib/src, lib/include) and the
# host-side loader conf/ with gcovr (not the double reference ref/).
# Fails below COV_LINES % of lines or COV_BRANCHES % of branches (defaults 98 / 95).
set -euo pipefail
cd "$(dirname "$0")/.."
lines=${COV_LINES:-98}
branches=${COV_BRANCHES:-95}
cmake --preset coverage >/dev/null
cmake --build --preset coverage
find build/coverage -name '*.gcda' -delete
ctest --preset coverage >/dev/null || { echo "coverage: tests failed"; ctest --preset coverage --rerun-failed --output-on-failure | tail -40; exit 1; }
mkdir -p build/coverage/report
gcovr --root . --object-directory build/coverage --filter 'lib/src/' --filter 'lib/include/' --filter 'conf/' \
  --exclude-unreachable-branches --exclude-throw-branches \
  --txt build/coverage/report/coverage.txt --html-details build/coverage/report/index.html \
  --print-summary \
  --fail-under-line "$lines" --fail-under-branch "$branches" \
  build/coverage | tee build/coverage/report/summary.txt
