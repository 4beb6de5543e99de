#!/usr/bin/env python3
"""Compare rattle-analyze's updates.csv with rattlemon --replay --json of the same log: the same
number of updates, and in each the same estimator state, omega_m, delta_omega, quality and, per
pair, impact model, rattle flag, class, RMS, index, the uncertain flag and its reason, and the
state of both inputs (both print the wire values at the same resolution: equal, not close). Standard library only.
Usage: same_as_rattlemon.py UPDATES_CSV RATTLEMON_JSON"""
import csv
import json
import sys


def main(upd_path, json_path):
    with open(upd_path, newline="") as f:
        rows = list(csv.DictReader(f))
    with open(json_path) as f:
        st = [json.loads(line) for line in f if '"type":"status"' in line]
    if len(rows) != len(st) or not rows:
        print(f"FAIL {len(rows)} rows in updates.csv, {len(st)} rattlemon updates")
        return 1
    bad = 0
    for i, (r, s) in enumerate(zip(rows, st)):
        e = s["est"]
        want = {"est_state": e["state"], "speed_input": s["input"]["speed"],
                "state_input": s["input"]["state"]}
        for k, col in (("omega_m", "omega_m_rad_s"), ("delta_omega", "delta_omega_rad_s"),
                       ("quality", "quality")):
            want[col] = e[k]
        for p, model in zip(s["pairs"], s["impact_model"]):
            n = p["name"]
            want[f"{n}_impact_model"] = model
            want[f"{n}_rattle"] = None if p.get("rattle") is None else int(p["rattle"])
            want[f"{n}_class"] = p.get("class")
            want[f"{n}_rms_mps2"] = p.get("rms")
            want[f"{n}_index"] = p.get("index")
            u = p.get("uncertain", "missing")  # the key must be there (null when unknown)
            want[f"{n}_uncertain"] = u if u in (None, "missing") else int(u)
            want[f"{n}_why"] = p.get("reason", "missing")  # its reason (null unless flagged)
        for k, v in want.items():
            got = r[k]
            if v == "missing":
                ok = False
            elif v is None or v == "n/a":
                ok = got == ""
            elif isinstance(v, str):
                ok = got == v
            else:
                # both print the wire value at its resolution (RMON_DP_*, RMON_RMS_DIGITS): equal
                ok = got != "" and float(got) == float(v)
            if not ok:
                bad += 1
                if bad <= 5:
                    print(f"FAIL update {i + 1} {k}: updates.csv {got!r}, rattlemon {v!r}")
    fields = len(want)
    if bad:
        print(f"FAIL {bad} differing values")
        return 1
    print(f"ok   {len(rows)} updates x {fields} values equal to rattlemon --replay --json")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
