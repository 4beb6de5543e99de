#!/usr/bin/env python3
"""Checks of the rattlemon end-to-end run (artifacts written by run_e2e.sh inside the VM).

  check_e2e.py faults|link|nominal|interop|memcheck OUT_DIR BUILD_DIR SRC_DIR

Every check prints what it compared and its numbers; any mismatch fails (exit 1). The expected
fault counts come from the injectors (rmon-gen's "expect" line, the shell's shell.json), never
from rattlemon's own output.
"""
import json
import os
import subprocess
import sys

FAILS = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILS.append(what)


def lines(path, typ=None):
    out = []
    with open(path) as f:
        for ln in f:
            ln = ln.strip()
            if not ln.startswith('{'):
                continue
            o = json.loads(ln)
            if typ is None or o.get('type') == typ:
                out.append(o)
    return out


def summary(d):
    s = lines(os.path.join(d, 'rattlemon.json'), 'summary')
    check(len(s) == 1, f'{d}: rattlemon printed its summary (clean exit)')
    rc = open(os.path.join(d, 'rattlemon.rc')).read().strip()
    check(rc == '0', f'{d}: rattlemon exit status {rc} (0 = clean stop on the signal, still running)')
    return s[0]['counters'] if s else {}


def statuses(d):
    return lines(os.path.join(d, 'rattlemon.json'), 'status')


def expect_eq(c, name, want, where):
    got = c.get(name)
    check(got == want, f'{where}: {name} = {got}, injected {want}')


def validity_invariants(st, where):
    """No value is presented as valid when its inputs are not."""
    bad = 0
    for s in st:
        est, pairs = s['est'], s['pairs']
        stale = s['stale']['speed'] or s['stale']['state']
        any_valid = est['valid'] != 0 or any(p['valid'] != 0 for p in pairs)
        if stale and any_valid:
            bad += 1
        if est['state'] != 'valid' and any_valid:
            bad += 1
        for bit, k in ((1, 'omega_m'), (2, 'delta_omega'), (4, 'quality')):
            if ((est['valid'] & bit) != 0) != (est[k] is not None):
                bad += 1
        for p in pairs:
            if (p['valid'] & 1) == 0 and (p['rattle'] is not None or p['class'] is not None):
                bad += 1
            for bit, k in ((2, 'rms_level'), (4, 'index'), (8, 'level_db'), (16, 'v_d')):
                if ((p['valid'] & bit) != 0) != (p[k] is not None):
                    bad += 1
            # the uncertain flag is known exactly when the status and the RMS are valid, and
            # never set without rattle
            if ((p['valid'] & 3) == 3) != (p['uncertain'] is not None):
                bad += 1
            if p['uncertain'] and not p['rattle']:
                bad += 1
    check(bad == 0, f'{where}: {len(st)} status updates, {bad} with a value valid while its '
          'input was stale / the estimator not valid / its bit clear')


def reference(build, src, out):
    """Offline (replay) result of the same library on the simulator's log: the reference."""
    ref = os.path.join(out, 'nominal', 'offline.json')
    mon = os.path.join(build, 'port', 'posix', 'rattlemon')
    with open(ref, 'w') as f:
        subprocess.run([mon, '-r', os.path.join(out, 'nominal', 'sim.log'), '-c',
                        os.path.join(src, 'examples', 'table1.ini'), '--json', '-q'],
                       stdout=f, check=True)
    return lines(ref, 'status')


def valid_values(st):
    """Sequence of distinct published valid values (estimator + every pair), in order."""
    seq = []
    for s in st:
        if s['est']['valid'] != 7 or any(p['valid'] == 0 for p in s['pairs']):
            continue
        # 'periods' counts excitation periods (25 ms): it depends on where the 100 ms cycle
        # samples the estimator, not on the estimate; everything else must be identical.
        est = {k: v for k, v in s['est'].items() if k != 'periods'}
        key = json.dumps({'est': est, 'pairs': s['pairs']}, sort_keys=True)
        if not seq or seq[-1] != key:
            seq.append(key)
    return seq


