#!/usr/bin/env python3
"""Prints an image's size figures and fails if text or static RAM is over budget.

text = code + read-only data + vectors (+ the .data load image); static RAM =
.data + .bss (the stack is not a section: see mps2_an386.ld). With --record,
the figures are also written to a file and compared with the previous build's.
"""
import argparse
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--text-budget", type=int, required=True)
    ap.add_argument("--ram-budget", type=int, required=True)
    ap.add_argument("--record")
    ap.add_argument("--report-only", action="store_true", help="print OVER BUDGET but exit 0")
    ap.add_argument("--harness", action="store_true",
                    help="a test image (replay check, benchmark): its budget line is for comparison only")
    a = ap.parse_args()
    out = subprocess.run([a.size, "-B", a.elf], check=True, capture_output=True, text=True).stdout
    fields = out.strip().splitlines()[1].split()
    text, data, bss = (int(x) for x in fields[:3])
    flash = text + data
    ram = data + bss
    prev = None
    if a.record:
        try:
            with open(a.record) as f:
                prev = [int(x) for x in f.read().split()]
        except (OSError, ValueError):
            prev = None
    delta = ""
    if prev and len(prev) == 2:
        delta = f" (previous build: text {prev[0]}, ram {prev[1]}; change {flash - prev[0]:+d} / {ram - prev[1]:+d})"
    if a.harness:
        print(f"size: text {flash} B, static RAM {ram} B (data {data}, bss {bss}){delta}; test image with its "
              f"harness: the budgets ({a.text_budget} / {a.ram_budget} B) apply to the board image")
    else:
        print(f"size: text {flash} B of {a.text_budget} budget, static RAM {ram} B "
              f"(data {data}, bss {bss}) of {a.ram_budget} budget{delta}")
    if a.record:
        with open(a.record, "w") as f:
            f.write(f"{flash} {ram}\n")
    if a.harness:
        return 0
    ok = True
    what = "board image"
    if flash > a.text_budget:
        print(f"size: OVER BUDGET ({what}): text {flash} > {a.text_budget}", file=sys.stderr)
        ok = False
    if ram > a.ram_budget:
        print(f"size: OVER BUDGET ({what}): static RAM {ram} > {a.ram_budget}", file=sys.stderr)
        ok = False
    return 0 if ok or a.report_only else 1


if __name__ == "__main__":
    sys.exit(main())
