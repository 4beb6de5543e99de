#!/usr/bin/env bash
# rattle-analyze figures: a simulated recording (rattle-sim's sensor.csv and its bus log) and a
# generated CSV with a known delta omega go through rattle-analyze; the columns, the estimates
# against the known values, the class per pair against the simulator's truth, and the CSV and
# log paths against each other are checked. Every figure checked is printed.
# Usage: test_figures.sh RATTLE_ANALYZE RATTLE_SIM SOURCE_DIR WORK_DIR RATTLEMON
ANALYZE=$1 SIM=$2 SRC=$3 WORK=$4 RATTLEMON=$5
. "$(dirname "$0")/common.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
# Budgets of issue 10 for the estimator: delta omega within 1 %, omega_m within 0.05 %.
DW_TOL=0.01 OM_TOL=0.0005

# col FILE NAME: index (1-based) of column NAME in the header of FILE, or 0.
col() { head -1 "$1" | tr ',' '\n' | awk -v n="$2" '$0 == n { print NR; f = 1; exit } END { if (!f) print 0 }'; }

# check_est NAME FILE OMEGA DELTA: every valid update within the budgets of the true values.
check_est() {
  local f=$2 om=$3 dw=$4 co cd
  co=$(col "$f" omega_m_rad_s) cd=$(col "$f" delta_omega_rad_s)
  awk -F, -v co="$co" -v cd="$cd" -v om="$om" -v dw="$dw" -v to="$OM_TOL" -v td="$DW_TOL" -v name="$1" '
    NR > 1 && $co != "" { n++; eo = ($co - om) / om; ed = ($cd - dw) / dw
      if (eo < 0) eo = -eo; if (ed < 0) ed = -ed
      if (eo > mo) mo = eo; if (ed > md) md = ed }
    END { printf "     %s: %d valid updates, max |omega_m error| %.4f %%, max |delta_omega error| %.3f %%\n",
            name, n, 100 * mo, 100 * md
          exit !(n >= 5 && mo <= to && md <= td) }' "$f" \
    && pass "$1: omega_m within $(awk -v t=$OM_TOL 'BEGIN{print 100*t}') %, delta_omega within $(awk -v t=$DW_TOL 'BEGIN{print 100*t}') % of the true values" \
    || fail "$1: estimates outside the budget (or fewer than 5 valid updates)"
}

# check_pairs NAME UPDATES TRUTH GEARBOX: header columns, and per pair the class of every valid
# update equals the simulator's regime where the simulation is steady (printed for the others);
# RMS and index agree (index = RMS / rms_ref).
check_pairs() {
  local name=$1 f=$2 truth=$3 gb=$4 want="t_s,omega_m_rad_s,delta_omega_rad_s,quality,est_state,speed_input,state_input" p regime ref model
  while IFS=, read -r _ p _; do want="$want,${p}_impact_model,${p}_rattle,${p}_class,${p}_rms_mps2,${p}_index,${p}_uncertain,${p}_why"; done < <(tail -n +2 "$truth")
  [ "$(head -1 "$f")" = "$want" ] && pass "$name: header $want" || fail "$name: header $(head -1 "$f"), expected $want"
  while IFS=, read -r _ p _ _ _ _ _ regime stable _; do
    ref=$(awk -v s="[pair $p]" '$0 == s { in_p = 1; next } /^\[/ { in_p = 0 } in_p && $1 == "rms_ref" { print $3; exit }' "$gb")
    # the impact model column: on every row, the model the summary names for the pair
    model=$(sed -n "s/^pair $p (impact model \([a-z]*\)).*/\1/p" "$(dirname "$f")/summary.txt")
    awk -F, -v c="$(col "$f" "${p}_impact_model")" -v m="$model" 'NR > 1 { n++; if ($c != m) bad++ } END { exit !(n > 0 && m != "" && !bad) }' "$f" \
      && pass "$name pair $p: ${p}_impact_model $model (the summary's) on every row" \
      || fail "$name pair $p: ${p}_impact_model differs from the summary's '$model'"
    # the uncertain column: 0 or 1 where the status and the RMS are valid, empty elsewhere
    awk -F, -v cc="$(col "$f" "${p}_class")" -v cr="$(col "$f" "${p}_rms_mps2")" -v ci="$(col "$f" "${p}_index")" \
        -v cu="$(col "$f" "${p}_uncertain")" -v want="$regime" -v ref="$ref" -v name="$name pair $p" '
      NR > 1 { known = ($cc != "" && $cr != ""); if (known ? ($cu != "0" && $cu != "1") : ($cu != "")) ubad++
               if ($cu == "1") nu++ }
      NR > 1 && $cc != "" { n++; if ($cc != want) bad++
        e = $cr / ref - $ci; if (e < 0) e = -e; if (e > me) me = e }
      END { printf "     %s: %d valid updates, class %s expected, %d differ; max |RMS/rms_ref - index| %.4f; %d flagged uncertain, %d uncertain fields inconsistent\n",
              name, n, want, bad, me, nu, ubad
            exit !(n >= 5 && me <= 0.02 && ubad == 0) + 2 * (bad > 0) }' "$f"
    case "$?:$stable" in
      0:*) pass "$name pair $p: class $regime in every valid update (simulator: $regime, stable $stable), RMS and index consistent" ;;
      2:0) pass "$name pair $p: RMS and index consistent; class not asserted (the simulation is not steady: the impact model need not agree)" ;;
      *) fail "$name pair $p: class, RMS/index or uncertain-column check failed" ;;
    esac
  done < <(tail -n +2 "$truth")
}

