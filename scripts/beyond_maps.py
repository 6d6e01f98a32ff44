#!/usr/bin/python3
"""The success maps of the beyond-the-paper grid and what held the failures:
scripts/beyond_maps.py SWEEP_OUT [--image PNG] [--energy-image PNG] [--table MD]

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
success and is counted apart.

Energy: --energy-image draws, beside the success maps, the energy per metre
walked (summary.json's energy_per_m_Jpm) on the same cells: the mean over the
cell's trials that succeeded (a failed trial's J/m is its start-up over the few
centimetres it made), blank where none did; one colour scale for every panel.
The energy table compares the strategies where they all did the same thing:
the mean J/m over the cells in which every trial of each strategy named
succeeded."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # sweep_doc beside this script
from sweep_doc import read_sweep_doc  # noqa: E402

GRIDS = [  # (sweep, axis that picks the row, its values, row label format)
    ("grid_bungee", "obstacles[0].force_scale", [0.5, 1, 2, 4], "bungee {}x"),
    ("grid_rope", "obstacles[0].slack", [0.02, 0.05, 0.1], "rope slack {} m"),
    ("grid_rigid", None, [None], "rigid bar"),
]
HEIGHT = "obstacles[0].height"
STRATEGY = "controller.strategy"


def read_rows(path):
    return read_sweep_doc(path, "beyond_maps.py")["rows"]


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
    energy_image = None
    if "--energy-image" in args:
        i = args.index("--energy-image")
        energy_image = args[i + 1]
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
    lines += [""] + energy_table(trials, strategies)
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
    if energy_image:
        draw_energy(trials, strategies, row_labels, heights, energy_image)


def cell_energy(trials, strategy, label, height):
    """Mean J/m over the cell's successful trials, or nan if none succeeded."""
    v = [t[3]["energy_per_m_Jpm"] for t in trials
         if t[0] == strategy and t[1] == label and t[2] == height and t[3]["success"]
         and t[3].get("energy_per_m_Jpm") is not None]
    return sum(v) / len(v) if v else math.nan


def all_succeed_cells(trials, names):
    """The (row, height) cells in which every trial of every strategy in `names` succeeded."""
    cells = {}
    for t in trials:
        if t[0] in names:
            ok, n = cells.get((t[1], t[2]), (0, 0))
            cells[(t[1], t[2])] = (ok + (1 if t[3]["success"] else 0), n + 1)
    per = len(names)
    return sorted(k for k, (ok, n) in cells.items() if ok == n and n >= per)


def energy_table(trials, strategies):
    """Mean J/m of each strategy over the cells where every strategy of a set succeeded in every trial."""
    lines = ["| cells where every trial succeeds, of | cells | " + " | ".join("%s J/m" % s for s in strategies) + " |",
             "|---|---|" + "---|" * len(strategies)]
    sets = [strategies, [s for s in strategies if s != "default"]]
    for names in sets:
        cells = all_succeed_cells(trials, names)
        row = []
        for s in strategies:
            v = [cell_energy(trials, s, lab, h) for lab, h in cells]
            v = [x for x in v if not math.isnan(x)]
            row.append("%.1f" % (sum(v) / len(v)) if v and s in names else "-")
        lines.append("| %s | %d | %s |" % (", ".join(names), len(cells), " | ".join(row)))
    return lines


def draw_energy(trials, strategies, row_labels, heights, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    grids = {}
    for s in strategies:
        grids[s] = [[cell_energy(trials, s, lab, h) for h in heights] for lab in row_labels]
    values = sorted(v for g in grids.values() for row in g for v in row if not math.isnan(v))
    if not values:
        sys.exit("beyond_maps.py: no successful trial has an energy_per_m_Jpm (sweeps from before the field?)")
    # One scale for every panel; the top at the 98th percentile so that a few
    # slow successes do not wash out the rest.
    vmin, vmax = values[0], values[min(len(values) - 1, int(0.98 * len(values)))]
    fig, axes = plt.subplots(len(strategies), 1, figsize=(11, 2.7 * len(strategies)), squeeze=False)
    fig.subplots_adjust(hspace=0.45, top=0.95, bottom=0.06)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("#dddddd")
    for ax, s in zip(axes[:, 0], strategies):
        im = ax.imshow(grids[s], aspect="auto", cmap=cmap, vmin=vmin, vmax=vmax, origin="upper")
        ax.set_yticks(range(len(row_labels)))
        ax.set_yticklabels(row_labels, fontsize=8)
        ax.set_xticks(range(0, len(heights), 2))
        ax.set_xticklabels(["%.2f" % heights[k] for k in range(0, len(heights), 2)], fontsize=8)
        mine = [v for row in grids[s] for v in row if not math.isnan(v)]
        ax.set_title("%s: energy per metre walked, mean over the successful trials (%d cells; grey: none succeeded)"
                     % (s, len(mine)), fontsize=10)
    axes[-1, 0].set_xlabel("cord height (m)")
    fig.colorbar(im, ax=axes[:, 0].tolist(), shrink=0.6, label="J/m")
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, path)


if __name__ == "__main__":
    main(sys.argv[1:])
