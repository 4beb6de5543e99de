#!/usr/bin/env python3
"""Flash an input adds to an ECU image: the code and constant data (nm symbols of type T, t, R,
r, D, d) that IMAGE links and BASE does not, by name, leaving out the symbols that the test
harness's own objects define (the recorded stream, the printing, the test main). Prints the
total and the largest symbols.

usage: flash_growth.py --nm NM --base BASE.elf --image IMAGE.elf [--exclude OBJ ...]
"""
import argparse
import subprocess
import sys


def symbols(nm, path, sized):
    args = [nm, "--defined-only"] + (["-S", "-t", "d"] if sized else []) + [path]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        p = line.split()
        if sized and len(p) == 4:
            rows.append((p[3], p[2], int(p[1])))
        elif not sized and len(p) == 3:
            rows.append((p[2], p[1], 0))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--base", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--exclude", nargs="*", default=[])
    a = ap.parse_args()
    base = {s[0] for s in symbols(a.nm, a.base, False)}
    harness = set()
    for obj in a.exclude:
        harness |= {s[0] for s in symbols(a.nm, obj, False)}
    grow = [s for s in symbols(a.nm, a.image, True)
            if s[1] in "TtRrDd" and s[0] not in base and s[0] not in harness]
    total = sum(s[2] for s in grow)
    print(f"flash added to {a.base.split('/')[-1]} by the input: {total} B in {len(grow)} symbols")
    top = sorted(grow, key=lambda s: -s[2])[:6]
    print("  largest: " + ", ".join(f"{n} {sz}" for n, _, sz in top))
    return 0 if grow else 1


if __name__ == "__main__":
    sys.exit(main())
