#!/usr/bin/python3
"""rattle-analyze against the independent generator (gen_signals.py): every VALID update's
omega_m and delta_omega against the analytic truth, per case, and the harmonics flag.

usage: check_independent.py RATTLE_ANALYZE TABLE1_INI WORKDIR

Truth (docs/estimator.md, docs/tooth-wheel.md):
- speed samples: omega_m is the mean of omega(t) over the output window with the window's own
  linear edges (the period before it rising 0 -> 1 by its phase, the last falling 1 -> 0); the
  periods are those of the phase n_o * integral of the mean from the first sample (the first
  cylinders + 1 periods at the first sample's speed: the estimator starts its phase there and
  its tracker has no cycle mean before they have closed); settling 3 cycles, then windows of
  W = max(2, ceil(avg_periods / cylinders)) cycles. An update carries the output of the last
  window closed before it: the truth is that window, or the one before when it explains the
  printed value better by more than half its 0.01 rad/s step (a window that closed within a
  frame of the update; their means differ by the ramp over a window, 1 rad/s at 3 rad/s^2 and
  800 rpm, so the choice hides no error of the budget's size).
- tooth edges: omega_m of a window of two blocks of two revolutions between two edges of tooth 0
  is 8 pi / (their true time difference), exact whatever the pitch errors and the runout (same
  tooth, four revolutions); blocks from the sync, each window published when the next block has
  closed; again the nearer of the last two published windows.
- delta_omega: dw (dw times the window's mean over w0 with a ramp: the generator scales the
  orders with the mean, see gen_signals.py).
"""
import csv
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gen_signals as g  # noqa: E402

W_BUDGET = 0.05  # % omega_m (issues 10 and 14)
D_BUDGET = 1.0   # % delta_omega
MIN_VALID = 10   # valid updates a case must have

T1 = 83.78  # rad/s, Table 1 idle


