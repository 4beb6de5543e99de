#!/usr/bin/env bash
# The measured figures of the docs, each written by the command that measures it into
# docs/reports/NAME.txt (the docs link these files instead of copying numbers into prose).
#   scripts/reports.sh            every report
#   scripts/reports.sh NAME...    only these: accuracy estimator fidelity bench sim target coverage
# Each file starts with the command, the date, the commit and the machine it ran on. Builds the
# presets it needs. Exits non-zero when a command fails (its output is still written, marked).
set -uo pipefail
cd "$(dirname "$0")/.."
out=docs/reports
mkdir -p "$out"
all=(accuracy estimator fidelity bench sim target coverage)
[ $# -gt 0 ] && names=("$@") || names=("${all[@]}")
rc=0

build() { # preset
  cmake --preset "$1" >/dev/null && cmake --build --preset "$1" >/dev/null
}

# ctest output of the tests of one label or regex, without ctest's own framing lines.
ctest_body() { # preset args...
  local p=$1; shift
  ctest --preset "$p" "$@" -V 2>&1 |
    sed -n 's/^[0-9]*: //p' | grep -v '^Test command:\|^Working Directory:\|^Environment variables:\|^Test timeout computed\|^ [A-Z_]*='
  return "${PIPESTATUS[0]}"
}

write() { # name command...
  local name=$1; shift
  local f="$out/$name.txt" tmp
  tmp=$(mktemp)
  echo "== $name: written by scripts/reports.sh $name"
  "$@" >"$tmp" 2>&1
  local r=$?
  {
    echo "# $name report, written by \`scripts/reports.sh $name\` (do not edit)"
    echo "# $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- lib ref conf port host-sim tools tests || echo ' + local changes'), $(nproc) CPU $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
    [ "$r" -eq 0 ] || echo "# THE COMMAND FAILED (exit $r): the figures below are not a passing run"
    echo
    cat "$tmp"
  } >"$f"
  rm -f "$tmp"
  [ "$r" -eq 0 ] || { echo "reports: $name failed (exit $r), see $f" >&2; rc=1; }
}

for n in "${names[@]}"; do
  case $n in
    accuracy)
      build host && write accuracy ctest_body host -L accuracy -E '^estimator_' ;;
    estimator)
      build host && write estimator ctest_body host -R '^estimator_(orders|synthetic|vs_ref)$' ;;
    fidelity)
      build host && write fidelity ctest_body host -L fidelity ;;
    bench)
      build release && write bench ctest_body release ;;
    sim)
      build release &&
        write sim bash -o pipefail -c 'build/release/host-sim/rattle-sim bench && tests/bench/callgrind_sim.sh build/release/host-sim/rattle-sim' ;;
    target)
      build cortex-m4 &&
        write target bash -o pipefail -c 'cmake --build --preset cortex-m4 --target report | grep -v "^\[ *[0-9]*%\]"' ;;
    coverage)
      write coverage bash -o pipefail -c 'scripts/check-coverage.sh 2>&1 | grep -E "^(lines|functions|branches):"' ;;
    *)
      echo "reports: unknown report '$n' (known: ${all[*]})" >&2; rc=2 ;;
  esac
done
exit "$rc"
