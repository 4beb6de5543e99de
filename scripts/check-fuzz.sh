#!/usr/bin/env bash
# Fuzzing stage: builds the libFuzzer targets (preset `fuzz`, clang 14), builds seed corpora from
# the library's own encoders and the example/bad gearbox files, runs every target for
# FUZZ_SECONDS (default 60), FUZZ_JOBS at a time (default: the cores), and fails on any crash,
# leak, timeout or sanitizer report.
# FUZZ_RUNS=N instead runs exactly N executions per target (for the long runs in docs/hardening.md);
# FUZZ_TARGETS="codec ini" limits the run to those targets.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${FUZZ_SECONDS:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzz_all
bin=build/fuzz/tests/fuzz
work=build/fuzz/corpus
mkdir -p "$work"
targets=$(cd "$bin" && ls fuzz_* | grep -v '^fuzz_seeds$')
for t in $targets; do mkdir -p "$work/${t#fuzz_}"; done
if [ -n "${FUZZ_TARGETS:-}" ]; then targets=$(for n in $FUZZ_TARGETS; do echo "fuzz_$n"; done); fi
"$bin/fuzz_seeds" "$work"
# Gearbox INI seeds: the shipped examples and the bad files of the calibration tests.
if [ -d "$work/ini" ]; then
  for f in examples/*.ini tests/calib/bad/*.ini host-sim/scenarios/*.ini; do
    [ -f "$f" ] && cp "$f" "$work/ini/$(echo "$f" | tr / _)"
  done
fi
# Targets run FUZZ_JOBS at a time (default: the number of cores), each on its own core.
jobs=${FUZZ_JOBS:-$(nproc)}
run_one() { # target -> build/fuzz/<target>.log, .ok or .fail
  local t=$1 name=${1#fuzz_} log=build/fuzz/$1.log maxlen
  mkdir -p "build/fuzz/artifacts/$name"
  case "$name" in  # long enough for the seeds of each target
    calib) maxlen=2048 ;; estimator|ini) maxlen=4096 ;; rattlemon) maxlen=4800 ;; edge) maxlen=8100 ;; *) maxlen=1024 ;;
  esac
  if [ -n "${FUZZ_RUNS:-}" ]; then limit=(-runs="$FUZZ_RUNS"); else limit=(-max_total_time="$secs"); fi
  rm -f "build/fuzz/$t.ok" "build/fuzz/$t.fail"
  if "$bin/$t" "${limit[@]}" -max_len="${FUZZ_MAXLEN:-$maxlen}" -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 \
       -artifact_prefix="build/fuzz/artifacts/$name/" "$work/$name" >"$log" 2>&1; then
    touch "build/fuzz/$t.ok"
  else
    touch "build/fuzz/$t.fail"
  fi
}
for t in $targets; do
  echo "=== fuzz $t (${FUZZ_RUNS:+$FUZZ_RUNS runs}$([ -z "${FUZZ_RUNS:-}" ] && echo "$secs s"))"
  run_one "$t" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
done
wait
fail=0
summary=""
for t in $targets; do
  name=${t#fuzz_}
  log=build/fuzz/$t.log
  if [ -f "build/fuzz/$t.ok" ]; then
    execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
    cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1)
    summary+="$t: ${execs:-?} executions, ${cov:-cov: ?}, 0 crashes"$'\n'
  else
    echo "FUZZ FAILURE in $t:"; tail -40 "$log"; fail=1
    summary+="$t: FAILED (see $log and build/fuzz/artifacts/$name/)"$'\n'
  fi
done
printf '%s' "$summary"
exit "$fail"
