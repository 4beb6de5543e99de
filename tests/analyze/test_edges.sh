#!/usr/bin/env bash
# rattle-sim's toothed wheel -> edges.csv -> rattle-analyze --edges: the file's columns, omega_m,
# delta_omega and the pair's class and RMS against the simulator's truth and against the same
# run's sensor.csv through the speed-sample path; the timer counts from t alone giving the same
# updates; a lost and a duplicate edge counted by the edge input, with no valid update computed
# across them. Every figure checked is printed.
# Usage: test_edges.sh RATTLE_ANALYZE RATTLE_SIM SOURCE_DIR WORK_DIR
ANALYZE=$1 SIM=$2 SRC=$3 WORK=$4
. "$(dirname "$0")/common.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
INI=$SRC/examples/table1.ini
# Budgets of issue 14 (and 10): delta omega within 1 %, omega_m within 0.05 %.
DW_TOL=0.01 OM_TOL=0.0005 RMS_TOL=0.01

col() { head -1 "$1" | tr ',' '\n' | awk -v n="$2" '$0 == n { print NR; f = 1; exit } END { if (!f) print 0 }'; }

# stats FILE COLUMN: "n mean" over the non-empty fields.
stats() { awk -F, -v c="$(col "$1" "$2")" 'NR > 1 && $c != "" { n++; s += $c } END { printf "%d %.6f\n", n, n ? s / n : 0 }' "$1"; }

# check_est NAME FILE OMEGA DELTA: every valid update within the budgets of the true values.
check_est() {
  local f=$2 co cd
  co=$(col "$f" omega_m_rad_s) cd=$(col "$f" delta_omega_rad_s)
  awk -F, -v co="$co" -v cd="$cd" -v om="$3" -v dw="$4" -v to="$OM_TOL" -v td="$DW_TOL" -v name="$1" '
    NR > 1 && $co != "" { n++; eo = ($co - om) / om; ed = ($cd - dw) / dw
      if (eo < 0) eo = -eo; if (ed < 0) ed = -ed
      if (eo > mo) mo = eo; if (ed > md) md = ed }
    END { printf "     %s: %d valid updates, max |omega_m error| %.4f %%, max |delta_omega error| %.3f %%\n",
            name, n, 100 * mo, 100 * md
          exit !(n >= 5 && mo <= to && md <= td) }' "$f" \
    && pass "$1: omega_m within 0.05 %, delta_omega within 1 % of the simulator's drive" \
    || fail "$1: estimates outside the budget (or fewer than 5 valid updates)"
}

