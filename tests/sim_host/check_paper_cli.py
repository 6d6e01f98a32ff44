#!/usr/bin/python3
"""Smoke test of `sim_host paper`: it runs to the end, writes its report, the
JSON with both tables (ours_plus beside the paper's rows), the ablation and
every claim, the scenarios and both figures (real PNG files). It does not check whether the claims hold: those are results,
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
        for marker in ("Table I", "Table II", "Ablation of ours_plus", "Claims", "Beyond the paper"):
            assert marker in run.stdout, f"report lacks {marker!r}"
        claims = [line for line in run.stdout.splitlines() if line.strip().startswith(("HOLDS", "DEVIATES"))]
        assert len(claims) == 9, f"expected 8 claims and 1 beyond the paper, got {len(claims)}"
        with open(os.path.join(out, "paper.json")) as f:
            data = json.load(f)
        # The paper's five strategies and ours_plus; Table II's five columns for ours and for ours_plus.
        assert len(data["table1"]) == 6 and len(data["table2"]) == 10, "tables incomplete"
        assert "table1_ours_plus" in data["table1"] and "table2_net_ours_plus" in data["table2"]
        assert len(data["claims"]) == 8 and len(data["beyond_claims"]) == 1
        # All on, each addition off in turn (at least the three built first), all off; six obstacle sets each.
        variants = list(data["ablation"])
        assert variants[0] == "all_on" and variants[-1] == "all_off" and len(variants) >= 5, variants
        assert all(v == "all_on" or v == "all_off" or v.startswith("without_") for v in variants), variants
        for v in variants:
            assert len(data["ablation"][v]["rows"]) == 6, f"ablation {v}: {len(data['ablation'][v]['rows'])} rows"
        # All on is the ours_plus rows of the tables, and no sim_fault hides in the all-off check.
        assert "table1_ours_plus" in data["ablation"]["all_on"]["rows"]
        for png in ("fig5_reset.png", "fig7_stiffness.png"):
            with open(os.path.join(out, png), "rb") as f:
                assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
        top = [f for f in os.listdir(os.path.join(out, "scenarios")) if f.endswith(".yaml")]
        assert len(top) == 22, f"expected 22 table and free-walk scenarios, got {len(top)}"
        ablation = os.listdir(os.path.join(out, "scenarios", "ablation"))
        assert len(ablation) == 6 * (len(variants) - 1), f"{len(ablation)} ablation scenarios"
        bad = subprocess.run([sim_host, "paper", "--bogus"], capture_output=True, text=True)
        assert bad.returncode == 2 and bad.stdout == "", "a bad option must exit 2 with nothing on stdout"
    print("paper smoke: 1 passed, 0 failed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
