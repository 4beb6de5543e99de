#!/usr/bin/env python3
"""analysis.png of a rattle-analyze run (docs/analyze.md): the speed the monitor received, its
mean speed and firing-order amplitude, and the severity of every gear pair over time.

Called by rattle-analyze with the output folder (updates.csv, speed.csv) and the labels; exit
status 3 when this python has no numpy/matplotlib (Debian: python3-matplotlib), 1 on other
errors. Values that were not available on the bus are empty fields and are not drawn."""
import argparse
import csv
import math
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:
    print(f"plot_analysis.py: {sys.executable} cannot import matplotlib ({e}); "
          "install python3-matplotlib or set RATTLE_PYTHON", file=sys.stderr)
    sys.exit(3)


def read(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        cols = {h: [] for h in head}
        for row in r:
            for h, v in zip(head, row):
                cols[h].append(v)
    return cols


def num(vals):
    return [float(v) if v != "" else math.nan for v in vals]


def top(vals):
    """Upper axis limit: 20 % above the largest finite value (1 if there is none)."""
    finite = [v for v in vals if not math.isnan(v)]
    return 1.2 * max(finite) if finite and max(finite) > 0 else 1.0


def uncertain_marks(upd, name, t, idx, labels, unmeasured_label):
    """The legend entries of pair name's uncertain marks: (label, [(t, index)]) per reason in
    its <name>_why column among the updates flagged uncertain (RattleStatus Uncertain), the
    label from labels (REASON -> text); then, when the input did not measure the harmonics
    (harmonics_unmeasured), (that text, []): no mark, a note."""
    why = upd[f"{name}_why"]
    unc = {}
    for tt, v, u, w in zip(t, idx, upd[f"{name}_uncertain"], why):
        if u == "1" and not math.isnan(v):
            unc.setdefault(w.split("+harmonics_unmeasured")[0], []).append((tt, v))
    out = [(labels.get(r, f"uncertain ({r})"), pts) for r, pts in sorted(unc.items())]
    n_unm = sum(1 for w in why if "harmonics_unmeasured" in w)
    if n_unm:
        out.append((f"{unmeasured_label} in {n_unm} of {len(why)} updates, not covered by the "
                    "uncertain marks", []))
    return out


def parse_args(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", required=True)
    ap.add_argument("--png", required=True)
    ap.add_argument("--gearbox", required=True)
    ap.add_argument("--input", required=True)
    ap.add_argument("--pair", action="append", default=[], help="NAME=IMPACT_MODEL")
    ap.add_argument("--uncertain-label", action="append", default=[], metavar="REASON=TEXT",
                    help="legend text of the updates flagged uncertain for REASON (the "
                         "<pair>_why of updates.csv; rattle-analyze passes "
                         "rattle_codec_uncertain_text() of rattle/codec.h for each reason)")
    ap.add_argument("--unmeasured-label", default="harmonics not measured",
                    help="legend text when <pair>_why says harmonics_unmeasured (the input did "
                         "not measure the harmonics: the uncertain marks do not cover them)")
    ap.add_argument("--kind", choices=("samples", "edges"), default="samples",
                    help="the input: speed samples (CSV, bus log) or tooth-edge times")
    return ap.parse_args(argv)


def main():
    a = parse_args()
    labels = dict(x.split("=", 1) for x in a.uncertain_label)
    upd = read(f"{a.dir}/updates.csv")
    spd = read(f"{a.dir}/speed.csv")
    t = num(upd["t_s"])
    fig, ax = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    models = ", ".join(p.replace("=", ": impact model ") for p in a.pair)
    fig.suptitle(f"rattle-analyze: gearbox {a.gearbox} ({models})\ninput {a.input}", fontsize=10)

    edges = a.kind == "edges"
    speed_label = ("tooth speed (edge input, one per tooth pitch)" if edges
                   else "speed received (bus, 0.01 rad/s)")
    ax[0].plot(num(spd["t"]), num(spd["speed"]), lw=0.4, color="0.45", label=speed_label)
    ax[0].plot(t, num(upd["omega_m_rad_s"]), lw=1.5, color="C0", label=r"$\omega_m$ estimate")
    ax[0].set_ylabel("shaft speed (rad/s)")
    ax[0].legend(loc="upper right", fontsize=8, framealpha=0.95)

    dw = num(upd["delta_omega_rad_s"])
    ax[1].plot(t, dw, lw=1.5, color="C1", label=r"$\Delta\omega$ (firing order)")
    ax[1].set_ylabel(r"$\Delta\omega$ (rad/s)")
    ax[1].set_ylim(0.0, top(dw))  # from zero: the wire's 0.01 rad/s steps are not structure
    q = ax[1].twinx()
    q.plot(t, num(upd["quality"]), lw=0.8, ls="--", color="C2", label="quality")
    q.set_ylabel("fit quality (1)")
    q.set_ylim(0.0, 1.05)
    h1, l1 = ax[1].get_legend_handles_labels()
    h2, l2 = q.get_legend_handles_labels()
    ax[1].legend(h1 + h2, l1 + l2, loc="lower right", fontsize=8)

    all_idx = []
    marks = {"none": "o", "single": "^", "double": "s"}
    for i, p in enumerate(a.pair):
        name, model = p.split("=", 1)
        idx = num(upd[f"{name}_index"])
        all_idx += idx
        ax[2].plot(t, idx, lw=1.2, color=f"C{i}", label=f"{name} ({model})")
        cls = upd[f"{name}_class"]
        for c, m in marks.items():
            pts = [(tt, v) for tt, v, k in zip(t, idx, cls) if k == c and not math.isnan(v)]
            if pts:
                ax[2].plot([x for x, _ in pts], [y for _, y in pts], m, ms=3, color=f"C{i}",
                           ls="none", label=f"{name}: {c}-sided" if c != "none" else f"{name}: no impact")
        for k, (label, pts) in enumerate(uncertain_marks(upd, name, t, idx, labels,
                                                          a.unmeasured_label)):
            if pts:
                ax[2].plot([x for x, _ in pts], [y for _, y in pts], "x+*"[k % 3], ms=6,
                           color=f"C{3 + k}", ls="none", label=f"{name}: {label}")
            else:  # nothing to mark: the legend says what the uncertain marks do not cover
                ax[2].plot([], [], ls="none", label=f"{name}: {label}")
    ax[2].set_ylabel("severity RMS / RMS_ref (x ref)")
    ax[2].set_ylim(0.0, top(all_idx))
    ax[2].set_xlabel("time since the first edge (s)" if edges
                     else "time since the first sample or frame (s)")
    # below the panel, not on it: a flat severity series at the top would sit under the legend
    ax[2].legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=3, fontsize=8,
                 frameon=False)
    for x in ax:
        x.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110, format="png", bbox_inches="tight")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (OSError, KeyError, ValueError, StopIteration) as e:
        print(f"plot_analysis.py: {e!r}", file=sys.stderr)
        sys.exit(1)
