#!/usr/bin/env python3
"""Compile the C examples of a documentation page against the real headers.

Every ```c block of PAGE that follows a line `<!-- snippet: GROUP -->` is compiled; blocks of the
same GROUP are concatenated in page order into one translation unit (an example that uses what an
earlier one defined), after `#include "snippet_prelude.h"` (the integrator's own functions).
A group named `excerpt ...` is a copy of a header and is skipped. A ```c block without a marker
is an error, so that no example escapes the check.

usage: snippets.py PAGE --cc CC [-I DIR ...] [--prelude-dir DIR]
Exit 0 when every group compiles with -std=c11 -Wall -Wextra -Werror, else 1 with the compiler's
messages (file names point into PAGE's lines).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def blocks(path):
    """Yield (group, first_line, text) for each ```c block; group None when unmarked."""
    lines = open(path, encoding="utf-8").read().split("\n")
    group = None
    i = 0
    while i < len(lines):
        m = re.match(r"<!-- snippet: (.+?) -->\s*$", lines[i])
        if m:
            group = m.group(1)
            i += 1
            continue
        if lines[i].strip() == "```c":
            start = i + 2  # 1-based line of the block's first code line
            body = []
            i += 1
            while i < len(lines) and lines[i].strip() != "```":
                body.append(lines[i])
                i += 1
            yield group, start, "\n".join(body)
            group = None
        elif lines[i].strip():
            group = None if not lines[i].startswith("<!--") else group
        i += 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("--cc", required=True)
    ap.add_argument("-I", dest="inc", action="append", default=[])
    ap.add_argument("--prelude-dir", default=os.path.dirname(os.path.abspath(__file__)))
    a = ap.parse_args()
    groups = {}
    order = []
    bad = 0
    for group, line, text in blocks(a.page):
        if group is None:
            print(f"{a.page}:{line}: a ```c block without a <!-- snippet: GROUP --> marker")
            bad += 1
            continue
        if group.startswith("excerpt"):
            continue
        if group not in groups:
            groups[group] = []
            order.append(group)
        groups[group].append((line, text))
    with tempfile.TemporaryDirectory() as tmp:
        for g in order:
            src = os.path.join(tmp, re.sub(r"[^A-Za-z0-9_-]", "_", g) + ".c")
            with open(src, "w", encoding="utf-8") as f:
                f.write('#include "snippet_prelude.h"\n')
                for line, text in groups[g]:
                    f.write(f'#line {line} "{a.page}"\n{text}\n')
            cmd = [a.cc, "-std=c11", "-Wall", "-Wextra", "-Werror", "-Wno-unused-function",
                   "-Wno-unused-variable", "-c", "-o", os.path.join(tmp, "snippet.o"),
                   "-I", a.prelude_dir]
            for d in a.inc:
                cmd += ["-I", d]
            r = subprocess.run(cmd + [src], capture_output=True, text=True)
            n = len(groups[g])
            if r.returncode != 0:
                print(f"group '{g}' ({n} block(s)): FAILED\n{r.stdout}{r.stderr}")
                bad += 1
            else:
                print(f"group '{g}' ({n} block(s)): compiles")
    print(f"{a.page}: {len(order)} group(s), {bad} failure(s)")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