def cases():
    cs = []

    def sp(name, cyl, **kw):
        c = dict(kind="speed", name=name, cyl=cyl, order=2 * cyl / 4, fs=1000, dur=4.0,
                 w0=T1, dw=12.57, phase=0.7, seed=len(cs) + 1)
        c.update(kw)
        cs.append(c)

    def ed(name, cyl, teeth, gap, clock, **kw):
        c = dict(kind="edges", name=name, cyl=cyl, order=2 * cyl / 4, teeth=teeth, gap=gap,
                 clock=clock, dur=4.0, w0=T1, dw=12.57, phase=0.7, seed=len(cs) + 1,
                 pitch_deg=0.05)
        c.update(kw)
        cs.append(c)

    allk = dict(harm2=0.3, harm3=0.3, half=0.2, runout=0.01, noise=0.1257)
    # speed samples (CSV), Table 1 (6 cylinders, n_o 3) and the same gearbox with 4 (n_o 2)
    sp("s6-clean", 6)
    sp("s4-clean-600rpm", 4, w0=62.83, dw=8.0, phase=2.1)
    sp("s6-harm", 6, harm2=0.3, harm3=0.3)
    sp("s4-harm2-1000rpm", 4, w0=104.72, dw=10.0, harm2=0.3)
    sp("s6-half-500rpm", 6, w0=52.36, dw=6.0, half=0.2, dur=5.0)
    sp("s4-half-1500rpm-2k", 4, w0=157.08, dw=20.0, half=0.2, fs=2000)
    sp("s6-noise-500Hz", 6, noise=0.1257, fs=500, speed_max=250)
    sp("s6-runout", 6, runout=0.01)
    sp("s6-ramp+3", 6, ramp=3.0, phase=math.pi / 2)
    sp("s4-ramp-5.24", 4, ramp=-5.24, w0=94.25, dw=9.0, phase=math.pi / 2)
    sp("s6-all-2k", 6, fs=2000, ramp=2.0, phase=math.pi / 2, **allk)
    sp("s4-all", 4, w0=73.3, dw=7.0, ramp=-2.0, phase=math.pi / 2, **allk)
    # tooth edges, pitch errors +-0.05 deg, no learning (rattle-analyze runs it off)
    ed("e6-60-2-1M", 6, 60, 2, 1e6)
    ed("e6-120-0-80M-harm", 6, 120, 0, 8e7, harm2=0.3, harm3=0.3, count0=2**32 - 5 * 10**7)
    ed("e6-36-1-8M-runout", 6, 36, 1, 8e6, runout=0.01)
    ed("e6-36-0-16M-half", 6, 36, 0, 1.6e7, half=0.2)
    ed("e6-20-0-1M", 6, 20, 0, 1e6)
    ed("e6-20-2-4M", 6, 20, 2, 4e6)
    ed("e6-60-2-40M-ramp+3", 6, 60, 2, 4e7, ramp=3.0, count0=2**32 - 10**8)
    ed("e6-60-0-2M-all", 6, 60, 0, 2e6, ramp=-2.0, harm2=0.3, harm3=0.3, half=0.2, runout=0.01)
    ed("e6-60-2-1M-500rpm", 6, 60, 2, 1e6, w0=52.36, dw=6.0, dur=5.0)
    ed("e4-60-2-1M-harm2", 4, 60, 2, 1e6, harm2=0.3, w0=104.72, dw=10.0)
    ed("e4-36-1-80M-half-runout", 4, 36, 1, 8e7, half=0.2, runout=0.01, w0=62.83, dw=8.0)
    ed("e4-120-2-10M-1500rpm", 4, 120, 2, 1e7, w0=157.08, dw=20.0, ramp=5.24)
    ed("e6-20-0-1M-harm", 6, 20, 0, 1e6, harm2=0.3, harm3=0.3)
    # the largest fluctuation of the fidelity envelope, delta_omega = 0.5 omega_m (30 rad/s at
    # 60 rad/s), where the tooth-to-tooth change 2 pi n_o beta / teeth stays inside the fault
    # rules' band (docs/tooth-wheel.md, bad edge streams and limits): 0.16 .. 0.31
    ed("e6-60-2-1M-dw0.5", 6, 60, 2, 1e6, dw=0.5 * T1)
    ed("e6-36-1-8M-dw0.5", 6, 36, 1, 8e6, dw=0.5 * T1)
    ed("e4-120-2-1M-dw0.5", 4, 120, 2, 1e6, dw=0.5 * T1)
    ed("e4-20-0-1M-dw0.5", 4, 20, 0, 1e6, dw=0.5 * T1)
    # every other edge missing for two revolutions at 1 s: the edge input must find the wheel
    # again (docs/tooth-wheel.md, bad edge streams: a complete settling after the fault)
    ed("e6-60-2-1M-altdrop", 6, 60, 2, 1e6, drop_alt=[1300, 116], dur=4.5)
    ed("e6-60-1-8M-altdrop", 6, 60, 1, 8e6, drop_alt=[1330, 118], dur=4.5)
    ed("e6-60-0-1M-altdrop", 6, 60, 0, 1e6, drop_alt=[1290, 120], dur=4.5)
    # +-0.2 deg pitch errors: outside what rattle-analyze claims for delta_omega (it cannot learn)
    # Delta omega = 0.05 omega_m (a third of the paper's): the docs' edge figures are measured at
    # 0.15 omega_m, and an unlearned position error moves delta_omega by an amount that does not
    # scale with it (docs/tooth-wheel.md: 2 n_o |E_no| / beta relative): printed, not held
    ed("e6-60-0-8M-beta0.05", 6, 60, 0, 8e6, dw=0.05 * T1, dur=3.0, seed=44)
    ed("e6-36-0-8M-beta0.05", 6, 36, 0, 8e6, dw=0.05 * T1, dur=3.0, seed=11)
    # (their seeds fixed: what they show is that of one error pattern each)
    ed("e6-60-2-1M-pitch0.2", 6, 60, 2, 1e6, pitch_deg=0.2, seed=26)
    ed("e6-120-2-8M-pitch0.2", 6, 120, 2, 8e6, pitch_deg=0.2, seed=27)
    return cs


def dw_budget(c):
    """The delta_omega budget the docs claim for case c (percent), None where they claim none."""
    if c["kind"] == "edges":
        if c["pitch_deg"] > 0.05:
            return None  # docs/analyze.md: pitch learning off; 1 % needs the learned wheel
        if c["dw"] < 0.1 * c["w0"]:
            return None  # below the docs' measured 0.15 omega_m
        if c["gap"] > 0 and c["teeth"] < 60:
            # docs/tooth-wheel.md, coarse wheels: before learning 20 and 36 teeth with a gap are
            # held at 1.3 % and 1.05 % (COARSE_GAP_20, COARSE_GAP_36), not at 1 %
            return 1.3 if c["teeth"] < 36 else 1.05
    return D_BUDGET


