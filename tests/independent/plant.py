#!/usr/bin/python3
"""Independent plant check of rattle-sim (the fidelity test's truth).

A second simulation of the idling gear pair, written from the model definitions of
shared/physics.md, docs/physics.md and docs/simulation.md, sharing no code and no method with
host-sim (which solves each phase in closed form and locates the contact boundaries by certified
stepping):

- The plant: the wheel (I_w) is the one free degree of freedom; the pinion's motion is prescribed
  (the kinematic drive), its speed w_m + dw cos(W t + phase0), W = order * w_m, from angle 0.
  The state is the wheel's tangential displacement relative to the pinion's mean rotation,
  q = r_bw theta_w - r_bp w_m t, and its rate. The dynamic transmission error is
  xi = r_bp (theta_p - w_m t) - q, the pinion's part known in closed form. Mesh force
  k_g (xi -+ b) + c_g xi' while |xi| > b (drive flank xi > b, coast flank xi < -b), zero in the
  backlash (damping in contact only, the default of both simulators), c_g = 2 zeta sqrt(k_g I_w) /
  r_bw; constant drag torque T on the wheel. Wheel:
  (I_w / r_bw^2) q'' = F - T / r_bw.
- The integrator: a generic explicit Runge-Kutta method, Dormand-Prince 5(4) with adaptive steps
  (absolute tolerances tol * b on q and tol * r_bp dw on q'), written out here for scalars (no
  closed form of any phase is used). The integral of the squared wheel acceleration is a third
  state integrated by the same stages. Contact entry and exit are located on a quintic Hermite
  interpolant of each step (q, q', q'' at both ends), sampled at 8 points per step with a check
  of every extremum of the guard between samples (grazing contacts), refined by Brent's method,
  then by Newton iterations on re-taken steps from the step's start, so the state at the event is
  the integrator's own.
- The start (docs/physics.md, "Start of the orbit: where the plant starts"): at t = 0, phase 0,
  in contact with the drive flank at the drag's static deflection, at rest relative to the pinion.
- The truth (docs/simulation.md section 3): every contact entry is an impact with
  v_d = |xi'|; its window RMS is the RMS of the wheel's tangential acceleration over
  [t_i, t_i + pi / w_d]. Per excitation period (T = 2 pi / W, counted from t = 0) the dominant
  impact is the one with the largest v_d; after `settle` periods, v_d and rms_first are the means
  of the dominant impact's v_d and window RMS over the `periods` measured periods; cv is the
  relative standard deviation of the dominant v_d; the period's class is double when it has
  coast-flank impacts, single with drive-flank impacts only, none without impacts.

Run `plant.py --help` for the comparison with rattle-sim's fidelity points (docs/simulation.md,
"Independent check").
"""

import argparse
import csv
import math
import multiprocessing
import os
import subprocess
import sys
import tempfile
import time

from scipy.optimize import brentq

# Table 1 base radius (shared/physics.md: z 25, module 4 mm, 20 deg pressure angle), both gears:
# the fidelity points keep Table 1's radii (docs/physics.md section 6).
RB_TABLE1 = 0.5 * 25 * 4e-3 * math.cos(math.radians(20.0))

# Dormand-Prince 5(4) tableau (Dormand and Prince 1980; Hairer, Norsett, Wanner, Solving ODE I).
C2, C3, C4, C5 = 1 / 5, 3 / 10, 4 / 5, 8 / 9
A21 = 1 / 5
A31, A32 = 3 / 40, 9 / 40
A41, A42, A43 = 44 / 45, -56 / 15, 32 / 9
A51, A52, A53, A54 = 19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729
A61, A62, A63, A64, A65 = 9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656
B1, B3, B4, B5, B6 = 35 / 384, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84
# error estimate: 5th order solution minus the embedded 4th order one
E1, E3, E4, E5, E6, E7 = 71 / 57600, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40

FLIGHT, DRIVE, COAST = 0, 1, -1


