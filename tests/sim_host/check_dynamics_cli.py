"""End-to-end check of `sim_host dynamics`, run by CTest as sim_host.dynamics_cli.

usage: /usr/bin/python3 check_dynamics_cli.py PATH/TO/sim_host

Runs the real binary the way other tools do, parses its stdout with Python's
json module (an independent parser), and checks keys, shapes and the symmetry
of M; then checks that bad command lines exit 2 with nothing on stdout.
"""
import json
import math
import subprocess
import sys

REQUIRED_KEYS = {"M", "G", "Cqd", "beta", "gravity", "joints", "links", "foot", "rotor_inertia"}
EXTRA_KEYS = {"leg", "corner", "q", "qd", "CTqd", "friction", "limits", "foot_position", "units"}


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def run(binary, *args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=30)


def check_vector(doc, key, n):
    v = doc[key]
    if not (isinstance(v, list) and len(v) == n and all(isinstance(x, (int, float)) for x in v)):
        fail(f"{key}: expected {n} numbers, got {v!r}")
    if not all(math.isfinite(x) for x in v):
        fail(f"{key}: non-finite value in {v!r}")


def check_good_run(binary):
    p = run(binary, "dynamics", "--leg", "spirit3", "--q", "0,0.76,1.52", "--qd", "0,2,-4")
    if p.returncode != 0:
        fail(f"good run exited {p.returncode}: {p.stderr}")
    if p.stderr:
        fail(f"good run wrote to stderr: {p.stderr}")
    # json rejects NaN/Infinity only if told to: make it strict.
    try:
        doc = json.loads(p.stdout, parse_constant=lambda c: fail(f"non-JSON constant {c}"))
    except json.JSONDecodeError as e:
        fail(f"stdout is not JSON ({e}): {p.stdout[:200]!r}")
    if not isinstance(doc, dict):
        fail("stdout is not one JSON object")
    missing = (REQUIRED_KEYS | EXTRA_KEYS) - set(doc)
    if missing:
        fail(f"missing keys {sorted(missing)}")
    n = 3
    m = doc["M"]
    if not (len(m) == n and all(len(row) == n for row in m)):
        fail(f"M is not {n}x{n}: {m!r}")
    for i in range(n):
        check_vector({"row": m[i]}, "row", n)
        for j in range(n):
            if m[i][j] != m[j][i]:
                fail(f"M not symmetric at ({i},{j}): {m[i][j]!r} != {m[j][i]!r}")
        if not m[i][i] > 0:
            fail(f"M[{i}][{i}] = {m[i][i]} is not positive")
    for key in ("G", "Cqd", "CTqd", "beta", "q", "qd", "rotor_inertia", "foot_position"):
        check_vector(doc, key, n)
    check_vector(doc, "gravity", 3)
    check_vector(doc, "foot", 3)
    for k in range(n):
        if abs(doc["beta"][k] - (doc["G"][k] - doc["CTqd"][k])) > 1e-12:
            fail(f"beta[{k}] != G[{k}] - CTqd[{k}]")
    if len(doc["joints"]) != n or len(doc["links"]) != n:
        fail("joints/links do not have one entry per joint")
    for joint in doc["joints"]:
        check_vector(joint, "axis", 3)
        check_vector(joint, "origin", 3)
    for link in doc["links"]:
        if not link["mass"] > 0:
            fail(f"link mass {link['mass']} is not positive")
        check_vector(link, "com", 3)
        if not (len(link["inertia"]) == 3 and all(len(r) == 3 for r in link["inertia"])):
            fail("link inertia is not 3x3")
    if doc["leg"] != "spirit3" or doc["corner"] != "FL":
        fail(f"leg/corner echoed as {doc['leg']}/{doc['corner']}")


def check_bad_runs(binary):
    bad = [
        ["dynamics", "--leg", "spirit3", "--q", "0,0.76", "--qd", "0,2,-4"],
        ["dynamics", "--leg", "spirit3", "--q", "0,nan,1.52", "--qd", "0,2,-4"],
        ["dynamics", "--leg", "spirit3", "--q", "0,0.76,4", "--qd", "0,2,-4"],
        ["dynamics", "--leg", "hexapod", "--q", "0,0.76", "--qd", "0,2"],
        ["dynamics", "--bogus"],
        ["nosuchcommand"],
        [],
    ]
    for args in bad:
        p = run(binary, *args)
        if p.returncode != 2:
            fail(f"{args}: exit {p.returncode}, expected 2")
        if p.stdout:
            fail(f"{args}: wrote to stdout: {p.stdout!r}")
        lines = p.stderr.splitlines()
        if len(lines) != 1 or not lines[0].startswith("sim_host"):
            fail(f"{args}: expected one error line on stderr, got {p.stderr!r}")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    binary = sys.argv[1]
    check_good_run(binary)
    check_bad_runs(binary)
    for args in (["--help"], ["dynamics", "--help"]):
        p = run(binary, *args)
        if p.returncode != 0 or not p.stdout.startswith("usage:") or p.stderr:
            fail(f"{args}: expected usage on stdout and exit 0")
    print("OK: sim_host dynamics output and errors")


if __name__ == "__main__":
    main()
