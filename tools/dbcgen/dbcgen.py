#!/usr/bin/env python3
"""Generate lib/src/codec_layout.h from can-dbc/rattle.dbc (the single source of the bus contract).

  python3 tools/dbcgen/dbcgen.py                 # rewrite lib/src/codec_layout.h
  python3 tools/dbcgen/dbcgen.py --check         # exit 1 if the committed header is stale
  python3 tools/dbcgen/dbcgen.py --dbc X --out Y # other paths
"""
import argparse
import os
import re
import sys
from fractions import Fraction

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dbc  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

# rattle_codec_slot_t order (lib/include/rattle/codec.h); the DBC must hold exactly these.
SLOTS = ["PinionSpeed", "GearboxState", "EstimatorStatus", "Diagnostics"] + [
    f"RattleStatus_{i}" for i in range(8)]


def macro(name):
    """CamelCase / Name_0 -> CAMEL_CASE / NAME_0."""
    s = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name)
    return s.upper()


def sig_init(sig):
    if sig.offset != 0:
        raise dbc.DbcError(f"{sig.name}: the codec supports offset 0 only")
    f = Fraction(sig.factor)
    if f <= 0 or f.numerator > 1000 or f.denominator > 1000:
        raise dbc.DbcError(f"{sig.name}: factor {sig.factor_text} must be a positive ratio of small integers")
    na = dbc.na_code(sig)
    return ("{%d, %d, %d, %d, %s, %du, %du, %s, %s}" % (
        f.numerator, f.denominator, sig.raw_min, sig.raw_max, str(na) if na is not None else "0",
        sig.start, sig.length, "true" if sig.signed else "false",
        "true" if na is not None else "false"))


def layout_key(sig):
    return (sig.name, sig.start, sig.length, sig.signed, sig.factor, sig.offset, sig.minimum,
            sig.maximum, sig.unit, tuple(sorted(sig.choices.items())))