class Plant:
    """One operating point (SI units) and the derived constants of the equations of motion."""

    def __init__(self, b, k, iw, zeta, omega_m, dw, drag, order, rb_p=RB_TABLE1, rb_w=RB_TABLE1,
                 phase0=0.0):
        self.b, self.k, self.iw, self.zeta = b, k, iw, zeta
        self.omega_m, self.dw, self.drag, self.order = omega_m, dw, drag, order
        self.me = iw / (rb_w * rb_w)                  # wheel's equivalent mass, kg
        self.cg = 2.0 * zeta * math.sqrt(k * iw) / rb_w  # mesh damping, N s/m
        self.kme = k / self.me                        # w_n^2, 1/s^2
        self.cme = self.cg / self.me                  # 2 zeta w_n, 1/s
        self.wn = math.sqrt(self.kme)
        self.wd = self.wn * math.sqrt(1.0 - zeta * zeta)
        self.aw = drag / (rb_w * self.me)             # drag deceleration, m/s^2
        self.W = order * omega_m                      # excitation, rad/s
        self.V = rb_p * dw                            # pinion's tangential speed amplitude, m/s
        self.S = self.V / self.W                      # its displacement amplitude, m
        self.phase0 = phase0
        self.sin0 = math.sin(phase0)
        self.period = 2.0 * math.pi / self.W
        self.window = math.pi / self.wd

    def pinion(self, t):
        """Pinion's tangential displacement and speed relative to its mean rotation."""
        ph = self.W * t + self.phase0
        return self.S * (math.sin(ph) - self.sin0), self.V * math.cos(ph)


