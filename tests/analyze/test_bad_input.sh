#!/usr/bin/env bash
# rattle-analyze on bad input: every case exits non-zero with file (and line) and reason, and
# writes nothing (or, for a log with unreadable lines, says that the outputs cover the rest).
# Usage: test_bad_input.sh RATTLE_ANALYZE RATTLE_SIM SOURCE_DIR WORK_DIR
ANALYZE=$1 SIM=$2 SRC=$3 WORK=$4
. "$(dirname "$0")/common.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
INI=$SRC/examples/table1.ini
good_rows() { awk 'BEGIN { for (k = 0; k < 400; k++) printf "%.6f,%.2f\n", k / 1000, 83.78 + 12.57 * sin(3 * 83.78 * k / 1000) }'; }

c=$WORK/missing_col.csv; { echo "t,velocity"; good_rows; } >"$c"
run_expect missing_column 1 "missing_col.csv:1: no column 'speed' in the header" "$WORK/o1" -c "$INI" --csv "$c" && nothing_written missing_column "$WORK/o1"

c=$WORK/text.csv; { echo "t,speed"; good_rows | head -5; echo "0.005,fast"; good_rows | tail -n +7; } >"$c"
run_expect text_in_number 1 "text.csv:7: column speed: 'fast' is not a number" "$WORK/o2" -c "$INI" --csv "$c" && nothing_written text_in_number "$WORK/o2"

c=$WORK/text_t.csv; { echo "t,speed"; good_rows | head -3; echo "0.0x3,80"; } >"$c"
run_expect text_in_time 1 "text_t.csv:5: column t: '0.0x3' is not a number" "$WORK/o3" -c "$INI" --csv "$c"

c=$WORK/back.csv; { echo "t,speed"; good_rows | head -10; echo "0.004,83.0"; good_rows | tail -n +12; } >"$c"
run_expect time_backwards 1 "back.csv:12: time goes backwards \(t = 0.004 s after 0.009 s on line 11\)" "$WORK/o4" -c "$INI" --csv "$c" && nothing_written time_backwards "$WORK/o4"

c=$WORK/same.csv; { echo "t,speed"; good_rows | head -10; good_rows | sed -n 10p; } >"$c"
run_expect time_repeated 1 "same.csv:12: time does not advance" "$WORK/o5" -c "$INI" --csv "$c"

: >"$WORK/empty.csv"
run_expect empty_csv 1 "empty.csv: empty file" "$WORK/o6" -c "$INI" --csv "$WORK/empty.csv" && nothing_written empty_csv "$WORK/o6"

echo "t,speed" >"$WORK/header_only.csv"
run_expect header_only 1 "header_only.csv:1: no data rows" "$WORK/o7" -c "$INI" --csv "$WORK/header_only.csv"

mkdir -p "$WORK/adir"
run_expect directory_csv 1 "adir: is a directory" "$WORK/o8" -c "$INI" --csv "$WORK/adir" && nothing_written directory_csv "$WORK/o8"
run_expect directory_log 1 "adir: is a directory" "$WORK/o9" -c "$INI" --log "$WORK/adir" && nothing_written directory_log "$WORK/o9"

head -c 3000 "$ANALYZE" >"$WORK/binary.csv"
run_expect binary_csv 1 "binary.csv:1: not a text CSV file \(byte 0x" "$WORK/o10" -c "$INI" --csv "$WORK/binary.csv" && nothing_written binary_csv "$WORK/o10"
{ echo "t,speed"; printf '0.000,83.7\0001\n'; } >"$WORK/nul.csv"
run_expect nul_in_csv 1 "nul.csv:2: not a text CSV file \(byte 0x00 at column 11\)" "$WORK/o11" -c "$INI" --csv "$WORK/nul.csv"

c=$WORK/fields.csv; { echo "t,speed,oil_temp"; echo "0.000,83.7,70"; echo "0.001,83.8"; } >"$c"
run_expect field_count 1 "fields.csv:3: 2 fields, the header has 3" "$WORK/o12" -c "$INI" --csv "$c"

c=$WORK/range.csv; { echo "t,speed"; good_rows | head -20; echo "0.020,-3"; } >"$c"
run_expect speed_range 1 "range.csv:22: column speed: -3 rad/s is outside 0 .. 655.34 rad/s" "$WORK/o13" -c "$INI" --csv "$c"

