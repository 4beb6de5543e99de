#!/bin/sh
# rattle-calib's summary row shows the ECU's fixed-point RMS beside the double reference: per
# pair, the summary's "ECU m/s^2" and "ECU %" columns equal the pair block's
# "ECU (lib, fixed point, ...): X m/s^2, +P % against the selected model above" line, and the
# row's reference RMS is the one the percentage is taken against.
# Prints rattle-calib's output first, so a ctest of the same run can match it as well.
# Usage: summary_ecu.sh RATTLE_CALIB [OPTIONS] GEARBOX.ini
out=$("$@") || { echo "FAIL rattle-calib exit status $?"; exit 1; }
printf '%s\n' "$out"
printf '%s\n' "$out" | awk '
  /ECU \(lib, fixed point, as the ECU evaluates it\):/ {
    n++; split($0, a, "it\\): "); split(a[2], b, " "); ecu[n] = b[1]; pct[n] = b[3] }
  /^  pair .*ECU m\/s\^2/ { hdr = 1; next }
  hdr && /^  [^ (]/ { r++; name[r] = $1; ref[r] = $7; secu[r] = $8; spct[r] = $9 }
  END {
    if (r == 0 || r != n) { printf "FAIL %d summary rows, %d ECU lines\n", r, n; exit 1 }
    for (i = 1; i <= r; i++) {
      d = 100 * (secu[i] / ref[i] - 1)
      printf "     %s: reference %s, ECU %s m/s^2 (%s %%; block %s m/s^2, %s %%)\n", name[i], ref[i], secu[i], spct[i], ecu[i], pct[i]
      if (secu[i] != ecu[i] || spct[i] != pct[i] || d - spct[i] > 0.06 || spct[i] - d > 0.06) bad++
    }
    if (bad) { printf "FAIL %d rows differ from their pair block\n", bad; exit 1 }
    printf "ok   %d summary rows: ECU RMS and its difference to the reference as in the pair blocks\n", r
  }'
