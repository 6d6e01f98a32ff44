#!/usr/bin/python3
"""Smoke test of `sim_host paper`: it runs to the end, writes its report, the
JSON with both tables and every claim, the scenarios and both figures (real
PNG files). It does not check whether the claims hold: those are results,
not mechanisms (make test gates on the mechanisms)."""
import json
import os
import subprocess
import sys
import tempfile


def main(sim_host):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "paper")
        run = subprocess.run([sim_host, "paper", "--out", out], capture_output=True, text=True, timeout=600)
        assert run.returncode == 0, f"exit {run.returncode}: {run.stderr}"
        for marker in ("Table I", "Table II", "Claims"):
            assert marker in run.stdout, f"report lacks {marker!r}"
        claims = [line for line in run.stdout.splitlines() if line.strip().startswith(("HOLDS", "DEVIATES"))]
        assert len(claims) == 8, f"expected 8 claims, got {len(claims)}"
        with open(os.path.join(out, "paper.json")) as f:
            data = json.load(f)
        assert len(data["table1"]) == 5 and len(data["table2"]) == 5, "tables incomplete"
        assert len(data["claims"]) == 8
        for png in ("fig5_reset.png", "fig7_stiffness.png"):
            with open(os.path.join(out, png), "rb") as f:
                assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
        assert len(os.listdir(os.path.join(out, "scenarios"))) == 15
        bad = subprocess.run([sim_host, "paper", "--bogus"], capture_output=True, text=True)
        assert bad.returncode == 2 and bad.stdout == "", "a bad option must exit 2 with nothing on stdout"
    print("paper smoke: 1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
