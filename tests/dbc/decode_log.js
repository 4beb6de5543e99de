#!/usr/bin/env node
// Decode a candump -L log through can-dbc/rattle.dbc with the third-party parser candied, so
// a test can check that what went over the bus means, per the DBC alone, what a program printed.
// Prints one JSON object per frame:
//   {"t":1700000000.123456,"iface":"vcan0","id":960,"name":"RattleStatus_0","crc_ok":true,
//    "signals":{"RmsLevel":137.5,"Vd":null,...}}
// null = the signal holds its not-available code (VAL_ Missing / Invalid / NotAvailable).
// crc_ok: E2E Profile 2 CRC recomputed in JS from the DBC's E2EDataIDList. Frames whose ID is
// not in the DBC, or whose length differs from the DLC, print {"t":..,"id":..,"unknown":true}.
// Usage: node decode_log.js DBC_FILE LOG_FILE
'use strict';
const fs = require('fs');
let candied;
try {
  candied = require('candied');
} catch (e) {
  console.error('decode_log: the npm package candied is not installed in ' + __dirname +
                ': run scripts/deps.sh (or: cd tests/dbc && npm ci)');
  process.exit(1);
}
const [dbcPath, logPath] = process.argv.slice(2);
if (!dbcPath || !logPath) {
  console.error('usage: node decode_log.js DBC_FILE LOG_FILE');
  process.exit(2);
}
const db = new candied.Dbc().load(fs.readFileSync(dbcPath, 'utf8'));
const can = new candied.Can();
can.database = db;
const byId = new Map();
for (const [, m] of db.messages) byId.set(m.id, m);

function crc8h2f(bytes) {
  let crc = 0xff;
  for (const b of bytes) {
    crc ^= b;
    for (let i = 0; i < 8; i++) crc = (crc & 0x80) ? ((crc << 1) ^ 0x2f) & 0xff : (crc << 1) & 0xff;
  }
  return crc ^ 0xff;
}
const NA = new Set(['Missing', 'Invalid', 'NotAvailable']);
const line_re = /^\((\d+\.\d{6})\) (\S+) ([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]*)(?: [RT])?\s*$/;
let bad = 0;
for (const line of fs.readFileSync(logPath, 'utf8').split('\n')) {
  if (!line.trim()) continue;
  const m = line_re.exec(line);
  if (!m || m[4].length % 2) { bad++; console.error('decode_log: unreadable line: ' + line); continue; }
  const id = parseInt(m[3], 16);
  const data = [];
  for (let i = 0; i < m[4].length; i += 2) data.push(parseInt(m[4].slice(i, i + 2), 16));
  const msg = m[3].length === 3 ? byId.get(id) : undefined;
  const out = { t: Number(m[1]), iface: m[2], id };
  if (!msg || msg.dlc !== data.length) { out.unknown = true; console.log(JSON.stringify(out)); continue; }
  const ids = String(msg.attributes.get('E2EDataIDList').value).split(',').map((s) => parseInt(s, 16));
  out.name = msg.name;
  out.crc_ok = crc8h2f(data.slice(1).concat([ids[data[1] & 15]])) === data[0];
  const bound = can.decode(can.createFrame(id, data));
  out.signals = {};
  for (const [name, sig] of msg.signals) {
    const b = bound.boundSignals.get(name);
    const label = sig.valueTable ? sig.valueTable.get(b.rawValue) : undefined;
    const phys = b.rawValue * sig.factor + sig.offset;
    out.signals[name] = (label && NA.has(label) && (phys < sig.min || phys > sig.max)) ? null : b.value;
  }
  console.log(JSON.stringify(out));
}
process.exitCode = bad ? 1 : 0; // not process.exit(): it would cut piped stdout short
