#!/usr/bin/python3
"""The body_hold table of README's "Beyond the paper": ours_plus with its
body_hold part on and off over the torso sweeps (scenarios/sweeps/beyond/
torso_*.yaml), from their trials.csv.

  scripts/body_hold_table.py out/sweep

Per obstacle kind and switch: successes, the failures by the surface that held
them (held_on), and over the successes the mean time to cross, the mean
electrical power in contact (P_o_W) and their product, an estimate of the
energy of a crossing (most of a crossing is in contact). Then the cells where
both succeed in every trial, paired: what body_hold costs where it is not
needed.
"""
import csv
import os
import sys
from collections import Counter, defaultdict

KINDS = ["torso_bungee", "torso_rope", "torso_rigid", "torso_soft_bungee"]
SWITCH = "controller.plus_body_hold"


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else float("nan")


def number(row, key):
    return float(row[key]) if row[key] != "" else None


def cell_key(row):
    return tuple((k, v) for k, v in row.items() if k.startswith("obstacles["))


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: body_hold_table.py SWEEP_DIR (holding torso_*/trials.csv)")
    base = argv[1]
    print("| cord | body_hold | successes | of trials | failed: held on torso | upper link / knee | lower link / toe "
          "| mean time of a success s | P_o W | energy of a success ≈ P_o × time, J |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    paired = []
    for kind in KINDS:
        path = os.path.join(base, kind, "trials.csv")
        if not os.path.exists(path):
            sys.exit(f"body_hold_table.py: {path}: missing (run sim_host sweep scenarios/sweeps/beyond/{kind}.yaml)")
        rows = list(csv.DictReader(open(path)))
        for on in ("true", "false"):
            rs = [r for r in rows if r[SWITCH] == on]
            ok = [r for r in rs if r["success"] == "true"]
            held = Counter(r["held_on"] for r in rs if r["success"] != "true")
            t = mean([number(r, "duration_s") for r in ok])
            p = mean([number(r, "P_o_W") for r in ok])
            e = mean([number(r, "P_o_W") * number(r, "duration_s") for r in ok if number(r, "P_o_W") is not None])
            print(f"| {kind[len('torso_'):]} | {'on' if on == 'true' else 'off'} | {len(ok)} | {len(rs)} | {held['torso']} "
                  f"| {held['upper_link'] + held['knee']} | {held['lower_link'] + held['toe']} | {t:.2f} | {p:.1f} | {e:.0f} |")
        cells = defaultdict(lambda: defaultdict(list))
        for r in rows:
            cells[cell_key(r)][r[SWITCH]].append(r)
        for cell in cells.values():
            if all(r["success"] == "true" for on in ("true", "false") for r in cell[on]):
                paired.append(cell)
    if paired:
        def both(key):
            return [mean([number(r, key) for r in cell[on]]) for cell in paired for on in ("true", "false")]
        n = len(paired)
        on_t = mean([mean([number(r, "duration_s") for r in c["true"]]) for c in paired])
        off_t = mean([mean([number(r, "duration_s") for r in c["false"]]) for c in paired])
        on_p = mean([mean([number(r, "P_o_W") for r in c["true"]]) for c in paired])
        off_p = mean([mean([number(r, "P_o_W") for r in c["false"]]) for c in paired])
        print()
        print(f"cells where every trial succeeds both ways: {n}; mean time {on_t:.2f} s on, {off_t:.2f} s off; "
              f"P_o {on_p:.1f} W on, {off_p:.1f} W off")


if __name__ == "__main__":
    main(sys.argv)