# run_wheel NAME TEETH GAP CLOCK RUNOUT JITTER: the Table 1 demo point (4 s) on that wheel, through
# both paths; checks against the truth and between the paths.
run_wheel() {
  local name=$1 teeth=$2 gap=$3 clock=$4 scen
  scen=$(scenario "$name" "$SRC/tests/e2e/scenarios/table1-demo.ini" 4.0)
  printf '\n[wheel]\nteeth = %s\ngap = %s\npitch_error = 0.05\nrunout = %s\nclock = %s\njitter = %s\n' \
    "$teeth" "$gap" "$5" "$clock" "$6" >>"$scen"
  "$SIM" run "$scen" --out "$WORK/$name" --no-trace >"$WORK/$name.sim" || { fail "$name: rattle-sim run"; return; }
  grep -q "^wheel: [0-9]* edges, $teeth-$gap teeth" "$WORK/$name.sim" && pass "$name: $(grep '^wheel:' "$WORK/$name.sim" | cut -d'>' -f1)" || fail "$name: no wheel line"
  local e=$WORK/$name/edges.csv
  [ "$(head -1 "$e")" = "t,count,tooth,t_true" ] && pass "$name: edges.csv header t,count,tooth,t_true" || fail "$name: edges.csv header $(head -1 "$e")"
  awk -F, -v n="$teeth" -v g="$gap" 'NR > 1 { seen[$3] = 1; if ($3 >= n - g) bad++ } END { for (k in seen) m++; exit !(m == n - g && !bad) }' "$e" \
    && pass "$name: every present tooth 0 .. $((teeth - gap - 1)) appears, none of the gap" || fail "$name: tooth column"
  "$ANALYZE" -c "$INI" --edges "$e" --teeth "$teeth" --gap "$gap" --clock "$clock" --out "$WORK/${name}_e" --no-plot >"$WORK/${name}_e.out" \
    && pass "$name: --edges status 0" || { fail "$name: --edges status $?"; return; }
  "$ANALYZE" -c "$INI" --csv "$WORK/$name/sensor.csv" --speed-col speed_meas --out "$WORK/${name}_c" --no-plot >"$WORK/${name}_c.out" \
    || fail "$name: --csv status $?"
  [ "$(head -1 "$WORK/${name}_e/updates.csv")" = "$(head -1 "$WORK/${name}_c/updates.csv")" ] \
    && pass "$name: updates.csv has the sensor.csv path's columns" || fail "$name: updates.csv columns differ"
  grep -q "edges accepted; faults: duplicate 0, backwards 0, stopped 0, extra 0, lost 0, gap missing 0" "$WORK/${name}_e.out" \
    && pass "$name: no edge fault" || fail "$name: $(grep '^edge input' "$WORK/${name}_e.out")"
  check_est "$name edges" "$WORK/${name}_e/updates.csv" 83.78 12.57
  local regime se sc
  regime=$(awk -F, 'NR == 2 { print $8 }' "$WORK/$name/truth.csv")
  awk -F, -v c="$(col "$WORK/${name}_e/updates.csv" main_class)" -v w="$regime" 'NR > 1 && $c != "" { n++; if ($c != w) bad++ } END { exit !(n >= 5 && !bad) }' "$WORK/${name}_e/updates.csv" \
    && pass "$name: class $regime (the simulator's) in every valid update" || fail "$name: class differs from the simulator's $regime"
  for c in delta_omega_rad_s main_rms_mps2; do
    se=$(stats "$WORK/${name}_e/updates.csv" $c) sc=$(stats "$WORK/${name}_c/updates.csv" $c)
    awk -v e="$se" -v s="$sc" -v t=$RMS_TOL -v c=$c -v name="$name" 'BEGIN { split(e, a, " "); split(s, b, " ")
        d = (a[2] - b[2]) / b[2]; printf "     %s %s: edges %.4f (%d updates), sensor.csv %.4f (%d updates), difference %.3f %%\n", name, c, a[2], a[1], b[2], b[1], 100 * d
        exit !(a[1] >= 5 && b[1] >= 5 && d <= t && d >= -t) }' \
      && pass "$name: mean $c of the edge path within 1 % of the sensor.csv path's" || fail "$name: mean $c differs by more than 1 %"
  done
}

run_wheel w60 60 2 1e6 0 0
# The edge input measures the harmonics ratio on the 60-2 wheel (docs/tooth-wheel.md,
# harmonics): the summary reads as the sensor.csv path's (no "not measured" clause), and no row
# of updates.csv says harmonics_unmeasured, as on the sensor.csv path.
grep -Eq "^pair main .*; uncertain in 0 of ([0-9]+) updates with a valid RMS$" "$WORK/w60_e.out" \
  && pass "w60: the summary reads as the sensor.csv path's: $(grep '^pair' "$WORK/w60_e.out" | sed 's/.*; uncertain/uncertain/')" || fail "w60: $(grep '^pair' "$WORK/w60_e.out")"
! grep -q harmonics_unmeasured "$WORK/w60_e/updates.csv" "$WORK/w60_e.out" \
  && pass "w60 edges: harmonics measured, never harmonics_unmeasured" || fail "w60 edges say harmonics_unmeasured"
! grep -q harmonics_unmeasured "$WORK/w60_c/updates.csv" "$WORK/w60_c.out" \
  && pass "w60 sensor.csv path: harmonics measured, never harmonics_unmeasured" || fail "w60 sensor.csv path says harmonics_unmeasured"
