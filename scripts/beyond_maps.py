#!/usr/bin/python3
"""The success maps of the beyond-the-paper grid and what held the failures:
scripts/beyond_maps.py SWEEP_OUT [--image PNG] [--table MD]

SWEEP_OUT is the folder `sim_host sweep` writes into (default out/sweep); it
reads grid_bungee/, grid_rope/ and grid_rigid/trials.json there (the sweeps of
scenarios/sweeps/beyond/). Rows of the map: the bungee at 0.5, 1, 2 and 4 times
the paper's force law, the rope at slack 0.02, 0.05 and 0.10 m, the rigid bar;
columns: the cord's height. A cell is the fraction of its trials that
succeeded; one panel per strategy. The table (Markdown, to stdout and --table)
gives per strategy the successes summed over the grid, and the failed trials
by what held them at the end (held_on: the torso, a link; "none" a trial that
timed out free) and whether the board detected anything (retractions 0: the
published method never reacted). A trial that ended in a sim_fault is never a
success and is counted apart."""
import json
import math
import os
import sys

GRIDS = [  # (sweep, axis that picks the row, its values, row label format)
    ("grid_bungee", "obstacles[0].force_scale", [0.5, 1, 2, 4], "bungee {}x"),
    ("grid_rope", "obstacles[0].slack", [0.02, 0.05, 0.1], "rope slack {} m"),
    ("grid_rigid", None, [None], "rigid bar"),
]
HEIGHT = "obstacles[0].height"
STRATEGY = "controller.strategy"


def read_rows(path):
    with open(path) as f:
        doc = json.load(f)
    if doc.get("format") != "untangle.sim_host.sweep":
        sys.exit("beyond_maps.py: %s is not a sweep's trials.json" % path)
    return doc["rows"]


def main(argv):
    args = list(argv)
    image = table_path = None
    if "--image" in args:
        i = args.index("--image")
        image = args[i + 1]
        del args[i:i + 2]
    if "--table" in args:
        i = args.index("--table")
        table_path = args[i + 1]
        del args[i:i + 2]
    out = args[0] if args else "out/sweep"
    trials = []  # (strategy, row label, height, row)
    for sweep, axis, values, label in GRIDS:
        path = os.path.join(out, sweep, "trials.json")
        if not os.path.exists(path):
            sys.exit("beyond_maps.py: %s: missing (run: sim_host sweep scenarios/sweeps/beyond/%s.yaml -j2)" % (path, sweep))
        for r in read_rows(path):
            v = r[axis] if axis else None
            if axis and v not in values:
                continue
            trials.append((r[STRATEGY], label.format(v) if axis else label, r[HEIGHT], r))
    # The baselines first, then the method and its variants; a name this list
    # does not know goes last, in alphabetical order.
    order = ["default", "high_step", "knee_forward", "always_retract", "ours", "ours_plus"]
    strategies = sorted({t[0] for t in trials}, key=lambda n: (order.index(n) if n in order else len(order), n))
    row_labels = []
    for sweep, axis, values, label in GRIDS:
        row_labels += [label.format(v) if axis else label for v in values]
    heights = sorted({t[2] for t in trials})

    lines = ["| strategy | successes | of trials | sim faults | failed: held on torso | hip pod | upper link / knee | lower link / toe | nothing at the end | failed with no retraction |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for s in strategies:
        mine = [t for t in trials if t[0] == s]
        ok = sum(1 for t in mine if t[3]["success"])
        faults = sum(1 for t in mine if t[3]["outcome"] == "sim_fault")
        failed = [t[3] for t in mine if not t[3]["success"] and t[3]["outcome"] != "sim_fault"]
        held = lambda names: sum(1 for r in failed if (r.get("held_on") or "") in names)
        silent = sum(1 for r in failed if (r.get("retractions") or 0) == 0)
        lines.append("| %s | %d | %d | %d | %d | %d | %d | %d | %d | %d |" % (
            s, ok, len(mine), faults, held({"torso"}), held({"hip_pod"}), held({"upper_link", "knee"}),
            held({"lower_link", "toe"}), held({""}), silent))
    # Cell by cell against ours: where a strategy falls more than one trial short.
    def cell_successes(strategy):
        cells = {}
        for t in trials:
            if t[0] == strategy:
                cells[(t[1], t[2])] = cells.get((t[1], t[2]), 0) + (1 if t[3]["success"] else 0)
        return cells
    if "ours" in strategies:
        ours_cells = cell_successes("ours")
        lines.append("")
        lines.append("| strategy | cells more than one trial below ours | cells above ours |")
        lines.append("|---|---|---|")
        for s in strategies:
            if s == "ours":
                continue
            mine = cell_successes(s)
            below = [k for k in ours_cells if mine.get(k, 0) < ours_cells[k] - 1]
            above = [k for k in ours_cells if mine.get(k, 0) > ours_cells[k]]
            lines.append("| %s | %d%s | %d |" % (s, len(below), (" (" + ", ".join("%s at %.2f m" % k for k in sorted(below)[:6]) + (", ..." if len(below) > 6 else "") + ")") if below else "", len(above)))
    table = "\n".join(lines) + "\n"
    sys.stdout.write(table)
    if table_path:
        tmp = table_path + ".tmp"
        with open(tmp, "w") as f:
            f.write(table)
        os.replace(tmp, table_path)

    if image:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(len(strategies), 1, figsize=(11, 2.7 * len(strategies)), squeeze=False)
        fig.subplots_adjust(hspace=0.45, top=0.95, bottom=0.06)
        for ax, s in zip(axes[:, 0], strategies):
            grid = [[math.nan] * len(heights) for _ in row_labels]
            for i, lab in enumerate(row_labels):
                for j, h in enumerate(heights):
                    cell = [t[3] for t in trials if t[0] == s and t[1] == lab and t[2] == h]
                    if cell:
                        grid[i][j] = sum(1 for r in cell if r["success"]) / len(cell)
            im = ax.imshow(grid, aspect="auto", cmap="RdYlGn", vmin=0, vmax=1, origin="upper")
            ax.set_yticks(range(len(row_labels)))
            ax.set_yticklabels(row_labels, fontsize=8)
            ax.set_xticks(range(0, len(heights), 2))
            ax.set_xticklabels(["%.2f" % heights[k] for k in range(0, len(heights), 2)], fontsize=8)
            total = sum(1 for t in trials if t[0] == s and t[3]["success"])
            n = sum(1 for t in trials if t[0] == s)
            ax.set_title("%s: %d of %d trials succeed" % (s, total, n), fontsize=10)
        axes[-1, 0].set_xlabel("cord height (m)")
        fig.colorbar(im, ax=axes[:, 0].tolist(), shrink=0.6, label="success (fraction of 3 trials)")
        tmp = image + ".tmp.png"
        fig.savefig(tmp, dpi=90)
        os.replace(tmp, image)


if __name__ == "__main__":
    main(sys.argv[1:])
