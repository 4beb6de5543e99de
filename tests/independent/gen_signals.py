#!/usr/bin/python3
"""Independent signal generator for rattle-analyze (python3 + numpy, double precision).

Written from the definitions of docs/estimator.md, docs/tooth-wheel.md and docs/physics.md, not
from the project's C generators. One shaft speed omega(t) per case:

    omega(t) = w_m(t) + s(t) * sum_j A_j cos(k_j theta_m(t) + phi_j)
    w_m(t)   = w0 + a t                     (a slow ramp of the mean, rad/s^2; a = 0: none)
    theta_m  = w0 t + a t^2 / 2             (the mean shaft angle, rad)
    s(t)     = w_m(t) / w0                  (1 without a ramp)

k_j are engine orders per shaft revolution: the firing order n_o (amplitude dw: Eq. 6's
delta_omega, a term of omega(t) in time with its phase n_o * integral of w_m), its 2nd and 3rd
harmonic, the half orders 0.5 .. n_o - 0.5 (cylinder imbalance). The factor s(t) is 1 without a
ramp; with one it makes the shaft angle closed form,

    theta(t) = theta_m(t) + sum_j A_j / (k_j w0) (sin(k_j theta_m + phi_j) - sin(phi_j)),

so the amplitude of every order follows the mean (dw s(t); the truth of a window is dw times its
mean over w0; check_independent.py prints how far that moves from dw).

Speed samples: omega at t = i / fs, plus white noise and a once-per-revolution runout
(r w0 cos(theta + phi_r)), quantized to 0.01 rad/s (the PinionSpeed signal, docs/bus.md).

Tooth edges: tooth k of N sits at the angle 2 pi k / N + e_k (e_k the pitch error, uniform in
+-pitch_deg from a seed; tooth 0 is the first after the gap, the gap's positions N-G .. N-1 emit
no edge); the sensor sees the apparent angle theta + eps sin(theta + phi_r) (runout: apparent
speed modulated by eps = r, a fraction of w0). Every edge time solves
theta_app(t) = 2 pi (rev N + k) / N + e_k by Newton on the closed form to 1e-12 s; the timer
latches count = floor(t clock) (mod 2^32) and the file's t is count / clock, so both agree.
"""
import json
import math
import sys

import numpy as np


def omega_terms(c):
    """(orders, amplitudes, phases) of the fluctuation of case dict c."""
    no = c["order"]
    rng = np.random.default_rng(c["seed"])
    ks = [no]
    amps = [c["dw"]]
    phs = [c["phase"]]
    for h, rel in ((2, c.get("harm2", 0.0)), (3, c.get("harm3", 0.0))):
        if rel:
            ks.append(h * no)
            amps.append(rel * c["dw"])
            phs.append(rng.uniform(0, 2 * math.pi))
    if c.get("half", 0.0):
        k = 0.5
        while k < no - 1e-9:
            ks.append(k)
            amps.append(c["half"] * c["dw"])
            phs.append(rng.uniform(0, 2 * math.pi))
            k += 0.5
    return np.array(ks), np.array(amps), np.array(phs)


def theta_m(c, t):
    return c["w0"] * t + 0.5 * c.get("ramp", 0.0) * t * t


def w_mean(c, t):
    return c["w0"] + c.get("ramp", 0.0) * t


def omega(c, t):
    """True shaft speed (rad/s) at times t (array)."""
    ks, amps, phs = omega_terms(c)
    tm = theta_m(c, t)
    s = w_mean(c, t) / c["w0"]
    osc = np.zeros_like(t)
    for k, a, p in zip(ks, amps, phs):
        osc += a * np.cos(k * tm + p)
    return w_mean(c, t) + s * osc


def theta(c, t):
    """True shaft angle (rad) at times t, closed form (the integral of omega)."""
    ks, amps, phs = omega_terms(c)
    tm = theta_m(c, t)
    th = tm.copy()
    for k, a, p in zip(ks, amps, phs):
        th += a / (k * c["w0"]) * (np.sin(k * tm + p) - math.sin(p))
    return th


