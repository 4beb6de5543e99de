#!/usr/bin/env bash
# analysis.png's legend names the reason of each uncertain mark: rattle-analyze passes the
# readouts' text per reason (rattle_codec_uncertain_text()) and the harmonics_unmeasured note;
# the plot script maps updates.csv's <pair>_why to them. The arguments are those of a real run
# (captured by a RATTLE_PYTHON wrapper, which only touches the PNG: drawing it takes 2 s and is
# analyze_figures's check); the rows are synthetic, one per reason. Usage: test_plot_legend.sh RATTLE_ANALYZE RATTLE_SIM SOURCE_DIR WORK_DIR PYTHON
ANALYZE=$1 SRC=$3 WORK=$4 PY=$5
. "$(dirname "$0")/common.sh"
rm -rf "$WORK" && mkdir -p "$WORK"
cat >"$WORK/py" <<PYSH
#!/bin/sh
printf '%s\\n' "\$@" >"$WORK/argv"
while [ \$# -gt 0 ]; do [ "\$1" = --png ] && : >"\$2"; shift; done
PYSH
chmod +x "$WORK/py"
{ echo "t,speed"; awk 'BEGIN { for (k = 0; k < 400; k++) printf "%.6f,%.2f\n", k / 1000, 83.78 + 12.57 * sin(3 * 83.78 * k / 1000) }'; } >"$WORK/in.csv"
RATTLE_PYTHON=$WORK/py "$ANALYZE" -c "$SRC/examples/table1.ini" --csv "$WORK/in.csv" --out "$WORK/o" >"$WORK/run.out" 2>&1 \
  && [ -e "$WORK/o/analysis.png" ] && pass "the plot script called (status 0)" || fail "run: $(tail -2 "$WORK/run.out")"
"$PY" - "$SRC" "$WORK/argv" <<'PYEOF' && pass "legend: one entry per reason, in the readouts' words" || fail "legend"
import math, re, sys
src, argv_file = sys.argv[1], sys.argv[2]
sys.path.insert(0, f"{src}/port/posix/analyze")
import plot_analysis as pa
argv = open(argv_file).read().split("\n")[1:-1]  # without the script's path
a = pa.parse_args(argv)
labels = dict(x.split("=", 1) for x in a.uncertain_label)
hdr = open(f"{src}/lib/include/rattle/codec.h").read()
def text(macro):
    return re.search(macro + r"\s*\\?\s*\"([^\"]*)\"", hdr).group(1)
rows = [("1", "harmonics"), ("1", "irregular"), ("0", "harmonics_unmeasured"),
        ("1", "irregular+harmonics_unmeasured"), ("0", "")]
upd = {"main_uncertain": [u for u, _ in rows], "main_why": [w for _, w in rows]}
got = pa.uncertain_marks(upd, "main", [0.1, 0.2, 0.3, 0.4, 0.5], [1.0] * 5, labels,
                         a.unmeasured_label)
want = [(text("RATTLE_CODEC_UNCERTAIN_HARMONICS_TEXT"), [(0.1, 1.0)]),
        (text("RATTLE_CODEC_UNCERTAIN_TEXT"), [(0.2, 1.0), (0.4, 1.0)])]
for g in got:
    print("     legend:", g[0], g[1])
ok = got[:2] == want and len(got) == 3 and got[2][1] == [] and \
    got[2][0].startswith("harmonics of the firing order not measured (edge input) in 2 of 5")
sys.exit(0 if ok else 1)
PYEOF
finish
