#!/usr/bin/python3
"""Figures of the paper reproduction, drawn from sim_host's per-trial CSV logs.

  plot_paper.py fig5 OUT.png NO_RESET.csv RESET.csv WIRE.csv
      Observer estimates on the front-left leg through free and obstructed
      swings: without re-initialisation, with it, and into a breaking wire
      (the paper's Fig. 5).
  plot_paper.py fig7 OUT.png SOFT.csv ROPE.csv RIGID.csv
      Estimates of the front legs walking into a soft bungee, a slack rope and
      a rigid bar, time shifted so the first contact is at t = 0 (Fig. 7).

The CSV columns are those `sim_host run` writes (time_s, FL_r_hip, ...,
FL_tau_ext_knee, FL_stuck, FL_obstacle_links, ...). Uses Debian's
python3-matplotlib with the non-interactive Agg backend.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THRESHOLD_NM = 2.0
# Spirit's axes walking forward: s_hip = -1, s_knee = +1 (docs/METHOD.md section 3);
# plotted as s_j r_j so "opposing travel" is up for both joints.
SIGNS = {"hip": -1.0, "knee": 1.0}


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"plot_paper.py: {path}: no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def swing_spans(log, leg):
    """(start, end) times of the swings, from the phase column (swing: phase >= duty 0.5)."""
    spans, start = [], None
    for t, phase in zip(log["time_s"], log[f"{leg}_phase"]):
        swing = phase >= 0.5
        if swing and start is None:
            start = t
        if not swing and start is not None:
            spans.append((start, t))
            start = None
    if start is not None:
        spans.append((start, log["time_s"][-1]))
    return spans


def first_contact_time(log, legs):
    times = [t for leg in legs for t, links in zip(log["time_s"], log[f"{leg}_obstacle_links"]) if links > 0]
    return min(times) if times else None


def plot_leg(ax, log, leg, t0=0.0, label_prefix=""):
    t = [x - t0 for x in log["time_s"]]
    for joint, style in (("hip", "-"), ("knee", "--")):
        r = [SIGNS[joint] * v for v in log[f"{leg}_r_{joint}"]]
        ax.plot(t, r, style, lw=1.2, label=f"{label_prefix}{leg} {joint} estimate")
        truth = [SIGNS[joint] * v for v in log[f"{leg}_tau_ext_{joint}"]]
        ax.plot(t, truth, style, lw=0.8, alpha=0.5, label=f"{label_prefix}{leg} {joint} true (obstacle)")
    ax.axhline(THRESHOLD_NM, color="k", lw=0.8, ls=":", label="threshold 2 N m")
    # Stance loads reach tens of N m; the swing-phase story is within +-12.
    ax.set_ylim(-12.0, 12.0)
    ax.set_ylabel("s_j r_j (N m)")
    ax.grid(True, alpha=0.3)


def shade_swings(ax, log, leg, t0=0.0):
    for a, b in swing_spans(log, leg):
        ax.axvspan(a - t0, b - t0, color="0.9", zorder=0)


def fig5(out, no_reset, reset, wire):
    panels = [(no_reset, "without re-initialisation"), (reset, "with re-initialisation (ours)"),
              (wire, "breaking wire, with re-initialisation")]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for ax, (path, title) in zip(axes, panels):
        log = read_log(path)
        shade_swings(ax, log, "FL")
        plot_leg(ax, log, "FL")
        ax.set_title(f"FL leg, {title} (grey: swing)")
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def fig7(out, soft, rope, rigid):
    panels = [(soft, "soft bungee"), (rope, "rope (slack 0.05 m, assumed)"), (rigid, "rigid bar")]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for ax, (path, title) in zip(axes, panels):
        log = read_log(path)
        t0 = first_contact_time(log, ["FL", "FR"])
        if t0 is None:
            ax.set_title(f"{title}: no contact")
            continue
        shade_swings(ax, log, "FL", t0)
        plot_leg(ax, log, "FL", t0)
        ax.set_xlim(-0.3, 0.8)
        ax.set_title(f"front legs into a {title}; first contact at t = 0")
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time since first contact (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    if len(argv) != 6 or argv[1] not in ("fig5", "fig7"):
        sys.stderr.write(__doc__)
        return 2
    {"fig5": fig5, "fig7": fig7}[argv[1]](argv[2], argv[3], argv[4], argv[5])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
