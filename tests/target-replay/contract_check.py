#!/usr/bin/env python3
"""The contract recording holds what it must: reads rattlemon --json status lines of the
"contract" replay (tests/target/replay/contract.ini on the bus-fault log) and requires
  - a non-rattling pair with fresh inputs, sent with the DBC's levels for RMS = 0
    (RmsLevel 0, Index 0, LevelDb -204.8 dB, Vd 0, all valid),
  - a saturated value sent as not available (an Index null while the RMS of the pair is valid),
  - a stale input, with no value valid while it is stale.
Both ports send the same frames for this recording (compare.sh, target.replay.contract), so
what holds for the daemon's published messages holds for the ECU's.
usage: contract_check.py STATUS.jsonl"""
import json
import sys


def main(path):
    quiet = saturated = stale = 0
    bad = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            d = json.loads(line)
            if d.get("type") != "status":
                continue
            is_stale = d["stale"]["speed"] or d["stale"]["state"]
            for p in d["pairs"]:
                if is_stale:
                    stale += 1
                    if p["valid"] != 0:
                        bad.append(f"seq {d['seq']}: pair {p['pair']} valid while stale")
                    continue
                if p["rattle"] is False:
                    want = {"rms_level": 0.0, "index": 0.0, "level_db": -204.8, "v_d": 0.0}
                    got = {k: p[k] for k in want}
                    if got != want:
                        bad.append(f"seq {d['seq']}: pair {p['pair']} no rattle, levels {got}")
                    quiet += 1
                if p["rattle"] is True and p["index"] is None and p["rms_level"] is not None:
                    saturated += 1
    print(f"contract_check: {quiet} non-rattling pair updates, {saturated} saturated indices "
          f"sent as not available, {stale} pair updates while an input was stale")
    for b in bad[:10]:
        print("FAIL:", b)
    if bad or quiet == 0 or saturated == 0 or stale == 0:
        print("FAIL: the recording must hold each case, with the contract's values")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
