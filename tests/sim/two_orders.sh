#!/bin/sh
# The severity on a speed with a harmonic of the firing order (docs/physics.md section 10, "One
# order"): rattle-sim's two_orders scenario (order 3 at 12.57 rad/s and order 6 at 4 rad/s) through
# rattle-analyze. Asserts what the estimator must do (delta_omega is the order-3 amplitude, within
# 0.5 %, every valid update); prints the severity against the simulated truth, which the single-order
# impact model does not meet with a harmonic present (the documented limit), and asserts that every
# update with a valid RMS says so: flagged uncertain for the harmonics of the firing order
# (RATTLE_REPORT_S_HARMONICS, the estimator's harmonics ratio above RATTLE_REPORT_HARMONICS_MAX).
# A single-order scenario (SINGLE) must have valid updates none of which is flagged for harmonics.
# Usage: two_orders.sh RATTLE_SIM RATTLE_ANALYZE SCENARIO GEARBOX SINGLE_SCENARIO
set -eu
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
"$1" run "$3" --out "$d/sim" >/dev/null
"$2" -c "$4" --log "$d/sim/bus.log" --out "$d/an" --no-plot >/dev/null
truth=$(awk -F, 'NR == 2 { print $3 }' "$d/sim/truth.csv")
dw=$(sed -n 's/.*delta_omega \([0-9.]*\) rad\/s.*/\1/p' "$d/an/summary.txt")
rms=$(sed -n 's/^pair main .*; RMS \([0-9.]*\) m\/s^2.*/\1/p' "$d/an/summary.txt")
[ -n "$dw" ] && [ -n "$rms" ] || { echo "no valid update"; cat "$d/an/summary.txt"; exit 1; }
awk -v dw="$dw" -v rms="$rms" -v t="$truth" 'BEGIN {
  printf "delta_omega %.3f rad/s (order 3 amplitude 12.57: %+.2f %%)\n", dw, 100 * (dw / 12.57 - 1)
  printf "severity RMS %.1f m/s^2 against the simulated truth %.1f m/s^2: %+.1f %% (harmonic not in the model)\n", rms, t, 100 * (rms / t - 1)
  if (dw / 12.57 - 1 > 0.005 || dw / 12.57 - 1 < -0.005) { print "FAIL: delta_omega off the order-3 amplitude"; exit 1 } }'
# the flag: "; uncertain (harmonics of the firing order; ...) in N of M updates with a valid RMS",
# N = M (every update), and no update flagged for another reason
line=$(grep '^pair main ' "$d/an/summary.txt")
flag=$(printf '%s\n' "$line" | sed -n 's/.*; \(uncertain (harmonics of the firing order[^)]*)\) in \([0-9]*\) of \([0-9]*\) updates with a valid RMS.*/\2 \3/p')
echo "two orders: flagged for harmonics in ${flag% *} of ${flag#* } updates with a valid RMS"
[ -n "$flag" ] && [ "${flag% *}" = "${flag#* }" ] && [ "${flag% *}" -gt 0 ] ||
  { echo "FAIL: not every update flagged uncertain for the harmonics: $line"; exit 1; }
n_reasons=$(printf '%s\n' "$line" | grep -o '; uncertain' | wc -l)
[ "$n_reasons" -eq 1 ] || { echo "FAIL: other uncertain reasons: $line"; exit 1; }
# a single-order scenario: valid updates, none flagged for harmonics
"$1" run "$5" --out "$d/sim1" >/dev/null
"$2" -c "$4" --log "$d/sim1/bus.log" --out "$d/an1" --no-plot >/dev/null
line1=$(grep '^pair main ' "$d/an1/summary.txt")
n1=$(printf '%s\n' "$line1" | sed -n 's/.*; RMS [0-9.]* m\/s^2 .*(means over \([0-9]*\) updates).*/\1/p')
echo "single order ($(basename "$5")): $line1"
[ -n "$n1" ] && [ "$n1" -gt 0 ] || { echo "FAIL: no valid update in the single-order scenario"; exit 1; }
case "$line1" in
*harmonics*) echo "FAIL: the single-order scenario is flagged for harmonics"; exit 1 ;;
esac
