#!/usr/bin/python3
"""scripts/beyond_tables.py on synthetic sweeps of known outcomes: the
ablation factorial over every plus_ key of kPlusPartNames, in which cell c
succeeds exactly when addition c mod P is on, so all on succeeds everywhere,
"without <name>" fails exactly that addition's cells, all off nowhere; the
grid's ours rows equal the all-off rows except one edited field in the rope
sweep, which the check must call DIFFERENT while the others are identical;
the free walks and a validation sweep of known counts; and no validation
table when there is no validation sweep (an old one is removed)."""
import importlib.util
import itertools
import json
import os
import re
import subprocess
import sys
import tempfile

KINDS = ["bungee", "rope", "rigid"]


def load_script(source):
    spec = importlib.util.spec_from_file_location("beyond_tables", os.path.join(source, "scripts", "beyond_tables.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_sweep(out, name, axes, rows):
    columns = ["point", "trial", "seed"] + [a for a, _ in axes] + [
        "outcome", "success", "distance_m", "P_f_W", "v_f_mps", "energy_per_m_Jpm", "retractions",
        "false_detections", "held_on", "fault"]
    doc = {"format": "untangle.sim_host.sweep", "version": 1, "sweep": name,
           "axes": [{"key": a, "values": v} for a, v in axes], "columns": columns, "rows": rows}
    os.makedirs(os.path.join(out, name))
    with open(os.path.join(out, name, "trials.json"), "w") as f:
        json.dump(doc, f)


def trial(point, values, success, distance=1.4):
    r = {"point": point, "trial": 0, "seed": 1}
    r.update(values)
    r.update({"outcome": "success" if success else "stall", "success": success, "distance_m": distance,
              "P_f_W": None, "v_f_mps": None, "energy_per_m_Jpm": None, "retractions": 2,
              "false_detections": 0, "held_on": None if success else "torso", "fault": None})
    return r


def build(out, parts):
    keys = ["controller." + key for _, key in parts]
    cells = [0.05 + 0.01 * c for c in range(2 * len(parts))]
    for kind in KINDS:
        rows, point = [], 0
        for on in itertools.product([True, False], repeat=len(parts)):
            for c, h in enumerate(cells):
                values = {"controller.strategy": "ours_plus", "obstacles[0].height": h}
                values.update(dict(zip(keys, on)))
                rows.append(trial(point, values, on[c % len(parts)]))
                point += 1
        axes = [("controller.strategy", ["ours_plus"])] + [(k, [True, False]) for k in keys] + \
               [("obstacles[0].height", cells)]
        write_sweep(out, "ablation_" + kind, axes, rows)
        grid, point = [], 0
        for s in ("always_retract", "ours", "ours_plus"):
            for c, h in enumerate(cells):
                values = {"controller.strategy": s, "obstacles[0].height": h}
                ok = s != "ours"  # ours = all off: no cell; ours_plus = all on and always_retract: every cell
                # One edited field in the rope's ours rows: the check must see it.
                distance = 0.7 if (kind == "rope" and s == "ours" and c == 1) else 1.4
                grid.append(trial(point, values, ok, distance))
                point += 1
        write_sweep(out, "grid_" + kind, [("controller.strategy", ["always_retract", "ours", "ours_plus"]),
                                          ("obstacles[0].height", cells)], grid)
    for name in ("free_walk_forward", "free_walk_backward"):
        rows = []
        for p, s in enumerate(("default", "ours", "ours_plus")):
            for k in range(3):
                r = trial(p, {"controller.strategy": s}, False)
                r.update({"outcome": "timeout", "trial": k, "P_f_W": 58.0 + k, "v_f_mps": 0.5,
                          "energy_per_m_Jpm": 115.0, "retractions": 0, "false_detections": 1 if s == "ours" else 0})
                rows.append(r)
        write_sweep(out, name, [("controller.strategy", ["default", "ours", "ours_plus"])], rows)


def table_rows(text):
    return {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
            for line in text.splitlines() if line.startswith("| ") and not line.startswith("| variant")
            and not line.startswith("| walk") and not line.startswith("| sweep")}


def verdict(check_line):
    """"identical" or "DIFFERENT": the word after "every summary field: "."""
    m = re.search(r"every summary field: (identical|DIFFERENT)", check_line)
    return m.group(1) if m else None


def run(source, out, extra):
    return subprocess.run(["/usr/bin/python3", os.path.join(source, "scripts", "beyond_tables.py"), out] + extra,
                          capture_output=True, text=True, timeout=120)


def main(source):
    parts = load_script(source).plus_parts()
    assert len(parts) >= 3 and parts[0][0] == "free_by_load", parts  # read from the header, in its order
    n = 2 * len(parts)
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "sweeps")
        build(out, parts)
        md = {k: os.path.join(tmp, k + ".md") for k in ("ablation", "free", "validation")}
        with open(md["validation"], "w") as f:
            f.write("an old table\n")
        r = run(source, out, ["--ablation", md["ablation"], "--free-walk", md["free"], "--validation", md["validation"]])
        assert r.returncode == 0, r.stderr
        with open(md["ablation"]) as f:
            ablation = f.read()
        rows = table_rows(ablation)
        expect = {"all on": n, "all off (= ours)": 0, "ours_plus (grid)": n, "ours (grid)": 0, "always_retract (grid)": n}
        for name, _ in parts:
            expect["without " + name] = n - 2
        for label, ok in expect.items():
            got = rows.get(label)
            want = ["%d / %d" % (ok, n)] * 3 + ["%d / %d" % (3 * ok, 3 * n)]
            if got is None or got[:4] != want:
                failures += 1
                print("FAIL ablation row %r: %s, expected %s" % (label, got, want))
        checks = [l for l in ablation.splitlines() if l.startswith("- ")]
        for kind in KINDS:
            off = [l for l in checks if l.startswith("- all off") and (", %s:" % kind) in l]
            on = [l for l in checks if l.startswith("- all on") and (", %s:" % kind) in l]
            want_off = "DIFFERENT" if kind == "rope" else "identical"
            if len(off) != 1 or verdict(off[0]) != want_off:
                failures += 1
                print("FAIL all-off check on %s: %s (expected %s)" % (kind, off, want_off))
            if len(on) != 1 or verdict(on[0]) != "identical":
                failures += 1
                print("FAIL all-on check on %s: %s" % (kind, on))
        if not any("rope" in l and "distance_m" in l for l in checks):
            failures += 1
            print("FAIL the rope difference is not named by its field: %s" % checks)
        with open(md["free"]) as f:
            free = [l for l in f.read().splitlines() if l.startswith("| forward | ours |")]
        # 3 walks, 3 ran 60 s, 3 false detections, 0 retractions, P_f mean 59.00
        if free != ["| forward | ours | 3 | 3 | 3 | 0 | 59.00 | 0.500 | 115.0 | 0 |"]:
            failures += 1
            print("FAIL free walk row: %s" % free)
        if os.path.exists(md["validation"]):
            failures += 1
            print("FAIL an old validation table survives a run without validation sweeps")
        # A validation sweep: ours 1 of 2, ours_plus 2 of 2.
        write_sweep(out, "validation_a", [("controller.strategy", ["ours", "ours_plus"])],
                    [trial(0, {"controller.strategy": "ours"}, True), trial(0, {"controller.strategy": "ours"}, False),
                     trial(1, {"controller.strategy": "ours_plus"}, True),
                     trial(1, {"controller.strategy": "ours_plus"}, True)])
        r = run(source, out, ["--validation", md["validation"]])
        assert r.returncode == 0, r.stderr
        with open(md["validation"]) as f:
            line = [l for l in f.read().splitlines() if l.startswith("| validation_a")]
        if line != ["| validation_a | 1 / 2 | 2 / 2 | 0 |"]:
            failures += 1
            print("FAIL validation row: %s" % line)
    print("beyond tables: %d failed" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