# 1. The Table 1 demo point (sensor noise 0.05 rad/s, 0.01 rad/s quantum), 4 s.
scen=$(scenario t1 "$SRC/tests/e2e/scenarios/table1-demo.ini" 4.0)
"$SIM" run "$scen" --out "$WORK/t1" --no-trace >"$WORK/t1.sim" || fail "rattle-sim t1"
"$ANALYZE" -c "$SRC/examples/table1.ini" --log "$WORK/t1/bus.log" --out "$WORK/t1_log" --no-plot >"$WORK/t1_log.out" \
  && pass "table1 log: status 0" || fail "table1 log: status $?"
"$ANALYZE" -c "$SRC/examples/table1.ini" --csv "$WORK/t1/sensor.csv" --speed-col speed_meas --out "$WORK/t1_csv" --no-plot >"$WORK/t1_csv.out" \
  && pass "table1 csv: status 0" || fail "table1 csv: status $?"
cmp -s "$WORK/t1_log/updates.csv" "$WORK/t1_csv/updates.csv" \
  && pass "table1: CSV and log paths give the same updates.csv ($(($(wc -l <"$WORK/t1_log/updates.csv") - 1)) rows)" \
  || fail "table1: CSV and log updates.csv differ"
cmp -s "$WORK/t1_log/speed.csv" "$WORK/t1_csv/speed.csv" && pass "table1: same speed.csv" || fail "table1: speed.csv differ"
check_est table1 "$WORK/t1_log/updates.csv" 83.78 12.57
check_pairs table1 "$WORK/t1_log/updates.csv" "$WORK/t1/truth.csv" "$SRC/examples/table1.ini"
# The plot, with the python3 the build found (RATTLE_PYTHON unset): a PNG file.
env -u RATTLE_PYTHON "$ANALYZE" -c "$SRC/examples/table1.ini" --log "$WORK/t1/bus.log" --out "$WORK/t1_plot" >"$WORK/t1_plot.out" 2>&1 \
  && grep -q "^plot: $WORK/t1_plot/analysis.png" "$WORK/t1_plot.out" && [ "$(head -c 4 "$WORK/t1_plot/analysis.png" | tail -c 3)" = PNG ] \
  && pass "table1: analysis.png made ($(wc -c <"$WORK/t1_plot/analysis.png") bytes)" || fail "table1: plot: $(tail -2 "$WORK/t1_plot.out")"
