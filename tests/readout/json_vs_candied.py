#!/usr/bin/env python3
"""rattlemon --json prints each wire value as the DBC decodes it: a replay of a rattle-sim
recording with its frames written (-w), the frames decoded by the third-party DBC parser candied
(tests/e2e/candied_decode.js, can-dbc/rattle.dbc only), and every number of every update of the
JSON equal to candied's raw x factor within 1e-9 (float rounding of the factor product; a Q16
decode printed with more decimals than the factor differs by up to 7.6e-6).
Usage: json_vs_candied.py RATTLE_SIM RATTLEMON NODE SOURCE_DIR"""
import json
import subprocess
import sys
import tempfile

LIMIT = 1e-9


def main():
    sim, mon, node, src = sys.argv[1:5]
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([sim, "run", src + "/tests/e2e/scenarios/table1-e2e.ini", "--out", d,
                        "--log", d + "/sim.log", "--no-trace"], check=True, capture_output=True)
        out = subprocess.run([mon, "-r", d + "/sim.log", "-c", src + "/examples/table1.ini",
                              "-w", d + "/out.candump", "--json", "-q"], check=True,
                             capture_output=True, text=True).stdout
        cd = subprocess.run([node, src + "/tests/e2e/candied_decode.js",
                             src + "/can-dbc/rattle.dbc", d + "/out.candump", "1"], check=True,
                            capture_output=True, text=True).stdout
    live = [json.loads(x) for x in out.splitlines() if '"type":"status"' in x]
    dec = [json.loads(x) for x in cd.splitlines() if x.startswith("{")]
    if not live or len(live) != len(dec):
        print(f"FAIL {len(live)} rattlemon updates, {len(dec)} decoded by candied")
        return 1
    worst, bad, n = 0.0, 0, 0
    for a, b in zip(dec, live):
        pairs = [(a["est"], b["est"], ("omega_m", "delta_omega", "quality"))]
        pairs += [(pa, pb, ("rms_level", "index", "level_db", "v_d"))
                  for pa, pb in zip(a["pairs"], b["pairs"])]
        for x, y, keys in pairs:
            for k in keys:
                if (x[k] is None) != (y[k] is None):
                    bad += 1
                elif x[k] is not None:
                    worst = max(worst, abs(x[k] - y[k]))
                    n += 1
    print(f"{len(live)} updates, {n} values: max |candied - rattlemon --json| {worst:.1e} "
          f"(limit {LIMIT:.0e}), {bad} null mismatches")
    if bad or worst > LIMIT:
        print("FAIL rattlemon --json differs from the DBC's decode")
        return 1
    print("ok   rattlemon --json prints the DBC's values")
    return 0


if __name__ == "__main__":
    sys.exit(main())