c=$WORK/jitter.csv; { echo "t,speed"; good_rows | head -50; echo "0.0505,80"; good_rows | tail -n +52; } >"$c"
run_expect irregular_sampling 1 "jitter.csv:52: sample interval .* irregular sampling is not resampled" "$WORK/o14" -c "$INI" --csv "$c"

c=$WORK/rate.csv; { echo "t,speed"; awk 'BEGIN { for (k = 0; k < 400; k++) printf "%.7f,83\n", k / 1000.5 }'; } >"$c"
run_expect fractional_rate 1 "rate.csv: sample rate 1000\.4999.* Hz .* is not a whole number of Hz" "$WORK/o15" -c "$INI" --csv "$c"

c=$WORK/r250.csv; { echo "t,speed"; awk 'BEGIN { for (k = 0; k < 400; k++) printf "%.6f,83\n", k / 250 }'; } >"$c"
run_expect rate_too_low 1 "^rattle-analyze: .*r250.csv: sample rate 250 Hz from column t is outside the estimator's 500 .. 5000 Hz \(is t in seconds\?\)$" "$WORK/o15b" -c "$INI" --csv "$c" && nothing_written rate_too_low "$WORK/o15b"
# t in ms: one message on the file's rate (not the INI's sample_rate), no note on stdout first
c=$WORK/tms.csv; { echo "t,speed"; good_rows | awk -F, '{ printf "%.3f,%s\n", $1 * 1000, $2 }'; } >"$c"
if run_expect t_in_ms 1 "tms.csv: sample rate 1 Hz from column t is outside the estimator's 500 .. 5000 Hz \(is t in seconds\?\)$" "$WORK/o15c" -c "$INI" --csv "$c"; then
  [ ! -s "$WORK/t_in_ms.out" ] && [ "$(wc -l <"$WORK/t_in_ms.err")" -eq 1 ] && ! grep -q "table1.ini" "$WORK/t_in_ms.err" \
    && pass "t_in_ms: one line, nothing on stdout, the INI not blamed" || fail "t_in_ms: $(cat "$WORK/t_in_ms.out" "$WORK/t_in_ms.err")"
fi
# Header rules: any case, a unit in brackets (the column's own), else the columns found; a
# header separated by ';' or tabs is named as not comma separated.
for h in "T,Speed,Oil_Temp" "t [s],speed [rad/s]" "t [S], SPEED [rad/s] ,oil_temp [degC]"; do
  c=$WORK/hdr.csv; n=$(echo "$h" | tr ',' '\n' | wc -l)
  { echo "$h"; good_rows | awk -F, -v n="$n" '{ printf "%s,%s%s\n", $1, $2, n == 3 ? ",70" : "" }'; } >"$c"
  "$ANALYZE" -c "$INI" --csv "$c" --out "$WORK/oh" --no-plot >"$WORK/hdr.out" 2>&1 && grep -q "^input: .*hdr.csv (CSV): 400 rows, 1000 Hz" "$WORK/hdr.out" \
    && pass "header '$h': read" || fail "header '$h': $(cat "$WORK/hdr.out")"
done
c=$WORK/semi.csv; { echo "t;speed;oil_temp"; good_rows | tr ',' ';'; } >"$c"
run_expect header_semicolon 1 "semi.csv:1: the header 't;speed;oil_temp' has no comma but a ';': the file is not comma separated" "$WORK/o15d" -c "$INI" --csv "$c"
c=$WORK/tab.csv; { printf 't\tspeed\n'; good_rows | tr ',' '\t'; } >"$c"
run_expect header_tab 1 "tab.csv:1: the header .* has no comma but a 'tab': the file is not comma separated" "$WORK/o15e" -c "$INI" --csv "$c"
c=$WORK/unit.csv; { echo "t [ms],speed"; good_rows; } >"$c"
run_expect header_wrong_unit 1 "unit.csv:1: column 't \[ms\]': the unit of t must be s \(or none\)" "$WORK/o15f" -c "$INI" --csv "$c"
c=$WORK/found.csv; { echo "time,velocity"; good_rows; } >"$c"
run_expect header_found 1 "found.csv:1: no column 't' in the header \(the header needs t and speed\); found: 'time', 'velocity'$" "$WORK/o15g" -c "$INI" --csv "$c"
# --help fits 78 columns
w=$("$ANALYZE" --help | awk '{ if (length($0) > m) m = length($0) } END { print m }')
[ "$w" -le 78 ] && pass "--help: widest line $w columns" || fail "--help: a line of $w columns"

