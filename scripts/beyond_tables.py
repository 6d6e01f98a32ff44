#!/usr/bin/python3
"""The beyond-the-paper tables besides the maps (make beyond):
scripts/beyond_tables.py [SWEEP_OUT] [--ablation MD] [--free-walk MD] [--validation MD]

SWEEP_OUT is the folder the sweeps were written into (default out/sweep; make
beyond uses out/beyond/sweeps), one folder per sweep named as its file's stem.
Each table goes to stdout, and as Markdown to the file named (written whole or
not at all).

Ablation (ablation_{bungee,rope,rigid}, grid_{bungee,rope,rigid}): the ablation
sweeps give the plus_ keys as linked variants (all on, each off in turn, all
off; a factorial over them reads the same); this script picks out those rows.
The additions and their order are read from the one table that defines them,
kPlusPartNames in reaction/include/reaction/swing_reaction.hpp. Rows: all on,
without <name> for each entry (that key false, every other true), all off
(= ours), then the grid's ours_plus, ours and always_retract on the same cells
for reference; per obstacle kind the successes out of the trials (3 a cell),
and over every kind the retractions and false detections. Two checks follow,
trial for trial over every summary field: all off against the grid's ours (it
must be identical: ours_plus with no addition is ours bit for bit), and all on
against the grid's ours_plus (the same scenario, another sweep).

Free walks (free_walk_forward, free_walk_backward): per strategy the walks,
how many ran the whole 60 s, false detections and retractions summed, and the
mean P_f, v_f and energy per metre.

Validation (every validation_* folder in SWEEP_OUT, from
scenarios/sweeps/beyond/validation_*.yaml): successes out of the trials per
strategy per sweep. With none, nothing is written (an older --validation file
is removed, so it cannot pass for this run's).

A trial that ended in a sim_fault is never a success; the faults are counted
apart in each table."""
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # sweep_doc beside this script
from sweep_doc import read_sweep_doc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PLUS_HEADER = os.path.join(HERE, "..", "reaction", "include", "reaction", "swing_reaction.hpp")
STRATEGY = "controller.strategy"
KINDS = ["bungee", "rope", "rigid"]
ORDER = ["default", "high_step", "knee_forward", "always_retract", "ours", "ours_plus"]


def plus_parts():
    """[(name, scenario key)] of kPlusPartNames, in the table's order."""
    with open(PLUS_HEADER) as f:
        text = f.read()
    m = re.search(r"kPlusPartNames\[\]\s*=\s*\{(.*?)\};", text, re.S)
    if not m:
        sys.exit("beyond_tables.py: %s: no kPlusPartNames table" % PLUS_HEADER)
    parts = re.findall(r'\{\s*kPlus\w+\s*,\s*"(\w+)"\s*,\s*"(\w+)"\s*\}', m.group(1))
    if not parts:
        sys.exit("beyond_tables.py: %s: kPlusPartNames has no entry this script can read" % PLUS_HEADER)
    return parts


def load(out, name, required=True):
    path = os.path.join(out, name, "trials.json")
    if not os.path.exists(path):
        if not required:
            return None
        sys.exit("beyond_tables.py: %s: missing (run: sim_host sweep scenarios/sweeps/beyond/%s.yaml -j2 --out %s)"
                 % (path, name, os.path.join(out, name)))
    return read_sweep_doc(path, "beyond_tables.py")


def axis_keys(doc):
    return [a["key"] for a in doc["axes"]]


def summary_columns(doc):
    """The per-trial summary fields: every column after the point, trial, seed and axes."""
    skip = {"point", "trial", "seed"} | set(axis_keys(doc))
    return [c for c in doc["columns"] if c not in skip]


def cell_key(doc, row):
    """The cell a row belongs to (its axis values other than the strategy and the plus_ switches) and its trial."""
    return tuple((k, row[k]) for k in axis_keys(doc) if k != STRATEGY and not k.startswith("controller.plus_")) + (
        ("trial", row["trial"]),)


def is_fault(row):
    return row["outcome"] == "sim_fault"