def simulate(p, settle, periods, tol=1e-9, max_steps=20_000_000):
    """Integrate the plant over settle + periods excitation periods (and one window beyond).

    Returns the truth figures of the measured periods (summarize) and the integrator's counts.
    """
    b, kme, cme, aw = p.b, p.kme, p.cme, p.aw
    W, S, V, ph0, sin0 = p.W, p.S, p.V, p.phase0, p.sin0
    sin, cos, sqrt = math.sin, math.cos, math.sqrt
    inv_aq = 1.0 / (tol * b)
    inv_av = 1.0 / (tol * V)
    T = p.period
    tw = p.window
    t_meas = settle * T
    t_stop_imp = (settle + periods) * T
    t_end = t_stop_imp + tw
    h_flight_max = T / 32.0        # flight: the guard is a sinusoid minus a parabola
    h_contact_max = 0.45 * tw      # contact: at most one extremum of the guard per half step
    h_contact0 = tw / 16.0

    def acc(t, q, v, mode):
        """Wheel acceleration q'' (m/s^2) in phase `mode`."""
        if mode == FLIGHT:
            return -aw
        ph = W * t + ph0
        xi = S * (sin(ph) - sin0) - q
        y = xi - b if mode == DRIVE else xi + b
        return kme * y + cme * (V * cos(ph) - v) - aw

    def step(t, q, v, e, a1, h, mode):
        """One Dormand-Prince step from (t, q, v, e) with q''(t) = a1 (FSAL); returns the new
        state, q'' there and the error norm (1 = at the tolerance)."""
        v1 = v
        q2 = q + h * A21 * v1
        v2 = v + h * A21 * a1
        a2 = acc(t + C2 * h, q2, v2, mode)
        q3 = q + h * (A31 * v1 + A32 * v2)
        v3 = v + h * (A31 * a1 + A32 * a2)
        a3 = acc(t + C3 * h, q3, v3, mode)
        q4 = q + h * (A41 * v1 + A42 * v2 + A43 * v3)
        v4 = v + h * (A41 * a1 + A42 * a2 + A43 * a3)
        a4 = acc(t + C4 * h, q4, v4, mode)
        q5 = q + h * (A51 * v1 + A52 * v2 + A53 * v3 + A54 * v4)
        v5 = v + h * (A51 * a1 + A52 * a2 + A53 * a3 + A54 * a4)
        a5 = acc(t + C5 * h, q5, v5, mode)
        q6 = q + h * (A61 * v1 + A62 * v2 + A63 * v3 + A64 * v4 + A65 * v5)
        v6 = v + h * (A61 * a1 + A62 * a2 + A63 * a3 + A64 * a4 + A65 * a5)
        a6 = acc(t + h, q6, v6, mode)
        qn = q + h * (B1 * v1 + B3 * v3 + B4 * v4 + B5 * v5 + B6 * v6)
        vn = v + h * (B1 * a1 + B3 * a3 + B4 * a4 + B5 * a5 + B6 * a6)
        en = e + h * (B1 * a1 * a1 + B3 * a3 * a3 + B4 * a4 * a4 + B5 * a5 * a5 + B6 * a6 * a6)
        a7 = acc(t + h, qn, vn, mode)
        eq = h * (E1 * v1 + E3 * v3 + E4 * v4 + E5 * v5 + E6 * v6 + E7 * vn) * inv_aq
        ev = h * (E1 * a1 + E3 * a3 + E4 * a4 + E5 * a5 + E6 * a6 + E7 * a7) * inv_av
        return qn, vn, en, a7, sqrt(0.5 * (eq * eq + ev * ev))

    # start: drive flank, the drag's static deflection, at rest relative to the pinion
    t = 0.0
    sp0, spd0 = p.pinion(0.0)
    q = sp0 - (b + aw / kme)
    v = spd0
    e = 0.0
    mode = DRIVE
    a = acc(t, q, v, mode)
    xid0 = spd0 - v       # xi' at t
    h = h_contact0
    impacts = []          # [t, flank, v_d, window rms]
    pending = []          # [t_window_end, e at the impact, index in impacts], by time
    n_steps = n_rejected = n_events = n_zero = 0

    while t < t_end:
        if n_steps > max_steps:
            raise RuntimeError("step limit reached at t = %g s" % t)
        hmax = t_end - t
        if pending and pending[0][0] - t < hmax:
            hmax = pending[0][0] - t
        hcap = h_flight_max if mode == FLIGHT else h_contact_max
        if hcap < hmax:
            hmax = hcap
        land = h >= hmax
        h_before = h
        if land:
            h = hmax
        qn, vn, en, an, err = step(t, q, v, e, a, h, mode)
        n_steps += 1
        if err > 1.0:
            n_rejected += 1
            h *= max(0.2, 0.9 * err ** -0.2)
            continue
        # the guards at the step's end (cheap); the interpolant only where an event may lie
        t1 = t + h
        ph = W * t1 + ph0
        xi1 = S * (sin(ph) - sin0) - qn
        xid1 = V * cos(ph) - vn
        ev = None
        if mode == FLIGHT:
            if xi1 > b or xi1 < -b or (xid0 > 0.0) != (xid1 > 0.0):
                ev = find_event(p, mode, t, q, v, a, t1, qn, vn, an)
        elif mode == DRIVE:
            if xi1 < b or (xid0 < 0.0 < xid1):
                ev = find_event(p, mode, t, q, v, a, t1, qn, vn, an)
        elif xi1 > -b or (xid0 > 0.0 > xid1):
            ev = find_event(p, mode, t, q, v, a, t1, qn, vn, an)
        if ev is not None:
            te, flank = ev
            # the state at the event from the integrator itself: the step from t re-taken to
            # the event, its length corrected by Newton on the guard
            he = te - t
            for _ in range(6):
                qe, ve, ee, ae, _ = step(t, q, v, e, a, he, mode)
                spe, spde = p.pinion(t + he)
                g = guard_value(mode, flank, spe - qe, b)
                gd = guard_rate(mode, flank, spde - ve)
                dh = -g / gd if gd != 0.0 else 0.0
                if abs(dh) <= 1e-15 * tw or not 0.0 < he + dh <= h:
                    break
                he += dh
            else:
                qe, ve, ee, ae, _ = step(t, q, v, e, a, he, mode)
            n_events += 1
            n_zero = n_zero + 1 if he <= 0.0 else 0
            if n_zero > 8:
                raise RuntimeError("phases of zero length at t = %.17g s" % t)
            t += he
            spe, spde = p.pinion(t)
            if mode == FLIGHT:
                newmode = DRIVE if flank == 0 else COAST
                if t < t_stop_imp:
                    impacts.append([t, newmode, abs(spde - ve), None])
                    if t >= t_meas:
                        pending.append([t + tw, ee, len(impacts) - 1])
                        pending.sort()
                h = min(max(he, 1e-3 * tw), h_contact0)
            else:
                newmode = FLIGHT
                h = max(h, he)
            # exactly on the boundary (a change of q within the event's rounding)
            q = spe - (b if (newmode if mode == FLIGHT else mode) == DRIVE else -b)
            v = ve
            e = ee
            mode = newmode
            a = acc(t, q, v, mode)
            xid0 = spde - v
            continue
        t, q, v, e, a = t1, qn, vn, en, an
        xid0 = xid1
        if land and pending and abs(pending[0][0] - t) <= 1e-12 * T:
            t = pending[0][0]
        while pending and pending[0][0] <= t:
            _, e0, idx = pending.pop(0)
            impacts[idx][3] = math.sqrt(max(e - e0, 0.0) / tw)
        h *= min(5.0, 0.9 * err ** -0.2) if err > 0 else 5.0
        if land and h < h_before:
            h = h_before
    res = summarize(p, impacts, settle, periods)
    res.update(steps=n_steps, rejected=n_rejected, events=n_events)
    return res