run_expect csv_as_log 1 "text.csv:1: not a candump -L log" "$WORK/o16" -c "$INI" --log "$WORK/text.csv" && nothing_written csv_as_log "$WORK/o16"
run_expect binary_log 1 "binary.csv:1: .*not a candump -L log" "$WORK/o17" -c "$INI" --log "$WORK/binary.csv" && nothing_written binary_log "$WORK/o17"
: >"$WORK/empty.log"
run_expect empty_log 1 "empty.log: no frames \(empty file" "$WORK/o18" -c "$INI" --log "$WORK/empty.log" && nothing_written empty_log "$WORK/o18"
echo "(1700000000.000000) vcan0 123#00" >"$WORK/foreign.log"
run_expect no_speed_frames 1 "foreign.log: no usable PinionSpeed frame" "$WORK/o19" -c "$INI" --log "$WORK/foreign.log" && nothing_written no_speed_frames "$WORK/o19"
run_expect missing_file 1 "nope.csv: cannot read: No such file" "$WORK/o20" -c "$INI" --csv "$WORK/nope.csv"

# A log damaged in the middle: the bad lines are named and counted, the rest is analysed.
scen=$(scenario short "$SRC/tests/e2e/scenarios/table1-demo.ini" 2.0)
"$SIM" run "$scen" --out "$WORK/sim" --no-trace >/dev/null || fail "rattle-sim run"
awk 'NR == 300 { print "(1700000000.3) vcan0 0C0#zz" } NR == 400 { print "garbage line" } { print }' "$WORK/sim/bus.log" >"$WORK/damaged.log"
if run_expect damaged_log 3 "damaged.log:300: bad hex in the data" "$WORK/o21" -c "$INI" --log "$WORK/damaged.log" --no-plot; then
  grep -q "damaged.log:401: missing field" "$WORK/damaged_log.err" && pass "damaged_log: second bad line named" || fail "damaged_log: line 401 not named"
  grep -q "outputs are complete for the rest of the log" "$WORK/damaged_log.err" && pass "damaged_log: says the outputs cover the rest" || fail "damaged_log: no note on the outputs"
  grep -q "; 2 malformed, " "$WORK/damaged_log.out" && grep -q "rejected: length 0," "$WORK/damaged_log.out" && pass "damaged_log: 2 malformed lines counted (as lines, not as frames)" || fail "damaged_log: count"
  [ -s "$WORK/o21/updates.csv" ] && pass "damaged_log: updates.csv written" || fail "damaged_log: no updates.csv"
fi

