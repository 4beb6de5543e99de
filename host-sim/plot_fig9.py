#!/usr/bin/env python3
"""Draw the paper's Fig. 9 from rattle-sim's fig9.csv.

usage: plot_fig9.py FIG9_CSV OUT_DIR
Writes OUT_DIR/fig9.png (2 x 2 normalized panels), OUT_DIR/fig9_<param>.png (one panel each)
and OUT_DIR/fig9_absolute.png (absolute RMS: simulated, rebound model, paper model, kinematic
model).
Every figure names the operating point and the drag. Simulated points carry error bars of
+-2 standard errors of the period mean (rms_sim_sem); unsteady points (class changes or
cv(v_d) >= 5 %) are drawn as open red circles. Rebound-model points whose report the library
flags uncertain (fig9.csv's uncertain = 1, the bus's Uncertain bit) carry an orange cross, its
legend in the words of every readout (RATTLE_CODEC_UNCERTAIN_TEXT). The normalized axes span at least 0.5 .. 1.5 so
that the simulation's noise (a few per cent) does not look like structure.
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


def op_text(rows):
    r = next(iter(rows.values()))[0]
    return ("omega_m %.2f rad/s, dw %.2f rad/s, order %s, drag %.4g N m at %s degC"
            % (float(r["omega_m"]), float(r["dw"]), r["order"], float(r["drag"]), r["oil_temp"]))


def xs(rows, param):
    return [float(r["value"]) if param == "damping" else float(r["factor"]) for r in rows]


def sim_points(ax, x, y, sem, stable, label):
    err = [2.0 * s * v for s, v in zip(sem, y)]
    ax.errorbar(x, y, yerr=err, fmt="k-", capsize=3, label=label + " (+-2 s.e.)")
    st = [(a, b) for a, b, s in zip(x, y, stable) if s]
    un = [(a, b) for a, b, s in zip(x, y, stable) if not s]
    if st:
        ax.plot([a for a, _ in st], [b for _, b in st], "ko")
    if un:
        ax.plot([a for a, _ in un], [b for _, b in un], "o", mfc="none", mec="r", ms=9,
                label="unsteady (simulation)")


# RATTLE_CODEC_UNCERTAIN_TEXT of lib/include/rattle/codec.h (the words every readout prints)
UNCERTAIN_TEXT = "uncertain (irregular rattle; may be off by more than 10 %)"


def uncertain_points(ax, x, y, rows):
    """An orange cross on each rebound point flagged uncertain (none: nothing drawn)."""
    pts = [(a, b) for a, b, r in zip(x, y, rows) if r["uncertain"] == "1"]
    if pts:
        ax.plot([a for a, _ in pts], [b for _, b in pts], "x", color="darkorange", ms=11, mew=2,
                label="rebound " + UNCERTAIN_TEXT)


def draw(ax, rows, param, title, xlabel):
    x = xs(rows, param)
    sn = [float(r["rms_sim_norm"]) for r in rows]
    sim_points(ax, x, sn, [float(r["rms_sim_sem"]) for r in rows],
               [r["stable"] == "1" for r in rows], "simulation")
    ax.plot(x, [float(r["rms_eq19_norm"]) for r in rows], "b--s", label="Eq. 19 (paper)")
    ax.plot(x, [float(r["rms_kin_norm"]) for r in rows], "r:^", label="exact kinematics")
    reb = [float(r["rms_reb_norm"]) for r in rows]
    ax.plot(x, reb, "g-.d", label="rebound (default)")
    uncertain_points(ax, x, reb, rows)
    ys = sn + [float(r[k]) for r in rows for k in ("rms_eq19_norm", "rms_kin_norm",
                                                   "rms_reb_norm")]
    ax.set_ylim(min(0.5, 0.95 * min(ys)), max(1.5, 1.05 * max(ys)))
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("RMS / RMS(Table 1)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def draw_abs(ax, rows, param, title, xlabel):
    x = xs(rows, param)
    sim = [float(r["rms_sim"]) for r in rows]
    sim_points(ax, x, sim, [float(r["rms_sim_sem"]) for r in rows],
               [r["stable"] == "1" for r in rows], "simulation")
    reb = [float(r["rms_reb"]) for r in rows]
    ax.plot(x, reb, "g-.d", label="rebound model (default)")
    uncertain_points(ax, x, reb, rows)
    ax.plot(x, [float(r["rms_paper"]) for r in rows], "b--s", label="paper model")
    kin = [float(r["rms_kin_lib"]) for r in rows]
    ax.plot(x, kin, "r:^", label="kinematic model")
    ax.set_ylim(0.0, 1.1 * max(sim + kin + [float(r["rms_paper"]) for r in rows]))
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("first-impact RMS, m/s^2")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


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
    op = op_text(rows)
    for name, fn, what in (("fig9.png", draw, "Normalized"), ("fig9_absolute.png", draw_abs,
                                                              "Absolute")):
        fig, axes = plt.subplots(2, 2, figsize=(10, 8.5))
        for ax, (param, title, xlabel) in zip(axes.flat, PANELS):
            fn(ax, rows[param], param, title, xlabel)
        fig.suptitle("%s first-impact RMS of the wheel acceleration (Fig. 9)\n%s" % (what, op),
                     fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=110)
        plt.close(fig)
    for param, title, xlabel in PANELS:
        fig, ax = plt.subplots(figsize=(5, 4.4))
        draw(ax, rows[param], param, title, xlabel)
        fig.suptitle(op, fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig9_%s.png" % param), dpi=100)
        plt.close(fig)
    print("plots: %s/fig9.png, fig9_absolute.png and fig9_{backlash,stiffness,inertia,damping}.png"
          % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
