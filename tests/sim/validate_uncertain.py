#!/usr/bin/env python3
"""rattle-sim validate: validate.csv's `uncertain` column (the library's RATTLE_REPORT_S_UNCERTAIN
for the rebound model) is 0/1, every printed "rebound > 10 %" line ends in
"; flagged " + RATTLE_CODEC_UNCERTAIN_TEXT exactly when its case's row has uncertain = 1, and the
summary's count of flagged cases (all, and stable rattle) equals the CSV's.
Usage: validate_uncertain.py RATTLE_SIM"""
import csv
import re
import subprocess
import sys
import tempfile

# RATTLE_CODEC_UNCERTAIN_TEXT (lib/include/rattle/codec.h), the words of every readout
UNC = "uncertain (irregular rattle; may be off by more than 10 %)"
LINE = re.compile(r"^  rebound > 10 %: (\S+)\s+wm\s+([\d.]+) dw\s+([\d.]+) oil\s+(\d+) .*?(; flagged "
                  + re.escape(UNC) + ")?$")
COUNT = re.compile(r"^rebound model " + re.escape(UNC)
                   + r" in (\d+) of (\d+) cases \((\d+) of the (\d+) stable rattle cases; "
                   r"column uncertain of validate\.csv\)$", re.M)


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
    stable = [r for r in rows if r["regime_sim"] != "0" and r["stable"] == "1"]
    counts = COUNT.findall(out)
    assert len(counts) == 1, "no (or more than one) count of flagged cases in the summary"
    want = (n1, len(rows), sum(r["uncertain"] == "1" for r in stable), len(stable))
    assert tuple(map(int, counts[0])) == want, "summary count %s, CSV %s" % (counts[0], want)
    print("validate.csv: %d cases, %d flagged uncertain; rebound > 10 %% lines: %d flagged, %d not"
          % (len(rows), n1, seen[True], seen[False]))
    assert seen[True] > 0 and seen[False] > 0, "the grid no longer has both kinds of miss"


main()