def steady(st):
    v = [s['pairs'][0]['rms_level'] for s in st if s['pairs'] and s['pairs'][0]['valid'] & 2]
    v.sort()
    return v[len(v) // 2] if v else None, len(v)


def value_bounds(st, ref_level, tol_db, where):
    """Every valid value is within tolerance of the offline reference (no garbage as valid)."""
    n, worst_w, worst_l = 0, 0.0, 0.0
    for s in st:
        e = s['est']
        if e['valid'] & 1:
            worst_w = max(worst_w, abs(e['omega_m'] - 83.78))
        for p in s['pairs']:
            if p['valid'] & 2:
                n += 1
                worst_l = max(worst_l, abs(p['rms_level'] - ref_level))
    check(worst_w <= 0.05, f'{where}: valid omega_m within {worst_w:.3f} rad/s of the '
          'generated 83.78 rad/s (limit 0.05)')
    check(n > 0 and worst_l <= tol_db, f'{where}: {n} valid rms_level values, worst '
          f'{worst_l:.4f} dB from the offline reference {ref_level} dB (limit {tol_db} dB)')


def crc8h2f(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def data_ids(src, msg_id):
    """DataIDList of a message, from its comment in the DBC (independent of the C tables)."""
    for ln in open(os.path.join(src, 'can-dbc', 'rattle.dbc')):
        if ln.startswith(f'CM_ BO_ {msg_id} ') and 'DataIDList:' in ln:
            part = ln.split('DataIDList:')[1].split('(')[0]
            return [int(x, 16) for x in part.replace(' ', '').split(',') if x]
    raise SystemExit(f'no DataIDList for {msg_id} in the DBC')


def max_delta(src, msg_id):
    for ln in open(os.path.join(src, 'can-dbc', 'rattle.dbc')):
        if ln.startswith(f'BA_ "E2EMaxDeltaCounter" BO_ {msg_id} '):
            return int(ln.split()[-1].rstrip(';'))
    raise SystemExit(f'no E2EMaxDeltaCounter for {msg_id} in the DBC')


class SpeedSeq:
    """An independent model of rattle/advanced/speed_seq.h: PinionSpeed frames lost from the 8-bit
    sequence (SpeedSeq:Counter) and the receive time (us) against a reference schedule."""
    LATE, EARLY_US, EARLY_C, EARLY_MAX, DRIFT = 224, 20000, 2, 24, 16384

    def __init__(self, cycle_us):
        self.c = cycle_us
        self.last = self.ideal = self.cand = None
        self.prev_missing = False

    def early(self, dt):
        return min(self.EARLY_US + self.EARLY_C * self.c, self.EARLY_MAX * self.c) + \
            dt // self.DRIFT

    def late(self, dt):
        return self.LATE * self.c + dt // self.DRIFT

    def ambiguous(self, dt):
        return dt >= 1 << 30 or self.early(dt) + self.late(dt) >= 256 * self.c

    def advance(self, d8, dt):
        """the a = d8 + 256 k with a * c in [dt - late, dt + early], else None"""
        lo, hi = max(0, dt - self.late(dt)), dt + self.early(dt)
        for a in range(d8 if d8 else 256, hi // self.c + 257, 256):
            if lo <= a * self.c <= hi:
                return a
        return None

    def take(self, seq, t, a):
        ideal = t
        if self.ideal is not None and a:
            pred = self.ideal + a * self.c + (a * self.c) // 1024
            if t >= pred:
                ideal = pred
        self.last, self.ideal, self.cand = seq, ideal, None

    def check(self, seq, t):
        """-> (status, lost) with status first/ok/lost/repeated/wrong/resync"""
        if self.last is None:
            self.take(seq, t, 0)
            return 'first', 0
        dt = max(0, t - self.ideal)
        if self.ambiguous(dt):
            self.take(seq, t, 0)
            return 'resync', 0
        d8 = (seq - self.last) % 256
        a = self.advance(d8, dt)
        if a is None:
            if d8 == 0 and dt <= self.late(dt):
                return 'repeated', 0
            fits = False
            if self.cand is not None:
                dc, dtc = (seq - self.cand[0]) % 256, max(0, t - self.cand[1])
                fits = dc != 0 and not self.ambiguous(dtc) and self.advance(dc, dtc) is not None
            if not fits and dt <= 256 * self.c:
                self.cand = (seq, t)
                return 'wrong', 0
            self.take(seq, t, 0)
            return 'resync', 0
        self.take(seq, t, a)
        return ('ok', 0) if a == 1 else ('lost', a - 1)


def signal_range(src, msg_id, name):
    """(raw_min, raw_max, raw_na) of a signal, from its SG_ line and VAL_ table in the DBC."""
    lo = hi = na = None
    cur = None
    for ln in open(os.path.join(src, 'can-dbc', 'rattle.dbc')):
        p = ln.split()
        if ln.startswith('BO_ '):
            cur = int(p[1])
        elif cur == msg_id and len(p) > 1 and p[0] == 'SG_' and p[1] == name:
            scale = float(ln.split('(')[1].split(',')[0])
            a, b = ln.split('[')[1].split(']')[0].split('|')
            lo, hi = round(float(a) / scale), round(float(b) / scale)
        if ln.startswith(f'VAL_ {msg_id} {name} '):
            na = int(p[3])
    if lo is None:
        raise SystemExit(f'no signal {name} in message {msg_id} of the DBC')
    return lo, hi, na


def e2e_model(src, candump, cycle_us=3000, used=None):
    """An independent receiver over the frames a candump was delivered (AUTOSAR E2E P2 for
    GearboxState, the 8-bit sequence against the receive time for PinionSpeed, the DBC range of
    OilTemp): what rattlemon, fed the same frames, must have counted. used: a dict that gets the
    receive times (us) of the frames used, per ID (0x0C0, 0x0C1)."""
    exp = {'rx_speed': 0, 'rx_state': 0, 'rej_sequence': 0, 'rej_crc': 0, 'lost_frames': 0,
           'gaps': 0, 'seq_resyncs': 0, 'missing_samples': 0, 'rej_range': 0, 'rej_length': 0,
           'rej_unknown_id': 0, 'resync_times': [], 'rej_seq_speed': 0}
    used = {} if used is None else used
    used.setdefault(0x0C0, [])
    used.setdefault(0x0C1, [])
    speed = SpeedSeq(cycle_us)
    anchor = None  # receive time of the frame the sequence reference was last taken from anew
    cfg = {0x0C0: (data_ids(src, 192), max_delta(src, 192)),
           0x0C1: (data_ids(src, 193), max_delta(src, 193))}
    oil_lo, oil_hi, oil_na = signal_range(src, 193, 'OilTemp')
    last = {}
    for ln in open(candump):
        parts = ln.split()
        if len(parts) < 3 or '#' not in parts[2]:
            continue
        ids, data = parts[2].split('#')
        fid = int(ids, 16)
        if fid & 0x7F0 != 0x0C0:
            continue
        if fid not in cfg:
            exp['rej_unknown_id'] += 1  # in the input block, not defined by the contract
            continue
        b = bytes.fromhex(data)
        dl, md = cfg[fid]
        t_us = int(round(float(parts[0].strip('()')) * 1e6))
        if len(b) != 8:
            exp['rej_length'] += 1  # a length fault, not a CRC fault
            continue
        if crc8h2f(b[1:] + bytes([dl[b[1] & 15]])) != b[0]:
            exp['rej_crc'] += 1
            continue
        c = b[1] & 15
        if fid == 0x0C0:
            st, lost = speed.check(b[1], t_us)
            anchor = t_us if st == 'first' else anchor
            if st in ('repeated', 'wrong'):
                exp['rej_sequence'] += 1
                exp['rej_seq_speed'] += 1
                continue
            if st == 'lost':
                exp['lost_frames'] += lost
                exp['gaps'] += 1
            if st == 'resync':
                exp['seq_resyncs'] += 1
                exp['gaps'] += 1
                exp['resync_times'].append((anchor, t_us))
                anchor = t_us
            for i in range(3):  # runs of missing samples are gap events
                miss = b[2 + 2 * i:4 + 2 * i] == b'\xff\xff'
                exp['missing_samples'] += miss
                if miss and not speed.prev_missing:
                    exp['gaps'] += 1
                speed.prev_missing = miss
            exp['rx_speed'] += 1
            used[fid].append(t_us)
            continue
        if fid not in last:
            status = 'initial'
        else:
            delta = (c - last[fid]) % 16
            status = ('repeated' if delta == 0 else 'ok' if delta == 1 else
                      'lost' if delta <= md else 'wrong')
            if status == 'lost' and fid == 0x0C0:
                exp['lost_frames'] += delta - 1
                exp['gaps'] += 1
        if status in ('repeated', 'wrong'):
            exp['rej_sequence'] += 1
            if status == 'wrong':
                last[fid] = c
                if fid == 0x0C0:
                    exp['gaps'] += 1
            continue
        last[fid] = c
        oil = int.from_bytes(b[2:4], 'little', signed=True)
        if oil != oil_na and not oil_lo <= oil <= oil_hi:
            exp['rej_range'] += 1  # its counter was consumed (above), the frame is not used
            continue
        exp['rx_state'] += 1
        used[fid].append(t_us)
    return exp


def faults(out, build, src):
    d = os.path.join(out, 'faults')
    c = summary(d)
    g = lines(os.path.join(d, 'gen.json'), 'expect')[0]
    sh = lines(os.path.join(d, 'shell.json'), 'shell')[0]
    ids = data_ids(src, 192)
    for fr in sh['crc_frames']:
        b = bytes.fromhex(fr.split('#')[1])
        good = crc8h2f(b[1:] + bytes([ids[b[1] & 15]]))
        check(good != b[0], f'shell frame {fr}: CRC byte {b[0]:#04x}, CRC8H2F gives {good:#04x} '
              '(a CRC fault)')
    where = 'faults'
    expect_eq(c, 'rej_crc', g['rej_crc'] + sh['rej_crc'], where)
    expect_eq(c, 'rej_sequence', g['rej_sequence'], where)
    expect_eq(c, 'rej_length', g['rej_length'] + sh['rej_length'], where)
    expect_eq(c, 'rej_unknown_id', g['rej_unknown_id'] + sh['rej_unknown_id'], where)
    expect_eq(c, 'rej_range', g['rej_range'], where)
    expect_eq(c, 'lost_frames', g['lost_frames'], where)
    expect_eq(c, 'gaps', g['gaps'], where)
    expect_eq(c, 'seq_resyncs', g['seq_resyncs'], where)
    expect_eq(c, 'missing_samples', g['missing_samples'], where)
    expect_eq(c, 'err_frames', g['err_frames'], where)
    expect_eq(c, 'err_ctrl', g['err_frames'], where)
    # pause 1800 ms: PinionSpeed stale (1000 ms); pause 3500 ms: both (GearboxState 2500 ms)
    expect_eq(c, 'stale_speed', 2, where)
    expect_eq(c, 'stale_state', 1, where)
    for k in ('kernel_drops', 'rx_foreign', 'link_down', 'link_gone', 'reopened'):
        expect_eq(c, k, 0, where)
    print(f'     generator: {g["sent_speed"]} PinionSpeed sent, worst lateness '
          f'{g.get("max_late_ms")} ms; foreign frames (must not count) {sh["foreign"]}')
    st = statuses(d)
    validity_invariants(st, where)
    seqs = [s['seq'] for s in st]
    check(seqs == list(range(1, len(seqs) + 1)) and c.get('ticks') == len(seqs),
          f'{where}: {len(seqs)} consecutive status updates (published through every fault)')
    ref = reference(build, src, out)
    lvl, _ = steady(ref)
    value_bounds(st, lvl, 0.0625, where)
    check(any(s['est']['valid'] == 7 for s in st[-5:]),
          f'{where}: valid again at the end (after the last fault)')


def link(out, build, src):
    d = os.path.join(out, 'link')
    c = summary(d)
    g = lines(os.path.join(d, 'gen.json'), 'expect')[0]
    where = 'link'
    expect_eq(c, 'link_down', 1, where)
    expect_eq(c, 'link_gone', 1, where)
    expect_eq(c, 'reopened', 1, where)
    for k in ('rej_length', 'rej_unknown_id', 'rej_range', 'kernel_drops'):
        expect_eq(c, k, 0, where)
    # down 3 s and removed 3 s: both inputs time out (1000 / 2500 ms) once per outage. The
    # generator stops first, then rattlemon: in a slow VM that can take longer than a timeout,
    # so the end of the input may also be stale: from the recording's last frame and rattlemon's
    # stop time (cycle 100 ms: between timeout and timeout + 150 ms either count is right).
    import datetime
    stop = None
    for ln in open(os.path.join(d, 'rattlemon.log')):
        if ' stop ' in ln:
            stop = datetime.datetime.strptime(ln.split()[0], '%Y-%m-%dT%H:%M:%S.%fZ').replace(
                tzinfo=datetime.timezone.utc).timestamp()
    last = {}
    for ln in open(os.path.join(d, 'bus.candump')):
        p = ln.split()
        if len(p) >= 3:
            last[p[2][:3]] = float(p[0].strip('()'))
    for name, fid, to in (('stale_speed', '0C0', 1.0), ('stale_state', '0C1', 2.5)):
        gap = stop - last.get(fid, stop) if stop else 0.0
        allowed = [2] if gap < to else [3] if gap > to + 0.15 else [2, 3]
        check(c.get(name) in allowed, f'{where}: {name} = {c.get(name)}, injected 2 outages '
              f'(+1 if the input ended more than {to} s before rattlemon stopped: '
              f'{gap:.2f} s) -> {allowed}')
    # Frames that were in flight while the link changed can be dropped by the kernel after the
    # sender's send() succeeded (a frame echoed after the device stopped running is dropped in
    # enqueue_to_backlog), so the generator cannot know them: candump, another receiver on the
    # same bus, recorded what was delivered, and an independent E2E receiver over that recording
    # gives the counts rattlemon must have.
    exp = e2e_model(src, os.path.join(d, 'bus.candump'))
    for k in ('rx_speed', 'rx_state', 'rej_sequence', 'rej_crc', 'lost_frames', 'gaps',
              'seq_resyncs'):
        expect_eq(c, k, exp[k], where + ' (E2E model over candump)')
    check(g['reopened'] == 1, f'{where}: the generator re-opened its socket too')
    st = statuses(d)
    validity_invariants(st, where)
    add = float([ln.split()[1] for ln in open(os.path.join(d, 'events'))
                 if ln.startswith('add ')][0])
    after = [s for s in st if s['t'] > add and s['est']['valid'] == 7 and
             all(p['valid'] == 31 for p in s['pairs'])]
    check(len(after) > 0, f'{where}: valid again after the interface came back '
          f'({len(after)} fully valid updates after the re-creation)')
    print(f'     tx_errors (status frames that could not be sent while down/removed) '
          f'{c.get("tx_errors")}')


def nominal(out, build, src):
    d = os.path.join(out, 'nominal')
    c = summary(d)
    source = open(os.path.join(d, 'source')).read().strip()
    n_speed = sum(1 for ln in open(os.path.join(d, 'sim.log')) if ' 0C0#' in ln)
    where = f'nominal ({source})'
    check(c.get('rx_speed') == n_speed, f'{where}: {c.get("rx_speed")} PinionSpeed used of '
          f'{n_speed} in the simulator log')
    for k in ('rej_crc', 'rej_sequence', 'rej_length', 'rej_unknown_id', 'rej_range',
              'lost_frames', 'kernel_drops'):
        expect_eq(c, k, 0, where)
    live = statuses(d)
    validity_invariants(live, where)
    ref = reference(build, src, out)
    lref, nref = steady(ref)
    llive, nlive = steady(live)
    # Tolerance: the live run and the replay feed the same frames to the same library, so the
    # published values are identical; the only difference is where the 100 ms cycle samples the
    # estimator's outputs. Documented tolerance: 1 wire LSB of RmsLevel (0.0625 dB).
    check(llive is not None and lref is not None and abs(llive - lref) <= 0.0625,
          f'{where}: steady rms_level live {llive} dB ({nlive} updates) vs offline replay '
          f'{lref} dB ({nref} updates), tolerance 0.0625 dB')
    sl, so = valid_values(live), valid_values(ref)
    ok = all(v in so for v in sl)
    check(ok and len(sl) > 0, f'{where}: every distinct valid update published live '
          f'({len(sl)}) is one the offline replay published ({len(so)})')
    p = os.path.join(out, 'player')
    pc = summary(p)
    check(pc.get('rx_speed') == n_speed, f'canplayer: rattlemon used {pc.get("rx_speed")} of '
          f'{n_speed} PinionSpeed replayed')
    pl = statuses(p)
    validity_invariants(pl, 'canplayer')
    lpl, npl = steady(pl)
    check(lpl is not None and abs(lpl - llive) <= 0.0625,
          f'canplayer replay of the simulator log: steady rms_level {lpl} dB ({npl} updates) '
          f'vs live {llive} dB')
    sp = valid_values(pl)
    check(all(v in so for v in sp) and len(sp) > 0,
          f'canplayer: every distinct valid update ({len(sp)}) equals one of the live/offline '
          'results')
    print('     steady state (offline): ' + json.dumps(ref[-1]['pairs'][0]))


def interop(out, build, src):
    d = os.path.join(out, 'nominal')
    live = statuses(d)
    dec = os.path.join(build, 'tests', 'e2e', 'rmon-decode')
    ini = os.path.join(src, 'examples', 'table1.ini')
    r = subprocess.run([dec, '-c', ini, os.path.join(d, 'bus.candump')], capture_output=True,
                       text=True, check=True)
    objs = [json.loads(x) for x in r.stdout.splitlines() if x.startswith('{')]
    decoded = [o for o in objs if o['type'] == 'decoded']
    summ = [o for o in objs if o['type'] == 'decode_summary'][0]
    check(summ['e2e_errors'] == 0 and summ['incomplete'] == 0,
          f'candump of rattlemon output: {summ["frames"]} frames, E2E errors '
          f'{summ["e2e_errors"]}, incomplete updates {summ["incomplete"]}')
    check(len(decoded) == len(live), f'candump: {len(decoded)} updates on the bus, rattlemon '
          f'printed {len(live)}')
    same = sum(1 for a, b in zip(decoded, live)
               if a['est'] == b['est'] and a['pairs'] == b['pairs'])
    check(same == len(live) and len(live) > 0, f'codec decode of the candump equals what '
          f'rattlemon printed in {same} of {len(live)} updates')
    # cycle times on the bus (GenMsgCycleTime): median spacing of each message in the candump
    times = {}
    for ln in open(os.path.join(d, 'bus.candump')):
        p = ln.split()
        if len(p) >= 3 and p[2][:3] in ('3B0', '3B1', '3C0'):
            times.setdefault(p[2][:3], []).append(float(p[0].strip('()')))
    for fid, want in (('3B0', 0.1), ('3C0', 0.1), ('3B1', 1.0)):
        t = times.get(fid, [])
        dt = sorted(b - a for a, b in zip(t, t[1:]))
        med = dt[len(dt) // 2] if dt else 0.0
        check(abs(med - want) <= 0.005, f'cycle of 0x{fid} on the bus: median {med * 1000:.1f} ms '
              f'over {len(dt)} intervals (DBC {want * 1000:.0f} ms, limit 5 ms)')
    js = os.path.join(src, 'tests', 'e2e', 'candied_decode.js')
    r = subprocess.run(['node', js, os.path.join(src, 'can-dbc', 'rattle.dbc'),
                        os.path.join(d, 'bus.candump'), str(len(live[0]['pairs']))],
                       capture_output=True, text=True)
    check(r.returncode == 0, f'candied (npm DBC parser) decoded the candump: {r.stderr.strip()}')
    cd = [json.loads(x) for x in r.stdout.splitlines() if x.startswith('{')]
    check(len(cd) == len(live), f'candied: {len(cd)} updates, rattlemon printed {len(live)}')
    worst = 0.0
    bad = 0
    for a, b in zip(cd, live):
        for k in ('omega_m', 'delta_omega', 'quality'):
            x, y = a['est'][k], b['est'][k]
            if (x is None) != (y is None):
                bad += 1
            elif x is not None:
                worst = max(worst, abs(x - y))
        if a['est']['state'] != b['est']['state']:
            bad += 1
        for pa, pb in zip(a['pairs'], b['pairs']):
            for k in ('rattle', 'class', 'uncertain'):
                if pa[k] != pb[k]:
                    bad += 1
            for k in ('rms_level', 'index', 'level_db', 'v_d'):
                x, y = pa[k], pb[k]
                if (x is None) != (y is None):
                    bad += 1
                elif x is not None:
                    worst = max(worst, abs(x - y))
    # rattlemon prints each value with its DBC factor's decimals (docs/daemon.md): the wire value
    # itself, equal to candied's raw x factor up to the float rounding of that product
    check(bad == 0 and worst <= 1e-9, f'candied decode vs rattlemon output: {bad} mismatches, '
          f'max |difference| {worst:.2e} (limit 1e-9)')


def memcheck(out, build, src):
    """rattlemon live under valgrind memcheck: no error, no leak, faults counted as injected."""
    d = os.path.join(out, 'memcheck')
    c = summary(d)
    vg = open(os.path.join(d, 'valgrind.txt')).read()
    errs = [ln for ln in vg.splitlines() if 'ERROR SUMMARY:' in ln]
    check(len(errs) == 1 and ' 0 errors from 0 contexts' in errs[0],
          f'memcheck: {errs[0].split("==", 2)[-1].strip() if errs else "no ERROR SUMMARY line"}')
    check('All heap blocks were freed' in vg or 'definitely lost: 0 bytes' in vg,
          'memcheck: no leaked heap block (full leak check)')
    g = lines(os.path.join(d, 'gen.json'), 'expect')[0]
    where = 'memcheck'
    for k in ('rej_crc', 'rej_sequence', 'rej_length', 'rej_unknown_id', 'rej_range',
              'lost_frames', 'gaps', 'seq_resyncs', 'missing_samples', 'err_frames'):
        expect_eq(c, k, g[k], where)
    expect_eq(c, 'kernel_drops', 0, where)
    check(c.get('rx_frames') == g['sent_total'],
          f'{where}: rattlemon received {c.get("rx_frames")} frames, rmon-gen sent {g["sent_total"]}')
    st = statuses(d)
    check(len(st) > 0 and any(s['est']['valid'] == 7 for s in st),
          f'{where}: {len(st)} status updates published, the estimate valid in some')
    validity_invariants(st, where)


def silences(times_us, timeout_us):
    """Timeouts of an input over the receive times of its used frames: every silence longer
    than the timeout (rattlemon checks at every frame and every cycle, so it sees each one)."""
    return sum(1 for a, b in zip(times_us, times_us[1:]) if b - a > timeout_us)


def stall_cover(stalls, a, b):
    """Seconds of [a, b] covered by measured stalls ((due, woke) intervals, merged)."""
    cut = sorted((max(a, s), min(b, e)) for s, e in stalls if e > a and s < b)
    total, end = 0.0, a
    for s, e in cut:
        s = max(s, end)
        if e > s:
            total += e - s
            end = e
    return total


def soak(out, build, src):
    """Soak of the live path (soak.sh): every counter equals what the bus delivered (an
    independent model over the recording) and what was injected, RSS and open fds flat, no
    status update late by more than one period unless a stall of the VM, measured apart from
    rattlemon (vm-stall), covers it. Prints the figures."""
    d = os.path.join(out, 'soak')
    c = summary(d)
    g = lines(os.path.join(d, 'gen.json'), 'expect')[0]
    dur, seed = open(os.path.join(d, 'params')).read().split()
    where = f'soak {dur} s (seed {seed})'
    speed_to, state_to = 1.0, 5.0  # soak.sh: --speed-timeout 1000 --state-timeout 5000
    # 1. Exact: rattlemon against an independent receiver over what the bus delivered (its
    # frames and their kernel receive times, the same stamps rattlemon's socket got). Timing
    # cannot excuse a difference here: the same frames at the same times give the same counts.
    used = {}
    exp = e2e_model(src, os.path.join(d, 'bus.candump'), cycle_us=1000, used=used)
    for k in ('rx_speed', 'rx_state', 'rej_sequence', 'rej_crc', 'rej_length', 'rej_unknown_id',
              'rej_range', 'lost_frames', 'gaps', 'seq_resyncs', 'missing_samples'):
        expect_eq(c, k, exp[k], where + ' (model over the recording)')
    # stale: every silence between used frames longer than the timeout, and the end of the
    # input if rattlemon ran on past the timeout (from its last update; within 0.2 s of the
    # timeout either count is right: the update is stamped after its cycle ran)
    st = statuses(d)
    t_end = st[-1]['t'] if st else 0.0
    for name, fid, to in (('stale_speed', 0x0C0, speed_to), ('stale_state', 0x0C1, state_to)):
        n = silences(used[fid], int(to * 1e6))
        tail = t_end - used[fid][-1] * 1e-6 if used[fid] else 0.0
        allowed = [n] if tail <= to else [n + 1] if tail > to + 0.2 else [n, n + 1]
        check(c.get(name) in allowed, f'{where} (silences > {to:g} s between used frames in the '
              f'recording: {n}, input ended {tail:.2f} s before the last update): {name} = '
              f'{c.get(name)}, expected {allowed}')
    # 2. Injected: what the generator did, against what the bus delivered.
    for k in ('rej_crc', 'rej_length', 'rej_unknown_id', 'rej_range', 'missing_samples'):
        check(exp[k] == g[k], f'{where} (generator): {k}: injected {g[k]}, on the bus {exp[k]}')
    expect_eq(c, 'err_frames', g['err_frames'], where + ' (generator)')
    ev = [ln.split() for ln in open(os.path.join(d, 'events'))]
    kinds = [e[0] for e in ev]
    expect_eq(c, 'link_down', kinds.count('down'), where + ' (events)')
    expect_eq(c, 'link_gone', kinds.count('del'), where + ' (events)')
    expect_eq(c, 'reopened', kinds.count('add'), where + ' (events)')
    check(g['reopened'] == kinds.count('add'), f'{where}: the generator re-opened its socket '
          f'{g["reopened"]} times for {kinds.count("add")} re-creations')
    # Lost PinionSpeed frames. The sequence counts frame cycles, so every cycle without a frame
    # on the bus is a lost frame for the receiver: the generator's skipped frames (bursts,
    # pauses), the cycles it was too late for (--skip-late 20: a real-time sender does not send
    # its backlog late), the frames it could not send (link down, removed) and frames the
    # kernel dropped in flight at a link change (sent, not in the recording). Between its first
    # and its last frame sent the generator counts span cycles; the receiver used rx_speed
    # frames of them: without a resync the difference must be lost_frames exactly. At a resync
    # (a frame beyond the window: a stalled sender) the losses there are unknown, by design.
    span = g['last_cycle'] - g['first_cycle'] + 1
    injected = span - exp['rx_speed']
    regular = exp['rx_speed'] + exp['rej_seq_speed'] - g['rej_sequence']  # repeats excluded
    skipped = g.get('late_skipped', 0)
    parts = (f'{span} cycles from the first to the last frame sent - {exp["rx_speed"]} used; '
             f'generator: {g["lost_frames"]} skipped (bursts, pauses and {skipped} cycles more '
             f'than 20 ms late), {g["unsent_down"]} + {g["unsent_gone"]} not sent while down / '
             f'removed, {g["sent_speed"] - regular} dropped in flight')
    if exp['seq_resyncs'] == 0:
        check(c.get('lost_frames') == injected, f'{where} (generator): lost_frames = '
              f'{c.get("lost_frames")}, injected {injected} ({parts})')
    else:
        # A resync is the machine's doing only where the sender was measured late enough for
        # its frames to leave the window (224 cycles late .. 20 ms + 2 cycles = 22 ms early at
        # 1 ms) since the sequence reference was last taken anew (the stream's first frame or
        # the previous resync): the reference is the earliest receive time consistent with the
        # sequence, so one taken at a frame sent more than 22 ms late makes the on-time frames
        # after it look early (docs/hardening.md). Measured by the generator after each send()
        # (--late-log: episodes of frames sent more than 20 ms behind schedule, worst lateness).
        gl = [(o['t'], o['end'], o['ms']) for o in lines(os.path.join(d, 'gen_late.json'),
                                                          'gen_late') if o['ms'] > 22.0]
        gs = lines(os.path.join(d, 'gen_late.json'), 'gen_late_summary')
        check(len(gs) == 1 and gs[0]['dropped'] == 0, f'{where}: the generator kept every '
              f'lateness episode ({gs[0] if gs else "no summary"})')
        unexpl = [t * 1e-6 for a, t in exp['resync_times']
                  if not any(s - 0.01 <= t * 1e-6 and a * 1e-6 <= e + 0.3 for s, e, _ in gl)]
        unknown = injected - (c.get('lost_frames') or 0)
        check(unknown >= 0 and not unexpl,
              f'{where} (generator): lost_frames {c.get("lost_frames")} counted, injected '
              f'{injected}: {unknown} lost in {exp["seq_resyncs"]} resyncs (counts there unknown, '
              f'by design), {exp["seq_resyncs"] - len(unexpl)} of them where the generator was '
              f'measured > 22 ms behind its schedule ({len(gl)} such episodes, worst '
              f'{max((m for _, _, m in gl), default=0):.0f} ms), {len(unexpl)} not'
              + (f' (at {", ".join(f"{t:.3f}" for t in unexpl[:5])})' if unexpl else ''))
    for k in ('kernel_drops', 'malformed_lines'):
        expect_eq(c, k, 0, where)
    # 3. Resources.
    res = [ln.split() for ln in open(os.path.join(d, 'resources')) if len(ln.split()) == 3]
    t_res = [float(r[0]) for r in res]
    rss = [int(r[1]) for r in res]
    fds = [int(r[2]) for r in res]
    i10 = next((i for i, t in enumerate(t_res) if t - t_res[0] >= 10.0), len(rss) - 1)
    warm = rss[i10]
    check(max(rss[i10:]) - warm <= 256 and len(rss) >= int(dur) // 5 and
          t_res[-1] - t_res[0] >= 0.8 * int(dur),
          f'{where}: RSS flat: {warm} kB after 10 s, max {max(rss)} kB, last {rss[-1]} kB '
          f'({len(rss)} samples over {t_res[-1] - t_res[0]:.0f} s; limit +256 kB)')
    check(max(fds) - min(fds) <= 1 and fds[-1] == fds[0],
          f'{where}: open fds flat: first {fds[0]}, min {min(fds)}, max {max(fds)}, last {fds[-1]}')
    validity_invariants(st, where)
    # 4. Timing. An update is late by more than one period when the interval since the one
    # before exceeds two periods (200 ms): measured between consecutive status lines, stamped
    # (CLOCK_REALTIME) when rattlemon wrote them. An interval is explained by the machine if
    # stalls measured by vm-stall (a process that only sleeps and wakes, on any CPU of the VM)
    # cover enough of it that without them it would be <= 200 ms; every other one fails.
    stalls, probes = [], []
    for o in lines(os.path.join(d, 'stalls.json')):
        if o['type'] == 'stall':
            stalls.append((o['due'], o['woke']))
        else:
            probes.append(o)
    ts = [s['t'] for s in st]
    late, unexplained = [], []
    for a, b in zip(ts, ts[1:]):
        if b - a > 0.2:
            cov = stall_cover(stalls, a, b)
            late.append((a, b, cov))
            if b - a - cov > 0.2:
                unexplained.append((a, b, cov))
    worst = max((b - a for a, b in zip(ts, ts[1:])), default=0.0)
    pr = ', '.join(f'CPU {p["cpu"]}: {p["wakeups"]} wake-ups, {p["stalls"]} late >= '
                   f'{p["min_us"] / 1000:g} ms, worst {p["late_max_ms"]:.1f} ms, '
                   f'{p["stalled_ms"] / 1000:.2f} s in all' for p in probes)
    print(f'     VM stalls measured by vm-stall (period {probes[0]["period_us"] if probes else "?"}'
          f' us): {pr}')
    check(len(probes) > 0 and all(p['lost'] == 0 for p in probes),
          f'{where}: vm-stall measured every CPU ({len(probes)}), no stall record lost')
    check(not unexplained, f'{where}: {len(st)} updates, largest interval {worst * 1000:.1f} ms; '
          f'{len(late)} intervals > 200 ms, {len(late) - len(unexplained)} covered by a measured '
          f'VM stall, {len(unexplained)} not (one period late at most: <= 200 ms without the '
          'stalls)')
    for a, b, cov in unexplained[:10]:
        print(f'     not explained: {b - a:.3f} s between updates at {a:.3f} and {b:.3f}, '
              f'stalls cover {cov:.3f} s of it')
    # rattlemon's own view of its lateness: zero unless some interval was late
    for k in ('tick_overruns', 'late_updates'):
        if late:
            print(f'     {k} {c.get(k)} (rattlemon\'s count; the intervals above say whether '
                  'the machine explains them)')
        else:
            expect_eq(c, k, 0, where + ' (no interval > 200 ms)')
    gen_late = f'generator late > 10 ms: {g.get("late")}, worst {g.get("max_late_ms")} ms'
    print(f'     injected: {len(open(os.path.join(d, "faults")).read().split())} generator '
          f'faults, {len(ev) // 2} link events; counters: lost_frames {c.get("lost_frames")}, '
          f'gaps {c.get("gaps")}, seq_resyncs {c.get("seq_resyncs")}, rej_crc {c.get("rej_crc")}, '
          f'rej_sequence {c.get("rej_sequence")}, rej_length {c.get("rej_length")}, '
          f'rej_unknown_id {c.get("rej_unknown_id")}, rej_range {c.get("rej_range")}, '
          f'missing_samples {c.get("missing_samples")}, err_frames {c.get("err_frames")}, '
          f'stale_speed {c.get("stale_speed")}, stale_state {c.get("stale_state")}, '
          f'link_down {c.get("link_down")}, link_gone {c.get("link_gone")}, '
          f'reopened {c.get("reopened")}, rx_speed {c.get("rx_speed")}, '
          f'rx_state {c.get("rx_state")}, ticks {c.get("ticks")}, tick_overruns '
          f'{c.get("tick_overruns")}, late_updates {c.get("late_updates")}; {gen_late}; '
          f'generator: {g.get("lost_frames")} frames skipped (bursts, pauses), '
          f'{g.get("unsent_down")} + {g.get("unsent_gone")} not sent (link down, removed), '
          f'{g.get("rej_sequence")} repeats')


def main():
    what, out, build, src = sys.argv[1:5]
    rc_file = os.path.join(out, 'run.rc')
    if not os.path.exists(rc_file):
        print(f'FAIL the VM run left no results in {out} (see the e2e_vm_run test output)')
        return 1
    {'faults': faults, 'link': link, 'nominal': nominal, 'interop': interop,
     'memcheck': memcheck, 'soak': soak}[what](out, build, src)
    print(f'{what}: {len(FAILS)} failure(s)')
    return 1 if FAILS else 0


if __name__ == '__main__':
    sys.exit(main())
