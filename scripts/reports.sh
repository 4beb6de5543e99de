#!/usr/bin/env bash
# The measured figures of the docs, each written by the command that measures it into
# docs/reports/NAME.txt (the docs link these files instead of copying numbers into prose).
#   scripts/reports.sh            every report
#   scripts/reports.sh NAME...    only these: accuracy estimator fidelity independent-sim bench sim
#                                 sweep validate target coverage bus daemon calib drag target-tests
#                                 valgrind static fuzz e2e soak independent
# Run times measured on the shared 2-core machine (load average 7 to 12), builds aside: bus,
# daemon, calib, drag, target-tests, valgrind under a minute each; static about 8 min; fuzz about
# 7 min (its clang build, then 60 s per target, the CI's FUZZ_SECONDS); e2e and soak each boot the
# CAN VM (tests/vm/canvm.sh), the only place their figures exist: e2e 3 to 4 min, soak about 2 min;
# independent-sim 3 to 5 min (120 points of the Python plant, two workers).
# Each file starts with the command, the date, the commit and the machine it ran on. Builds the
# presets it needs. Exits non-zero when a command fails (its output is still written, marked).
set -uo pipefail
cd "$(dirname "$0")/.."
out=docs/reports
mkdir -p "$out"
all=(accuracy estimator fidelity independent-sim bench sim sweep validate target coverage bus daemon calib drag target-tests valgrind static fuzz e2e soak independent)
[ $# -gt 0 ] && names=("$@") || names=("${all[@]}")
rc=0

build() { # preset
  cmake --preset "$1" >/dev/null && cmake --build --preset "$1" >/dev/null
}

# The tests' own lines of `ctest -V`; with REPORT_TIMES set also ctest's line per test with its
# run time (for the reports whose tests boot a VM: how long the boot and the phases took).
ctest_lines() {
  if [ -n "${REPORT_TIMES:-}" ]; then
    sed -n -e 's/^[0-9]*: //p' -e 's/^ *[0-9]*\/[0-9]* Test *#[0-9]*: \([^ ]*\) [ .]*\([A-Za-z*]*\) *\([0-9.]* sec\)$/ctest: \1 \2 \3/p'
  else
    sed -n 's/^[0-9]*: //p'
  fi
}

# ctest output of the tests of one label or regex, without ctest's own framing lines, cmocka's
# per-test bookkeeping (its FAILED lines stay) and the work tree's path.
ctest_body() { # preset args...
  local p=$1; shift
  ctest --preset "$p" "$@" -V 2>&1 | ctest_lines |
    grep -v '^Test command:\|^Working Directory:\|^Environment variables:\|^Test timeout computed\|^ [A-Z0-9_]*=' |
    grep -v '^\[ *\(RUN\|OK\|PASSED\) *\]\|^\[=*\]' | sed "s|$PWD/||g"
  return "${PIPESTATUS[0]}"
}

# rattlemon over a rattle-sim recording of the Table 1 scenario: the exit summary (stderr) and
# the last status and summary lines of --json (docs/daemon.md).
daemon_report() {
  local d b=build/host
  d=$(mktemp -d) || return 1
  echo "\$ rattle-sim run tests/e2e/scenarios/table1-e2e.ini --out DIR --log DIR/sim.log --no-trace"
  "$b/host-sim/rattle-sim" run tests/e2e/scenarios/table1-e2e.ini --out "$d" --log "$d/sim.log" \
    --no-trace >/dev/null || return 1
  echo "\$ rattlemon -r DIR/sim.log -c examples/table1.ini"
  "$b/port/posix/rattlemon" -r "$d/sim.log" -c examples/table1.ini 2>&1 >/dev/null || return 1
  echo "\$ rattlemon -r DIR/sim.log -c examples/table1.ini --json -q | tail -2"
  "$b/port/posix/rattlemon" -r "$d/sim.log" -c examples/table1.ini --json -q | tail -2 || return 1
  rm -rf "$d"
}

# rattle-calib's design report and calibration emitter over the Table 1 example, and the emitted
# images checked against the library and the double reference (docs/gearbox-ini.md, drag.md).
calib_report() {
  local d b=build/host
  d=$(mktemp -d) || return 1
  echo "\$ rattle-calib examples/table1.ini"
  "$b/tools/rattle-calib/rattle-calib" examples/table1.ini || return 1
  echo
  echo "\$ rattle-calib --emit-c DIR/table1_calib.c --symbol calib_table1 examples/table1.ini"
  "$b/tools/rattle-calib/rattle-calib" --emit-c "$d/table1_calib.c" --symbol calib_table1 \
    examples/table1.ini 2>&1 | sed "s|$d/|DIR/|" || return 1
  rm -rf "$d"
  echo
  ctest_body host -R '^calib_emit$'
}
# The paper's Fig. 9 sweeps (docs/simulation.md section 4): the printed table, the Table 1 row of
# fig9_detail.csv (absolute levels and impact speeds), and the plots copied into docs/img.
sweep_report() {
  local d b=build/host
  d=$(mktemp -d) || return 1
  echo "\$ rattle-sim sweep --out DIR"
  "$b/host-sim/rattle-sim" sweep --out "$d" | sed "s|$d/|DIR/|" || return 1
  echo
  echo "\$ the Table 1 case of DIR/fig9_detail.csv (m/s^2, m/s)"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["param"] == "backlash" && $c["factor"] == 1 {
      printf "rms_sim %.1f  rms_kin_lib %.1f  rms_eq19_tri %.1f  v_d sim %.6f  kin %.6f  eq19_tri %.6f\n",
        $c["rms_sim"], $c["rms_kin_lib"], $c["rms_eq19_tri"], $c["vd_sim"], $c["vd_kin"], $c["vd_eq19_tri"] }' \
    "$d/fig9_detail.csv" || return 1
  cp "$d"/fig9*.png docs/img/ || return 1
  rm -rf "$d"
}
# The library's estimate against the simulated truth over the validation grid (docs/simulation.md
# section 5): the summary and the listed misses, as printed (validate.csv is left out).
validate_report() {
  local d b=build/host
  d=$(mktemp -d) || return 1
  echo "\$ rattle-sim validate --out DIR"
  "$b/host-sim/rattle-sim" validate --out "$d" | sed "s|$d/|DIR/|" || return 1
  rm -rf "$d"
}
export -f ctest_lines ctest_body daemon_report calib_report sweep_report validate_report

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
      build host && write accuracy ctest_body host -L accuracy -E '^(estimator|independent)_' ;;
    estimator)
      build host && write estimator ctest_body host -R '^estimator_(orders|synthetic|vs_ref)$' ;;
    fidelity)
      build host && write fidelity ctest_body host -L fidelity ;;
    independent-sim)
      # rattle-sim's truth against the independent Python plant (docs/simulation.md, "Independent
      # check"): more points than the ctest, the tolerance's convergence on 10 steady points, and
      # steady points whose transient outlasts the settling in the plant rerun with 200 periods;
      # how independent starts 1e-4 rad apart are, at the irregular point 1
      build host && write independent-sim bash -o pipefail -c \
        '/usr/bin/python3 tests/independent/plant.py --sim build/host/host-sim/rattle-sim --points 120 --seed 1 --settle 40 --periods 160 --jobs 2 --converge 10 --resettle 200 --spread 1,24,1e-4 --spread 1,24,1e-2 --check' ;;
    bench)
      build release && write bench ctest_body release ;;
    sim)
      build release &&
        write sim bash -o pipefail -c 'build/release/host-sim/rattle-sim bench && tests/bench/callgrind_sim.sh build/release/host-sim/rattle-sim' ;;
    sweep)
      build host && write sweep bash -o pipefail -c sweep_report ;;
    validate)
      build host && write validate bash -o pipefail -c validate_report ;;
    target)
      build cortex-m4 &&
        write target bash -o pipefail -c 'cmake --build --preset cortex-m4 --target report | grep -v "^\[ *[0-9]*%\]"' ;;
    bus)
      build host && write bus ctest_body host \
        -R '^(codec_roundtrip|codec_e2e|dbc_candied_crosscheck|dbc_parser_strict|dbc_busload_15pct|dbc_vd_range|canlog_log2long)$' ;;
    daemon)
      build host && write daemon bash -o pipefail -c daemon_report ;;
    calib)
      build host && write calib bash -o pipefail -c calib_report ;;
    independent)
      build host && write independent ctest_body host -R '^independent_analyze$' ;;
    drag)
      build host && write drag ctest_body host -R '^drag_(unit|accuracy)$' ;;
    target-tests)
      build cortex-m4 && build host &&
        write target-tests bash -o pipefail -c 'ctest_body cortex-m4 && ctest_body host -R "^target_replay"' ;;
    valgrind)
      write valgrind bash -o pipefail -c 'scripts/check-valgrind.sh 2>&1 | grep -v "^\[ *[0-9]*%\]" | sed -E "s|/tmp/tmp\.[A-Za-z0-9]+|TMPDIR|g"' ;;
    static)
      write static scripts/check-static.sh ;;
    fuzz)
      write fuzz bash -o pipefail -c 'scripts/check-fuzz.sh 2>&1 | grep -v "^\[ *[0-9]*%\]"' ;;
    e2e)
      build host && REPORT_TIMES=1 write e2e ctest_body host -R '^e2e_(vm_run|faults|link|nominal|interop|memcheck)$' ;;
    soak)
      build host && REPORT_TIMES=1 write soak ctest_body host -R '^e2e_soak$' ;;
    coverage)
      write coverage bash -o pipefail -c 'scripts/check-coverage.sh 2>&1 | grep -E "^(lines|functions|branches):"' ;;
    *)
      echo "reports: unknown report '$n' (known: ${all[*]})" >&2; rc=2 ;;
  esac
done
exit "$rc"
