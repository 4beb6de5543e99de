#!/usr/bin/env python3
"""rattle-sim validate: validate.csv's `uncertain` column (the library's RATTLE_REPORT_S_UNCERTAIN
for the rebound model) is 0/1, and every printed "rebound > 10 %" line ends in
"(flagged uncertain)" exactly when its case's row has uncertain = 1.
Usage: validate_uncertain.py RATTLE_SIM"""
import csv
import re
import subprocess
import sys
import tempfile

LINE = re.compile(r"^  rebound > 10 %: (\S+)\s+wm\s+([\d.]+) dw\s+([\d.]+) oil\s+(\d+) .*?(\(flagged uncertain\))?$")


def main():
    with tempfile.TemporaryDirectory() as d:
        out = subprocess.run([sys.argv[1], "validate", "--out", d], check=True,
                             capture_output=True, text=True).stdout
        with open(d + "/validate.csv", newline="") as f:
            rows = list(csv.DictReader(f))
    assert rows and list(rows[0].keys())[-1] == "uncertain", "last column is not 'uncertain'"
    bad = [r for r in rows if r["uncertain"] not in ("0", "1")]
    assert not bad, "uncertain not 0/1: %s" % bad[:3]
    seen = {True: 0, False: 0}
    for line in out.splitlines():
        m = LINE.match(line)
        if not m:
            assert not line.startswith("  rebound > 10"), "unparsed line: " + line
            continue
        var, wm, dw, oil, flag = m.groups()
        match = [r for r in rows if r["variant"] == var and abs(float(r["omega_m"]) - float(wm)) < 0.01
                 and abs(float(r["dw"]) - float(dw)) < 0.01 and float(r["oil"]) == float(oil)]
        assert len(match) == 1, "%d rows for: %s" % (len(match), line)
        assert (match[0]["uncertain"] == "1") == (flag is not None), "flag differs: " + line
        seen[flag is not None] += 1
    n1 = sum(r["uncertain"] == "1" for r in rows)
    print("validate.csv: %d cases, %d flagged uncertain; rebound > 10 %% lines: %d flagged, %d not"
          % (len(rows), n1, seen[True], seen[False]))
    assert seen[True] > 0 and seen[False] > 0, "the grid no longer has both kinds of miss"


main()
