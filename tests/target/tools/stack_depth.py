#!/usr/bin/env python3
"""Worst-case stack depth of lib's entry points, from GCC's -fcallgraph-info=su graphs (.ci).

Every lib function's own frame comes from the compiler (.ci / -fstack-usage). Functions the
compiler calls but lib does not define (libgcc helpers such as __aeabi_uldivmod) are looked up
in the linked image's disassembly: frame = 4 * pushed registers + `sub sp, #n`, callees = `bl`
targets. The depth of a function is its frame plus the deepest callee, over the whole graph.
Fails (exit 1) on recursion, on a dynamic or unbounded frame, or on an indirect call, since
then no static bound exists, except at the documented callbacks (CALLBACKS): there the
integrator's function runs on top of lib's stack, so the report prints the stack in use at the
call, which the callback's own stack adds to.

usage: stack_depth.py --image IMAGE.elf --objdump OBJDUMP [--limit BYTES] CI_FILE...
"""
import argparse
import re
import subprocess
import sys

NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r'\\n(\d+) bytes \(([a-z,]+)\)')
INDIRECT = "__indirect_call"  # GCC's placeholder callee of an indirect call in the .ci graph
# Functions of lib that call the integrator's code through a pointer, by design (plain name:
# what they call)
CALLBACKS = {"send_frame": "rattle_node_config_t.send, the integrator's CAN transmit"}


def plain(fn):
    """Function name without the "path/file.c:" of a static function's title."""
    return fn.rsplit(":", 1)[-1] if "/" in fn else fn


def parse_ci(files):
    frames, edges, quals = {}, {}, {}
    for f in files:
        with open(f) as fh:
            for line in fh:
                m = NODE.search(line)
                if m:
                    name, label = m.group(1), m.group(2)
                    fm = FRAME.search(label)
                    if fm:
                        frames[name] = int(fm.group(1))
                        quals[name] = fm.group(2)
                    continue
                m = EDGE.search(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges, quals


def image_functions(image, objdump):
    """Frames and callees of every function in the image, from its disassembly."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", image], check=True,
                         capture_output=True, text=True).stdout
    frames, calls, indirect = {}, {}, set()
    cur = None
    for line in out.splitlines():
        m = re.match(r'^[0-9a-f]+ <([^>]+)>:$', line)
        if m:
            cur = m.group(1)
            frames[cur] = 0
            calls[cur] = set()
            continue
        if cur is None or ':' not in line:
            continue
        ins = line.split(':', 1)[1].strip()
        m = re.match(r'(?:push|stmdb)(?:\.w)?\s+(?:sp!,\s*)?\{([^}]*)\}', ins)
        if m:
            regs = 0
            for part in m.group(1).split(','):
                part = part.strip()
                r = re.match(r'r(\d+)-r(\d+)', part)
                regs += (int(r.group(2)) - int(r.group(1)) + 1) if r else 1
            frames[cur] += 4 * regs
            continue
        m = re.match(r'str\S*\s+.*\[sp,\s*#-(\d+)\]!', ins)  # e.g. strd ip, lr, [sp, #-16]!
        if m:
            frames[cur] += int(m.group(1))
            continue
        m = re.match(r'sub(?:\.w|w)?\s+sp,\s*(?:sp,\s*)?#(\d+)', ins)
        if m:
            frames[cur] += int(m.group(1))
            continue
        m = re.match(r'bl\s+[0-9a-f]+ <([^>+]+)>', ins)
        if m:
            calls[cur].add(m.group(1))
            continue
        if re.match(r'blx\s+r', ins):
            indirect.add(cur)
    return frames, calls, indirect


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--image", required=True)
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--limit", type=int, default=512)
    ap.add_argument("--top", type=int, default=12)
    ap.add_argument("ci", nargs="+")
    a = ap.parse_args()
    frames, edges, quals = parse_ci(a.ci)
    ext_frames, ext_calls, indirect = image_functions(a.image, a.objdump)
    problems = []
    for name, q in quals.items():
        if q != "static":
            problems.append(f"{name}: frame is {q}, not static")
    for name in frames:
        # an indirect call shows in the graph (the placeholder callee) and in the image (blx rN:
        # the image names a static function without its path)
        if INDIRECT in edges.get(name, set()) or plain(name) in indirect:
            if plain(name) not in CALLBACKS:
                problems.append(f"{name}: indirect call (no static bound)")

    memo, onpath = {}, set()

    def depth(fn):
        """(bytes, path) of the deepest chain starting in fn."""
        if fn in memo:
            return memo[fn]
        if fn in onpath:
            problems.append(f"recursion through {fn}")
            return (0, [fn])
        onpath.add(fn)
        if fn in frames:
            own, callees = frames[fn], edges.get(fn, set())
        elif fn in ext_frames:
            own, callees = ext_frames[fn], ext_calls.get(fn, set())
        else:
            # declared but neither in lib nor in the image: not reachable from this image
            own, callees = 0, set()
        best = (0, [])
        for c in sorted(callees):
            d = depth(c)
            if d[0] > best[0]:
                best = d
        onpath.discard(fn)
        short = fn.rsplit("/", 1)[-1]  # static functions are titled "path/file.c:name"
        memo[fn] = (own + best[0], [f"{short}({own})"] + best[1])
        return memo[fn]

    # the stack in use when a callback is called: the deepest chain from an entry point to it
    memo_cb = {}

    def depth_to(fn, target):
        """Largest sum of frames along a chain from fn to target (incl. both), or -1."""
        key = (fn, target)
        if key in memo_cb:
            return memo_cb[key]
        memo_cb[key] = -1  # recursion is reported by depth()
        own = frames.get(fn, ext_frames.get(fn, 0))
        if fn == target:
            memo_cb[key] = own
            return own
        best = -1
        for c in edges.get(fn, set()) if fn in frames else ext_calls.get(fn, set()):
            d = depth_to(c, target)
            best = max(best, d)
        memo_cb[key] = own + best if best >= 0 else -1
        return memo_cb[key]

    public = sorted(n for n in frames if n.startswith("rattle_"))
    results = sorted(((depth(n)[0], n) for n in public), reverse=True)
    print(f"worst-case stack depth of lib functions (bytes; frame of each function in the chain)")
    for d, n in results[:a.top]:
        print(f"  {d:5d}  {' -> '.join(depth(n)[1])}")
    worst = results[0][0] if results else 0
    print(f"functions analysed: {len(frames)} in lib, "
          f"{sum(1 for n in memo if n not in frames and n in ext_frames)} libgcc helpers")
    print(f"worst case: {worst} B (goal <= {a.limit} B): {'MET' if worst <= a.limit else 'NOT MET'}")
    for fn in sorted(n for n in frames if plain(n) in CALLBACKS):
        at = max(((depth_to(n, fn), n) for n in public), default=(-1, ""))
        if at[0] >= 0:
            print(f"callback: {plain(fn)} calls {CALLBACKS[plain(fn)]} with {at[0]} B of lib's "
                  f"stack in use (from {at[1]}); the callback's own stack adds to that, and to "
                  f"the bound above where it is larger")
    for p in sorted(set(problems)):
        print("PROBLEM: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