def runout_phase(c):
    return np.random.default_rng(c["seed"] + 1000).uniform(0, 2 * math.pi)


def speed_samples(c):
    fs = c["fs"]
    n = int(round(c["dur"] * fs)) + 1
    t = np.arange(n) / fs
    w = omega(c, t)
    if c.get("runout", 0.0):
        w = w + c["runout"] * c["w0"] * np.cos(theta(c, t) + runout_phase(c))
    if c.get("noise", 0.0):
        w = w + np.random.default_rng(c["seed"] + 2000).normal(0.0, c["noise"], n)
    return t, np.round(w * 100.0) / 100.0


def pitch_errors(c):
    n = c["teeth"]
    e = np.radians(np.random.default_rng(c["seed"] + 3000).uniform(-1, 1, n) * c.get("pitch_deg", 0.0))
    e[0] = 0.0  # tooth 0 is the reference: the errors are relative to it
    return e


def edge_times(c):
    """True times (s) of the tooth edges and their tooth numbers."""
    n_t, gap = c["teeth"], c["gap"]
    e = pitch_errors(c)
    eps = c.get("runout", 0.0)
    phr = runout_phase(c)
    # the first revolution starts slightly before t = 0 so the first edge is tooth 0 at t > 0
    revs = int(math.ceil(c["dur"] * (c["w0"] + abs(c.get("ramp", 0.0)) * c["dur"]) / (2 * math.pi))) + 1
    k = np.arange(revs * n_t)
    tooth = k % n_t
    keep = tooth < n_t - gap
    k, tooth = k[keep], tooth[keep]
    target = 2 * math.pi * k / n_t + e[tooth] + c.get("angle0", 0.05)

    def app(tt):
        th = theta(c, tt)
        return th + eps * np.sin(th + phr) - eps * math.sin(phr)

    def dapp(tt):
        th = theta(c, tt)
        return omega(c, tt) * (1.0 + eps * np.cos(th + phr))

    # start from the angle tabulated every 0.1 ms (theta is monotonic: omega > 0), then Newton
    grid = np.arange(0.0, c["dur"] + 0.1, 1e-4)
    a_grid = app(grid)
    inside = target < a_grid[-1]
    k, tooth, target = k[inside], tooth[inside], target[inside]
    t = np.interp(target, a_grid, grid)
    for _ in range(60):
        step = (app(t) - target) / dapp(t)
        t = t - step
        if np.max(np.abs(step)) < 1e-13:
            break
    assert np.max(np.abs(step)) < 1e-12, "Newton did not converge"
    inside = t <= c["dur"]
    return t[inside], tooth[inside]


def write_speed(c, path, scale=1.0):
    """The speed CSV (scale: a control's deliberate error of the speed values)."""
    t, w = speed_samples(c)
    w = np.round(w * scale * 100.0) / 100.0
    with open(path, "w") as f:
        f.write("t,speed\n")
        for ti, wi in zip(t, w):
            f.write(f"{ti:.6f},{wi:.2f}\n")


def kept_edges(c):
    """Edge times and teeth as the file has them: with "drop_alt" [i0, n], every other edge of
    the n from index i0 is missing (a sensor that misses alternate teeth for a while)."""
    t, tooth = edge_times(c)
    if c.get("drop_alt"):
        i0, n = c["drop_alt"]
        i = np.arange(len(t))
        keep = ~((i >= i0) & (i < i0 + n) & ((i - i0) % 2 == 1))
        t, tooth = t[keep], tooth[keep]
    return t, tooth


def write_edges(c, path):
    t, _ = kept_edges(c)
    clock = c["clock"]
    cnt = np.floor(t * clock).astype(np.int64) + c.get("count0", 0)
    with open(path, "w") as f:
        f.write("t,count\n")
        for ci in cnt:
            f.write(f"{(ci - c.get('count0', 0)) / clock:.11f},{ci % (1 << 32)}\n")


if __name__ == "__main__":
    # gen_signals.py CASE.json OUT.csv: one case (the dict of this module's functions)
    case = json.loads(open(sys.argv[1]).read())
    (write_edges if case["kind"] == "edges" else write_speed)(case, sys.argv[2])
