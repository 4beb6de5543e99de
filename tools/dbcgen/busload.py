#!/usr/bin/env python3
"""Worst-case bus load of can-dbc/rattle.dbc on classic CAN.

Frame length (11-bit ID, n data bytes), worst-case bit stuffing (Davis, Burns, Bril, Lukkien,
"Controller Area Network (CAN) schedulability analysis: refuted, revisited and revised",
Real-Time Systems 35, 2007):  bits = 8n + 47 + floor((34 + 8n - 1) / 4)
(34 + 8n bits from SOF to the end of the CRC are subject to stuffing; 13 more for CRC delimiter,
ACK, EOF and the 3-bit intermission). Frame rate = 1000 / GenMsgCycleTime.
The PinionSpeed rate scales with the sensor rate (3 samples per frame): --sample-rate.

  python3 tools/dbcgen/busload.py [--bitrate 500000] [--sample-rate 1000] [--markdown]
                                  [--frames EXE]
--frames EXE runs tests/dbc's dbc_frames (frames written by the C codec, JSON lines) and also
reports the actual bit-stuffed length of those frames (CRC-15 computed), which must never exceed
the worst-case formula.
"""
import argparse
import os
import sys
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SAMPLES_PER_FRAME = 3
NOMINAL_RATE = 1000


def frame_bits(n, stuffing=True):
    base = 8 * n + 47
    return base + ((34 + 8 * n - 1) // 4 if stuffing else 0)


def crc15(bits):
    """CAN CRC-15 (poly 0x4599, init 0) over a bit list, MSB first."""
    crc = 0
    for b in bits:
        nxt = b ^ ((crc >> 14) & 1)
        crc = (crc << 1) & 0x7FFF
        if nxt:
            crc ^= 0x4599
    return crc


def stuffed_bits(can_id, data):
    """Exact length of a classic base-format data frame incl. stuff bits and intermission."""
    bits = [0]  # SOF
    bits += [(can_id >> (10 - i)) & 1 for i in range(11)]
    bits += [0, 0, 0]  # RTR, IDE, r0
    bits += [(len(data) >> (3 - i)) & 1 for i in range(4)]
    for b in data:
        bits += [(b >> (7 - i)) & 1 for i in range(8)]
    crc = crc15(bits)
    bits += [(crc >> (14 - i)) & 1 for i in range(15)]
    stuff, run_bit, run_len = 0, None, 0
    for b in bits:
        if b == run_bit:
            run_len += 1
        else:
            run_bit, run_len = b, 1
        if run_len == 5:
            stuff += 1
            run_bit, run_len = 1 - b, 1  # the stuff bit starts a new run
    return len(bits) + stuff + 13  # CRC delimiter, ACK slot + delimiter, EOF 7, intermission 3


def measure(exe):
    import json
    import subprocess
    check = crc15([(c >> (7 - i)) & 1 for c in b"123456789" for i in range(8)])
    if check != 0x059E:  # CRC-15/CAN catalogue check value
        raise SystemExit(f"busload: CRC-15 self-test gave 0x{check:04X}, expected 0x059E")
    out = subprocess.run([exe, "1000"], capture_output=True, text=True, check=True).stdout.splitlines()
    lengths = [stuffed_bits(r["id"], r["data"]) for r in (json.loads(l) for l in out[1:])]
    return lengths


def rows(db, sample_rate):
    out = []
    for m in db.messages:
        cyc = db.attr(m, "GenMsgCycleTime")
        if cyc <= 0:
            raise dbc.DbcError(f"{m.name}: GenMsgCycleTime missing")
        rate = Fraction(1000, cyc)
        if m.name == "PinionSpeed":
            # the DBC cycle is for the nominal 1 kHz sensor rate: 3 samples every 3 ms
            rate = Fraction(sample_rate, SAMPLES_PER_FRAME)
        out.append((m, cyc, rate, frame_bits(m.dlc), frame_bits(m.dlc, False)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dbc", default=os.path.join(ROOT, "can-dbc", "rattle.dbc"))
    ap.add_argument("--bitrate", type=int, default=None, help="default: the DBC's Baudrate")
    ap.add_argument("--sample-rate", type=int, default=NOMINAL_RATE, help="pinion speed sensor rate, Hz")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--frames", default=None, help="dbc_frames executable (actual stuffing)")
    ap.add_argument("--max-load", type=float, default=None,
                    help="exit 1 if the worst-case load exceeds this percentage")
    a = ap.parse_args()
    db = dbc.load(a.dbc)
    bitrate = a.bitrate or int(db.attributes.get("Baudrate", 500000))
    rs = rows(db, a.sample_rate)
    total_fps = sum(r[2] for r in rs)
    total_bits = sum(r[2] * r[3] for r in rs)
    total_nostuff = sum(r[2] * r[4] for r in rs)
    load = float(total_bits) / bitrate * 100
    if a.markdown:
        print(f"| message | ID | DLC | cycle | frames/s | bits/frame (worst stuffed) | bit/s | load |")
        print("|---|---|---|---|---|---|---|---|")
        for m, cyc, rate, bits, _ in rs:
            cyc_txt = f"{cyc} ms" if m.name != "PinionSpeed" else f"{float(1000 / rate):.3g} ms"
            print(f"| {m.name} | 0x{m.frame_id:03X} | {m.dlc} | {cyc_txt} | {float(rate):.2f} | {bits} | "
                  f"{float(rate * bits):.0f} | {float(rate * bits) / bitrate * 100:.2f} % |")
        print(f"| **total** | | | | **{float(total_fps):.2f}** | | **{float(total_bits):.0f}** | "
              f"**{load:.2f} %** |")
    else:
        for m, cyc, rate, bits, _ in rs:
            print(f"{m.name:16s} 0x{m.frame_id:03X} {float(rate):8.2f} frames/s x {bits} bits = "
                  f"{float(rate * bits):8.0f} bit/s")
    print(f"\nbit rate {bitrate} bit/s, pinion speed sensor rate {a.sample_rate} Hz "
          f"({SAMPLES_PER_FRAME} samples per PinionSpeed frame)")
    print(f"worst case (every frame maximally stuffed): {float(total_bits):.0f} bit/s = {load:.2f} % "
          f"bus load; without stuffing {float(total_nostuff):.0f} bit/s = "
          f"{float(total_nostuff) / bitrate * 100:.2f} %")
    # highest sensor rate that keeps the worst case within 15 %
    others = sum(r[2] * r[3] for r in rs if r[0].name != "PinionSpeed")
    ps_bits = frame_bits(db.message("PinionSpeed").dlc)
    limit = (Fraction(15, 100) * bitrate - others) / ps_bits * SAMPLES_PER_FRAME
    print(f"highest sensor rate within 15 % worst-case load: {float(limit):.0f} Hz")
    if a.frames:
        lengths = measure(a.frames)
        worst = frame_bits(8)
        mean = sum(lengths) / len(lengths)
        print(f"actual stuffing of {len(lengths)} codec frames (random values, all 12 messages): "
              f"mean {mean:.1f} bits, max {max(lengths)} bits, worst-case formula {worst} bits")
        if max(lengths) > worst:
            print("busload: a real frame is longer than the worst-case formula", file=sys.stderr)
            return 1
    if a.max_load is not None and load > a.max_load:
        print(f"busload: {load:.2f} % exceeds {a.max_load} %", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
