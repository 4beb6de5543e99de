#!/usr/bin/env bash
# Vector ASC / BLF through python-can (Debian python3-can): a bus log from rattle-sim is written
# as .asc and .blf with `python3 -m can.logconvert`, converted back to a candump -L log the same
# way, and analysed; the result must equal the direct run. This is the documented route for
# other log formats (docs/analyze.md); rattle-analyze has no converter of its own.
# Usage: test_python_can.sh RATTLE_ANALYZE RATTLE_SIM SOURCE_DIR WORK_DIR PYTHON3
ANALYZE=$1 SIM=$2 SRC=$3 WORK=$4 PY=$5
. "$(dirname "$0")/common.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
if ! "$PY" -c 'import can' 2>"$WORK/import.err"; then
  fail "$PY has no python-can ($(tail -1 "$WORK/import.err")); install python3-can (scripts/deps-apt.txt)"
  finish
fi
INI=$SRC/examples/table1.ini
scen=$(scenario pc "$SRC/tests/e2e/scenarios/table1-demo.ini" 2.0)
"$SIM" run "$scen" --out "$WORK/sim" --no-trace >/dev/null || fail "rattle-sim run"
"$ANALYZE" -c "$INI" --log "$WORK/sim/bus.log" --out "$WORK/direct" --no-plot >/dev/null || fail "direct run: status $?"
for fmt in asc blf; do
  if "$PY" -m can.logconvert "$WORK/sim/bus.log" "$WORK/bus.$fmt" >"$WORK/$fmt.out" 2>&1 &&
     "$PY" -m can.logconvert "$WORK/bus.$fmt" "$WORK/from_$fmt.log" >>"$WORK/$fmt.out" 2>&1; then
    pass "$fmt: bus.log -> bus.$fmt -> from_$fmt.log ($(wc -l <"$WORK/from_$fmt.log") lines, first: $(head -1 "$WORK/from_$fmt.log"))"
  else
    fail "$fmt: can.logconvert failed: $(tail -2 "$WORK/$fmt.out")"; continue
  fi
  "$ANALYZE" -c "$INI" --log "$WORK/from_$fmt.log" --out "$WORK/out_$fmt" --no-plot >"$WORK/an_$fmt.out" 2>&1 \
    && pass "$fmt: rattle-analyze status 0" || fail "$fmt: rattle-analyze status $?: $(tail -2 "$WORK/an_$fmt.out")"
  grep -q "malformed 0\|0 malformed" "$WORK/an_$fmt.out" && grep -q "rejected: length 0, unknown id 0, CRC 0, sequence 0, range 0" "$WORK/an_$fmt.out" \
    && pass "$fmt: no line or frame rejected" || fail "$fmt: rejections: $(grep -E '^(input|bus)' "$WORK/an_$fmt.out")"
  cmp -s "$WORK/direct/updates.csv" "$WORK/out_$fmt/updates.csv" \
    && pass "$fmt: updates.csv equals the direct run ($(($(wc -l <"$WORK/direct/updates.csv") - 1)) updates)" \
    || fail "$fmt: updates.csv differs from the direct run"
done
finish