def tally(rows):
    ok = sum(1 for r in rows if r["success"])
    return {"ok": ok, "n": len(rows), "faults": sum(1 for r in rows if is_fault(r)),
            "retractions": sum(r.get("retractions") or 0 for r in rows),
            "false": sum(r.get("false_detections") or 0 for r in rows)}


def write(path, text):
    if not path:
        return
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def identical(doc_a, rows_a, doc_b, rows_b):
    """(trials of rows_a whose cell and trial rows_b has with every summary field equal, trials compared, first difference)."""
    fields = [c for c in summary_columns(doc_a) if c in set(summary_columns(doc_b))]
    by_cell = {cell_key(doc_b, r): r for r in rows_b}
    same, first = 0, ""
    for r in rows_a:
        other = by_cell.get(cell_key(doc_a, r))
        diff = "no such trial" if other is None else next((c for c in fields if r.get(c) != other.get(c)), "")
        if not diff:
            same += 1
        elif not first:
            first = "%s: %s" % (", ".join("%s %s" % kv for kv in cell_key(doc_a, r)), diff)
    return same, len(rows_a), first


def ablation_table(out):
    parts = plus_parts()
    variants = [("all on", set())] + [("without " + name, {name}) for name, _ in parts] + \
               [("all off (= ours)", {name for name, _ in parts})]
    rows = {v: {} for v, _ in variants}      # variant -> kind -> rows
    reference = {s: {} for s in ("ours_plus", "ours", "always_retract")}
    notes, checks = [], []
    for kind in KINDS:
        abl = load(out, "ablation_" + kind)
        grid = load(out, "grid_" + kind)
        present = [(name, key) for name, key in parts if "controller." + key in axis_keys(abl)]
        for name, key in parts:
            if (name, key) not in present:
                notes.append("ablation_%s has no axis controller.%s: its rows ran with %s on, and the rows "
                             "without it are missing" % (kind, key, name))
        for v, off in variants:
            picked = [r for r in abl["rows"]
                      if {name for name, key in present if r["controller." + key] is False} == off]
            if len(present) < len(parts) and off and not off <= {n for n, _ in present}:
                picked = []
            rows[v][kind] = picked
        for s in reference:
            reference[s][kind] = [r for r in grid["rows"] if r[STRATEGY] == s]
        for v, s in (("all off (= ours)", "ours"), ("all on", "ours_plus")):
            same, n, first = identical(abl, rows[v][kind], grid, reference[s][kind])
            checks.append((v, s, kind, same, n, first))
    head = "| variant | " + " | ".join("%s successes" % k for k in KINDS) + \
           " | all successes | retractions | false detections | sim faults |"
    lines = ["Successes of the trials (3 a cell); retractions and false detections summed over every kind.", "",
             head, "|" + "---|" * (len(KINDS) + 5)]

    def line(label, per_kind):
        t = {k: tally(per_kind.get(k, [])) for k in KINDS}
        ok, n = sum(x["ok"] for x in t.values()), sum(x["n"] for x in t.values())
        cells = ["%d / %d" % (t[k]["ok"], t[k]["n"]) if t[k]["n"] else "-" for k in KINDS]
        if n == 0:  # not in the sweeps (a part without an axis)
            lines.append("| %s | %s | - | - | - | - |" % (label, " | ".join(cells)))
            return
        lines.append("| %s | %s | %d / %d | %d | %d | %d |" % (
            label, " | ".join(cells), ok, n, sum(x["retractions"] for x in t.values()),
            sum(x["false"] for x in t.values()), sum(x["faults"] for x in t.values())))

    for v, _ in variants:
        line(v, rows[v])
    for s in reference:
        line("%s (grid)" % s, reference[s])
    lines.append("")
    for v, s, kind, same, n, first in checks:
        if n == 0:
            lines.append("- %s against the grid's %s, %s: not in the sweep" % (v, s, kind))
            continue
        verdict = "identical" if same == n and n > 0 else "DIFFERENT"
        lines.append("- %s against the grid's %s, %s: %d of %d trials identical in every summary field: %s%s" % (
            v, s, kind, same, n, verdict, "" if not first else " (first difference: %s)" % first))
    lines += ["- note: " + n for n in notes]
    return "\n".join(lines) + "\n"


