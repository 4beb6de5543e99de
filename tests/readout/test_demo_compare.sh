#!/usr/bin/env bash
# The demo's estimate-vs-truth block (scripts/demo.sh --compare) says that the estimate is
# uncertain, in rattle-analyze's words (RATTLE_CODEC_UNCERTAIN_TEXT), when the summary counts
# updates flagged uncertain, and says nothing of it when none was. The summaries come from
# test_readout_uncertain (ran_pair_summary, the function rattle-analyze prints them with).
# Usage: test_demo_compare.sh SOURCE_DIR OUT GEARBOX.ini
set -u
src=$1 out=$2 ini=$3
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
text=$(sed -n 's/^#define RATTLE_CODEC_UNCERTAIN_TEXT "\(.*\)"$/\1/p' "$src/lib/include/rattle/codec.h")
[ -n "$text" ] || fail "RATTLE_CODEC_UNCERTAIN_TEXT not found in lib/include/rattle/codec.h"
name=$(sed -n 's/^pair \([^ ]*\) (impact model.*/\1/p' "$out/flagged/analysis/summary.txt")
[ -n "$name" ] || fail "no pair line in $out/flagged/analysis/summary.txt"
for d in flagged clear; do
  mkdir -p "$out/$d/sim"
  # rattle-sim's truth.csv: pair, name, rms_first, ... (the demo reads the first three columns)
  printf 'pair,name,rms_first,rms_overall\n0,%s,1900.0,1900.0\n' "$name" >"$out/$d/sim/truth.csv"
  "$src/scripts/demo.sh" --compare "$out/$d" "$ini" >"$out/$d/compare.out" 2>&1 ||
    fail "$d: demo.sh --compare exit status $?"
  sed 's/^/  /' "$out/$d/compare.out"
  grep -q "^  monitor, on the bus .* m/s^2 " "$out/$d/compare.out" || fail "$d: no estimate line"
  grep -q "^  simulator truth        1900.0 m/s^2" "$out/$d/compare.out" || fail "$d: no truth line"
done
grep -qxF "  estimate $text in 2 of 3 updates" "$out/flagged/compare.out" ||
  fail "flagged: no line '  estimate $text in 2 of 3 updates'"
! grep -q "uncertain" "$out/clear/compare.out" || fail "clear: says uncertain with none flagged"
# The demo's own figures (Table 1 at 800 rpm): the ECU's value 1648.1 m/s^2 arrives as RmsLevel
# 1643.0 (+0.1 % against the truth 1640.7) and Index 1.65 (+0.6 %). The block names each figure's
# bus resolution and the monitor's error against the truth, where both rounding intervals overlap:
# RMS 1643.0 times or divided by 10^(0.0625/40): 1637.1 .. 1649.0, Index 1.6445 .. 1.6555 (0.005 step + 0.0005
# printed digit) x 1000: 1644.5 .. 1649.0 m/s^2, +0.2 .. +0.5 % (the ECU's +0.45 % inside).
mkdir -p "$out/demo/analysis" "$out/demo/sim"
sed 's/RMS [0-9.]* m\/s^2 ([0-9.]* \.\. [0-9.]*), [0-9.]* x ref/RMS 1643.0 m\/s^2 (1643.0 .. 1643.0), 1.650 x ref/' \
  "$out/clear/analysis/summary.txt" >"$out/demo/analysis/summary.txt"
printf 'pair,name,rms_first,rms_overall\n0,%s,1640.7,1640.7\n' "$name" >"$out/demo/sim/truth.csv"
"$src/scripts/demo.sh" --compare "$out/demo" "$ini" >"$out/demo/compare.out" 2>&1 || fail "demo: exit status $?"
sed 's/^/  /' "$out/demo/compare.out"
grep -q "^  bus figure - truth      +0.1 %            +0.6 %$" "$out/demo/compare.out" ||
  fail "demo: not the two bus figures' errors +0.1 % and +0.6 %"
grep -q "^  bus resolution      0.0625 dB steps    0.01 steps$" "$out/demo/compare.out" &&
  grep -q "^ *(+- 0.36 %)  *(+- 0.30 % at 1.65)$" "$out/demo/compare.out" ||
  fail "demo: no bus resolution of each figure (+- 0.36 %, +- 0.30 % at 1.65)"
grep -q "^  monitor - truth     +0.2 .. +0.5 % (its value before the bus, 1644.5 .. 1649.0 m/s^2" "$out/demo/compare.out" ||
  fail "demo: no monitor error +0.2 .. +0.5 % against the truth"
# rattle-analyze's plot over the updates with the flag set (marked, labelled with the wording)
py=${RATTLE_PYTHON:-/usr/bin/python3}
"$py" "$src/port/posix/analyze/plot_analysis.py" --dir "$out/flagged/analysis" \
  --png "$out/flagged/analysis/analysis.png" --gearbox test --input fabricated --pair "$name=rebound" \
  --uncertain-label "irregular=$text" && [ "$(head -c 4 "$out/flagged/analysis/analysis.png" | tail -c 3)" = PNG ] ||
  fail "plot_analysis.py over updates flagged uncertain: no PNG"
[ "$fails" -eq 0 ] && echo "demo compare: the estimate is called '$text' when flagged (2 of 3 updates), not otherwise; the monitor's error against the truth is the overlap of both bus figures' steps"
exit "$fails"
