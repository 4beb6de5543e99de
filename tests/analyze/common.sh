# Helpers of the rattle-analyze tests (sourced). $ANALYZE, $SIM, $SRC and $WORK are set by the
# caller (CMake passes them as arguments).
set -uo pipefail
fails=0

pass() { echo "ok   $*"; }
fail() { echo "FAIL $*"; fails=$((fails + 1)); }

# run_expect NAME STATUS REGEX OUTDIR ARGS...: rattle-analyze exits with STATUS and its stderr
# matches REGEX (extended); the output folder is fresh.
run_expect() {
  local name=$1 want=$2 re=$3 out=$4
  shift 4
  rm -rf "$out"
  "$ANALYZE" "$@" --out "$out" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local rc=$?
  if [ "$rc" -ne "$want" ]; then
    fail "$name: exit status $rc, expected $want"; sed 's/^/     /' "$WORK/$name.err"; return 1
  fi
  if ! grep -Eq -- "$re" "$WORK/$name.err"; then
    fail "$name: stderr does not match /$re/"; sed 's/^/     /' "$WORK/$name.err"; return 1
  fi
  pass "$name: status $rc, $(grep -E -m1 -- "$re" "$WORK/$name.err")"
  return 0
}

# nothing_written NAME OUTDIR: the folder holds no file (no output, no temporary left behind).
nothing_written() {
  local n; n=$(find "$2" -type f 2>/dev/null | wc -l)
  if [ "$n" -eq 0 ]; then pass "$1: nothing written"; else fail "$1: $n files written: $(find "$2" -type f)"; fi
}

# scenario NAME BASE DURATION: a copy of scenario BASE with its duration and an absolute gearbox.
scenario() {
  local base=$2 dur=$3 gb
  gb=$(sed -n 's/^gearbox *= *\([^ ;]*\).*/\1/p' "$base")
  case "$gb" in /*) ;; *) gb=$(cd "$(dirname "$base")" && realpath "$gb") ;; esac
  sed -e "s#^duration *=.*#duration = $dur#" -e "s#^gearbox *=.*#gearbox = $gb#" "$base" >"$WORK/$1.ini"
  echo "$WORK/$1.ini"
}

finish() {
  if [ "$fails" -ne 0 ]; then echo "$fails check(s) failed"; exit 1; fi
  echo "all checks passed"
}
