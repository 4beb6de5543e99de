#!/usr/bin/env node
// Third-party cross-check of the bus contract: candied (npm, pinned in package-lock.json) loads
// can-dbc/rattle.dbc and decodes frames written by the C codec (dbc_frames). Fails on any
// disagreement: a signal the C side does not describe, a value outside 0.5 LSB of what the C
// encoder was given, a value different from what the C decoder returned, a not-available code
// where C says valid (or the reverse), a CRC that an independent JS CRC8H2F does not reproduce,
// or metadata (IDs, names, cycle times, E2E data-ID lists) that differs between C and the DBC.
// Usage: node crosscheck.js DBC_FILE DBC_FRAMES_EXE [frames-per-message]
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');

let candied;
try {
  candied = require('candied');
} catch (e) {
  console.error('crosscheck: the npm package candied is not installed in ' + __dirname +
                ': run scripts/deps.sh (or: cd tests/dbc && npm ci)');
  process.exit(1);
}
const [dbcPath, exe, nArg] = process.argv.slice(2);
if (!dbcPath || !exe) {
  console.error('usage: node crosscheck.js DBC_FILE DBC_FRAMES_EXE [frames-per-message]');
  process.exit(2);
}
const version = JSON.parse(fs.readFileSync(path.join(__dirname, 'node_modules', 'candied',
                                                     'package.json'), 'utf8')).version;
const db = new candied.Dbc().load(fs.readFileSync(dbcPath, 'utf8'));
const can = new candied.Can();
can.database = db;

let failures = 0;
function fail(msg) {
  failures++;
  if (failures <= 30) console.error('MISMATCH: ' + msg);
}

const NA_LABELS = new Set(['Missing', 'Invalid', 'NotAvailable']);
function naCode(sig) {
  if (!sig.valueTable) return undefined;
  for (const [raw, label] of sig.valueTable) {
    const phys = raw * sig.factor + sig.offset;
    if (NA_LABELS.has(label) && (phys < sig.min || phys > sig.max)) return Number(raw);
  }
  return undefined;
}

function crc8h2f(bytes) {
  let crc = 0xff;
  for (const b of bytes) {
    crc ^= b;
    for (let i = 0; i < 8; i++) crc = (crc & 0x80) ? ((crc << 1) ^ 0x2f) & 0xff : (crc << 1) & 0xff;
  }
  return crc ^ 0xff;
}

const byId = new Map();
for (const [, m] of db.messages) byId.set(m.id, m);
function attr(m, name) {
  const a = m.attributes.get(name);
  return a ? a.value : undefined;
}

const out = execFileSync(exe, [nArg || '2000'], { maxBuffer: 1 << 30 }).toString().trim().split('\n');
const meta = JSON.parse(out[0]).meta;
if (meta.length !== byId.size) fail(`C knows ${meta.length} messages, the DBC ${byId.size}`);
const dataIds = new Map();
for (const c of meta) {
  const m = byId.get(c.id);
  if (!m) { fail(`C message ${c.name} (ID ${c.id}) is not in the DBC`); continue; }
  if (m.name !== c.name) fail(`ID ${c.id}: C name ${c.name}, DBC ${m.name}`);
  if (m.dlc !== 8) fail(`${m.name}: DLC ${m.dlc}`);
  if (Number(attr(m, 'GenMsgCycleTime')) !== c.cycle_ms)
    fail(`${m.name}: GenMsgCycleTime ${attr(m, 'GenMsgCycleTime')} vs C ${c.cycle_ms}`);
  if (Number(attr(m, 'E2EMaxDeltaCounter')) !== c.max_delta)
    fail(`${m.name}: E2EMaxDeltaCounter ${attr(m, 'E2EMaxDeltaCounter')} vs C ${c.max_delta}`);
  if (attr(m, 'E2EProfile') !== 'AUTOSAR_P02') fail(`${m.name}: E2EProfile ${attr(m, 'E2EProfile')}`);
  const ids = String(attr(m, 'E2EDataIDList')).split(',').map((s) => parseInt(s, 16));
  if (ids.length !== 16 || ids.some((v, i) => v !== c.data_ids[i]))
    fail(`${m.name}: E2EDataIDList ${ids} vs C ${c.data_ids}`);
  if (!m.description || !m.description.includes(ids.map((v) => '0x' + v.toString(16).toUpperCase().padStart(2, '0')).join(',')))
    fail(`${m.name}: the message comment does not list the data IDs`);
  dataIds.set(c.id, ids);
}