def guard_value(mode, flank, xi, b):
    """Distance from the phase's boundary (m), positive inside the phase; flank 0 is the drive
    flank's boundary (xi = b), 1 the coast flank's (xi = -b)."""
    if mode == FLIGHT:
        return b - xi if flank == 0 else xi + b
    return xi - b if mode == DRIVE else -xi - b


def guard_rate(mode, flank, xid):
    if mode == FLIGHT:
        return -xid if flank == 0 else xid
    return xid if mode == DRIVE else -xid


def find_event(p, mode, t0, q0, v0, a0, t1, q1, v1, a1):
    """The first time in (t0, t1] where a guard of the phase crosses zero, or None.

    The step's quintic Hermite interpolant of q (value, rate and acceleration at both ends)
    gives the guard inside the step: a sign change between the ends, or a minimum inside (the
    guard's rate from negative to positive) that dips below zero. The steps are capped so that
    a step holds at most one extremum of the guard."""
    h = t1 - t0
    m0, c0 = h * v0, h * h * a0
    d0 = q1 - q0 - m0 - 0.5 * c0
    d1 = h * v1 - m0 - c0
    d2 = h * h * a1 - c0
    A3 = 10 * d0 - 4 * d1 + 0.5 * d2
    A4 = -15 * d0 + 7 * d1 - d2
    A5 = 6 * d0 - 3 * d1 + 0.5 * d2
    W, S, V, ph0, sin0, b = p.W, p.S, p.V, p.phase0, p.sin0, p.b
    sin, cos = math.sin, math.cos

    def xi_at(th):
        qh = q0 + th * (m0 + th * (0.5 * c0 + th * (A3 + th * (A4 + th * A5))))
        return S * (sin(W * (t0 + th * h) + ph0) - sin0) - qh

    def xid_at(th):  # d xi / d theta
        dq = m0 + th * (c0 + th * (3 * A3 + th * (4 * A4 + th * 5 * A5)))
        return h * V * cos(W * (t0 + th * h) + ph0) - dq

    sp0, spd0 = p.pinion(t0)
    sp1, spd1 = p.pinion(t1)
    x0, xd0, x1, xd1 = sp0 - q0, h * (spd0 - v0), sp1 - q1, h * (spd1 - v1)
    tiny = 1e-12 * b
    best = None
    for fl in range(2 if mode == FLIGHT else 1):
        def g(th, fl=fl):
            return guard_value(mode, fl, xi_at(th), b)

        def gd(th, fl=fl):
            return guard_rate(mode, fl, xid_at(th))

        ga, gda = guard_value(mode, fl, x0, b), guard_rate(mode, fl, xd0)
        gb, gdb = guard_value(mode, fl, x1, b), guard_rate(mode, fl, xd1)
        root = None
        near0 = abs(ga) <= tiny
        if ga < -tiny:
            raise RuntimeError("guard %g m outside its phase at t = %.17g s" % (ga, t0))
        if near0 and gda <= 0.0:
            root = 0.0          # a phase entered at t0 that it leaves at once (grazing)
        elif gb < 0.0 or (gda < 0.0 < gdb):
            # a sign change, or a minimum inside: from just past t0 if this phase began there
            lo = 1e-9 if near0 else 0.0
            if g(lo) <= 0.0:
                root = 0.0
            elif gb < 0.0:
                root = brentq(g, lo, 1.0, xtol=1e-13, rtol=1e-14, maxiter=200)
            else:
                thm = brentq(gd, lo, 1.0, xtol=1e-13, rtol=1e-14, maxiter=200)
                if g(thm) < 0.0:
                    root = brentq(g, lo, thm, xtol=1e-13, rtol=1e-14, maxiter=200)
        if root is not None and (best is None or root < best[0]):
            best = (root, fl)
    if best is None:
        return None
    return t0 + best[0] * h, best[1]