def ini_for(c, work, table1):
    """table1.ini, or a copy with 4 cylinders and / or another speed_max (500 Hz needs
    n_o speed_max / (2 pi) <= fs / 4, docs/estimator.md)."""
    smax = c.get("speed_max")
    if c["cyl"] == 6 and smax is None:
        return table1
    path = os.path.join(work, "gearbox-%dcyl-%s.ini" % (c["cyl"], smax))
    with open(table1) as f:
        txt = f.read()
    for old, new in (("cylinders = 6 ", "cylinders = %d " % c["cyl"]),
                     ("speed_max = 400 ", "speed_max = %s " % (smax or 400))):
        assert old in txt
        txt = txt.replace(old, new)
    with open(path, "w") as f:
        f.write(txt)
    return path


def speed_windows(c, t, w_samp, k0):
    """(close time, true window mean) of every output window of the estimator's schedule, its
    first k0 periods at the first sample's speed."""
    fs, no, cyl = c["fs"], c["order"], c["cyl"]
    # cumulative phase in periods: the first k0 periods at the first sample's speed, then the
    # true mean's
    tm = g.theta_m(c, t)
    t0 = 2 * math.pi / (no * w_samp[0])
    phi = np.where(t < k0 * t0, t / t0,
                   k0 + no * (tm - g.theta_m(c, np.array([k0 * t0]))[0]) / (2 * math.pi))
    per = np.floor(phi).astype(int)
    frac = phi - per
    settle = max(3, math.ceil(max(4, 8) / cyl)) * cyl  # settle_periods 4, table1.ini
    b = max(2, math.ceil(8 / cyl)) * cyl               # avg_periods 8
    wt = g.omega(c, t)
    out = []
    j = 0
    while True:
        r = settle + j * b  # the rising period
        last = r + b
        idx = np.nonzero((per >= r) & (per <= last))[0]
        if len(idx) == 0 or per[-1] <= last:
            break
        wgt = np.where(per[idx] == r, frac[idx], np.where(per[idx] == last, 1.0 - frac[idx], 1.0))
        close = t[idx[-1]]
        out.append((close, float(np.sum(wgt * wt[idx]) / np.sum(wgt))))
        j += 1
    return out


def edge_windows(c):
    """(publish time, true window mean) of every window of the edge input's schedule
    (docs/tooth-wheel.md, settling): blocks of two revolutions from the sync (with a gap: tooth 0
    after the first gap seen, the file's second revolution; without one: the second edge, the
    first interval being provisional), block 0 for the first mean, 3 settling blocks, then
    windows of 2 blocks (one output per window), each published when the block after it has
    closed (the drift term's look-ahead)."""
    t, _ = g.edge_times(c)
    per_rev = c["teeth"] - c["gap"]  # edges per revolution
    b0 = per_rev if c["gap"] > 0 else 1
    blk = 2 * per_rev
    out = []
    j = 0
    while True:
        end = b0 + (6 + 2 * j) * blk
        if end + blk >= len(t):
            return out
        out.append((t[end + blk], 8 * math.pi / (t[end] - t[end - 2 * blk])))
        j += 1


def compare(c, valid, wins):
    """omega_m and delta_omega errors (%) of the valid updates against the windows wins."""
    werr, derr, latest, scaled = [], [], 0, 0.0
    for r in valid:
        tu = float(r["t_s"])
        wm, dwm = float(r["omega_m_rad_s"]), float(r["delta_omega_rad_s"])
        cand = [w for w in wins if w[0] <= tu + 0.005][-2:]
        if not cand:
            werr.append(float("inf"))
            derr.append(float("inf"))
            continue
        # the last window unless the one before explains the printed value better by more than
        # half its 0.01 rad/s step
        pick = len(cand) - 1
        if len(cand) == 2 and abs(cand[0][1] - wm) < abs(cand[1][1] - wm) - 0.005:
            pick = 0
        latest += pick == len(cand) - 1
        truth = cand[pick][1]
        dw_true = c["dw"] * truth / c["w0"] * c.get("control_dw_scale", 1.0)
        scaled = max(scaled, abs(truth / c["w0"] - 1.0))
        werr.append(100.0 * (wm - truth) / truth)
        derr.append(100.0 * (dwm - dw_true) / dw_true)
    return dict(werr=werr, derr=derr, latest=latest, scaled=scaled)