let frames = 0, compared = 0, naChecked = 0, satChecked = 0;
let maxDec = 0, maxEnc = 0; // |candied - C decoded| in Q16 LSB, |candied - C input| in wire LSB
for (const line of out.slice(1)) {
  const rec = JSON.parse(line);
  frames++;
  const m = byId.get(rec.id);
  if (!m) { fail(`frame ID ${rec.id} not in the DBC`); continue; }
  const ids = dataIds.get(rec.id);
  const crc = crc8h2f(rec.data.slice(1).concat([ids[rec.data[1] & 15]]));
  if (crc !== rec.data[0]) fail(`${m.name}: CRC ${rec.data[0]} but JS CRC8H2F gives ${crc}`);
  const bound = can.decode(can.createFrame(rec.id, rec.data));
  if (!bound) { fail(`${m.name}: candied did not decode ${rec.data}`); continue; }
  for (const [name] of m.signals) {
    if (!(name in rec.sig)) fail(`${m.name}.${name}: in the DBC but not described by the C side`);
  }
  for (const [name, exp] of Object.entries(rec.sig)) {
    const sig = m.signals.get(name);
    const got = bound.boundSignals.get(name);
    if (!sig || !got) { fail(`${m.name}.${name}: C signal not in the DBC`); continue; }
    compared++;
    const na = naCode(sig);
    if (exp === null) {
      naChecked++;
      if (na === undefined || got.rawValue !== na)
        fail(`${m.name}.${name}: C says not available, candied raw ${got.rawValue} (NA code ${na})`);
      continue;
    }
    if (na !== undefined && got.rawValue === na) {
      fail(`${m.name}.${name}: candied sees the not-available code, C says ${exp.v}`);
      continue;
    }
    const dec = Math.abs(got.value - exp.v) * 65536;
    maxDec = Math.max(maxDec, dec);
    if (dec > 0.5 + 1e-6) fail(`${m.name}.${name}: candied ${got.value}, C decoder ${exp.v}`);
    if (exp.sat) {
      satChecked++;
      const lim = Math.abs(got.value - sig.min) < Math.abs(got.value - sig.max) ? sig.min : sig.max;
      if (Math.abs(got.value - lim) > 1e-9 || (lim === sig.min ? exp.x > sig.min : exp.x < sig.max))
        fail(`${m.name}.${name}: saturated input ${exp.x} decoded by candied as ${got.value}`);
    } else {
      const enc = Math.abs(got.value - exp.x) / sig.factor;
      maxEnc = Math.max(maxEnc, enc);
      if (enc > 0.5 + 1e-6) fail(`${m.name}.${name}: C encoder given ${exp.x}, candied decodes ${got.value}`);
    }
  }
}
// decode_log.js (candump -L log -> JSON through the DBC) must agree with the C side as well.
{
  const os = require('os');
  const recs = out.slice(1).map((l) => JSON.parse(l));
  const log = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'rattle-dbc-')), 'frames.log');
  fs.writeFileSync(log, recs.map((r, i) => `(${1700000000 + i}.000000) vcan0 ` +
    r.id.toString(16).toUpperCase().padStart(3, '0') + '#' +
    r.data.map((b) => b.toString(16).toUpperCase().padStart(2, '0')).join('') + '\n').join(''));
  const dec = execFileSync(process.execPath, [path.join(__dirname, 'decode_log.js'), dbcPath, log],
                           { maxBuffer: 1 << 30 }).toString().trim().split('\n').map((l) => JSON.parse(l));
  if (dec.length !== recs.length) fail(`decode_log.js printed ${dec.length} frames of ${recs.length}`);
  let logChecked = 0;
  for (let i = 0; i < Math.min(dec.length, recs.length); i++) {
    const d = dec[i], r = recs[i];
    if (d.unknown || !d.crc_ok || d.id !== r.id) { fail(`decode_log.js frame ${i}: ${JSON.stringify(d)}`); continue; }
    for (const [name, exp] of Object.entries(r.sig)) {
      const got = d.signals[name];
      logChecked++;
      if (exp === null ? got !== null : (got === null || Math.abs(got - exp.v) * 65536 > 0.5 + 1e-6))
        fail(`decode_log.js ${d.name}.${name}: ${got} vs C ${exp === null ? 'not available' : exp.v}`);
    }
  }
  fs.rmSync(path.dirname(log), { recursive: true });
  console.log(`decode_log.js: ${dec.length} candump -L lines, ${logChecked} signal values agree with the C side`);
}
console.log(`candied ${version}: ${frames} frames of ${byId.size} messages, ${compared} signal values ` +
            `compared (${naChecked} not-available codes, ${satChecked} saturated inputs)`);
console.log(`max |candied - C decoder| = ${maxDec.toFixed(3)} Q16 LSB, ` +
            `max |candied - C encoder input| = ${maxEnc.toFixed(3)} wire LSB`);
if (failures) {
  console.error(`crosscheck: ${failures} disagreements`);
  process.exitCode = 1; // not process.exit(): it would cut piped output short
} else {
  console.log('crosscheck: C codec and candied agree on every signal');
}
