#!/usr/bin/env python3
"""Generated sections of a Markdown page: check them against their command, or rewrite them.

A page marks text that a command prints (a table from the DBC, a program's --help) as

    <!-- generated: COMMAND ARGS... -->
    ...the command's output...
    <!-- end generated -->

or with `generated fenced:` when the output sits in a ``` block (the fences are part of the
section). COMMAND runs in the repository root; `python3` is this interpreter, any other program is
looked up in the --path folders first, then in PATH.

  docsections.py --check PAGE.md [--path DIR]...   exit 1 and a diff if a section is stale
  docsections.py --write PAGE.md [--path DIR]...   rewrite every section from its command

The page keeps the text a reader needs; the check (a ctest per page, tests/docs) keeps it true.
"""
import argparse
import difflib
import os
import re
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BEGIN = re.compile(r"^<!-- generated( fenced)?: (.+) -->$")
END = "<!-- end generated -->"


def run(cmd, paths):
    argv = shlex.split(cmd)
    if argv[0] == "python3":
        argv[0] = sys.executable
    else:
        found = shutil.which(argv[0], path=os.pathsep.join(paths + [os.environ.get("PATH", "")]))
        if found is None:
            sys.exit(f"docsections: program '{argv[0]}' of `{cmd}` not found (--path)")
        argv[0] = found
    p = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, check=False)
    if p.returncode != 0:
        sys.exit(f"docsections: `{cmd}` failed (exit {p.returncode}):\n{p.stderr}")
    return p.stdout.rstrip("\n").split("\n")


def sections(lines, page):
    """(begin index, end index, fenced, command) of every section; begin/end are marker lines."""
    out, i = [], 0
    while i < len(lines):
        m = BEGIN.match(lines[i])
        if m:
            j = i + 1
            while j < len(lines) and lines[j] != END and not BEGIN.match(lines[j]):
                j += 1
            if j == len(lines) or lines[j] != END:
                sys.exit(f"{page}:{i + 1}: generated section without '{END}'")
            out.append((i, j, m.group(1) is not None, m.group(2)))
            i = j
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--check", action="store_true")
    mode.add_argument("--write", action="store_true")
    ap.add_argument("page")
    ap.add_argument("--path", action="append", default=[], help="folder searched first for programs")
    a = ap.parse_args()
    with open(a.page, encoding="utf-8") as f:
        lines = f.read().split("\n")
    secs = sections(lines, a.page)
    if not secs:
        sys.exit(f"{a.page}: no generated section (a check of nothing cannot fail)")
    stale, out, prev = 0, [], 0
    for b, e, fenced, cmd in secs:
        want = run(cmd, a.path)
        if fenced:
            want = ["```"] + want + ["```"]
        have = lines[b + 1:e]
        if have != want:
            stale += 1
            sys.stdout.writelines(difflib.unified_diff(
                [x + "\n" for x in have], [x + "\n" for x in want],
                f"{a.page}:{b + 2} (page)", f"`{cmd}` (now)"))
        out += lines[prev:b + 1] + want
        prev = e
    out += lines[prev:]
    if a.write:
        with open(a.page, "w", encoding="utf-8") as f:
            f.write("\n".join(out))
        print(f"{a.page}: {len(secs)} generated section(s), {stale} rewritten")
        return 0
    if stale:
        print(f"{a.page}: {stale} of {len(secs)} generated section(s) stale; "
              f"rewrite with python3 tools/docgen/docsections.py --write {a.page}")
        return 1
    print(f"{a.page}: {len(secs)} generated section(s) up to date")
    return 0


if __name__ == "__main__":
    sys.exit(main())
