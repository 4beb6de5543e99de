"""Strict parser for the subset of the Vector DBC grammar that can-dbc/rattle.dbc uses.

Sections: VERSION, NS_, BS_, BU_, BO_ / SG_, CM_, BA_DEF_, BA_DEF_DEF_, BA_, VAL_.
It rejects anything else, and checks what cantools checks in strict mode (signals inside the
frame, no overlapping bits) plus the naming limits of Vector tools (identifiers <= 32 chars).
Used by dbcgen.py (C layout header), busload.py (bus load) and the docs table generator.
"""
import re
from fractions import Fraction

_TOKEN = re.compile(r'''
    (?P<ws>\s+)
  | (?P<str>"[^"]*")
  | (?P<num>[-+]?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?)
  | (?P<id>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<punct>[:;|@()\[\],+-])
''', re.VERBOSE)

NS_KEYWORDS = {
    "NS_DESC_", "CM_", "BA_DEF_", "BA_", "VAL_", "CAT_DEF_", "CAT_", "FILTER", "BA_DEF_DEF_",
    "EV_DATA_", "ENVVAR_DATA_", "SGTYPE_", "SGTYPE_VAL_", "BA_DEF_SGTYPE_", "BA_SGTYPE_",
    "SIG_TYPE_REF_", "VAL_TABLE_", "SIG_GROUP_", "SIG_VALTYPE_", "SIGTYPE_VALTYPE_", "BO_TX_BU_",
    "BA_DEF_REL_", "BA_REL_", "BA_DEF_DEF_REL_", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_",
    "SG_MUL_VAL_",
}
SECTION_KEYWORDS = {"VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_",
                    "BA_", "VAL_"}


class DbcError(Exception):
    pass


class Signal:
    def __init__(self, name, start, length, little_endian, signed, factor, offset, minimum,
                 maximum, unit, receivers, line):
        self.name, self.start, self.length = name, start, length
        self.little_endian, self.signed = little_endian, signed
        self.factor_text, self.offset_text = factor, offset
        self.factor, self.offset = Fraction(factor), Fraction(offset)
        self.min_text, self.max_text = minimum, maximum
        self.minimum, self.maximum = Fraction(minimum), Fraction(maximum)
        self.unit, self.receivers, self.line = unit, receivers, line
        self.comment = ""
        self.choices = {}  # raw value -> label

    @property
    def raw_lo(self):
        return -(1 << (self.length - 1)) if self.signed else 0

    @property
    def raw_hi(self):
        return (1 << (self.length - 1)) - 1 if self.signed else (1 << self.length) - 1

    def raw_of(self, phys):
        raw = (Fraction(phys) - self.offset) / self.factor
        if raw.denominator != 1:
            raise DbcError(f"signal {self.name}: {phys} is not a multiple of the factor")
        return int(raw)

    @property
    def raw_min(self):
        return self.raw_of(self.minimum)

    @property
    def raw_max(self):
        return self.raw_of(self.maximum)


class Message:
    def __init__(self, frame_id, name, dlc, sender, line):
        self.frame_id, self.name, self.dlc, self.sender, self.line = frame_id, name, dlc, sender, line
        self.signals = []
        self.comment = ""
        self.attributes = {}

    def signal(self, name):
        for s in self.signals:
            if s.name == name:
                return s
        raise DbcError(f"message {self.name}: no signal {name}")


class Database:
    def __init__(self):
        self.version = None
        self.nodes = []
        self.messages = []
        self.comment = ""
        self.attr_defs = {}      # name -> (object type, value type, args)
        self.attr_defaults = {}
        self.attributes = {}     # network attributes

    def message(self, key):
        for m in self.messages:
            if m.name == key or m.frame_id == key:
                return m
        raise DbcError(f"no message {key}")

    def attr(self, msg, name):
        """Attribute value of a message, falling back to BA_DEF_DEF_."""
        if name in msg.attributes:
            return msg.attributes[name]
        if name in self.attr_defaults:
            return self.attr_defaults[name]
        raise DbcError(f"attribute {name} has no value for {msg.name} and no default")


def _tokenize(text):
    toks = []
    pos, line = 0, 1
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise DbcError(f"line {line}: unexpected character {text[pos]!r}")
        kind = m.lastgroup
        val = m.group(kind)
        if kind != "ws":
            toks.append((kind, val, line))
        line += val.count("\n")
        pos = m.end()
    return toks


