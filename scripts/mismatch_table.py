#!/usr/bin/python3
"""The model-mismatch table: scripts/mismatch_table.py [SWEEP_OUT] [--table MD]

SWEEP_OUT is the folder `sim_host sweep` writes into (default out/sweep); it
reads the eight sweeps of scenarios/sweeps/beyond/mismatch_*.yaml there: per
error (leg mass, joint friction, torque constant, current bias), a 60 s free
walk (mismatch_<error>_free) and the paper's bungee at 0.15 m
(mismatch_<error>_bungee), each for ours and ours_plus, 3 trials a point;
and, where they are there, the values beyond +-30 % (the bias beyond +-1.1 A)
of mismatch_<error>_far_free and mismatch_<error>_far_bungee, merged in.

One Markdown row per error and value (to stdout, and to --table); each cell is
"ours / ours_plus":
  free: false detections   summed over the 3 free walks (every detection there
                           is false: nothing touches the legs)
  free: retractions        summed likewise: every one is a false reaction, the
                           detector's or one of ours_plus's own (held_load's
                           counts no detection)
  free: J/m                the mean energy per metre walked (energy_per_m_Jpm)
  free: walked             free walks that ran the 60 s out (a timeout; a fall
                           or a stall is a walk that broke)
  bungee: successes        of the 3 trials
  bungee: missed           missed detections summed over the 3 trials
  bungee: false            false detections summed over the 3 trials
  bungee: J/m              the mean energy per metre of the 3 trials
A trial that ended in a sim_fault counts in none of these and is listed under
the table."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # sweep_doc beside this script
from sweep_doc import read_sweep_doc  # noqa: E402

ERRORS = [  # (sweep stem, scenario key, label, value format)
    ("mass", "mismatch.leg_mass", "leg mass", "{:+.0%}"),
    ("friction", "mismatch.joint_friction", "joint friction", "{:+.0%}"),
    ("kt", "mismatch.torque_constant", "torque constant", "{:+.0%}"),
    ("bias", "mismatch.current_bias", "current bias", "{:+.3f} A"),
]
STRATEGIES = ["ours", "ours_plus"]
STRATEGY = "controller.strategy"


def read_rows(path):
    return read_sweep_doc(path, "mismatch_table.py")["rows"]


def load(out, stem, scene):
    name = "mismatch_%s_%s" % (stem, scene)
    path = os.path.join(out, name, "trials.json")
    if not os.path.exists(path):
        sys.exit("mismatch_table.py: %s: missing (run: sim_host sweep scenarios/sweeps/beyond/%s.yaml -j2)" % (path, name))
    return read_rows(path)


def load_far(out, stem, scene):
    """The rows of mismatch_<stem>_far_<scene>, or none if that sweep was not run."""
    path = os.path.join(out, "mismatch_%s_far_%s" % (stem, scene), "trials.json")
    return read_rows(path) if os.path.exists(path) else []


def group(rows, key):
    """(value, strategy) -> the rows that are not sim faults; and the faulted ones."""
    cells, faults = {}, []
    for r in rows:
        if r["outcome"] == "sim_fault":
            faults.append(r)
            continue
        cells.setdefault((r[key], r[STRATEGY]), []).append(r)
    return cells, faults


def pair(cells, value, fn):
    return " / ".join(fn(cells.get((value, s), [])) for s in STRATEGIES)


def total(field):
    return lambda rs: str(sum(r[field] for r in rs))


def mean_energy(rs):
    v = [r["energy_per_m_Jpm"] for r in rs if r["energy_per_m_Jpm"] is not None]
    return "%.0f" % (sum(v) / len(v)) if v else "-"


def walked(rs):
    return "%d" % sum(1 for r in rs if r["outcome"] == "timeout")


def successes(rs):
    return "%d" % sum(1 for r in rs if r["success"])


def table(out):
    head = ("| error | value | free: false detections | free: retractions | free: J/m | free: walked 60 s | "
            "bungee: successes | bungee: missed | bungee: false | bungee: J/m |")
    lines = [head, "|" + "---|" * 10]
    notes = []
    for stem, key, label, fmt in ERRORS:
        free, free_faults = group(load(out, stem, "free") + load_far(out, stem, "free"), key)
        bungee, bungee_faults = group(load(out, stem, "bungee") + load_far(out, stem, "bungee"), key)
        for r in free_faults + bungee_faults:
            notes.append("sim_fault: %s = %s, %s, trial %d (%s)" % (key, r[key], r[STRATEGY], r["trial"], r["fault"]))
        for value in sorted({v for v, _ in free} | {v for v, _ in bungee}):
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label, fmt.format(value),
                pair(free, value, total("false_detections")), pair(free, value, total("retractions")),
                pair(free, value, mean_energy),
                pair(free, value, walked), pair(bungee, value, successes),
                pair(bungee, value, total("missed_detections")), pair(bungee, value, total("false_detections")),
                pair(bungee, value, mean_energy)))
    text = "Each cell: ours / ours_plus; 3 trials a point (free: 60 s walks; bungee: 0.15 m).\n\n" + "\n".join(lines) + "\n"
    if notes:
        text += "\n" + "\n".join("- " + n for n in notes) + "\n"
    return text


def main(argv):
    args = list(argv)
    table_path = None
    if "--table" in args:
        i = args.index("--table")
        if i + 1 >= len(args):
            sys.exit("mismatch_table.py: --table needs a file name")
        table_path = args[i + 1]
        del args[i:i + 2]
    if len(args) > 1 or any(a.startswith("-") for a in args):
        sys.exit("usage: scripts/mismatch_table.py [SWEEP_OUT] [--table MD]")
    text = table(args[0] if args else "out/sweep")
    sys.stdout.write(text)
    if table_path:
        tmp = table_path + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, table_path)  # whole or not at all


if __name__ == "__main__":
    main(sys.argv[1:])