def run_case(c, exe, table1, work):
    d = os.path.join(work, c["name"])
    os.makedirs(d, exist_ok=True)
    f = os.path.join(d, "in.csv")
    ini = ini_for(c, work, table1)
    if c["kind"] == "speed":
        g.write_speed(c, f, c.get("control_speed_scale", 1.0))
        t, ws = g.speed_samples(c)
        args = ["--csv", f]
    else:
        g.write_edges(c, f)
        wins = edge_windows(c)
        args = ["--edges", f, "--teeth", str(c["teeth"]), "--gap", str(c["gap"]),
                "--clock", "%d" % (c["clock"] * c.get("control_clock_scale", 1.0))]
    p = subprocess.run([exe, "-c", ini] + args + ["--out", os.path.join(d, "out"), "--no-plot"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        return dict(name=c["name"], fail="rattle-analyze exit %d: %s" % (p.returncode, p.stderr.strip()[-300:]))
    rows = list(csv.DictReader(open(os.path.join(d, "out", "updates.csv"))))
    valid = [r for r in rows if r["est_state"] == "valid"]
    if c.get("drop_alt"):
        # no ramp: the truth is w0 and dw whatever the window; the windows after the stretch
        # are those of a restart at its end (the sync, 7 blocks, docs/tooth-wheel.md)
        t_all, _ = g.edge_times(c)
        i0, n = c["drop_alt"]
        t_rev = 2 * math.pi / c["w0"]
        t_end = t_all[i0 + n]
        t_rec = t_end + 15 * t_rev
        wins = [(t_rec, c["w0"])]
        cmp = dict(compare(c, valid, [(-1.0, c["w0"])]), k0=0)
        early_from = t_all[i0] + 0.1
    elif c["kind"] == "speed":
        # the lock-in: the estimator starts its phase at the first sample's speed, and the docs
        # do not say for how many periods the tracker keeps it before its first cycle mean (the
        # mean over cylinders + 1 periods); one lock-in per run, k0 = 1 .. cylinders + 1, the one
        # that explains the run best (searched with a ramp only: without one every k0 gives w0)
        best = None
        for k0 in range(1, c["cyl"] + 2 if c.get("ramp") else 2):
            cmp = compare(c, valid, speed_windows(c, t, ws, k0))
            if best is None or max(map(abs, cmp["werr"] or [0])) < max(map(abs, best["werr"] or [0])) - 1e-9:
                best = dict(cmp, k0=k0, wins=speed_windows(c, t, ws, k0))
        cmp, wins = best, best["wins"]
    else:
        cmp = dict(compare(c, valid, wins), k0=0)
    werr, derr, latest, scaled = cmp["werr"], cmp["derr"], cmp["latest"], cmp["scaled"]
    nvalid, flagged, unmeasured, withrms = len(valid), 0, 0, 0
    for r in valid:
        if r["main_uncertain"] != "":
            withrms += 1
            flagged += "harmonics" in r["main_why"] and "unmeasured" not in r["main_why"]
            unmeasured += "harmonics_unmeasured" in r["main_why"]
    # every update from 10 ms after the schedule's first output on must be valid (nothing refused,
    # no restart), and none before it
    want = sum(1 for r in rows if float(r["t_s"]) >= wins[0][0] + 0.01) if wins else 0
    early = sum(1 for r in rows if r["est_state"] == "valid" and float(r["t_s"]) < wins[0][0] - 0.01) \
        if wins else nvalid
    if c.get("drop_alt"):
        # nothing valid from the stretch on until the restart's settling has passed, and the
        # stretch counted as faults
        early = sum(1 for r in rows if r["est_state"] == "valid"
                    and early_from <= float(r["t_s"]) < t_rec - 2 * t_rev)
        m = [ln for ln in open(os.path.join(d, "out", "summary.txt")) if ln.startswith("edge input:")]
        faults = sum(int(x) for x in re.findall(r"(?:lost|extra) (\d+)", m[0])) if m else 0
        if faults == 0:
            early += 1000  # the stretch went unnoticed
        want = sum(1 for r in rows if float(r["t_s"]) >= t_rec + 0.1 or float(r["t_s"]) < early_from - 0.1
                   and float(r["t_s"]) >= edge_windows(c)[0][0] + 0.01)
    res = dict(name=c["name"], valid=nvalid, updates=len(rows), latest=latest, want=want, early=early,
               k0=cmp["k0"],
               scaled=scaled,
               first=wins[0][0] if wins else float("nan"),
               werr=max(map(abs, werr)) if werr else float("nan"),
               derr=max(map(abs, derr)) if derr else float("nan"),
               wmean=float(np.mean(werr)) if werr else float("nan"),
               dmean=float(np.mean(derr)) if derr else float("nan"),
               withrms=withrms, flagged=flagged, unmeasured=unmeasured)
    # the harmonics flag (README, docs/estimator.md and docs/tooth-wheel.md, harmonics ratio)
    harm = c.get("harm2", 0.0) + c.get("harm3", 0.0) > 0
    if c["kind"] == "edges" and (c["teeth"] < 36 or 3 * c["order"] >= c["teeth"] / 2):
        res["flag_want"] = "unmeasured"
        res["flag_ok"] = withrms > 0 and unmeasured == withrms and flagged == 0
    elif c["kind"] == "edges" and dw_budget(c) is None:
        res["flag_want"] = "not checked"  # h where the docs claim no bound (+-0.2 deg, small dw)
        res["flag_ok"] = True
    else:
        res["flag_want"] = "flagged" if harm else "not flagged"
        res["flag_ok"] = withrms > 0 and flagged == (withrms if harm else 0) and unmeasured == 0
    return res


def self_check():
    """The generator against its own definitions, before anything is compared with it: the
    angle is the integral of the speed, the firing-order term of omega(t) in time has the
    amplitude dw (Eq. 6), and every edge sits at its tooth's apparent angle. Returns the largest
    deviations; raises when one is outside its bound."""
    worst = dict(dtheta=0.0, eq6=0.0, edge=0.0, revs=0.0)
    for c in cases():
        t = np.linspace(0.5, 3.5, 30001)
        h = 1e-6
        d = (g.theta(c, t + h) - g.theta(c, t - h)) / (2 * h)
        worst["dtheta"] = max(worst["dtheta"], float(np.max(np.abs(d - g.omega(c, t)))) / c["w0"])
        if c["kind"] == "speed" and not c.get("ramp"):
            # whole engine cycles (2 revolutions of the 4-stroke), rectangle rule (exact for a
            # periodic integrand up to aliasing far above the orders)
            tc = 4 * math.pi / c["w0"]
            n = 20000
            tt = np.arange(n) * (6 * tc / n)
            z = 2 * np.mean(g.omega(c, tt) * np.exp(-1j * c["order"] * c["w0"] * tt))
            worst["eq6"] = max(worst["eq6"], abs(abs(z) - c["dw"]) / c["dw"])
        if c["kind"] == "edges":
            t, tooth = g.edge_times(c)
            e = g.pitch_errors(c)
            th = g.theta(c, t)
            eps, phr = c.get("runout", 0.0), g.runout_phase(c)
            app = th + eps * np.sin(th + phr) - eps * math.sin(phr)
            rev = np.round((app - e[tooth] - c.get("angle0", 0.05)) / (2 * math.pi) - tooth / c["teeth"])
            want = 2 * math.pi * (rev + tooth / c["teeth"]) + e[tooth] + c.get("angle0", 0.05)
            worst["edge"] = max(worst["edge"], float(np.max(np.abs(app - want) / g.omega(c, t))))
            z = t[tooth == 0]
            dth = g.theta(c, z[4:]) - g.theta(c, z[:-4])
            worst["revs"] = max(worst["revs"], float(np.max(np.abs(dth - 8 * math.pi))))
    print("generator self-check: |d theta/dt - omega| / w0 max %.1e; Eq. 6 amplitude of the "
          "firing-order term vs dw max %.1e (relative); edge time residual max %.1e s; "
          "tooth 0 to tooth 0 over 4 revolutions minus 8 pi max %.1e rad"
          % (worst["dtheta"], worst["eq6"], worst["edge"], worst["revs"]))
    assert worst["dtheta"] < 1e-6 and worst["eq6"] < 1e-9 and worst["edge"] < 1e-12 \
        and worst["revs"] < 1e-9, worst


def main():
    exe, table1, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    fails = 0
    print("independent check of rattle-analyze: signals of tests/independent/gen_signals.py "
          "(numpy, closed form), truth from the documented definitions")
    print("budgets: omega_m %.2f %%, delta_omega %.1f %% (edges, 20 and 36 teeth with a gap before "
          "learning: the documented 1.3 / 1.05 %%; +-0.2 deg unlearned and dw 0.05 w0: printed, not held), "
          "at least %d valid updates and every update from the documented settling on valid"
          % (W_BUDGET, D_BUDGET, MIN_VALID))
    self_check()
    print("%-26s %5s %7s %6s %4s %6s %9s %9s %9s %8s  %s" % ("case", "valid", "updates", "first", "k0", "latest", "max|w|%",
                                                    "max|dw|%", "mean dw%", "budget",
                                                    "harmonics flag (valid RMS)"))
    print("  (first: s, the first output of the documented schedule; k0: speed samples, the periods "
          "of the lock-in at the first sample's speed that explain the run best, 1 .. cylinders + 1; latest: valid updates whose truth is the last window of the schedule, not the one "
          "before; max|w|%, max|dw|%: the largest |error| in %, mean dw%: the mean signed error)")
    mx = {"speed": [0.0, 0.0], "edges": [0.0, 0.0]}
    scaled = 0.0
    for c in cases():
        r = run_case(c, exe, table1, work)
        if "fail" in r:
            print("%-26s FAIL %s" % (c["name"], r["fail"]))
            fails += 1
            continue
        db = dw_budget(c)
        bad = []
        if r["valid"] < max(MIN_VALID, r["want"]):
            bad.append("too few valid updates (%d expected from the settling schedule)" % r["want"])
        if r["early"]:
            bad.append("%d valid updates before the schedule's first output" % r["early"])
        if not r["werr"] <= W_BUDGET:
            bad.append("omega_m")
        if db is not None and not r["derr"] <= db:
            bad.append("delta_omega")
        if not r["flag_ok"]:
            bad.append("harmonics flag")
        k = c["kind"]
        scaled = max(scaled, r["scaled"])
        mx[k][0] = max(mx[k][0], r["werr"])
        if db is not None:
            mx[k][1] = max(mx[k][1], r["derr"])
        flag = "%s: %d flagged, %d unmeasured of %d" % (r["flag_want"], r["flagged"], r["unmeasured"],
                                                       r["withrms"])
        print("%-26s %5d %7d %6.3f %4s %6d %9.4f %9.3f %+9.3f %8s  %s%s" % (
            c["name"], r["valid"], r["updates"], r["first"], r["k0"] or "-", r["latest"], r["werr"], r["derr"], r["dmean"],
            "%.2f" % db if db is not None else "printed", flag,
            ("  FAIL: " + ", ".join(bad)) if bad else ""))
        fails += bool(bad)
    print("the ramp cases' delta_omega truth (dw times the window's mean over w0): up to %.1f %% "
          "from their nominal dw" % (100 * scaled))
    # controls: the same comparison must see an error just outside a budget
    base = {c["name"]: c for c in cases()}
    controls = (("s6-clean", "control_speed_scale", 1.001, "omega_m"),
                ("e6-60-2-1M", "control_clock_scale", 1.001, "omega_m"),
                ("s6-harm", "control_dw_scale", 1.012, "delta_omega"),
                ("e6-36-0-16M-half", "control_dw_scale", 1.012, "delta_omega"))
    for name, key, val, what in controls:
        c = dict(base[name], **{key: val})
        c["name"] = name + "-control"
        r = run_case(c, exe, table1, work)
        seen = r.get("werr", 0) > W_BUDGET if what == "omega_m" else r.get("derr", 0) > D_BUDGET
        print("control %-22s %s x %.3f: max|w| %.4f %%, max|dw| %.3f %%: %s %s" % (
            name, key[8:], val, r.get("werr", float("nan")), r.get("derr", float("nan")),
            what, "outside its budget, as it must be" if seen else "NOT SEEN: FAIL"))
        fails += not seen
    print("summary: speed samples max |omega_m err| %.4f %%, max |dw err| %.3f %%; tooth edges max "
          "|omega_m err| %.4f %%, max |dw err| %.3f %% (held cases); %d case(s) outside budget"
          % (mx["speed"][0], mx["speed"][1], mx["edges"][0], mx["edges"][1], fails))
    print("PASSED" if fails == 0 else "FAILED")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
