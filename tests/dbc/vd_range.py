#!/usr/bin/env python3
"""Does the bus signal Vd (RattleStatus, can-dbc/rattle.dbc) carry every impact speed of the
envelope? Runs `rattle-sim fidelity` (the random rattling operating points of the fidelity test,
docs/physics.md) with --csv, and compares the largest impact speed of the simulation, of the
library's models and of the double reference with the DBC's Vd maximum. Fails if any of them
exceeds it (it would travel as not available), or if the simulator produced no point.

  vd_range.py RATTLE_SIM [--points N] [--seed S] [--jobs J]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "dbcgen"))
import dbc  # noqa: E402

# fidelity --csv columns: the simulated truth, the library's rebound and paper models, and the
# rebound model's double reference
COLUMNS = [("vd_sim", "simulated (rattle-sim)"), ("vd_rebound", "rebound model (lib)"),
           ("vd_paper", "paper model (lib)"), ("vd_ref", "rebound double reference")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sim")
    ap.add_argument("--points", type=int, default=400)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    db = dbc.load(os.path.join(ROOT, "can-dbc", "rattle.dbc"))
    vd = db.message("RattleStatus_0").signal("Vd")
    vd_max = float(vd.maximum)
    with tempfile.TemporaryDirectory(prefix="rattle-vd-") as tmp:
        path = os.path.join(tmp, "fidelity.csv")
        cmd = [a.sim, "fidelity", "--points", str(a.points), "--seed", str(a.seed), "--jobs",
               str(a.jobs), "--settle", "40", "--periods", "160", "--csv", path]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            print(f"FAIL vd_range: {' '.join(cmd)}: exit status {r.returncode}\n{r.stderr}")
            return 1
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    if not rows:
        print("FAIL vd_range: the simulator wrote no operating point")
        return 1
    print(f"impact speed v_d over {len(rows)} rattling operating points of the fidelity envelope "
          f"(rattle-sim fidelity --points {a.points} --seed {a.seed}):")
    rc = 0
    for col, what in COLUMNS:
        vals = [float(x[col]) for x in rows if x.get(col, "") not in ("", "nan")]
        if not vals:
            print(f"FAIL vd_range: column {col} is empty")
            rc = 1
            continue
        top = max(vals)
        print(f"  {what:<27} largest {top:.3f} m/s, median {sorted(vals)[len(vals) // 2]:.3f} m/s")
        if top > vd_max:
            print(f"FAIL vd_range: {what}: {top:.3f} m/s is above Vd's maximum {vd_max:g} m/s")
            rc = 1
    print(f"Vd ({vd.start}|{vd.length}, {vd.factor_text} m/s) carries 0 .. {vd_max:g} m/s")
    return rc


if __name__ == "__main__":
    sys.exit(main())
