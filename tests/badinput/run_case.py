#!/usr/bin/env python3
"""Run one bad-input case (tests/badinput/cases/*.case) and check its expectations.

A case is a data file of directives, one per line ('#' starts a comment line):
  cmd: TOOL ARGS...            the command (shell-quoted words; TOOL is rattlemon, rattle-calib
                               or rattle-sim, mapped by --bin; placeholders below)
  stdin: PATH / stdout-to: PATH / stdout-closed: yes
  status: N                    expected exit status (required)
  stderr: REGEX                must be found in stderr (any number of these)
  no-stderr: REGEX             must not be found in stderr (any number of these)
  stdout: REGEX                must be found in stdout
  no-stdout: yes               stdout must be empty
  no-stdout-match: REGEX       must not be found in stdout (any number of these)
  counter.NAME: N              counter NAME of rattlemon's --json summary line equals N
  counter.NAME: <= N           ... is at most N
  eventlog: REGEX              must be found in {T}/ev.log (rattlemon --log {T}/ev.log)
  unchanged: PATH              the file has the same bytes after the run as before
  max-stdout-bytes: N          bounded output (runaway guard)
  file PATH <<                 an inline file up to a line '>>'; \\xNN escapes are decoded
  derive PATH: OP ARGS         a file made from another one:
      drop-speed BASE AFTER N      BASE without N PinionSpeed (0C0) frames after the AFTER-th
      concat BASE1 BASE2 SHIFT     BASE1 then BASE2 with SHIFT seconds added to its time stamps
      set-line BASE LINE TEXT      BASE with line LINE replaced by TEXT (\\xNN decoded)
      insert-line BASE LINE TEXT   BASE with TEXT inserted before line LINE
      head BASE N                  the first N lines of BASE
      ini-set BASE SECTION KEY VALUE   BASE with KEY of [SECTION] set to VALUE (added if absent)
      repeat TEXT N                TEXT (\\xNN decoded) N times
  symlink PATH: TARGET / hardlink PATH: TARGET / mkdir: PATH
Placeholders: {T} a fresh scratch folder, {D} tests/badinput, {S} the source tree.
Every case also fails on a sanitizer report, a crash (signal), or a run longer than 30 s.
"""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile


def unescape(text):
    return re.sub(rb"\\x([0-9A-Fa-f]{2})", lambda m: bytes([int(m.group(1), 16)]),
                  text.encode("utf-8"))


def read_lines(path):
    with open(path, "rb") as f:
        return f.read().split(b"\n")