# Edge files (--edges): file:line and reason, nothing written.
edge_rows() { awk 'BEGIN { for (k = 1; k <= 400; k++) printf "%.7f,%d\n", k * 0.00125, k * 1250 }'; }
e=$WORK/e_nocol.csv; { echo "time,count"; edge_rows; } >"$e"
run_expect edges_no_t 1 "e_nocol.csv:1: no column 't' in the header" "$WORK/e1" -c "$INI" --edges "$e" --teeth 60 --gap 0 && nothing_written edges_no_t "$WORK/e1"
e=$WORK/e_text.csv; { echo "t,count"; edge_rows | head -9; echo "0.0x1,1"; } >"$e"
run_expect edges_text 1 "e_text.csv:11: column t: '0.0x1' is not a number" "$WORK/e2" -c "$INI" --edges "$e" --teeth 60 --gap 0
e=$WORK/e_count.csv; { echo "t,count"; edge_rows | head -4; echo "0.00625,6250.5"; } >"$e"
run_expect edges_count 1 "e_count.csv:6: column count: '6250.5' is not a timer count" "$WORK/e3" -c "$INI" --edges "$e" --teeth 60 --gap 0
e=$WORK/e_count2.csv; { echo "t,count"; edge_rows | head -4; echo "0.00625,4294967296"; } >"$e"
run_expect edges_count_range 1 "e_count2.csv:6: column count: '4294967296' is not a timer count" "$WORK/e3b" -c "$INI" --edges "$e" --teeth 60 --gap 0
e=$WORK/e_back.csv; { echo "t,count"; edge_rows | head -20; echo "0.001,1000"; } >"$e"
run_expect edges_backwards 1 "e_back.csv:22: time goes backwards \(t = 0.001 s after 0.025 s on line 21\)" "$WORK/e4" -c "$INI" --edges "$e" --teeth 60 --gap 0 && nothing_written edges_backwards "$WORK/e4"
e=$WORK/e_fields.csv; { echo "t,count"; edge_rows | head -3; echo "0.005"; } >"$e"
run_expect edges_fields 1 "e_fields.csv:5: 1 fields, the header has 2" "$WORK/e5" -c "$INI" --edges "$e" --teeth 60 --gap 0
e=$WORK/e_clock.csv; { echo "t,count"; edge_rows; } >"$e"
run_expect edges_clock_mismatch 1 "e_clock.csv: the count column advances 1e\+06 counts per second of t, but --clock is 2e\+06 Hz" "$WORK/e5b" -c "$INI" --edges "$e" --teeth 60 --gap 0 --clock 2e6 && nothing_written edges_clock_mismatch "$WORK/e5b"
echo "t" >"$WORK/e_header.csv"
run_expect edges_header_only 1 "e_header.csv:1: no data rows" "$WORK/e6" -c "$INI" --edges "$WORK/e_header.csv" --teeth 60 --gap 0
: >"$WORK/e_empty.csv"
run_expect edges_empty 1 "e_empty.csv: empty file" "$WORK/e7" -c "$INI" --edges "$WORK/e_empty.csv" --teeth 60 --gap 0
run_expect edges_binary 1 "binary.csv:1: not a text CSV file" "$WORK/e8" -c "$INI" --edges "$WORK/binary.csv" --teeth 60 --gap 0
run_expect edges_dir 1 "adir: is a directory" "$WORK/e9" -c "$INI" --edges "$WORK/adir" --teeth 60 --gap 0
e=$WORK/e_ok.csv; { echo "t,count"; edge_rows; } >"$e"
run_expect edges_no_teeth 2 "--teeth N goes with --edges FILE" "$WORK/e10" -c "$INI" --edges "$e"
run_expect edges_no_gap 2 "--gap G is required with --edges FILE" "$WORK/e10b" -c "$INI" --edges "$e" --teeth 60
run_expect teeth_without_edges 2 "--teeth N goes with --edges FILE" "$WORK/e11" -c "$INI" --csv "$c" --teeth 60
run_expect edges_teeth_range 2 "--teeth: '7' is not an integer 8 .. 200" "$WORK/e12" -c "$INI" --edges "$e" --teeth 7 --gap 0
run_expect edges_gap_range 2 "--gap: '3' is not an integer 0 .. 2" "$WORK/e13" -c "$INI" --edges "$e" --teeth 60 --gap 3
run_expect edges_clock 2 "--clock: '5e5' is not a whole 1e6 .. 8e7 Hz" "$WORK/e14" -c "$INI" --edges "$e" --teeth 60 --gap 0 --clock 5e5
run_expect edges_gap_teeth 2 "edge input: .*field edge_gap" "$WORK/e15" -c "$INI" --edges "$e" --teeth 8 --gap 2 && nothing_written edges_gap_teeth "$WORK/e15"
run_expect gap_without_edges 2 "--gap and --clock go with --edges FILE" "$WORK/e16" -c "$INI" --csv "$c" --gap 1

# Usage and configuration errors: status 2, nothing written.
run_expect no_config 2 "-c GEARBOX.ini is required" "$WORK/o22" --csv "$WORK/text.csv"
run_expect both_inputs 2 "exactly one of --csv FILE, --log FILE and --edges FILE" "$WORK/o23" -c "$INI" --csv a --log b
run_expect bad_ini 2 "no_such.ini" "$WORK/o24" -c "$WORK/no_such.ini" --csv "$WORK/text.csv"

# The plot cannot be made: status 4, the reason, updates.csv complete, no analysis.png.
c=$WORK/ok.csv; { echo "t,speed"; good_rows; } >"$c"
if RATTLE_PYTHON=/bin/false run_expect no_python 4 "analysis.png not made .* the other outputs are complete" "$WORK/o25" -c "$INI" --csv "$c"; then
  [ -s "$WORK/o25/updates.csv" ] && [ ! -e "$WORK/o25/analysis.png" ] && pass "no_python: updates.csv kept, no analysis.png" || fail "no_python: outputs"