run_wheel w36 36 1 8e6 0.01 2e-7
# Below RATTLE_EDGE_HARM_TEETH_MIN (36) teeth the edge input does not measure the harmonics
# (RATTLE_EST_HARMONICS_UNMEASURED): on a 20-0 wheel the summary says the uncertain count does
# not cover them, and every row with a known flag says harmonics_unmeasured in main_why.
scen=$(scenario w20 "$SRC/tests/e2e/scenarios/table1-demo.ini" 4.0)
printf '\n[wheel]\nteeth = 20\ngap = 0\npitch_error = 0.05\nrunout = 0\nclock = 1e6\njitter = 0\n' >>"$scen"
"$SIM" run "$scen" --out "$WORK/w20" --no-trace >"$WORK/w20.sim" || fail "w20: rattle-sim run"
"$ANALYZE" -c "$INI" --edges "$WORK/w20/edges.csv" --teeth 20 --gap 0 --clock 1e6 --out "$WORK/w20_e" --no-plot >"$WORK/w20_e.out" \
  || fail "w20: --edges status $?"
grep -Eq "^pair main .*; uncertain in 0 of ([0-9]+) updates with a valid RMS; harmonics of the firing order not measured \(edge input\) in \1 of \1 updates with a valid RMS: the uncertain count does not cover them$" "$WORK/w20_e.out" \
  && pass "w20: the summary says the harmonics were not measured" || fail "w20: $(grep '^pair' "$WORK/w20_e.out")"
awk -F, -v cu="$(col "$WORK/w20_e/updates.csv" main_uncertain)" -v cw="$(col "$WORK/w20_e/updates.csv" main_why)" \
  'NR > 1 && $cu != "" { n++; if ($cw !~ /harmonics_unmeasured$/) bad++ } END { printf "     w20 edges: %d rows with a known flag, %d without harmonics_unmeasured\n", n, bad; exit !(n >= 5 && !bad) }' "$WORK/w20_e/updates.csv" \
  && pass "w20: main_why says harmonics_unmeasured in every row with a known flag" || fail "w20: main_why"

# The timer counts from t alone (no count column): the same counts up to a constant, the same
# updates.
cut -d, -f1 "$WORK/w60/edges.csv" >"$WORK/t_only.csv"
"$ANALYZE" -c "$INI" --edges "$WORK/t_only.csv" --teeth 60 --gap 2 --out "$WORK/t_only" --no-plot >"$WORK/t_only.out" || fail "t only: status $?"
grep -q "timer counts t x clock" "$WORK/t_only.out" && cmp -s "$WORK/t_only/updates.csv" "$WORK/w60_e/updates.csv" \
  && pass "t only: counts from t x clock, the same updates.csv as with the count column" || fail "t only: updates differ"

# A lost edge (row 1500 removed) and, later, a duplicate (row 2500 repeated 0.1 us later with its
# count): each counted by the edge input, no valid update until it settled again.
awk -F, 'NR == 1500 { next } { print } NR == 2500 { printf "%.10f,%s,%s,%s\n", $1 + 1e-7, $2, $3, $4 }' "$WORK/w60/edges.csv" >"$WORK/bad_stream.csv"
"$ANALYZE" -c "$INI" --edges "$WORK/bad_stream.csv" --teeth 60 --gap 2 --out "$WORK/bad_stream" --no-plot >"$WORK/bad_stream.out" 2>"$WORK/bad_stream.err" || fail "bad stream: status $?"
# each fault named on stderr with the line of its edge (the lost edge shows at the next one,
# file line 1500 once row 1500 is gone; the duplicate is file line 2500) and its time
tl1500=$(sed -n 1500p "$WORK/bad_stream.csv" | cut -d, -f1) tl2500=$(sed -n 2500p "$WORK/bad_stream.csv" | cut -d, -f1)
for want in "1500: lost $tl1500" "2500: duplicate $tl2500"; do
  set -- $want
  grep -E "^rattle-analyze: .*bad_stream\.csv:$1 edge at t = [0-9.]+ s: $2 \(counted by the edge input\)$" "$WORK/bad_stream.err" \
    | awk -v t="$3" '{ v = $0; sub(/.* t = /, "", v); sub(/ s:.*/, "", v); d = v - t; if (d < 0) d = -d; if (d < 1e-8) ok = 1 } END { exit !ok }' \
    && pass "bad stream: stderr names the $2 edge at line ${1%:} (t = $3 s)" || fail "bad stream: $2 at line ${1%:} not named: $(cat "$WORK/bad_stream.err")"
