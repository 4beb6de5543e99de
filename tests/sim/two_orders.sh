#!/bin/sh
# The severity on a speed with a harmonic of the firing order (docs/physics.md section 10, "One
# order"): rattle-sim's two_orders scenario (order 3 at 12.57 rad/s and order 6 at 4 rad/s) through
# rattle-analyze. Asserts what the estimator must do (delta_omega is the order-3 amplitude, within
# 0.5 %, every valid update); prints the severity against the simulated truth, which the single-order
# impact model does not meet with a harmonic present (the documented limit).
# Usage: two_orders.sh RATTLE_SIM RATTLE_ANALYZE SCENARIO GEARBOX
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
