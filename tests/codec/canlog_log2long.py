#!/usr/bin/env python3
"""can-utils' own parser (log2long) reads a log written by rattle_canlog_format and must see the
same timestamp, interface, ID, length and bytes on every line.
Usage: canlog_log2long.py TEST_CANLOG_EXE WORKDIR"""
import os
import re
import shutil
import subprocess
import sys

exe, work = sys.argv[1], sys.argv[2]
tool = shutil.which("log2long")
if tool is None:
    sys.exit("canlog_log2long: log2long (can-utils) not installed: run scripts/deps.sh")
log = os.path.join(work, "canlog_test.log")
subprocess.run([exe, "--write-log", log], check=True)
with open(log) as f:
    ours = f.read().splitlines()
theirs = subprocess.run([tool], stdin=open(log), capture_output=True, text=True, check=True).stdout.splitlines()
if len(ours) != len(theirs):
    sys.exit(f"canlog_log2long: {len(ours)} lines written, log2long printed {len(theirs)}")
pat = re.compile(r"^(\(\d+\.\d{6}\))\s+(\S+)\s+([0-9A-F]+)\s+\[(\d)\]\s*((?:[0-9A-F]{2} ?)*)")
for a, b in zip(ours, theirs):
    ts, iface, frame = a.split(" ")
    fid, data = frame.split("#")
    m = pat.match(b)
    if not m:
        sys.exit(f"canlog_log2long: cannot read log2long output {b!r}")
    want = (ts, iface, fid, len(data) // 2, [data[i:i + 2] for i in range(0, len(data), 2)])
    got = (m.group(1), m.group(2), m.group(3), int(m.group(4)), m.group(5).split())
    if want != got:
        sys.exit(f"canlog_log2long: {a!r} read by log2long as {b!r}")
print(f"canlog_log2long: log2long read all {len(ours)} lines as written")
