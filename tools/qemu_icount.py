#!/usr/bin/env python3
"""Exact instruction counts per control tick of the benchmark image under QEMU.

Runs untangle_bench.elf with `-singlestep -d exec,nochain` (every executed
instruction is its own translation block and is logged once),
then counts the log lines between each entry to bench_begin() and the next
entry to bench_end(). The image measures, per tick, the segments it names in
its first output line (tick, sensors, observer, detector, empty); the empty
segment is the markers' own cost and is subtracted from the others. These are
instructions, not cycles (QEMU models no pipeline or wait states).

Exit status: 0 when the targets hold (observer + detector + reaction per leg
on the typical path <= --leg-target instructions, and with --worst-target the
worst path, EXTEND-ADVANCE with the inverse kinematics, <= that), 1
otherwise, 2 when the run itself failed. Every measured tick counts: the
maximum over the ticks is what is held against a target.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

CPU_OF_MACHINE = {"mps2-an386": "Cortex-M4F", "mps2-an385": "Cortex-M3"}
TRACE = re.compile(rb"^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/")


def symbol_address(nm, elf, name):
    out = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[2] == name:
            return int(parts[0], 16) & ~1
    raise SystemExit(f"qemu_icount: {name} not in {elf}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--machine", default="mps2-an386", choices=sorted(CPU_OF_MACHINE),
                    help="QEMU -M: mps2-an386 (Cortex-M4F, default) or mps2-an385 (Cortex-M3)")
    ap.add_argument("--leg-target", type=int, default=1500,
                    help="typical path per leg (observer + detector + reaction, nominal swing): fail above this")
    ap.add_argument("--worst-target", type=int,
                    help="worst path per leg (observer + detector + the costliest of RETRACT, "
                         "EXTEND-ADVANCE and the catch tick): fail above this")
    ap.add_argument("--keep-log", help="keep the exec trace at this path")
    a = ap.parse_args()

    begin = symbol_address(a.nm, a.elf, "bench_begin")
    end = symbol_address(a.nm, a.elf, "bench_end")
    # The trace (~150 bytes per instruction) is streamed through a pipe, never stored.
    read_fd, write_fd = os.pipe()
    cmd = ["timeout", "120", a.qemu, "-M", a.machine, "-nographic", "-monitor", "none", "-serial", "none",
           "-semihosting-config", "enable=on,target=native", "-singlestep", "-d", "exec,nochain",
           "-D", f"/dev/fd/{write_fd}", "-kernel", a.elf]
    console_file = tempfile.TemporaryFile(mode="w+")
    proc = subprocess.Popen(cmd, stdout=console_file, stderr=subprocess.STDOUT, pass_fds=(write_fd,))
    os.close(write_fd)
    keep = open(a.keep_log, "wb") if a.keep_log else None
    counts, total_lines, inside, n = [], 0, False, 0
    with os.fdopen(read_fd, "rb") as f:
        for line in f:
            if keep:
                keep.write(line)
            t = TRACE.match(line)
            if not t:
                continue
            total_lines += 1
            pc = int(t.group(1), 16)
            if pc == begin:
                inside, n = True, 0
            elif pc == end and inside:
                counts.append(n)
                inside = False
            elif inside:
                n += 1
    rc = proc.wait()
    if keep:
        keep.close()
    console_file.seek(0)
    console = console_file.read()
    if rc != 0:
        print(console, file=sys.stderr)
        print(f"qemu_icount: the benchmark image exited with {rc}", file=sys.stderr)
        return 2
    m = re.search(r"bench: segments=(\S+)", console)
    if not m:
        print(console, file=sys.stderr)
        return 2
    names = m.group(1).split(",")
    if len(counts) % len(names) != 0 or not counts:
        print(f"qemu_icount: {len(counts)} segments do not divide into {names}", file=sys.stderr)
        return 2
    per = {name: counts[i::len(names)] for i, name in enumerate(names)}
    overhead = per["empty"][0]
    if any(x != overhead for x in per["empty"]):
        print("qemu_icount: the empty segment is not constant", file=sys.stderr)
        return 2
    net = {k: [x - overhead for x in v] for k, v in per.items() if k != "empty"}
    ticks = len(net["tick"])
    print(f"instructions under QEMU ({a.machine}, {CPU_OF_MACHINE[a.machine]}, -O2), {ticks} ticks on the typical path "
          f"(FL in swing past t_up, three legs in stance, a 245-byte planner frame every 10 ticks); "
          f"marker overhead {overhead} subtracted; {total_lines} instructions traced in all")
    print(f"{'segment':<28}{'min':>8}{'median':>8}{'max':>8}")
    for k, v in net.items():
        print(f"{k:<28}{min(v):>8}{int(statistics.median(v)):>8}{max(v):>8}")
    def row(label, v):
        print(f"{label:<28}{min(v):>8}{int(statistics.median(v)):>8}{max(v):>8}")

    typical = [o + d + r for o, d, r in zip(net["observer"], net["detector"], net["reaction"])]
    # The costliest reaction tick: RETRACT, EXTEND-ADVANCE, or a swing that
    # begins stuck (ours_plus placing the contact), if the image measures it.
    caught = net.get("catch", [0] * len(net["retract"]))
    worst_r = [max(x, y, z) for x, y, z in zip(net["retract"], net["extend"], caught)]
    worst = [o + d + r for o, d, r in zip(net["observer"], net["detector"], worst_r)]
    row("per leg obs+det+reaction", typical)
    row("  + sensors (2 joints)", [t + s for t, s in zip(typical, net["sensors"])])
    row("per leg, worst path", worst)
    row("tick / 4 legs", [x // 4 for x in net["tick"]])
    m = re.search(r"reaction_states=(\d),(\d),(\d)", console)
    if m:
        print(f"reaction states in the measured ticks: nominal={m.group(1)} retract={m.group(2)} extend={m.group(3)} "
              f"(0 NOMINAL, 1 RETRACT, 2 EXTEND-ADVANCE, 3 EXTEND-DESCEND)")
    ok = max(typical) <= a.leg_target
    print(f"target: observer + detector + reaction per leg, typical path <= {a.leg_target}: "
          f"{'HOLDS' if ok else 'EXCEEDED'} (max {max(typical)}); worst path max {max(worst)}")
    if a.worst_target is not None:
        worst_ok = max(worst) <= a.worst_target
        print(f"target: per leg, worst path (EXTEND-ADVANCE with the inverse kinematics) <= {a.worst_target}: "
              f"{'HOLDS' if worst_ok else 'EXCEEDED'} (max {max(worst)})")
        ok = ok and worst_ok
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