def summarize(p, impacts, settle, periods):
    """The truth of docs/simulation.md section 3 over the measured periods."""
    T = p.period
    dom = [None] * periods          # the dominant impact of each measured period: (v_d, rms)
    flanks = [set() for _ in range(periods)]
    for t, flank, vd, rms in impacts:
        k = int(math.floor(t / T)) - settle
        if 0 <= k < periods:
            flanks[k].add(flank)
            if dom[k] is None or vd > dom[k][0]:
                dom[k] = (vd, rms)
    got = [x for x in dom if x is not None]
    classes = [2 if COAST in f else (1 if DRIVE in f else 0) for f in flanks]
    n = len(got)
    vd = rms = cv = 0.0
    if n:
        vd = sum(x[0] for x in got) / n
        rms = sum(x[1] for x in got) / n
        cv = math.sqrt(sum((x[0] - vd) ** 2 for x in got) / n) / vd if vd > 0 else 0.0
    counts = [classes.count(c) for c in (0, 1, 2)]
    cls = max(range(3), key=lambda c: counts[c])
    stable = int(counts[cls] == periods and cv < 0.05)
    return {"vd": vd, "rms": rms, "cv": cv, "class": cls, "stable": stable,
            "impacts": len(impacts), "periods_with_impact": n}


# --------------------------------------------------------------------------------------------
# The comparison with rattle-sim's fidelity points

PARAMS = ("b", "k", "iw", "zeta", "omega_m", "dw", "drag", "order")
# Agreement asserted (fixed before the comparison was first run; docs/simulation.md,
# "Independent check"):
# - steady points (rattle-sim: stable, not start-sensitive): v_d and RMS within STEADY_BOUND, the
#   issue 11 figure. Both simulations integrate the same equations to a tolerance far below it;
#   what can separate them is a perturbation: the CSV's parameters carry 5 to 7 significant
#   digits, and a steady point moved by less than 2 % when rattle-sim's start was shifted by
#   1e-4 rad;
# - irregular points (not stable, or start-sensitive): the truth is a statistical quantity. Both
#   sides are means over starts (drive phase j 1e-4 rad, j = 0 .. STARTS - 1, as rattle-sim's
#   start-sensitive truth; one start where rattle-sim found the point insensitive), so their
#   difference has the standard deviation s sqrt(1/STARTS + 1/n_sim), s the spread of one start's
#   mean over the starts (measured here): asserted within IRREGULAR_SIGMAS of it, at least
#   STEADY_BOUND;
# - the class (none / single / double) on the steady points.
STEADY_BOUND = 0.025
IRREGULAR_SIGMAS = 4.0
STARTS = 8
DPHASE = 1e-4


