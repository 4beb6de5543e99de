#!/usr/bin/env python3
"""The severity with a harmonic of the firing order in the drive (docs/physics.md section 10,
"One order"). Table 1 at 83.78 rad/s, order 3 at 12.57 rad/s plus one more order (6: the 2nd
harmonic, 9: the 3rd, 1.5: a half order) at 1, 2, 4, 6 rad/s and five phases: the simulated
truth (rattle-sim run, 3 s, kinematic drive) against the library's single-order severity at
equivalent amplitudes of the acceleration waveform (none: the firing order's own; peak: the peak
deceleration; rms: the acceleration's RMS; perperiod: the peak deceleration of each firing
period, severities averaged), evaluated by rattle-calib --delta (the ECU's fixed-point figure).
Last, the harmonics ratio h = k a / 12.57 of each row (k = 2 for order 6, 3 for order 9: the
acceleration of the harmonic relative to the firing order's, the estimator's
rattle_est_out_t.harmonics) and the smallest h at which the library's severity ("none") leaves
+-10 %, interpolated linearly in h between the amplitudes of one order and phase (from h = 0,
error 0): the report's flag threshold RATTLE_REPORT_HARMONICS_MAX is chosen below it.
Usage: harmonics.py BUILD_DIR (e.g. build/host); about 1 min."""
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

build = sys.argv[1] if len(sys.argv) > 1 else "build/host"
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ini = os.path.join(root, "examples", "table1.ini")
sim = os.path.join(build, "host-sim", "rattle-sim")
calib = os.path.join(build, "tools", "rattle-calib", "rattle-calib")
WM, A1 = 83.78, 12.57

grid = np.arange(6.0, 40.01, 0.5)
lib = []
for d in grid:
    out = subprocess.run([calib, "--delta", f"{d:g}", ini], capture_output=True, text=True,
                         check=True).stdout
    lib.append(float(re.search(r"ECU \(lib, fixed point[^:]*: ([0-9.]+) m", out).group(1)))
lib = np.array(lib)


def model(d):
    return float(np.interp(d, grid, lib))


th = np.linspace(0.0, 4.0 * np.pi, 40001)  # phase of order 3 over two firing periods
rows = []
with tempfile.TemporaryDirectory() as tmp:
    for o2 in (6.0, 9.0, 1.5):
        for a2 in (1.0, 2.0, 4.0, 6.0):
            for ph in (0.0, 0.7, 1.57, 3.14, 4.71):
                sc = os.path.join(tmp, "h.ini")
                with open(sc, "w") as f:
                    f.write(f"[scenario]\nname = h\ngearbox = {ini}\nduration = 3.0\nsettle = 0.5\n"
                            f"[drive]\nmode = kinematic\nomega_m = {WM}\norder1 = 3\namp1 = {A1}\n"
                            f"order2 = {o2:g}\namp2 = {a2:g}\nphase2 = {ph:g}\n"
                            "[plant]\ndrag = gearbox\noil_temp = 70\n")
                od = os.path.join(tmp, "out")
                subprocess.run([sim, "run", sc, "--out", od], capture_output=True, check=True)
                with open(os.path.join(od, "truth.csv")) as f:
                    truth = float(f.read().splitlines()[1].split(",")[2])
                dec = A1 * np.sin(th) + a2 * (o2 / 3.0) * np.sin(o2 / 3.0 * th + ph)
                half = len(th) // 2
                est = {
                    "none": model(A1),
                    "peak": model(dec.max()),
                    "rms": model(np.hypot(A1, o2 / 3.0 * a2)),
                    "perperiod": 0.5 * (model(dec[:half].max()) + model(dec[half:].max())),
                }
                rows.append((o2, a2, ph, truth, est))

print("severity error = library / simulated - 1, Table 1, order 3 at 12.57 rad/s plus one order")
print(f"{'order':>5} {'amp':>4} {'phase':>5} {'truth':>8}  " +
      " ".join(f"{k:>9}" for k in rows[0][4]))
for o2, a2, ph, truth, est in rows:
    print(f"{o2:5g} {a2:4g} {ph:5g} {truth:8.1f}  " +
          " ".join(f"{100 * (v / truth - 1):+8.1f}%" for v in est.values()))
for k in rows[0][4]:
    for o2 in (6.0, 9.0, 1.5):
        e = np.array([r[4][k] / r[3] - 1 for r in rows if r[0] == o2])
        print(f"{k:>9} order {o2:3g}: mean {100 * e.mean():+5.1f} %, from {100 * e.min():+5.1f} "
              f"to {100 * e.max():+5.1f} %")
# the harmonics ratio and where the severity error leaves +-10 %
print("harmonics ratio h = k amp / 12.57 (k = order / 3) and the library's severity error:")
cross = []
for o2 in (6.0, 9.0):
    k = o2 / 3.0
    for ph in (0.0, 0.7, 1.57, 3.14, 4.71):
        pts = [(0.0, 0.0)] + [(k * r[1] / A1, r[4]["none"] / r[3] - 1) for r in rows
                              if r[0] == o2 and r[2] == ph]
        print(f"  order {o2:g} phase {ph:4g}: " +
              ", ".join(f"h {h:.3f} {100 * e:+.1f} %" for h, e in pts[1:]))
        for (h0, e0), (h1, e1) in zip(pts, pts[1:]):
            if abs(e1) >= 0.10:
                # linear in h between the two points, |e| from |e0| to |e1|
                hc = h0 + (0.10 - abs(e0)) / (abs(e1) - abs(e0)) * (h1 - h0)
                cross.append((hc, o2, ph))
                break
hc, o2, ph = min(cross)
print(f"smallest h at which the severity error leaves +-10 %: {hc:.3f} (order {o2:g}, phase {ph:g}); "
      f"largest h of a row still within +-10 % (the error depends on the phase): "
      f"{max(k * r[1] / A1 for r in rows for k in [r[0] / 3.0] if r[0] in (6.0, 9.0) and abs(r[4]['none'] / r[3] - 1) < 0.10):.3f}")
