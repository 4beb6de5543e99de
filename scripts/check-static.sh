#!/usr/bin/env bash
# Static analysis gate (issue 6) over lib/:
#   1. cppcheck 2.x with the MISRA C:2012 addon (+ warning/style/performance/portability) over
#      lib/src and lib/include;
#   2. clang-tidy with the check set in .clang-tidy over lib/src, ref/ and conf/.
# A finding is accepted only if it is a documented deviation: docs/misra-deviations.md, block
# ```suppressions``` (tool, id, path glob, deviation ID), or an in-code suppression
# (`cppcheck-suppress ... ; DEV-nnn`, `NOLINT(check) DEV-nnn`) whose ID is documented there.
# The script fails on any other finding, on an in-code suppression naming no documented ID, on
# tool errors, and if either tool misses the known findings of its self-test (a tool that
# silently analyses nothing must not pass).
# Usage: scripts/check-static.sh [--only cppcheck|tidy]
# Build dir for the compile database: $RATTLE_STATIC_BUILD (default build/static).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
doc=docs/misra-deviations.md
only=""
while [ $# -gt 0 ]; do
    case "$1" in
    --only) only="$2"; shift ;;
    *) echo "usage: $0 [--only cppcheck|tidy]" >&2; exit 2 ;;
    esac
    shift
done
out="${RATTLE_STATIC_BUILD:-build/static}"
# No persistent cppcheck cache: with --cppcheck-build-dir kept between runs, the MISRA addon
# mixed stale per-file data of a changed header with the new (false 5.6/5.7/8.5 findings).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: >"$tmp/cppcheck.txt"
: >"$tmp/tidy.txt"
# Self-test input: known findings for each tool (MISRA 12.1 and 17.8; clang-tidy
# readability-braces-around-statements). Each tool must report them, or the gate fails instead
# of passing on a tool that analysed nothing.
mkdir -p "$tmp/selftest" "$tmp/cppcheck-build"
printf '%s\n' 'unsigned rattle_selftest(unsigned a, unsigned b);' \
    'unsigned rattle_selftest(unsigned a, unsigned b)' '{' '    if (a > b)' '        a = b;' \
    '    return a + b * 2u;' '}' >"$tmp/selftest/bad.c"