fi
# An oil temperature outside the drag model's -20 .. 120 degC: --oil-temp is said once on stderr
# before the run, and the summary names the reason instead of only "no valid update"; from the
# CSV's oil_temp column (--oil-temp not used: no warning) the same reason; at the file's own
# temperature the same speeds give valid updates (so the oil is the cause).
long_rows() { awk -v oil="$1" 'BEGIN { for (k = 0; k < 1000; k++) printf "%.6f,%.2f%s\n", k / 1000, 83.78 + 12.57 * sin(3 * 83.78 * k / 1000), oil }'; }
c=$WORK/long.csv; { echo "t,speed"; long_rows ""; } >"$c"
OILRE="no valid update: oil temperature 130.0 degC outside the drag model's -20 .. 120 degC \(RATTLE_REPORT_S_OIL\) in [1-9][0-9]* of [1-9][0-9]* updates"
if run_expect oil_outside 0 "^rattle-analyze: warning: --oil-temp 130.0 degC is outside the drag model's -20 .. 120 degC: 1 pair\(s\) with drag = model will have no valid update \(RATTLE_REPORT_S_OIL\)$" "$WORK/o26" -c "$INI" --csv "$c" --oil-temp 130 --no-plot; then
  n=$(grep -c "warning: --oil-temp" "$WORK/oil_outside.err")
  [ "$n" -eq 1 ] && pass "oil_outside: warned once" || fail "oil_outside: warned $n times"
  grep -Eq "^pair main \(impact model rebound\): $OILRE" "$WORK/o26/summary.txt" && pass "oil_outside: summary names the oil temperature" || fail "oil_outside: summary: $(grep '^pair' "$WORK/o26/summary.txt")"
  grep -q "GearboxState frames (oil constant 130.0 degC from --oil-temp, state neutral)" "$WORK/o26/summary.txt" \
    && pass "oil_outside: the input line gives the oil sent and its source (--oil-temp)" || fail "oil_outside: $(grep 'GearboxState frames (' "$WORK/o26/summary.txt")"
fi
c=$WORK/long_oil.csv; { echo "t,speed,oil_temp"; long_rows ",130"; } >"$c"
# run_ok NAME OUTDIR ARGS...: status 0 (stderr may be empty)
run_ok() {
  local name=$1 out=$2; shift 2
  rm -rf "$out"
  "$ANALYZE" "$@" --out "$out" >"$WORK/$name.out" 2>"$WORK/$name.err" && pass "$name: status 0" && return 0
  fail "$name: exit status $?"; sed 's/^/     /' "$WORK/$name.err"; return 1
}
if run_ok oil_column_outside "$WORK/o27" -c "$INI" --csv "$c" --no-plot; then
  grep -q "warning: --oil-temp" "$WORK/oil_column_outside.err" && fail "oil_column_outside: warned about an unused --oil-temp" || pass "oil_column_outside: no --oil-temp warning"
  grep -Eq "$OILRE" "$WORK/o27/summary.txt" && pass "oil_column_outside: summary names the oil temperature" || fail "oil_column_outside: summary: $(grep '^pair' "$WORK/o27/summary.txt")"
  grep -q "GearboxState frames (oil from the oil_temp column, state neutral)" "$WORK/o27/summary.txt" \
    && pass "oil_column_outside: the input line names the oil_temp column" || fail "oil_column_outside: $(grep 'GearboxState frames (' "$WORK/o27/summary.txt")"
fi
if run_ok oil_inside "$WORK/o28" -c "$INI" --csv "$WORK/long.csv" --no-plot; then
  grep -q "warning" "$WORK/oil_inside.err" && fail "oil_inside: warned" || pass "oil_inside: no warning"
  grep -Eq "^pair main .*: rattle in [1-9]" "$WORK/o28/summary.txt" && pass "oil_inside: valid updates" || fail "oil_inside: summary: $(grep '^pair' "$WORK/o28/summary.txt")"
  ini_oil=$(awk '/^\[oil\]/ { o = 1; next } /^\[/ { o = 0 } o && $1 == "temp" { printf "%.1f", $3 }' "$INI")
  grep -q "GearboxState frames (oil constant $ini_oil degC from the INI's \[oil\] temp, state neutral)" "$WORK/o28/summary.txt" \
    && pass "oil_inside: the input line gives the INI's oil temperature ($ini_oil degC)" || fail "oil_inside: $(grep 'GearboxState frames (' "$WORK/o28/summary.txt")"
fi
# No temporary file is left behind anywhere.
left=$(find "$WORK" -name '.*.tmp' | wc -l)
[ "$left" -eq 0 ] && pass "no temporary files left" || fail "$left temporary files left"
finish
