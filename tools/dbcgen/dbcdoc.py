#!/usr/bin/env python3
"""Markdown tables of every message and signal of can-dbc/rattle.dbc (for docs/bus.md).

  python3 tools/dbcgen/dbcdoc.py
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def num(fr):
    f = float(fr)
    return f"{f:g}" if f != int(f) else str(int(f))


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "can-dbc", "rattle.dbc")
    db = dbc.load(path)
    print("| message | ID | DLC | cycle | sender | E2E | max counter jump |")
    print("|---|---|---|---|---|---|---|")
    for m in db.messages:
        print(f"| {m.name} | 0x{m.frame_id:03X} | {m.dlc} | {db.attr(m, 'GenMsgCycleTime')} ms | {m.sender} | "
              f"{db.attr(m, 'E2EProfile')} | {db.attr(m, 'E2EMaxDeltaCounter')} |")
    print()
    print("E2E data-ID lists (DataIDList[Counter], attribute E2EDataIDList):")
    print()
    print("| message | data IDs for counter 0..15 |")
    print("|---|---|")
    for m in db.messages:
        print(f"| {m.name} | {' '.join(f'{x:02X}' for x in dbc.data_id_list(db, m))} |")
    seen = None
    for m in db.messages:
        if m.name.startswith("RattleStatus_") and m.name != "RattleStatus_0":
            continue
        title = "RattleStatus_0 .. RattleStatus_7 (0x3C0 .. 0x3C7, one per gear pair)" \
            if m.name == "RattleStatus_0" else f"{m.name} (0x{m.frame_id:03X})"
        print()
        print(f"### {title}")
        print()
        print(m.comment.split(" E2E AUTOSAR")[0])
        print()
        print("| signal | bits | type | LSB | range | unit | not available | values | meaning |")
        print("|---|---|---|---|---|---|---|---|---|")
        for s in m.signals:
            na = dbc.na_code(s)
            vals = ", ".join(f"{k} {v}" for k, v in sorted(s.choices.items()) if k != na)
            na_txt = f"0x{na & ((1 << s.length) - 1):X}" if na is not None else ""
            print(f"| {s.name} | {s.start}\\|{s.length} | {'s' if s.signed else 'u'}{s.length} | "
                  f"{s.factor_text} | {s.min_text} .. {s.max_text} | {s.unit} | {na_txt} | {vals} | "
                  f"{s.comment} |")
    _ = seen


if __name__ == "__main__":
    main()
