#!/usr/bin/env python3
"""Count executed Thumb-2 instructions of marked code windows, deterministically, under QEMU.

Runs the image with `-singlestep -d exec,nochain`: QEMU then translates one guest instruction
per block and logs every block it executes, so each `Trace` line is exactly one executed
instruction (an IT instruction counts as one, like each instruction it predicates; a
conditional instruction whose condition fails still counts). No timing model is involved.
A window is every instruction executed from entering rattle_mark_start up to entering
rattle_mark_stop; the fixed cost of the empty window (phase 0 of the bench) is subtracted, so a
figure is the instructions of the measured call itself, argument setup included.
Phases are separated by rattle_mark_phase; their names come from the bench's semihosting
output lines "phase <n> <name>".

usage: insn_count.py --qemu QEMU --nm NM IMAGE.elf
"""
import argparse
import bisect
import os
import re
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("image")
    a = ap.parse_args()
    addr = {}
    funcs = []  # (address, name) of every function, for the per-function breakdown
    for line in subprocess.run([a.nm, "-n", a.image], check=True, capture_output=True,
                               text=True).stdout.splitlines():
        p = line.split()
        if len(p) == 3 and p[2] in ("rattle_mark_start", "rattle_mark_stop", "rattle_mark_phase"):
            addr[p[2]] = int(p[0], 16) & ~1
        if len(p) == 3 and p[1] in "Tt":
            funcs.append((int(p[0], 16) & ~1, p[2]))
    f_addr = [f[0] for f in funcs]
    if len(addr) != 3:
        print("insn_count: marker functions not found in " + a.image)
        return 1
    with tempfile.TemporaryDirectory() as td:
        log = os.path.join(td, "trace.log")
        r = subprocess.run([a.qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none",
                            "-serial", "none", "-semihosting-config", "enable=on,target=native",
                            "-singlestep", "-d", "exec,nochain", "-D", log, "-kernel", a.image],
                           capture_output=True, text=True, timeout=600)
        out = r.stdout + r.stderr
        if r.returncode != 0:
            print(out)
            print(f"insn_count: image exited with {r.returncode}")
            return 1
        names = dict(re.findall(r"^phase (\d+) (.+)$", out, re.M))
        start, stop, phase_pc = addr["rattle_mark_start"], addr["rattle_mark_stop"], \
            addr["rattle_mark_phase"]
        phases = [[]]
        per_fn = [{}]
        counting, n = False, 0
        pc_re = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
        with open(log) as fh:
            for line in fh:
                m = pc_re.match(line)
                if not m:
                    continue
                pc = int(m.group(1), 16)
                if pc == start:
                    counting, n = True, 0
                elif pc == stop and counting:
                    phases[-1].append(n)
                    counting = False
                elif pc == phase_pc:
                    phases.append([])
                    per_fn.append({})
                if counting:
                    n += 1
                    i = bisect.bisect_right(f_addr, pc) - 1
                    fn = funcs[i][1] if i >= 0 else "?"
                    per_fn[-1][fn] = per_fn[-1].get(fn, 0) + 1
    if not phases[0]:
        print("insn_count: no baseline windows")
        return 1
    base = min(phases[0])
    print(f"empty-window overhead subtracted: {base} instructions")
    print(f"{'phase':44s} {'calls':>6s} {'min':>6s} {'mean':>8s} {'max':>6s}")
    for i, w in enumerate(phases):
        if not w:
            continue
        w = [x - base for x in w]
        name = names.get(str(i), f"phase {i}")
        print(f"{name:44s} {len(w):6d} {min(w):6d} {sum(w) / len(w):8.1f} {max(w):6d}")
    print("\nwhere the instructions go (share of all instructions of the phase, top 5 functions)")
    for i, w in enumerate(phases):
        if not w or i == 0:
            continue
        tot = sum(per_fn[i].values())
        top = sorted(per_fn[i].items(), key=lambda kv: -kv[1])[:5]
        name = names.get(str(i), f"phase {i}")
        print(f"  {name}: " + ", ".join(f"{fn} {100.0 * c / tot:.0f}%" for fn, c in top))
    return 0


if __name__ == "__main__":
    sys.exit(main())