if [ "$only" != "tidy" ]; then
    command -v cppcheck >/dev/null || { echo "check-static: cppcheck not installed" >&2; exit 2; }
    echo "== cppcheck $(cppcheck --version | sed 's/Cppcheck //') + MISRA C:2012 addon over lib/src lib/include"
    # Rule texts are not redistributable; without them the addon reports rule numbers only.
    rules=()
    [ -n "${MISRA_RULE_TEXTS:-}" ] && rules=(--rule-texts="$MISRA_RULE_TEXTS")
    if [ ${#rules[@]} -gt 0 ]; then
        printf '{"script": "misra.py", "args": ["--rule-texts=%s"]}\n' "$MISRA_RULE_TEXTS" >"$tmp/misra.json"
        addon="$tmp/misra.json"
    else
        addon=misra
    fi
    selftest=$(cppcheck --addon="$addon" --std=c11 --language=c -q \
        --template='{id}' "$tmp/selftest/bad.c" 2>&1)
    for id in misra-c2012-12.1 misra-c2012-17.8; do
        grep -qx "$id" <<<"$selftest" || {
            echo "check-static: self-test: cppcheck did not report $id on a known bad input" >&2
            echo "$selftest" >&2
            exit 2
        }
    done
    echo "   self-test: cppcheck reports the known 12.1 and 17.8 findings"
    if ! cppcheck --addon="$addon" --std=c11 --language=c --enable=warning,style,performance,portability \
        --inline-suppr --cppcheck-build-dir="$tmp/cppcheck-build" -I lib/include -I lib/src \
        --template='{file}:{line}:{column}: {severity}: {id}: {message}' -q \
        lib/src lib/include >"$tmp/cppcheck.txt" 2>&1; then
        echo "check-static: cppcheck failed to run" >&2
        cat "$tmp/cppcheck.txt" >&2
        exit 2
    fi
    if grep -qE 'Bailing out|[Ii]nternal error|Traceback' "$tmp/cppcheck.txt"; then
        echo "check-static: cppcheck or its MISRA addon crashed; output:" >&2
        grep -E 'Bailing out|[Ii]nternal error|Traceback|Error' "$tmp/cppcheck.txt" | head -5 >&2
        exit 2
    fi
    grep -c . "$tmp/cppcheck.txt" | sed 's/^/   raw findings: /'
fi

if [ "$only" != "cppcheck" ]; then
    command -v clang-tidy >/dev/null || { echo "check-static: clang-tidy not installed" >&2; exit 2; }
    echo "== $(clang-tidy --version | grep -i version | head -1 | sed 's/^ *//') (.clang-tidy) over lib/"
    if ! cmake -S . -B "$out" -DRATTLE_TESTS=OFF -DRATTLE_BENCH=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
        >"$tmp/cmake.log" 2>&1; then
        echo "check-static: cmake configure of $out failed (needed for compile_commands.json)" >&2
        tail -20 "$tmp/cmake.log" >&2
        exit 2
    fi
    if ! clang-tidy --config-file=.clang-tidy --quiet "$tmp/selftest/bad.c" -- -std=c11 2>/dev/null |
        grep -q 'readability-braces-around-statements'; then
        echo "check-static: self-test: clang-tidy did not report a known finding" >&2
        exit 2
    fi
    echo "   self-test: clang-tidy reports the known readability-braces-around-statements finding"
    mapfile -t srcs < <(find lib/src ref conf -name '*.c' 2>/dev/null | sort)
    for f in "${srcs[@]}"; do
        clang-tidy -p "$out" --quiet "$f" >>"$tmp/tidy.txt" 2>/dev/null
    done
    grep -cE ': (warning|error): ' "$tmp/tidy.txt" | sed 's/^/   raw findings: /'
fi

python3 - "$root" "$doc" "$tmp/cppcheck.txt" "$tmp/tidy.txt" "$only" <<'PY'
import fnmatch, os, re, subprocess, sys
root, doc, cpp_path, tidy_path, only = sys.argv[1:6]
os.chdir(root)
text = open(doc).read() if os.path.exists(doc) else ""

def block(name):
    m = re.search(r"```" + name + r"\n(.*?)```", text, re.S)
    return m.group(1).splitlines() if m else []

dev_ids = set(re.findall(r"^###\s+((?:DEV|FP)-\d{3})\b", text, re.M))
supp = []  # (tool, id, glob, devid)
for ln in block("suppressions"):
    ln = ln.strip()
    if not ln or ln.startswith("#"):
        continue
    parts = ln.split()
    if len(parts) != 4 or parts[0] not in ("cppcheck", "tidy"):
        print("check-static: bad suppressions line in %s: %s" % (doc, ln)); sys.exit(2)
    if parts[3] not in dev_ids:
        print("check-static: suppression names undocumented ID %s: %s" % (parts[3], ln)); sys.exit(1)
    supp.append(tuple(parts))

def rel(p):
    p = p.strip()
    return os.path.relpath(p, root) if os.path.isabs(p) else os.path.normpath(p)

findings = []  # (tool, file, id, line text)
cpp_re = re.compile(r"^(.+?):(\d+):(\d+): (\w+): ([\w.\-]+): (.*)$")
if only != "tidy":
    for ln in open(cpp_path):
        ln = ln.rstrip("\n")
        m = cpp_re.match(ln)
        if not m:
            if ln.strip() and not ln.startswith(("^", " ")):
                findings.append(("cppcheck", "?", "unparsed", ln))
            continue
        f, fid = rel(m.group(1)), m.group(5)
        findings.append(("cppcheck", f, fid, "%s:%s:%s: %s: %s: %s" % (f, m.group(2), m.group(3), m.group(4), fid, m.group(6))))
if only != "cppcheck":
    lines = open(tidy_path).read().splitlines()
    w_re = re.compile(r"^(/.+?|lib/.+?):(\d+):(\d+): (warning|error): (.*)$")
    tag_re = re.compile(r"\[([\w.\-,]+)\]\s*$")
    seen = set()
    for i, ln in enumerate(lines):
        m = w_re.match(ln)
        if not m:
            continue
        tag = tag_re.search(ln)
        j = i + 1
        while tag is None and j < len(lines) and not w_re.match(lines[j]):
            tag = tag_re.search(lines[j]); j += 1
        cid = tag.group(1) if tag else "unknown"
        f = rel(m.group(1))
        msg = tag_re.sub("", m.group(5)).strip()
        key = (f, m.group(2), m.group(3), cid)
        if key in seen:  # headers are reported once per including file
            continue
        seen.add(key)
        findings.append(("tidy", f, cid, "%s:%s:%s: %s: %s [%s]" % (f, m.group(2), m.group(3), m.group(4), msg, cid)))

def deviated(t, f, fid):
    for tool, sid, glob, dev in supp:
        if tool == t and fnmatch.fnmatch(fid, sid) and fnmatch.fnmatch(f, glob):
            return dev
    return None

kept, devcount = [], {}
for t, f, fid, ln in findings:
    d = deviated(t, f, fid)
    if d:
        devcount[d] = devcount.get(d, 0) + 1
    else:
        kept.append((t, f, fid, ln))

# In-code suppressions must name a documented ID.
bad_inline = []
inline_count = {}
src = subprocess.run(["git", "ls-files", "lib"], capture_output=True, text=True).stdout.split()
src += [p for p in subprocess.run(["git", "ls-files", "--others", "--exclude-standard", "lib"],
                                  capture_output=True, text=True).stdout.split()]
for p in sorted(set(src)):
    if not p.endswith((".c", ".h")) or not os.path.exists(p):
        continue
    for n, ln in enumerate(open(p, errors="replace"), 1):
        if "cppcheck-suppress" in ln or "NOLINT" in ln:
            ids = re.findall(r"\b((?:DEV|FP)-\d{3})\b", ln)
            if not ids or any(i not in dev_ids for i in ids):
                bad_inline.append("%s:%d: %s" % (p, n, ln.strip()))
            for i in ids:
                inline_count[i] = inline_count.get(i, 0) + 1

if re.search(r"```baseline\n", text):
    print("check-static: %s has a baseline block: open findings are not accepted any more" % doc)
    sys.exit(1)

print("check-static: %d findings: %d under documented deviations (%s), %d open" % (
    len(findings), sum(devcount.values()),
    ", ".join("%s x%d" % (d, n) for d, n in sorted(devcount.items())) or "none", len(kept)))
print("check-static: %d in-code suppressions naming a deviation (%s)" % (
    sum(inline_count.values()),
    ", ".join("%s x%d" % (d, n) for d, n in sorted(inline_count.items())) or "none"))
rc = 0
if bad_inline:
    rc = 1
    print("check-static: in-code suppressions without a documented DEV/FP ID:")
    for b in bad_inline:
        print("  " + b)
if kept:
    rc = 1
    print("check-static: findings that are not a documented deviation (fix them, or document a")
    print("deviation in %s and name its ID in the suppression):" % doc)
    for _, _, _, ln in kept:
        print("  " + ln)
print("check-static: %s" % ("FAILED" if rc else "PASSED"))
sys.exit(rc)
PY
