#!/usr/bin/env python3
"""Every key of rattlemon --json is documented in docs/daemon.md's JSON table: a top-level key of
a status or summary object as the head of a backticked key in the table (`key`, `key.sub`,
`key[i].sub`), a nested key (of stale, gearbox, est, pairs[i]) as the last part of one. The objects
come from a --replay of a rattle-sim recording of the Table 1 e2e scenario.
Usage: json_keys_documented.py RATTLE_SIM RATTLEMON SOURCE_DIR"""
import json
import re
import subprocess
import sys
import tempfile


def doc_table(path):
    text = open(path, encoding="utf-8").read()
    sec = text.split("## JSON (`--json`)", 1)[1].split("\n## ", 1)[0]
    rows = [l for l in sec.splitlines() if l.startswith("| `")]
    heads, lasts = set(), set()
    for k in re.findall(r"`([^`]+)`", "\n".join(rows)):
        heads.add(re.split(r"[.\[]", k, 1)[0])
        lasts.add(re.split(r"[.\]]", k)[-1])
    return heads, lasts


def main():
    sim, mon, src = sys.argv[1:4]
    first, anywhere = doc_table(src + "/docs/daemon.md")
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([sim, "run", src + "/tests/e2e/scenarios/table1-e2e.ini", "--out", d,
                        "--log", d + "/sim.log", "--no-trace"], check=True, capture_output=True)
        out = subprocess.run([mon, "-r", d + "/sim.log", "-c", src + "/examples/table1.ini",
                              "--json", "-q"], check=True, capture_output=True, text=True).stdout
    objs = [json.loads(l) for l in out.splitlines()]
    top, nested = set(), set()
    for o in objs:
        for k, v in o.items():
            top.add(k)
            if k in ("counters", "usage"):
                continue  # the counters have their own table (section Counters)
            items = v if isinstance(v, list) else [v]
            for it in items:
                if isinstance(it, dict):
                    nested.update(it.keys())
    miss_top = sorted(top - first)
    miss_nested = sorted(nested - anywhere)
    print("status/summary objects: %d; top-level keys %s; nested keys %s"
          % (len(objs), sorted(top), sorted(nested)))
    if miss_top or miss_nested:
        print("FAIL undocumented in docs/daemon.md's JSON table: top-level %s, nested %s"
              % (miss_top, miss_nested))
        return 1
    print("ok every key documented")
    return 0


sys.exit(main())