def mean(values):
    v = [x for x in values if x is not None]
    return sum(v) / len(v) if v else None


def number(v, fmt):
    return fmt % v if v is not None else "-"


def free_walk_table(out):
    lines = ["| walk | strategy | walks | ran 60 s | false detections | retractions | P_f W | v_f m/s | J/m | sim faults |",
             "|" + "---|" * 10]
    for name, label in (("free_walk_forward", "forward"), ("free_walk_backward", "backward")):
        doc = load(out, name)
        strategies = sorted({r[STRATEGY] for r in doc["rows"]},
                            key=lambda s: (ORDER.index(s) if s in ORDER else len(ORDER), s))
        for s in strategies:
            rs = [r for r in doc["rows"] if r[STRATEGY] == s]
            good = [r for r in rs if not is_fault(r)]
            lines.append("| %s | %s | %d | %d | %d | %d | %s | %s | %s | %d |" % (
                label, s, len(rs), sum(1 for r in good if r["outcome"] == "timeout"),
                sum(r["false_detections"] or 0 for r in good), sum(r["retractions"] or 0 for r in good),
                number(mean(r["P_f_W"] for r in good), "%.2f"), number(mean(r["v_f_mps"] for r in good), "%.3f"),
                number(mean(r.get("energy_per_m_Jpm") for r in good), "%.1f"), len(rs) - len(good)))
    return "\n".join(lines) + "\n"


def validation_table(out):
    """The validation sweeps' table, or None when there is none."""
    names = sorted(d for d in os.listdir(out) if d.startswith("validation_") and
                   os.path.exists(os.path.join(out, d, "trials.json"))) if os.path.isdir(out) else []
    if not names:
        return None
    docs = {n: load(out, n) for n in names}
    strategy_of = lambda r: r.get(STRATEGY, "(the base's strategy)")
    strategies = sorted({strategy_of(r) for d in docs.values() for r in d["rows"]},
                        key=lambda s: (ORDER.index(s) if s in ORDER else len(ORDER), s))
    lines = ["Successes of the trials per strategy (scenarios/sweeps/beyond/<sweep>.yaml).", "",
             "| sweep | " + " | ".join(strategies) + " | sim faults |", "|" + "---|" * (len(strategies) + 2)]
    for n in names:
        rows = docs[n]["rows"]
        cells = []
        for s in strategies:
            t = tally([r for r in rows if strategy_of(r) == s])
            cells.append("%d / %d" % (t["ok"], t["n"]) if t["n"] else "-")
        lines.append("| %s | %s | %d |" % (n, " | ".join(cells), sum(1 for r in rows if is_fault(r))))
    return "\n".join(lines) + "\n"


def main(argv):
    args = list(argv)
    paths = {}
    for opt in ("--ablation", "--free-walk", "--validation"):
        if opt in args:
            i = args.index(opt)
            if i + 1 >= len(args):
                sys.exit("beyond_tables.py: %s needs a file name" % opt)
            paths[opt] = args[i + 1]
            del args[i:i + 2]
    if len(args) > 1 or any(a.startswith("-") for a in args):
        sys.exit("usage: scripts/beyond_tables.py [SWEEP_OUT] [--ablation MD] [--free-walk MD] [--validation MD]")
    out = args[0] if args else "out/sweep"
    ablation = ablation_table(out)
    sys.stdout.write("Ablation of ours_plus\n\n" + ablation + "\n")
    write(paths.get("--ablation"), ablation)
    free = free_walk_table(out)
    sys.stdout.write("Free walks (60 s, 3 trials a strategy)\n\n" + free + "\n")
    write(paths.get("--free-walk"), free)
    validation = validation_table(out)
    if validation is None:
        sys.stdout.write("Validation: no validation_* sweep in %s\n" % out)
        if paths.get("--validation") and os.path.exists(paths["--validation"]):
            os.remove(paths["--validation"])
    else:
        sys.stdout.write("Validation\n\n" + validation)
        write(paths.get("--validation"), validation)


if __name__ == "__main__":
    main(sys.argv[1:])
