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
  grep -q "^  monitor estimate .* m/s^2 " "$out/$d/compare.out" || fail "$d: no estimate line"
  grep -q "^  simulator truth      1900.0 m/s^2" "$out/$d/compare.out" || fail "$d: no truth line"
done
grep -qxF "  estimate $text in 2 of 3 updates" "$out/flagged/compare.out" ||
  fail "flagged: no line '  estimate $text in 2 of 3 updates'"
! grep -q "uncertain" "$out/clear/compare.out" || fail "clear: says uncertain with none flagged"
# rattle-analyze's plot over the updates with the flag set (marked, labelled with the wording)
py=${RATTLE_PYTHON:-/usr/bin/python3}
"$py" "$src/port/posix/analyze/plot_analysis.py" --dir "$out/flagged/analysis" \
  --png "$out/flagged/analysis/analysis.png" --gearbox test --input fabricated --pair "$name=rebound" \
  --uncertain-label "irregular=$text" && [ "$(head -c 4 "$out/flagged/analysis/analysis.png" | tail -c 3)" = PNG ] ||
  fail "plot_analysis.py over updates flagged uncertain: no PNG"
[ "$fails" -eq 0 ] && echo "demo compare: the estimate is called '$text' when flagged (2 of 3 updates), not otherwise"
exit "$fails"