grep -q "^pair main (impact model rebound): " "$WORK/t1_log.out" && pass "table1: summary names the impact model" || fail "table1: no impact model in the summary"

# 2. The five-speed gearbox (five pairs, kinematic model) at the idle point of its INI file
#    (four-cylinder: order 2, omega_m 88, delta omega 9 rad/s, 2000 Hz), 2 s.
scen=$(scenario f5 "$SRC/host-sim/scenarios/five_speed.ini" 2.0)
sed -i -e 's/^omega_m *=.*/omega_m = 88/' -e 's/^order1 *=.*/order1 = 2/' -e 's/^amp1 *=.*/amp1 = 9/' \
  -e 's/^rate *=.*/rate = 2000/' "$scen"
"$SIM" run "$scen" --out "$WORK/f5" --no-trace >"$WORK/f5.sim" || fail "rattle-sim f5"
"$ANALYZE" -c "$SRC/examples/five-speed.ini" --log "$WORK/f5/bus.log" --out "$WORK/f5_log" --no-plot >"$WORK/f5_log.out" \
  && pass "five-speed log: status 0" || fail "five-speed log: status $?"
check_est five-speed "$WORK/f5_log/updates.csv" 88 9
check_pairs five-speed "$WORK/f5_log/updates.csv" "$WORK/f5/truth.csv" "$SRC/examples/five-speed.ini"

# The same values as the daemon: rattlemon --replay --json of both logs, update by update.
for run in "t1 table1" "f5 five-speed"; do
  set -- $run
  "$RATTLEMON" -r "$WORK/$1/bus.log" -c "$SRC/examples/$2.ini" --json -q >"$WORK/$1.json" || fail "rattlemon --replay $1"
  if python3 "$(dirname "$0")/same_as_rattlemon.py" "$WORK/$1_log/updates.csv" "$WORK/$1.json" >"$WORK/$1.same"; then
    pass "$2: $(sed 's/^ok *//' "$WORK/$1.same")"
  else
    fail "$2: updates.csv differs from rattlemon --replay"; sed 's/^/     /' "$WORK/$1.same"
  fi
done

# 3. A generated CSV at 2000 Hz (not the INI's 1000 Hz): omega_m 90, delta omega 9.0 rad/s at
#    the firing order 3, oil_temp column, 5 % jitter on every 7th interval, a gap of 25 samples
#    at 1.5 s and 3 empty (missing) speed fields.
awk 'BEGIN { print "t,speed,oil_temp"; fs = 2000; om = 90; dw = 9
  for (k = 0; k < 8000; k++) { if (k >= 3000 && k < 3025) continue
    t = k / fs + (k % 7 == 0 ? 0.05 / fs : 0); s = om + dw * sin(3 * om * t + 0.3)
    if (k == 5000 || k == 5001 || k == 6000) printf "%.7f,,70.0\n", t; else printf "%.7f,%.4f,70.0\n", t, s } }' >"$WORK/gen.csv"
"$ANALYZE" -c "$SRC/examples/table1.ini" --csv "$WORK/gen.csv" --out "$WORK/gen" --no-plot >"$WORK/gen.out" \
  && pass "generated csv: status 0" || fail "generated csv: status $?"
grep -q "gen.csv is sampled at 2000 Hz: the estimator runs at that rate" "$WORK/gen.out" && pass "generated csv: 2000 Hz found and used" || fail "generated csv: rate"
grep -q "3 rows with an empty (or nan) speed, 1 time gaps (25 samples inserted as missing), largest jitter 5.0 %" "$WORK/gen.out" \
  && pass "generated csv: 3 missing, 1 gap of 25 samples, 5 % jitter reported" || fail "generated csv: gap/jitter report: $(grep '^input' "$WORK/gen.out")"
grep -q "missing samples 28," "$WORK/gen.out" && pass "generated csv: the monitor saw 28 missing samples" || fail "generated csv: missing samples: $(grep '^bus' "$WORK/gen.out")"
check_est generated "$WORK/gen/updates.csv" 90 9
finish