class _Parser:
    def __init__(self, text):
        self.toks = _tokenize(text)
        self.i = 0
        self.db = Database()

    def peek(self, k=0):
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else (None, None, self.toks[-1][2] if self.toks else 0)

    def line(self):
        return self.peek()[2]

    def next(self, kind=None, value=None):
        tok = self.peek()
        if tok[0] is None:
            raise DbcError("unexpected end of file")
        if kind and tok[0] != kind:
            raise DbcError(f"line {tok[2]}: expected {kind} {value or ''}, got {tok[1]!r}")
        if value is not None and tok[1] != value:
            raise DbcError(f"line {tok[2]}: expected {value!r}, got {tok[1]!r}")
        self.i += 1
        return tok[1]

    def ident(self):
        name = self.next("id")
        if len(name) > 32:
            raise DbcError(f"line {self.line()}: identifier {name} longer than 32 characters")
        return name

    def string(self):
        s = self.next("str")[1:-1]
        if ";" in s:
            # valid DBC, but some parsers (candied 2.2) split statements on ';' inside strings
            raise DbcError(f"line {self.line()}: keep ';' out of strings (portability)")
        return s

    def integer(self):
        v = self.next("num")
        if not re.fullmatch(r"[-+]?\d+", v):
            raise DbcError(f"line {self.line()}: expected an integer, got {v}")
        return int(v)

    def number(self):
        return self.next("num")

    def parse(self):
        db = self.db
        while self.peek()[0] is not None:
            kind, kw, line = self.peek()
            if kind != "id" or kw not in SECTION_KEYWORDS:
                raise DbcError(f"line {line}: unexpected {kw!r} at top level")
            self.i += 1
            getattr(self, "p_" + kw)()
        return db

    def p_VERSION(self):
        self.db.version = self.string()

    def p_NS_(self):
        self.next("punct", ":")
        while self.peek()[0] == "id" and self.peek()[1] in NS_KEYWORDS:
            self.i += 1

    def p_BS_(self):
        self.next("punct", ":")
        if self.peek()[0] == "num":
            raise DbcError(f"line {self.line()}: BS_ baud rate settings are obsolete; leave empty")

    def p_BU_(self):
        self.next("punct", ":")
        while self.peek()[0] == "id" and self.peek()[1] not in SECTION_KEYWORDS:
            n = self.ident()
            if n in self.db.nodes:
                raise DbcError(f"line {self.line()}: node {n} defined twice")
            self.db.nodes.append(n)

    def p_BO_(self):
        line = self.line()
        fid = self.integer()
        name = self.ident()
        self.next("punct", ":")
        dlc = self.integer()
        sender = self.ident()
        if any(m.frame_id == fid for m in self.db.messages):
            raise DbcError(f"line {line}: message ID {fid} defined twice")
        if any(m.name == name for m in self.db.messages):
            raise DbcError(f"line {line}: message {name} defined twice")
        if fid < 0 or fid > 0x7FF:
            raise DbcError(f"line {line}: {name}: only 11-bit IDs are used on this bus")
        if not 0 <= dlc <= 8:
            raise DbcError(f"line {line}: {name}: DLC {dlc} is not classic CAN")
        if sender != "Vector__XXX" and sender not in self.db.nodes:
            raise DbcError(f"line {line}: {name}: sender {sender} is not in BU_")
        msg = Message(fid, name, dlc, sender, line)
        self.db.messages.append(msg)
        used = [None] * (dlc * 8)
        while self.peek()[0] == "id" and self.peek()[1] == "SG_":
            self.i += 1
            sig = self.signal_def()
            if any(s.name == sig.name for s in msg.signals):
                raise DbcError(f"line {sig.line}: {name}: signal {sig.name} defined twice")
            if not sig.little_endian:
                raise DbcError(f"line {sig.line}: {sig.name}: this bus uses Intel byte order only")
            if sig.length < 1 or sig.start + sig.length > dlc * 8:
                raise DbcError(f"line {sig.line}: {sig.name} does not fit in {dlc} bytes")
            for b in range(sig.start, sig.start + sig.length):
                if used[b] is not None:
                    raise DbcError(f"line {sig.line}: {sig.name} overlaps {used[b]} at bit {b}")
                used[b] = sig.name
            if not (sig.raw_lo <= sig.raw_min <= sig.raw_max <= sig.raw_hi):
                raise DbcError(f"line {sig.line}: {sig.name}: [min|max] outside the raw range")
            msg.signals.append(sig)

    def p_SG_(self):
        raise DbcError(f"line {self.line()}: SG_ outside a BO_")

    def signal_def(self):
        line = self.line()
        name = self.ident()
        if self.peek()[0] == "id":
            raise DbcError(f"line {line}: {name}: multiplexed signals are not used on this bus")
        self.next("punct", ":")
        start = self.integer()
        self.next("punct", "|")
        length = self.integer()
        self.next("punct", "@")
        order = self.integer()
        sign = self.next("punct")
        if order not in (0, 1) or sign not in "+-":
            raise DbcError(f"line {line}: {name}: bad byte order / sign")
        self.next("punct", "(")
        factor = self.number()
        self.next("punct", ",")
        offset = self.number()
        self.next("punct", ")")
        self.next("punct", "[")
        mn = self.number()
        self.next("punct", "|")
        mx = self.number()
        self.next("punct", "]")
        unit = self.string()
        rx = [self.ident()]
        while self.peek()[1] == ",":
            self.i += 1
            rx.append(self.ident())
        for r in rx:
            if r != "Vector__XXX" and r not in self.db.nodes:
                raise DbcError(f"line {line}: {name}: receiver {r} is not in BU_")
        if Fraction(factor) == 0:
            raise DbcError(f"line {line}: {name}: factor 0")
        return Signal(name, start, length, order == 1, sign == "-", factor, offset, mn, mx, unit,
                      rx, line)

    def p_CM_(self):
        kind, val, line = self.peek()
        if kind == "str":
            self.db.comment = self.string()
        else:
            obj = self.next("id")
            if obj == "BU_":
                n = self.ident()
                if n not in self.db.nodes:
                    raise DbcError(f"line {line}: CM_ for unknown node {n}")
                self.string()
            elif obj == "BO_":
                m = self.db.message(self.integer())
                m.comment = self.string()
            elif obj == "SG_":
                m = self.db.message(self.integer())
                s = m.signal(self.ident())
                s.comment = self.string()
            else:
                raise DbcError(f"line {line}: CM_ {obj} not supported")
        self.next("punct", ";")

    def p_BA_DEF_(self):
        line = self.line()
        obj = ""
        if self.peek()[0] == "id":
            obj = self.next("id")
            if obj not in ("BU_", "BO_", "SG_", "EV_"):
                raise DbcError(f"line {line}: BA_DEF_ object type {obj}")
        name = self.string()
        typ = self.next("id")
        args = []
        if typ in ("INT", "HEX"):
            args = [self.integer(), self.integer()]
        elif typ == "FLOAT":
            args = [Fraction(self.number()), Fraction(self.number())]
        elif typ == "ENUM":
            args.append(self.string())
            while self.peek()[1] == ",":
                self.i += 1
                args.append(self.string())
        elif typ != "STRING":
            raise DbcError(f"line {line}: attribute type {typ}")
        self.next("punct", ";")
        if name in self.db.attr_defs:
            raise DbcError(f"line {line}: attribute {name} defined twice")
        self.db.attr_defs[name] = (obj, typ, args)

    def attr_value(self, name, line):
        if name not in self.db.attr_defs:
            raise DbcError(f"line {line}: attribute {name} not defined by BA_DEF_")
        obj, typ, args = self.db.attr_defs[name]
        if typ in ("INT", "HEX"):
            v = self.integer()
            if not args[0] <= v <= args[1]:
                raise DbcError(f"line {line}: {name} = {v} outside [{args[0]}, {args[1]}]")
            return v
        if typ == "FLOAT":
            return Fraction(self.number())
        if typ == "STRING":
            return self.string()
        # ENUM: BA_ gives the index, BA_DEF_DEF_ gives the label
        if self.peek()[0] == "str":
            v = self.string()
            if v not in args:
                raise DbcError(f"line {line}: {name} = {v!r} is not one of {args}")
            return v
        v = self.integer()
        if not 0 <= v < len(args):
            raise DbcError(f"line {line}: {name} index {v} outside the enum")
        return args[v]

    def p_BA_DEF_DEF_(self):
        line = self.line()
        name = self.string()
        self.db.attr_defaults[name] = self.attr_value(name, line)
        self.next("punct", ";")

    def p_BA_(self):
        line = self.line()
        name = self.string()
        if name not in self.db.attr_defs:
            raise DbcError(f"line {line}: attribute {name} not defined by BA_DEF_")
        obj = self.db.attr_defs[name][0]
        if self.peek()[0] == "id":
            kw = self.next("id")
            if kw != obj:
                raise DbcError(f"line {line}: attribute {name} is for {obj or 'the network'}, not {kw}")
            if kw == "BO_":
                m = self.db.message(self.integer())
                m.attributes[name] = self.attr_value(name, line)
            else:
                raise DbcError(f"line {line}: BA_ on {kw} not supported")
        else:
            if obj:
                raise DbcError(f"line {line}: attribute {name} needs a {obj} object")
            self.db.attributes[name] = self.attr_value(name, line)
        self.next("punct", ";")

    def p_VAL_(self):
        line = self.line()
        m = self.db.message(self.integer())
        s = m.signal(self.ident())
        if s.choices:
            raise DbcError(f"line {line}: VAL_ for {m.name}.{s.name} given twice")
        while self.peek()[0] == "num":
            v = self.integer()
            label = self.string()
            if not s.raw_lo <= v <= s.raw_hi:
                raise DbcError(f"line {line}: VAL_ {v} does not fit {s.name}")
            if v in s.choices:
                raise DbcError(f"line {line}: VAL_ {v} twice in {s.name}")
            s.choices[v] = label
        self.next("punct", ";")


def load(path):
    with open(path, encoding="ascii") as f:
        text = f.read()
    return _Parser(text).parse()


NA_LABELS = ("Missing", "Invalid", "NotAvailable")


def na_code(sig):
    """Raw value labelled as not-available (Missing / Invalid / NotAvailable) outside [min|max]."""
    for raw, label in sig.choices.items():
        if label in NA_LABELS and not sig.raw_min <= raw <= sig.raw_max:
            return raw
    return None


def data_id_list(db, msg):
    txt = db.attr(msg, "E2EDataIDList")
    ids = [int(x, 16) for x in txt.split(",")]
    if len(ids) != 16 or any(not 0 <= x <= 255 for x in ids):
        raise DbcError(f"{msg.name}: E2EDataIDList must hold 16 bytes")
    return ids
