#!/usr/bin/env node
// Decode rattlemon's output frames in a candump -L log with the third-party DBC parser candied
// (npm, installed in tests/dbc by scripts/deps.sh) and can-dbc/rattle.dbc, independently of the
// C codec. Prints one JSON line per status update (EstimatorStatus then RattleStatus_0..n-1):
//   {"est":{"state":"valid","omega_m":83.78,...},"pairs":[{"rattle":true,"class":"double",...}]}
// A not-available code prints as null. Usage: node candied_decode.js DBC LOG N_PAIRS
'use strict';
const fs = require('fs');
const path = require('path');
let candied;
try {
  candied = require(path.join(__dirname, '..', 'dbc', 'node_modules', 'candied'));
} catch (e) {
  console.error('candied_decode: candied is not installed in tests/dbc: run scripts/deps.sh');
  process.exit(1);
}
const [dbcPath, logPath, nArg] = process.argv.slice(2);
const nPairs = Number(nArg);
const db = new candied.Dbc().load(fs.readFileSync(dbcPath, 'utf8'));
const can = new candied.Can();
can.database = db;

const NA = new Set(['NotAvailable']);
function val(bound, msg, name) {
  const b = bound.boundSignals.get(name);
  const sig = msg.signals.get(name);
  if (sig.valueTable) {
    for (const [raw, label] of sig.valueTable) {
      if (NA.has(label) && Number(raw) === b.rawValue) return null;
    }
  }
  return b.value;
}
const byId = new Map();
for (const [, m] of db.messages) byId.set(m.id, m);
const STATE = ['settling', 'valid', 'gap', 'implausible'];
const CLASS = ['none', 'single', 'double', null];

let cur = null;
let updates = 0;
for (const line of fs.readFileSync(logPath, 'utf8').split('\n')) {
  const m = /^\((\d+)\.(\d+)\)\s+\S+\s+([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)/.exec(line);
  if (!m) continue;
  const id = parseInt(m[3], 16);
  if (id !== 0x3b0 && !(id >= 0x3c0 && id < 0x3c0 + 8)) continue;
  const data = [];
  for (let i = 0; i < m[4].length; i += 2) data.push(parseInt(m[4].substr(i, 2), 16));
  const msg = byId.get(id);
  const bound = can.decode(can.createFrame(id, data));
  if (!bound) { console.error(`candied_decode: cannot decode ${line}`); process.exit(1); }
  if (id === 0x3b0) {
    cur = { est: {
      state: STATE[val(bound, msg, 'EstState')],
      omega_m: val(bound, msg, 'OmegaM'), delta_omega: val(bound, msg, 'DeltaOmega'),
      quality: val(bound, msg, 'Quality'), periods: val(bound, msg, 'Periods') }, pairs: [] };
    continue;
  }
  if (!cur || id - 0x3c0 !== cur.pairs.length) { cur = null; continue; }
  const valid = val(bound, msg, 'StatusValid') === 1;
  cur.pairs.push({
    pair: id - 0x3c0,
    rattle: valid ? val(bound, msg, 'RattleFlag') === 1 : null,
    class: valid ? CLASS[val(bound, msg, 'ImpactClass')] : null,
    rms_level: val(bound, msg, 'RmsLevel'), index: val(bound, msg, 'Index'),
    level_db: val(bound, msg, 'LevelDb'), v_d: val(bound, msg, 'Vd'),
    // the DBC: Uncertain qualifies a valid status with a valid RmsLevel (else unknown, null)
    uncertain: valid && val(bound, msg, 'RmsLevel') !== null ? val(bound, msg, 'Uncertain') === 1
                                                             : null });
  if (cur.pairs.length === nPairs) {
    console.log(JSON.stringify(cur));
    updates++;
    cur = null;
  }
}
console.error(`candied_decode: ${updates} updates`);
