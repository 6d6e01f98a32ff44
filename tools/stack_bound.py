#!/usr/bin/env python3
"""Worst-case stack from GCC's -fstack-usage / -fcallgraph-info=su output.

Reads every .ci file (the call graph, with each function's frame size as in
its .su file) under the given directories, keeps the functions the linked
image actually contains (arm-none-eabi-nm), and takes the deepest path from
each root. Recursion, indirect calls and dynamic (alloca/VLA) frames make a
bound impossible: they fail the check. Library functions without call-graph
data (newlib's memcpy and friends) are charged a stated leaf allowance.

Bound of the control loop = main's frame + deepest path from the loop root
+ one exception entry with FP context (108 B) + the SysTick handler's path.
Whole-program bound = deepest path from Reset_Handler + exception entry +
SysTick; it must fit in the linker script's stack reserve.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

EXCEPTION_FRAME = 26 * 4 + 4  # r0-r3, r12, lr, pc, xpsr, s0-s15, fpscr, reserved word; + 4 for 8-byte alignment
LIBC_LEAF_ALLOWANCE = {  # newlib-nano, Thumb-2: measured from its disassembly (push lists)
    "memcpy": 16, "memset": 16, "memmove": 16, "memcmp": 16, "strlen": 8,
    # libgcc's 64-bit division (the fixed-point build's x / y did call it; it
    # now divides with 32-bit UDIVs, detail::udiv64_32): 16 B of its
    # own, then __udivmoddi4's push of 8 registers (32 B); it calls nothing else
    # (division by zero is a tail branch to __aeabi_idiv0, which returns).
    "__aeabi_uldivmod": 48, "__aeabi_ldivmod": 48 + 8, "__aeabi_idiv0": 0,
}

NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"')
EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
FRAME = re.compile(r'(\d+) bytes \((static|dynamic|dynamic,bounded)\)')


def symbol_of(title):
    """GCC titles a defined function "file:symbol"; calls to other units name the symbol."""
    return title.rsplit(":", 1)[-1] if ":" in title and not title.startswith("_Z") else title


def load(dirs):
    frames, kinds, edges = {}, {}, {}
    for d in dirs:
        for path in glob.glob(os.path.join(d, "**", "*.ci"), recursive=True):
            text = open(path, encoding="utf-8", errors="replace").read()
            for title, label in NODE.findall(text):
                m = FRAME.search(label)
                if m:
                    frames[title] = max(frames.get(title, 0), int(m.group(1)))
                    kinds[title] = m.group(2)
            for src, dst in EDGE.findall(text):
                edges.setdefault(src, set()).add(dst)
    # An edge to a bare symbol means whichever unit defines it.
    by_symbol = {}
    for title in frames:
        by_symbol.setdefault(symbol_of(title), []).append(title)
    for sym, titles in by_symbol.items():
        if sym not in frames:
            frames[sym] = max(frames[t] for t in titles)
            kinds[sym] = "static" if all(kinds[t] == "static" for t in titles) else "dynamic"
            edges.setdefault(sym, set()).update(*(edges.get(t, set()) for t in titles))
    # Complete-object constructors/destructors (C1/D1) are aliases of C2/D2.
    for sym in list(frames):
        for a, b in (("C2E", "C1E"), ("D2E", "D1E"), ("C2I", "C1I")):
            if a in sym:
                alias = sym.replace(a, b)
                frames.setdefault(alias, frames[sym])
                kinds.setdefault(alias, kinds[sym])
                edges.setdefault(alias, set()).update(edges.get(sym, set()))
    return frames, kinds, edges


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--ci-dirs", nargs="+", required=True)
    ap.add_argument("--loop-root", default=None)
    ap.add_argument("--loop-bound", type=int, required=True)
    ap.add_argument("--reserve", type=int, required=True)
    a = ap.parse_args()

    nm = subprocess.run([a.nm, a.elf], check=True, capture_output=True, text=True).stdout
    linked = {line.split()[-1] for line in nm.splitlines() if len(line.split()) >= 3}
    addr = {line.split()[-1]: line.split()[0] for line in nm.splitlines() if len(line.split()) >= 3}
    init_array_empty = addr.get("__init_array_start") == addr.get("__init_array_end") is not None
    if not init_array_empty:
        print("stack: the image has static constructors (.init_array is not empty)", file=sys.stderr)
    frames, kinds, edges = load(a.ci_dirs)
    problems = []
    memo = {}

    def depth(fn, stack):
        if fn in memo:
            return memo[fn]
        if fn in stack:
            problems.append("recursion: " + " -> ".join(stack[stack.index(fn):] + [fn]))
            return 0, [fn]
        if fn == "__indirect_call":
            # The reset handler's loop over .init_array is the one indirect
            # call allowed, and only while that array is empty.
            if stack and stack[-1].endswith("Reset_Handler") and init_array_empty:
                return 0, []
            problems.append("indirect call from " + stack[-1])
            return 0, [fn]
        if fn not in frames:
            if fn in LIBC_LEAF_ALLOWANCE:
                return LIBC_LEAF_ALLOWANCE[fn], [fn + " (libc allowance)"]
            if fn not in linked:
                return 0, [fn + " (not linked)"]  # inlined or discarded everywhere
            problems.append(f"no stack data for {fn} (called from {stack[-1] if stack else '?'})")
            return 0, [fn]
        if kinds.get(fn) != "static":
            problems.append(f"{fn}: {kinds.get(fn)} frame")
        best, best_path = 0, []
        for callee in sorted(edges.get(fn, ())):
            d, p = depth(callee, stack + [fn])
            if d > best:
                best, best_path = d, p
        memo[fn] = (frames[fn] + best, [f"{fn} ({frames[fn]})"] + best_path)
        return memo[fn]

    tick_isr, tick_path = depth("SysTick_Handler", [])
    whole, whole_path = depth("Reset_Handler", [])
    whole += EXCEPTION_FRAME + tick_isr
    name = os.path.basename(a.elf)
    print(f"stack: {name}: whole program {whole} B (reserve {a.reserve} B); path: "
          + " > ".join(whole_path))
    ok = True
    if whole > a.reserve:
        print(f"stack: FAIL {whole} > reserve {a.reserve}", file=sys.stderr)
        ok = False
    if a.loop_root:
        roots = [s for s in frames if symbol_of(s) == a.loop_root or
                 (":" in s and re.search(r"\d" + re.escape(a.loop_root) + r"E", symbol_of(s)))]
        if not roots:
            problems.append(f"loop root {a.loop_root} not found")
        else:
            loop, loop_path = max(depth(r, []) for r in roots)
            main_frame = max([f for t, f in frames.items() if symbol_of(t) == "main"] or [0])
            bound = main_frame + loop + EXCEPTION_FRAME + tick_isr
            print(f"stack: {name}: control loop {bound} B (bound {a.loop_bound} B) = main {main_frame} + "
                  f"tick {loop} + exception entry {EXCEPTION_FRAME} + SysTick {tick_isr}; path: "
                  + " > ".join(loop_path))
            if bound > a.loop_bound:
                print(f"stack: FAIL control loop {bound} > bound {a.loop_bound}", file=sys.stderr)
                ok = False
    for p in sorted(set(problems)):
        print("stack: FAIL " + p, file=sys.stderr)
    return 0 if ok and not problems else 1


if __name__ == "__main__":
    sys.exit(main())