done
[ "$(grep -c 'counted by the edge input' "$WORK/bad_stream.err")" -eq 2 ] && pass "bad stream: two faults, two lines" || fail "bad stream: $(cat "$WORK/bad_stream.err")"
grep -q "GearboxState frames (oil constant 70.0 degC from the INI's \[oil\] temp, state neutral)" "$WORK/bad_stream.out" \
  && pass "bad stream: the oil sent and its source named" || fail "bad stream: $(grep 'GearboxState frames' "$WORK/bad_stream.out")"
grep -q "faults: duplicate 1, backwards 0, stopped 0, extra 0, lost 1, gap missing 0" "$WORK/bad_stream.out" \
  && pass "bad stream: 1 lost and 1 duplicate edge counted" || fail "bad stream: $(grep '^edge input' "$WORK/bad_stream.out")"
grep -q "(the last fault: duplicate)" "$WORK/bad_stream.out" \
  && pass "bad stream: the last fault named (duplicate)" || fail "bad stream: last fault not named: $(grep '^edge input' "$WORK/bad_stream.out")"
tl=$(awk -F, 'NR == 1500 { print $1 }' "$WORK/w60/edges.csv") td=$(awk -F, 'NR == 2500 { print $1 }' "$WORK/w60/edges.csv")
awk -F, -v tl="$tl" -v td="$td" 'NR > 1 { v = ($5 == "valid")
    if ($1 > tl && $1 < tl + 0.5 && v) bad++; if ($1 > td && $1 < td + 0.5 && v) bad++; if (v) n++ }
  END { printf "     bad stream: lost edge at %.3f s, duplicate at %.3f s; %d valid updates, %d within 0.5 s after either\n", tl, td, n, bad; exit !(n > 0 && !bad) }' "$WORK/bad_stream/updates.csv" \
  && pass "bad stream: no valid update within 0.5 s after either fault (re-settling)" || fail "bad stream: a valid update across a fault"
# A hole in the edge stream: 37 edges removed (about 50 ms at 800 rpm on the 60-2 wheel, longer
# than the timeout of a pitch at speed_min x (gap + 1)). The timer-driven timeout check (every
# 10 ms of recording time between edges) finds it: a TIMEOUT fault, not a LOW interval.
awk -F, 'NR >= 1500 && NR < 1537 { next } { print }' "$WORK/w60/edges.csv" >"$WORK/hole.csv"
"$ANALYZE" -c "$INI" --edges "$WORK/hole.csv" --teeth 60 --gap 2 --out "$WORK/hole" --no-plot >"$WORK/hole.out" 2>"$WORK/hole.err" || fail "hole: status $?"
grep -Eq "^rattle-analyze: .*hole\.csv:1500: edge at t = [0-9.]+ s: timeout in the hole before it \(counted by the edge input\)$" "$WORK/hole.err" \
  && pass "hole: stderr names the timeout at the edge after the hole (line 1500)" || fail "hole: timeout not named: $(cat "$WORK/hole.err")"
# Twelve duplicates (every 200th row from 800 repeated 0.1 us later): the first 10 named, then
# the count (status 5: restarted every 200 edges, the input never settles to a valid update).
awk -F, '{ print } NR >= 800 && NR <= 3000 && NR % 200 == 0 { printf "%.10f,%s,%s,%s\n", $1 + 1e-7, $2, $3, $4 }' "$WORK/w60/edges.csv" >"$WORK/dups.csv"
"$ANALYZE" -c "$INI" --edges "$WORK/dups.csv" --teeth 60 --gap 2 --out "$WORK/dups" --no-plot >"$WORK/dups.out" 2>"$WORK/dups.err"
rc=$?; [ "$rc" -eq 5 ] && pass "dups: status 5 (no valid update)" || fail "dups: status $rc"
n=$(grep -c ": duplicate (counted by the edge input)$" "$WORK/dups.err")
grep -q "faults: duplicate 12," "$WORK/dups.out" && [ "$n" -eq 10 ] && grep -q "dups.csv: 12 edge faults in all (the first 10 named)$" "$WORK/dups.err" \
  && pass "dups: 12 duplicates counted, the first 10 named, then the count" || fail "dups: $n named: $(tail -2 "$WORK/dups.err"); $(grep '^edge input' "$WORK/dups.out")"
