#!/usr/bin/env python3
"""Purity and size of the ARM build of lib (librattle.a), and what of it an image links.

Purity (exit 1 on any violation):
  * every symbol lib needs from outside itself is on an allow-list of integer libgcc helpers and
    mem* functions: no __aeabi_f*/__aeabi_d* (soft float), no libm, no malloc/free, no stdio;
  * no VFP/FPU instruction (a mnemonic starting with 'v') in the disassembly of lib;
  * no .data or .bss in lib (no static mutable state).
Sizes: .text .rodata .data .bss of the archive (arm-none-eabi-size -A of each member), and the
flash of lib inside a linked image (sizes of lib-defined symbols kept by --gc-sections).

usage: lib_report.py --lib librattle.a --tool-prefix arm-none-eabi- [--image IMAGE.elf]
                     [--flash-limit BYTES]
"""
import argparse
import re
import subprocess
import sys

ALLOWED_EXTERNALS = {
    # 64-bit integer arithmetic and shifts (Cortex-M4 has no 64-bit divide)
    "__aeabi_uldivmod", "__aeabi_ldivmod", "__aeabi_llsl", "__aeabi_llsr", "__aeabi_lasr",
    "__aeabi_lmul", "__aeabi_lcmp", "__aeabi_ulcmp", "__aeabi_idiv", "__aeabi_uidiv",
    "__aeabi_idivmod", "__aeabi_uidivmod", "__clzdi2", "__ctzdi2", "__clzsi2", "__ctzsi2",
    "__popcountsi2", "__popcountdi2", "__udivmoddi4", "__divdi3", "__udivdi3", "__moddi3",
    "__umoddi3",
    # block copies the compiler may emit for struct assignment / zeroing
    "memcpy", "memset", "memmove", "__aeabi_memcpy", "__aeabi_memcpy4", "__aeabi_memcpy8",
    "__aeabi_memset", "__aeabi_memset4", "__aeabi_memset8", "__aeabi_memclr", "__aeabi_memclr4",
    "__aeabi_memclr8", "__aeabi_memmove", "__aeabi_memmove4", "__aeabi_memmove8",
}


def run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lib", required=True)
    ap.add_argument("--tool-prefix", default="arm-none-eabi-")
    ap.add_argument("--image")
    ap.add_argument("--flash-limit", type=int, default=8192)
    a = ap.parse_args()
    tp = a.tool_prefix
    bad = []

    # --- externals -------------------------------------------------------------------------
    undefined, defined = set(), set()
    for line in run(tp + "nm", "-A", a.lib).splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[-2] == "U":
            undefined.add(parts[-1])
        elif len(parts) >= 3:
            defined.add(parts[-1])
    external = sorted(undefined - defined)
    print("## Purity of lib (" + a.lib.split("/")[-1] + ")")
    print("symbols lib takes from outside itself: " + (", ".join(external) or "none"))
    for s in external:
        if s not in ALLOWED_EXTERNALS:
            why = "soft-float helper" if re.match(r"__aeabi_(f|d|[a-z0-9]*2[fd])", s) or \
                re.match(r"__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|un)[sdt]f", s) or \
                re.match(r"__(float|fix|extend|trunc)", s) else "not on the allow-list"
            bad.append(f"external symbol {s}: {why}")

    # --- FPU instructions ------------------------------------------------------------------
    dis = run(tp + "objdump", "-d", "--no-show-raw-insn", a.lib)
    vfp = [l.strip() for l in dis.splitlines()
           if re.match(r"^\s+[0-9a-f]+:\s+v[a-z0-9.]+\s", l)]
    n_ins = sum(1 for l in dis.splitlines() if re.match(r"^\s+[0-9a-f]+:\s+\S", l))
    print(f"instructions in lib: {n_ins}; VFP/FPU instructions: {len(vfp)}")
    for l in vfp[:10]:
        bad.append("FPU instruction: " + l)

    # --- sections ---------------------------------------------------------------------------
    tot = {"text": 0, "rodata": 0, "data": 0, "bss": 0}
    per_obj = {}
    obj = None
    for line in run(tp + "size", "-A", a.lib).splitlines():
        m = re.match(r"^(\S+)\s+\(ex (\S+)\):", line)
        if m:
            obj = m.group(1)
            per_obj[obj] = {"text": 0, "rodata": 0, "data": 0, "bss": 0}
            continue
        m = re.match(r"^\.(text|rodata|data|bss)\S*\s+(\d+)", line)
        if m and obj:
            per_obj[obj][m.group(1)] += int(m.group(2))
            tot[m.group(1)] += int(m.group(2))
    print("\n## Size of lib, whole archive (arm-none-eabi-size -A, bytes)")
    print(f"{'object':28s} {'.text':>7s} {'.rodata':>7s} {'.data':>6s} {'.bss':>6s}")
    for o in sorted(per_obj):
        v = per_obj[o]
        print(f"{o:28s} {v['text']:7d} {v['rodata']:7d} {v['data']:6d} {v['bss']:6d}")
    flash = tot["text"] + tot["rodata"] + tot["data"]
    print(f"{'total':28s} {tot['text']:7d} {tot['rodata']:7d} {tot['data']:6d} {tot['bss']:6d}")
    print(f"lib flash (text+rodata+data): {flash} B = {flash / 1024:.2f} KiB "
          f"(goal <= {a.flash_limit} B: {'MET' if flash <= a.flash_limit else 'NOT MET'}); "
          f"lib RAM (data+bss): {tot['data'] + tot['bss']} B")
    if tot["data"] or tot["bss"]:
        bad.append(f"lib has static mutable state: .data {tot['data']} B, .bss {tot['bss']} B")

    # --- lib inside an image ----------------------------------------------------------------
    if a.image:
        lib_syms = set()
        for line in run(tp + "nm", "--defined-only", a.lib).splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in "TtRrDdBb":
                lib_syms.add(parts[2])
        used = {"T": 0, "R": 0, "D": 0, "B": 0}
        for line in run(tp + "nm", "-S", "--defined-only", a.image).splitlines():
            parts = line.split()
            if len(parts) == 4 and parts[3] in lib_syms:
                used[parts[2].upper()] = used.get(parts[2].upper(), 0) + int(parts[1], 16)
        print(f"\nlib linked into {a.image.split('/')[-1]} (after --gc-sections): "
              f"code {used['T']} B, const {used['R']} B, data {used['D']} B, bss {used['B']} B")
        img = run(tp + "size", "-A", a.image)
        secs = {m.group(1): int(m.group(2))
                for m in re.finditer(r"^(\.\S+)\s+(\d+)", img, re.M)}
        print(f"whole image {a.image.split('/')[-1]}: "
              + ", ".join(f"{k} {secs.get(k, 0)} B" for k in
                          (".isr_vector", ".text", ".rodata", ".data", ".bss", ".stack")))
        syms = run(tp + "nm", a.image)
        for forbidden in ("malloc", "_sbrk", "free", "printf", "_malloc_r"):
            if re.search(r"\s" + forbidden + r"$", syms, re.M):
                bad.append(f"image links {forbidden}")

    print()
    for b in bad:
        print("PURITY VIOLATION: " + b)
    print("purity: " + ("FAILED" if bad else "PASSED (no float helpers, no FPU instructions, "
                        "no libm, no heap, no static mutable state)"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