def generate(db, dbc_rel):
    names = [m.name for m in db.messages]
    if sorted(names) != sorted(SLOTS):
        raise dbc.DbcError(f"the DBC must define exactly {SLOTS}, has {names}")
    out = []
    w = out.append
    w(f"/* GENERATED from {dbc_rel} by tools/dbcgen/dbcgen.py -- do not edit.")
    w(" * Change the DBC, then run `python3 tools/dbcgen/dbcgen.py`; the unit test dbcgen_up_to_date")
    w(" * fails while this file is stale. Private to lib/src/codec_*.c. */")
    w("#ifndef RATTLE_CODEC_LAYOUT_H")
    w("#define RATTLE_CODEC_LAYOUT_H")
    w("")
    w("#include <stdbool.h>")
    w("#include <stdint.h>")
    w("")
    w('#include "rattle/codec.h"')
    w("")
    w("/* One signal: Intel bit position, physical = raw * num / den (offset 0), DBC [min|max] in raw")
    w(" * units, and the not-available code (VAL_ Missing / Invalid / NotAvailable) if any. Widest")
    w(" * members first: no padding. */")
    w("typedef struct rattle_codec_sig {")
    w("    int32_t num;     /* factor numerator */")
    w("    int32_t den;     /* factor denominator */")
    w("    int32_t raw_min; /* DBC minimum / factor */")
    w("    int32_t raw_max; /* DBC maximum / factor */")
    w("    int32_t na;      /* not-available raw code (valid if has_na) */")
    w("    uint8_t start;   /* first (least significant) bit, 0..63 */")
    w("    uint8_t len;     /* bits, 1..32 */")
    w("    bool is_signed;  /* two's complement */")
    w("    bool has_na;")
    w("} rattle_codec_sig_t;")
    w("")
    w("/* One message: ID, GenMsgCycleTime, E2EMaxDeltaCounter, name, E2E Profile 2 data-ID list.")
    w(" * Widest members first: no padding. */")
    w("typedef struct rattle_codec_slot_info {")
    w("    const char *name;")
    w("    uint32_t id;")
    w("    uint16_t cycle_ms;")
    w("    uint8_t max_delta;")
    w("    rattle_e2e_p2_config_t e2e;")
    w("} rattle_codec_slot_info_t;")
    w("")
    w("/* Helpers in codec_bits.c. */")
    w("/* Write raw (two's complement for signed signals) into its bits; other bits untouched. */")
    w("void rattle_codec_put(uint8_t *data, const rattle_codec_sig_t *s, int32_t raw);")
    w("/* The same on the 8 data bytes as one little-endian word (byte 0 in bits 0..7): an encoder")
    w(" * puts every signal into a word and stores it once. */")
    w("void rattle_codec_put_word(uint64_t *w, const rattle_codec_sig_t *s, int32_t raw);")
    w("/* Store a data word into the 8 data bytes. */")
    w("void rattle_codec_store_word(uint8_t *data, uint64_t w);")
    w("/* Read a signal's raw value (sign-extended for signed signals). */")
    w("int32_t rattle_codec_get(const uint8_t *data, const rattle_codec_sig_t *s);")
    w("/* Physical Q15.16 -> raw, rounded to nearest (ties away from 0), clamped to [raw_min, raw_max];")
    w(" * *sat |= bit if clamped. */")
    w("int32_t rattle_codec_q16_to_raw(rattle_q16_t v, const rattle_codec_sig_t *s, uint32_t *sat,")
    w("                                uint32_t bit);")
    w("/* Raw -> physical Q15.16, rounded to nearest. raw must be within [raw_min, raw_max]. */")
    w("rattle_q16_t rattle_codec_raw_to_q16(int32_t raw, const rattle_codec_sig_t *s);")
    w("/* RATTLE_OK if raw is within [raw_min, raw_max], else RATTLE_ERR_BELOW_MIN / ABOVE_MAX. */")
    w("rattle_err_t rattle_codec_range(int32_t raw, const rattle_codec_sig_t *s);")
    w("/* Table of every slot, in rattle_codec_slot_t order (codec_meta.c); NULL if slot invalid. */")
    w("const rattle_codec_slot_info_t *rattle_codec_slot_info(rattle_codec_slot_t slot);")
    w("/* Start an encode: zero the frame, set ID and length. */")
    w("void rattle_codec_frame_begin(rattle_can_frame_t *frame, rattle_codec_slot_t slot);")
    w("/* Finish an encode: write the counter (0..15) and the E2E CRC. */")
    w("rattle_err_t rattle_codec_frame_end(rattle_can_frame_t *frame, rattle_codec_slot_t slot,")
    w("                                    uint8_t counter);")
    w("/* Check a received frame against a slot: ID (RATTLE_ERR_UNKNOWN_ID), length")
    w(" * (RATTLE_ERR_LENGTH) and CRC (RATTLE_ERR_CRC). */")
    w("rattle_err_t rattle_codec_frame_check(const rattle_can_frame_t *frame, rattle_codec_slot_t slot);")
    w("/* Unpack a frame already checked (ID, length, E2E) into its message: range checks only. */")
    w("rattle_err_t rattle_codec_unpack_pinion_speed(const rattle_can_frame_t *frame,")
    w("                                              rattle_msg_pinion_speed_t *m);")
    w("rattle_err_t rattle_codec_unpack_gearbox_state(const rattle_can_frame_t *frame,")
    w("                                               rattle_msg_gearbox_state_t *m);")
    w("rattle_err_t rattle_codec_unpack_rattle_status(const rattle_can_frame_t *frame, uint8_t pair,")
    w("                                               rattle_msg_rattle_status_t *m);")
    w("rattle_err_t rattle_codec_unpack_estimator_status(const rattle_can_frame_t *frame,")
    w("                                                  rattle_msg_estimator_status_t *m);")
    w("rattle_err_t rattle_codec_unpack_diagnostics(const rattle_can_frame_t *frame,")
    w("                                             rattle_msg_diagnostics_t *m);")
    w("")
    w("// clang-format off")
    seen_rs = None
    slot_rows = []
    for slot, name in enumerate(SLOTS):
        m = db.message(name)
        if m.dlc != 8:
            raise dbc.DbcError(f"{name}: DLC must be 8")
        if db.attr(m, "E2EProfile") != "AUTOSAR_P02":
            raise dbc.DbcError(f"{name}: E2EProfile must be AUTOSAR_P02")
        crc, ctr = m.signal("Crc"), m.signal("Counter")
        if (crc.start, crc.length, ctr.start, ctr.length) != (0, 8, 8, 4):
            raise dbc.DbcError(f"{name}: Profile 2 needs Crc at 0|8 and Counter at 8|4")
        ids = dbc.data_id_list(db, m)
        cyc = db.attr(m, "GenMsgCycleTime")
        md = db.attr(m, "E2EMaxDeltaCounter")
        slot_rows.append("    {\"%s\", %du, %du, %du, {{%s}, 8u}}" % (
            name, m.frame_id, cyc, md, ", ".join(f"0x{x:02X}u" for x in ids)))
        if name.startswith("RattleStatus_"):
            idx = int(name.split("_")[1])
            if m.frame_id != 0x3C0 + idx:
                raise dbc.DbcError(f"{name}: ID must be 0x3C0 + {idx}")
            key = [layout_key(s) for s in m.signals]
            if seen_rs is None:
                seen_rs = key
            elif key != seen_rs:
                raise dbc.DbcError(f"{name}: layout differs from RattleStatus_0")
            if idx != 0:
                continue
            pre = "RATTLE_L_RATTLE_STATUS"
            w(f"/* RattleStatus_0..7 (0x3C0 + pair): one layout, checked identical */")
        else:
            pre = "RATTLE_L_" + macro(name)
            w(f"/* {name} 0x{m.frame_id:03X}, cycle {cyc} ms */")
            w(f"#define {pre}_ID 0x{m.frame_id:03X}u")
        for s in m.signals:
            w(f"#define {pre}_{macro(s.name)} {sig_init(s)}")
        w("")
    w("/* Every slot in rattle_codec_slot_t order: {name, id, cycle_ms, max_delta, {data IDs, len}} */")
    w("#define RATTLE_L_SLOTS \\")
    w("    { \\")
    w(", \\\n".join(slot_rows) + " \\")
    w("    }")
    w("")
    w("// clang-format on")
    w("")
    w("#endif /* RATTLE_CODEC_LAYOUT_H */")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dbc", default=os.path.join(ROOT, "can-dbc", "rattle.dbc"))
    ap.add_argument("--out", default=os.path.join(ROOT, "lib", "src", "codec_layout.h"))
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    a = ap.parse_args()
    try:
        db = dbc.load(a.dbc)
        text = generate(db, "can-dbc/rattle.dbc")
    except dbc.DbcError as e:
        print(f"dbcgen: {a.dbc}: {e}", file=sys.stderr)
        return 2
    if a.check:
        try:
            with open(a.out, encoding="ascii") as f:
                cur = f.read()
        except OSError as e:
            print(f"dbcgen: {e}", file=sys.stderr)
            return 1
        if cur != text:
            print(f"dbcgen: {a.out} is stale: run python3 tools/dbcgen/dbcgen.py", file=sys.stderr)
            return 1
        print(f"dbcgen: {a.out} matches {a.dbc}")
        return 0
    with open(a.out, "w", encoding="ascii", newline="\n") as f:
        f.write(text)
    print(f"dbcgen: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