grep -q "lost 0, gap missing 0, low 0, high 0, timeout 1 (the last fault: timeout)" "$WORK/hole.out" \
  && pass "hole: a 50 ms hole is one timeout (no low interval)" || fail "hole: $(grep '^edge input' "$WORK/hole.out")"
# A clean run: no fault, and resets 1 (the monitor restarts its input once when the first
# GearboxState makes the transmission state usable; docs/analyze.md).
grep -q "timeout 0 (the last fault: none); resets 1, syncs 1," "$WORK/w60_e.out" \
  && pass "w60: no fault, resets 1 (the restart at the first GearboxState)" || fail "w60: $(grep '^edge input' "$WORK/w60_e.out")"
# No valid update (exit status 5, the likely causes printed): the 60-2 wheel read without its gap;
# the 36-1 wheel read as 36-2 (the gap not where --gap expects it); 16-bit timer counts; a run
# too short for a first output.
no_valid() {
  local name=$1 want=$2 st=0
  shift 2
  "$ANALYZE" -c "$INI" "$@" --out "$WORK/$name" --no-plot >"$WORK/$name.out" 2>"$WORK/$name.err" || st=$?
  [ "$st" -eq 5 ] && grep -q -- "$want" "$WORK/$name.err" \
    && pass "$name: status 5, '$(grep -m1 -- "$want" "$WORK/$name.err" | sed 's/^ *- //' | cut -c1-90)...'" \
    || fail "$name: status $st, $(cat "$WORK/$name.err")"
}
no_valid nv_gap0 "a wheel with a reference gap read as one without" --edges "$WORK/w60/edges.csv" --teeth 60 --gap 0
no_valid nv_gap_wrong "--gap 2, but the gap was" --edges "$WORK/w36/edges.csv" --teeth 36 --gap 2 --clock 8e6
awk -F, 'NR == 1 { print "t,count"; next } { printf "%s,%d\n", $1, $2 % 65536 }' "$WORK/w60/edges.csv" >"$WORK/c16.csv"
no_valid nv_16bit "counts of a 16-bit timer" --edges "$WORK/c16.csv" --teeth 60 --gap 2
head -400 "$WORK/w60/edges.csv" >"$WORK/short.csv"
no_valid nv_short "the run is too short" --edges "$WORK/short.csv" --teeth 60 --gap 2
# The estimator line counts the updates per estimator state (why "0 valid"): the counts add up to
# the updates and their valid count is the valid updates (no stale input here), in every run
# above; the 60-2 wheel read with --gap 0 is gap, the 16-bit counts implausible, every update.
for o in "$WORK"/*.out; do
  line=$(grep -m1 '^estimator:' "$o") || continue
  echo "$line" | awk '{ n = $2; v = $4; gsub(/[(),;]/, " "); s = 0
      for (i = 1; i <= NF; i++) if ($i ~ /^(settling|valid|gap|implausible|unexplained)$/ && $(i + 1) ~ /^[0-9]+$/) { s += $(i + 1); if ($i == "valid") sv = $(i + 1) }
      exit !(s == n && sv == v) }' \
    && pass "$(basename "$o" .out): $(echo "$line" | cut -d';' -f1)" || fail "$(basename "$o" .out): state counts do not add up: $line"
done
grep -q "^estimator: 39 updates, 0 valid (state: settling 0, valid 0, gap 39," "$WORK/nv_gap0.out" \
  && pass "nv_gap0: every update in state gap" || fail "nv_gap0: $(grep '^estimator' "$WORK/nv_gap0.out")"
grep -q "^estimator: 39 updates, 0 valid (state: settling 0, valid 0, gap 0, implausible 39," "$WORK/nv_16bit.out" \
  && pass "nv_16bit: every update in state implausible" || fail "nv_16bit: $(grep '^estimator' "$WORK/nv_16bit.out")"
finish
