#!/usr/bin/env python3
"""The strict DBC checker in tools/dbcgen/dbc.py accepts can-dbc/rattle.dbc and rejects each of a
set of broken variants of it (what cantools' grammar or strict mode would refuse, plus this bus's
own rules). Without this, "the DBC passed the checker" would mean little.
Usage: test_dbc_parser.py [DBC]"""
import os
import sys
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "dbcgen"))
import dbc  # noqa: E402

path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "can-dbc", "rattle.dbc")
text = open(path, encoding="ascii").read()
db = dbc.load(path)
assert len(db.messages) == 12, "12 messages expected"

MUTATIONS = [
    ("missing ';' after a comment", '(rattlemon daemon or the ECU port).";', '(rattlemon daemon or the ECU port)."'),
    ("signal beyond the DLC", "SG_ Speed2 : 48|16@1+", "SG_ Speed2 : 49|16@1+"),
    ("overlapping signals", "SG_ SpeedSeq : 12|4@1+", "SG_ SpeedSeq : 11|4@1+"),
    ("Motorola byte order", "SG_ Speed0 : 16|16@1+", "SG_ Speed0 : 16|16@0+"),
    ("duplicate message ID", "BO_ 193 GearboxState: 8", "BO_ 192 GearboxState: 8"),
    ("duplicate signal", "SG_ Speed1 : 32|16@1+", "SG_ Speed0 : 32|16@1+"),
    ("unknown sender", "BO_ 192 PinionSpeed: 8 Powertrain", "BO_ 192 PinionSpeed: 8 Engine"),
    ("unknown receiver", '"rad/s" RattleMon', '"rad/s" Dashboard'),
    ("DLC 9", "BO_ 193 GearboxState: 8", "BO_ 193 GearboxState: 9"),
    ("29-bit ID", "BO_ 193 GearboxState: 8", "BO_ 2147483841 GearboxState: 8"),
    ("[min|max] beyond the raw range", "[0|655.34]", "[0|655.36]"),
    ("max not a multiple of the factor", "[0|655.34]", "[0|655.345]"),
    ("attribute not defined", 'BA_ "GenMsgCycleTime" BO_ 192 3;', 'BA_ "CycleTime" BO_ 192 3;'),
    ("INT attribute out of range", 'BA_ "E2EMaxDeltaCounter" BO_ 192 4;', 'BA_ "E2EMaxDeltaCounter" BO_ 192 16;'),
    ("ENUM index out of range", 'BA_ "GenMsgSendType" BO_ 192 0;', 'BA_ "GenMsgSendType" BO_ 192 5;'),
    ("VAL_ beyond the signal", 'VAL_ 193 TransState 3 "Invalid"', 'VAL_ 193 TransState 4 "Invalid"'),
    ("VAL_ for an unknown signal", "VAL_ 193 TransState", "VAL_ 193 TransMode"),
    ("comment for an unknown message", "CM_ BO_ 192 ", "CM_ BO_ 999 "),
    ("';' inside a string", "Pinion speed samples, 3 per frame", "Pinion speed samples; 3 per frame"),
    ("name longer than 32 characters", "BO_ 945 Diagnostics:", "BO_ 945 DiagnosticsCountersOfTheRattleMonitor:"),
    ("garbage at top level", "BS_:", "BS_:\nHELLO"),
    ("multiplexed signal", "SG_ SpeedSeq : 12|4@1+", "SG_ SpeedSeq M : 12|4@1+"),
]

failures = 0
for what, old, new in MUTATIONS:
    if old not in text:
        print(f"test_dbc_parser: mutation '{what}': pattern {old!r} not in the DBC")
        failures += 1
        continue
    with tempfile.NamedTemporaryFile("w", suffix=".dbc", delete=False) as f:
        f.write(text.replace(old, new, 1))
        tmp = f.name
    try:
        dbc.load(tmp)
        print(f"test_dbc_parser: NOT rejected: {what}")
        failures += 1
    except dbc.DbcError as e:
        print(f"rejected ({what}): {e}")
    finally:
        os.unlink(tmp)
if failures:
    sys.exit(f"test_dbc_parser: {failures} broken variants accepted")
print(f"test_dbc_parser: rattle.dbc accepted, all {len(MUTATIONS)} broken variants rejected")
