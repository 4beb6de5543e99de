#!/usr/bin/env python3
"""Draw the four panels of the paper's Fig. 9 from rattle-sim's fig9.csv.

usage: plot_fig9.py FIG9_CSV OUT_DIR
Writes OUT_DIR/fig9.png (2 x 2 panels) and OUT_DIR/fig9_<param>.png (one panel each).
Called by `rattle-sim sweep`; needs python3-matplotlib (Debian)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("backlash", "(a) half backlash b", "b / b_Table1"),
    ("stiffness", "(b) mesh stiffness k_g", "k_g / k_g,Table1"),
    ("inertia", "(c) wheel inertia I_w", "I_w / I_w,Table1"),
    ("damping", "(d) damping factor zeta", "zeta"),
]


def load(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["param"], []).append(r)
    return rows


def draw(ax, rows, param, title, xlabel):
    x = [float(r["value"]) if param == "damping" else float(r["factor"]) for r in rows]
    ax.plot(x, [float(r["rms_sim_norm"]) for r in rows], "ko-", label="simulation (rattle-sim)")
    ax.plot(x, [float(r["rms_eq19_norm"]) for r in rows], "b--s", label="Eq. 19 (paper)")
    ax.plot(x, [float(r["rms_kin_norm"]) for r in rows], "r:^", label="exact kinematics")
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("RMS / RMS(Table 1)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    rows = load(sys.argv[1])
    out = sys.argv[2]
    missing = [p for p, _, _ in PANELS if p not in rows]
    if missing:
        sys.stderr.write("plot_fig9.py: %s lacks %s\n" % (sys.argv[1], ", ".join(missing)))
        return 1
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for ax, (param, title, xlabel) in zip(axes.flat, PANELS):
        draw(ax, rows[param], param, title, xlabel)
    fig.suptitle("Normalized first-impact RMS of the wheel acceleration (Fig. 9)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig9.png"), dpi=110)
    plt.close(fig)
    for param, title, xlabel in PANELS:
        fig, ax = plt.subplots(figsize=(5, 4))
        draw(ax, rows[param], param, title, xlabel)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig9_%s.png" % param), dpi=100)
        plt.close(fig)
    print("plots: %s/fig9.png and fig9_{backlash,stiffness,inertia,damping}.png" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