def derive(op, args, subst):
    a = [subst(x) for x in args]
    if op == "drop-speed":
        base, after, n = a[0], int(a[1]), int(a[2])
        out, k = [], 0
        for line in read_lines(base):
            if b" 0C0#" in line:
                k += 1
                if after < k <= after + n:
                    continue
            out.append(line)
        return b"\n".join(out)
    if op == "concat":
        shift = float(a[2])
        out = read_lines(a[0])
        while out and out[-1] == b"":
            out.pop()
        for line in read_lines(a[1]):
            m = re.match(rb"^\((\d+)\.(\d{6})\)(.*)$", line)
            if m:
                t = int(m.group(1)) + int(shift)
                line = b"(%d.%s)%s" % (t, m.group(2), m.group(3))
            out.append(line)
        return b"\n".join(out)
    if op in ("set-line", "insert-line"):
        lines = read_lines(a[0])
        i = int(a[1]) - 1
        text = unescape(" ".join(args[2:]))
        if op == "set-line":
            lines[i] = text
        else:
            lines.insert(i, text)
        return b"\n".join(lines)
    if op == "head":
        return b"\n".join(read_lines(a[0])[: int(a[1])]) + b"\n"
    if op == "ini-set":
        lines = read_lines(a[0])
        sec, key, value = a[1], a[2], unescape(" ".join(args[3:])).decode("latin-1")
        cur, done, out = None, False, []
        for line in lines:
            s = line.strip()
            if s.startswith(b"["):
                if cur == sec and not done:
                    out.append(("%s = %s" % (key, value)).encode("latin-1"))
                    done = True
                cur = s[1:s.index(b"]")].decode() if b"]" in s else None
            elif cur == sec and re.match(rb"^\s*" + re.escape(key.encode()) + rb"\s*=", line):
                line = ("%s = %s" % (key, value)).encode("latin-1")
                done = True
            out.append(line)
        if not done:
            out.append(("%s = %s" % (key, value)).encode("latin-1"))
        return b"\n".join(out)
    if op == "repeat":
        return unescape(args[0]) * int(a[1])
    raise SystemExit("unknown derive op %s" % op)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--bin", action="append", default=[], help="TOOL=PATH")
    ap.add_argument("--src", required=True)
    opt = ap.parse_args()
    bins = dict(b.split("=", 1) for b in opt.bin)
    tmp = tempfile.mkdtemp(prefix="badinput_")
    here = os.path.dirname(os.path.abspath(__file__))

    def subst(s):
        return s.replace("{T}", tmp).replace("{D}", here).replace("{S}", opt.src)

    lines = open(opt.case, encoding="utf-8").read().split("\n")
    d = {"stderr": [], "no-stderr": [], "stdout": [], "no-stdout-match": [], "counter": {}, "eventlog": [], "unchanged": []}
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        m = re.match(r"^file (\S+) <<$", line)
        if m:
            body = []
            while i < len(lines) and lines[i] != ">>":
                body.append(lines[i])
                i += 1
            i += 1
            with open(subst(m.group(1)), "wb") as f:
                f.write(unescape("\n".join(body) + "\n"))
            continue
        m = re.match(r"^derive (\S+): (\S+) (.*)$", line)
        if m:
            # backslashes are \xNN escapes of the data, not shell quoting
            data = derive(m.group(2), shlex.split(m.group(3).replace("\\", "\\\\")), subst)
            with open(subst(m.group(1)), "wb") as f:
                f.write(data)
            continue
        m = re.match(r"^(symlink|hardlink) (\S+): (\S+)$", line)
        if m:
            (os.symlink if m.group(1) == "symlink" else os.link)(subst(m.group(3)),
                                                               subst(m.group(2)))
            continue
        key, _, val = line.partition(":")
        key, val = key.strip(), val.strip()
        if key.startswith("counter."):
            d["counter"][key[8:]] = val
        elif key in ("stderr", "no-stderr", "stdout", "no-stdout-match", "eventlog", "unchanged"):
            d[key].append(val)
        elif key == "mkdir":
            os.makedirs(subst(val), exist_ok=True)
        else:
            d[key] = val
    if "cmd" not in d or "status" not in d:
        raise SystemExit("%s: needs cmd: and status:" % opt.case)

    words = [subst(w) for w in shlex.split(d["cmd"])]
    tool = words[0]
    if tool not in bins:
        raise SystemExit("no --bin for %s" % tool)
    words[0] = bins[tool]
    before = {}
    for p in d["unchanged"]:
        with open(subst(p), "rb") as f:
            before[p] = f.read()
    stdin = open(subst(d["stdin"]), "rb") if "stdin" in d else subprocess.DEVNULL
    if d.get("stdout-closed") == "yes":
        stdout_f = None
    elif "stdout-to" in d:
        stdout_f = open(subst(d["stdout-to"]), "wb")
    else:
        stdout_f = subprocess.PIPE
    print("case:", os.path.basename(opt.case))
    print("run :", " ".join(shlex.quote(w) for w in [tool] + words[1:]))
    fails = []
    try:
        r = subprocess.run(words, stdin=stdin, stdout=stdout_f, stderr=subprocess.PIPE,
                           timeout=30, close_fds=True,
                           pass_fds=(), cwd=tmp,
                           preexec_fn=(lambda: os.close(1)) if stdout_f is None else None)
    except subprocess.TimeoutExpired:
        print("FAIL: no exit within 30 s (runaway)")
        return 1
    out = r.stdout if isinstance(r.stdout, bytes) else b""
    err = r.stderr.decode("utf-8", "backslashreplace")
    print("exit:", r.returncode)
    print("stderr:", err.strip()[:2000])
    if r.returncode < 0:
        fails.append("killed by signal %d" % -r.returncode)
    if re.search(r"AddressSanitizer|LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer", err):
        fails.append("sanitizer report")
    if r.returncode != int(d["status"]):
        fails.append("exit status %d, expected %s" % (r.returncode, d["status"]))
    for rx in d["stderr"]:
        if not re.search(rx, err, re.S):
            fails.append("stderr does not match: %s" % rx)
    for rx in d["no-stderr"]:
        if re.search(rx, err, re.S):
            fails.append("stderr matches, it must not: %s" % rx)
    text = out.decode("utf-8", "backslashreplace")
    for rx in d["stdout"]:
        if not re.search(rx, text, re.S):
            fails.append("stdout does not match: %s" % rx)
    for rx in d["no-stdout-match"]:
        if re.search(rx, text, re.S):
            fails.append("stdout matches, it must not: %s" % rx)
    if d.get("no-stdout") == "yes" and out:
        fails.append("stdout not empty: %r" % out[:200])
    if "max-stdout-bytes" in d and len(out) > int(d["max-stdout-bytes"]):
        fails.append("stdout %d bytes > %s" % (len(out), d["max-stdout-bytes"]))
    if d["counter"]:
        summ = None
        for line in text.splitlines():
            if line.startswith('{"type":"summary"'):
                summ = json.loads(line)["counters"]
        if summ is None:
            fails.append("no --json summary line on stdout")
        else:
            for name, want in d["counter"].items():
                got = summ.get(name)
                print("counter %s = %s (want %s)" % (name, got, want))
                if got is None:
                    fails.append("no counter %s" % name)
                elif want.startswith("<="):
                    if not got <= int(want[2:]):
                        fails.append("counter %s = %d, want %s" % (name, got, want))
                elif got != int(want):
                    fails.append("counter %s = %d, want %s" % (name, got, want))
    if d["eventlog"]:
        try:
            ev = open(os.path.join(tmp, "ev.log"), encoding="utf-8", errors="replace").read()
        except OSError:
            ev = ""
        for rx in d["eventlog"]:
            if not re.search(rx, ev, re.M):
                fails.append("event log does not match: %s" % rx)
        print("event log:", ev[:1500])
    for p, data in before.items():
        with open(subst(p), "rb") as f:
            if f.read() != data:
                fails.append("%s was changed" % p)
    shutil.rmtree(tmp, ignore_errors=True)
    for f in fails:
        print("FAIL:", f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