def read_points(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    pts = []
    for r in rows:
        d = {k: float(r[k]) for k in PARAMS}
        for k in ("rms_sim", "vd_sim", "vd_cv", "rms_one", "vd_one", "vd_lo", "vd_hi"):
            d[k] = float(r[k])
        for k in ("class_sim", "stable", "sensitive"):
            d[k] = int(r[k])
        pts.append(d)
    return pts


def plant_of(pt, phase0=0.0):
    return Plant(*(pt[k] for k in PARAMS), phase0=phase0)


def run_task(task):
    i, j, pt, settle, periods, tol = task
    t0 = time.process_time()
    res = simulate(plant_of(pt, j * DPHASE), settle, periods, tol=tol)
    res["cpu"] = time.process_time() - t0
    return i, j, res


def run_task_phase(task):
    """run_task with the drive phase given in the point (`_phase`, rad)."""
    i, j, pt, settle, periods, tol = task
    t0 = time.process_time()
    res = simulate(plant_of(pt, pt["_phase"]), settle, periods, tol=tol)
    res["cpu"] = time.process_time() - t0
    return res


def irregular(pt):
    return not pt["stable"] or pt["sensitive"]


def compare(pts, runs, tol_runs=None):
    """Per point: rattle-sim's truth against this simulation; returns (lines, failures, rows)."""
    out, fails, rows = [], [], []
    for i, pt in enumerate(pts):
        mine = runs[i]
        one = mine[0]
        p = plant_of(pt)
        kappa = p.wn / p.W
        rho = p.aw / (p.V * p.W)
        beta = 2.0 * p.b * p.W / p.V
        row = {"i": i, "pt": pt, "kappa": kappa, "rho": rho, "beta": beta, "one": one}
        if irregular(pt):
            n = len(mine)
            vds = [mine[j]["vd"] for j in sorted(mine)]
            rmss = [mine[j]["rms"] for j in sorted(mine)]
            mv, mr = sum(vds) / n, sum(rmss) / n
            sv = math.sqrt(sum((x - mv) ** 2 for x in vds) / (n - 1)) if n > 1 else 0.0
            sr = math.sqrt(sum((x - mr) ** 2 for x in rmss) / (n - 1)) if n > 1 else 0.0
            nsim = STARTS if pt["sensitive"] else 1
            f = math.sqrt(1.0 / n + 1.0 / nsim)
            bv = max(STEADY_BOUND, IRREGULAR_SIGMAS * sv * f / mv) if mv > 0 else STEADY_BOUND
            br = max(STEADY_BOUND, IRREGULAR_SIGMAS * sr * f / mr) if mr > 0 else STEADY_BOUND
            cat = "sensitive" if pt["sensitive"] else "irregular"
            row.update(cat=cat, vd=mv, rms=mr, sv=sv, sr=sr, bv=bv, br=br, starts=n)
        else:
            row.update(cat="steady", vd=one["vd"], rms=one["rms"], bv=STEADY_BOUND,
                       br=STEADY_BOUND, starts=1)
        dv = row["vd"] / pt["vd_sim"] - 1.0 if pt["vd_sim"] > 0 else float("inf")
        dr = row["rms"] / pt["rms_sim"] - 1.0 if pt["rms_sim"] > 0 else float("inf")
        row.update(dv=dv, dr=dr)
        ok = abs(dv) <= row["bv"] and abs(dr) <= row["br"]
        cls_ok = row["cat"] != "steady" or one["class"] == pt["class_sim"]
        row.update(ok=ok, cls_ok=cls_ok)
        if not ok or not cls_ok:
            fails.append(row)
        rows.append(row)
    return rows, fails


def fmt_row(r):
    pt, one = r["pt"], r["one"]
    s = ("%3d %-9s b %6.1f um k %8.3g Iw %7.3g zeta %.4f w_m %6.2f dw %5.2f T %.4f n %.1f"
         " | kappa %5.1f rho %.4f beta %.4f | rattle-sim v_d %.6g RMS %.6g cv %.4f class %d%s"
         % (r["i"], r["cat"], pt["b"] * 1e6, pt["k"], pt["iw"], pt["zeta"], pt["omega_m"],
            pt["dw"], pt["drag"], pt["order"], r["kappa"], r["rho"], r["beta"], pt["vd_sim"],
            pt["rms_sim"], pt["vd_cv"], pt["class_sim"], "" if pt["stable"] else " unsteady"))
    if r["cat"] == "steady":
        s += (" | plant v_d %.6g RMS %.6g cv %.4f class %d | diff v_d %+.2e RMS %+.2e"
              " (bound %.1f %%)%s%s"
              % (r["vd"], r["rms"], one["cv"], one["class"], r["dv"], r["dr"],
                 100 * STEADY_BOUND, "" if r["cls_ok"] else " CLASS DIFFERS",
                 "" if r["ok"] else " OUTSIDE"))
    else:
        s += (" | plant, mean of %d starts: v_d %.6g (sd %.2g) RMS %.6g (sd %.2g), start 0: v_d"
              " %.6g RMS %.6g cv %.4f class %d | diff v_d %+.2e (bound %.1f %%) RMS %+.2e"
              " (bound %.1f %%)%s"
              % (r["starts"], r["vd"], r["sv"], r["rms"], r["sr"], one["vd"], one["rms"],
                 one["cv"], one["class"], r["dv"], 100 * r["bv"], r["dr"], 100 * r["br"],
                 "" if r["ok"] else " OUTSIDE"))
        if r["cat"] == "sensitive":
            s += (" | single start (not asserted): rattle-sim v_d %.6g RMS %.6g, plant %+.2e %+.2e,"
                  " rattle-sim's starts v_d %.6g .. %.6g"
                  % (pt["vd_one"], pt["rms_one"], one["vd"] / pt["vd_one"] - 1,
                     one["rms"] / pt["rms_one"] - 1, pt["vd_lo"], pt["vd_hi"]))
    return s


def dist(xs):
    a = sorted(abs(x) for x in xs)
    if not a:
        return "none"
    med = a[len(a) // 2] if len(a) % 2 else 0.5 * (a[len(a) // 2 - 1] + a[len(a) // 2])
    return "median %.2e max %.2e" % (med, a[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Independent plant check: rattle-sim's fidelity truth against a generic "
                    "Runge-Kutta simulation of the same plant (docs/simulation.md, "
                    "'Independent check').")
    ap.add_argument("--sim", help="rattle-sim executable: draws the points and their truth")
    ap.add_argument("--csv-in", help="a `rattle-sim fidelity --csv` file instead of --sim")
    ap.add_argument("--points", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--settle", type=int, default=40, help="periods skipped (40)")
    ap.add_argument("--periods", type=int, default=160, help="periods measured (160)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--tol", type=float, default=1e-8,
                    help="integrator tolerance, relative to b and r_b dw (1e-8)")
    ap.add_argument("--converge", type=int, default=0, metavar="N",
                    help="also rerun the first N steady points at tol / 100 and print the change")
    ap.add_argument("--resettle", type=int, default=0, metavar="P",
                    help="rerun with P settling periods the steady points that rattle-sim found "
                         "periodic (cv < 1e-4) and this plant did not (cv >= 1e-3); printed, "
                         "not asserted")
    ap.add_argument("--spread", action="append", default=[], metavar="I,N,DPHASE",
                    help="print the spread of point I's v_d over N starts DPHASE rad apart "
                         "(how independent the starts are); repeatable, not asserted")
    ap.add_argument("--check", action="store_true", help="exit 1 when a bound is missed")
    a = ap.parse_args(argv)
    wall0 = time.time()
    if a.csv_in:
        path, cmdline = a.csv_in, "(points from %s)" % a.csv_in
        pts = read_points(path)
        settle, periods = a.settle, a.periods
    else:
        if not a.sim:
            ap.error("--sim or --csv-in is needed")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "fidelity.csv")
            cmd = [a.sim, "fidelity", "--points", str(a.points), "--seed", str(a.seed), "--jobs",
                   str(a.jobs), "--settle", str(a.settle), "--periods", str(a.periods), "--csv",
                   path]
            cmdline = "$ rattle-sim " + " ".join(cmd[1:-1]) + " FILE"
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            pts = read_points(path)
        settle, periods = a.settle, a.periods
    print("independent plant check of rattle-sim: %d points %s" % (len(pts), cmdline))
    print("plant.py: Dormand-Prince 5(4), tolerance %g of b and r_b dw, events on the step's "
          "quintic Hermite interpolant; %d settling + %d measured periods from the plant's start"
          % (a.tol, settle, periods))
    tasks = []
    for i, pt in enumerate(pts):
        for j in range(STARTS if irregular(pt) else 1):
            tasks.append((i, j, pt, settle, periods, a.tol))
    conv = [i for i, pt in enumerate(pts) if not irregular(pt)][:a.converge]
    ctasks = [(i, 0, pts[i], settle, periods, a.tol / 100) for i in conv]
    # the costliest first (contacts cost steps in proportion to kappa), for the two workers
    order = sorted(tasks + ctasks, key=lambda t: -plant_of(t[2]).wn / plant_of(t[2]).W)
    runs = {i: {} for i in range(len(pts))}
    cruns = {}
    cpu = 0.0
    steps = 0
    with multiprocessing.Pool(a.jobs) as pool:
        for i, j, res, tol in ((r[0], r[1], r[2], t[5]) for t, r in
                               zip(order, pool.imap(run_task, order))):
            cpu += res["cpu"]
            steps += res["steps"]
            if tol == a.tol:
                runs[i][j] = res
            else:
                cruns[i] = res
    rows, fails = compare(pts, runs)
    for r in rows:
        print(fmt_row(r))
    steady = [r for r in rows if r["cat"] == "steady"]
    irr = [r for r in rows if r["cat"] != "steady"]
    print("steady points (rattle-sim stable, not start-sensitive): %d of %d; |diff| v_d %s, "
          "RMS %s; bound %.1f %%: %d outside; class agreement %d of %d"
          % (len(steady), len(rows), dist([r["dv"] for r in steady]),
             dist([r["dr"] for r in steady]), 100 * STEADY_BOUND,
             sum(not r["ok"] for r in steady), sum(r["cls_ok"] for r in steady), len(steady)))
    print("irregular points (unsteady or start-sensitive, compared in the mean over starts): %d "
          "(%d start-sensitive); |diff| v_d %s, RMS %s; %d outside their bound (%.0f sd of the "
          "difference, at least %.1f %%)"
          % (len(irr), sum(r["cat"] == "sensitive" for r in irr), dist([r["dv"] for r in irr]),
             dist([r["dr"] for r in irr]), sum(not r["ok"] for r in irr), IRREGULAR_SIGMAS,
             100 * STEADY_BOUND))
    if conv:
        dv = [cruns[i]["vd"] / runs[i][0]["vd"] - 1 for i in conv]
        dr = [cruns[i]["rms"] / runs[i][0]["rms"] - 1 for i in conv]
        for i, x, y in zip(conv, dv, dr):
            print("convergence: point %d (rattle-sim cv %.4f) at tolerance %g: v_d %+.2e, RMS %+.2e"
                  % (i, pts[i]["vd_cv"], a.tol / 100, x, y))
        print("convergence: %d steady points again at tolerance %g: change of v_d %s, RMS %s"
              % (len(conv), a.tol / 100, dist(dv), dist(dr)))
    if a.resettle:
        late = [r for r in steady if r["pt"]["vd_cv"] < 1e-4 and r["one"]["cv"] >= 1e-3]
        rtasks = [(r["i"], 0, r["pt"], a.resettle, periods, a.tol) for r in late]
        with multiprocessing.Pool(a.jobs) as pool:
            for r, (i, _, res) in zip(late, pool.imap(run_task, rtasks)):
                cpu += res["cpu"]
                steps += res["steps"]
                print("late transient: point %d periodic in rattle-sim, plant cv %.4f after %d "
                      "settling periods (diff v_d %+.2e); after %d: cv %.4f, diff v_d %+.2e, "
                      "RMS %+.2e"
                      % (i, r["one"]["cv"], settle, r["dv"], a.resettle, res["cv"],
                         res["vd"] / r["pt"]["vd_sim"] - 1, res["rms"] / r["pt"]["rms_sim"] - 1))
        print("late transients (steady points periodic in rattle-sim, cv >= 1e-3 in the plant): "
              "%d, rerun with %d settling periods" % (len(late), a.resettle))
    nspread = 0
    for spec in a.spread:
        si, sn, sph = spec.split(",")
        si, sn, sph = int(si), int(sn), float(sph)
        pt = pts[si]
        stasks = [(si, 0, dict(pt), settle, periods, a.tol) for _ in range(sn)]
        nspread += sn
        for j, t in enumerate(stasks):
            t[2]["_phase"] = j * sph
        with multiprocessing.Pool(a.jobs) as pool:
            res = list(pool.imap(run_task_phase, stasks))
        vds = [r["vd"] for r in res]
        cpu += sum(r["cpu"] for r in res)
        steps += sum(r["steps"] for r in res)
        m = sum(vds) / sn
        sd = math.sqrt(sum((x - m) ** 2 for x in vds) / (sn - 1))
        print("spread: point %d, %d starts %g rad apart: v_d mean %.6g, sd %.2e of the mean; "
              "rattle-sim's truth %+.2e from that mean (%.1f sd)"
              % (si, sn, sph, m, sd / m, pt["vd_sim"] / m - 1, (pt["vd_sim"] - m) / sd))
    nlate = len(rtasks) if a.resettle else 0
    print("runs: %d (%d points, %d starts each where irregular%s%s%s), %d steps, %.1f s CPU, "
          "%.1f s wall with %d workers"
          % (len(tasks) + len(ctasks) + nlate + nspread, len(pts), STARTS,
             ", %d convergence reruns" % len(ctasks) if ctasks else "",
             ", %d late-transient reruns" % nlate if nlate else "",
             ", %d spread runs" % nspread if nspread else "", steps, cpu,
             time.time() - wall0, a.jobs))
    if fails:
        print("%s: %d point(s) outside the bounds: %s"
              % ("FAIL" if a.check else "note", len(fails),
                 ", ".join(str(r["i"]) for r in fails)))
        return 1 if a.check else 0
    print("PASS" if a.check else "all points within the bounds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
