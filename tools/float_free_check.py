#!/usr/bin/env python3
"""Proves that a linked Cortex-M image runs no floating point from given roots.

Disassembles the image (arm-none-eabi-objdump -d), builds its static call
graph and walks it from each --root. An edge is
  - a call: bl / blx <imm>,
  - a branch (b, b.w, b<cond>, cbz, cbnz) whose target lies in another
    function: a tail call or a jump into a split-off part,
  - a reference: a literal-pool word (or a movw/movt pair) holding a
    function's address with the Thumb bit set: the function may be called
    through that pointer, so it counts as reachable.
The check FAILS (exit 1) when a reachable function
  - calls a soft-float helper (every __aeabi_f*, __aeabi_d*, the integer to
    float/double conversions, __aeabi_c{f,d}{r,}cmp*, libgcc's __addsf3 ...
    __fix* __float* __extendsfdf2 __truncdfsf2 comparisons, ...) or any libm
    function (sqrtf, sinf, ...; with --libm, every function libm.a defines),
  - contains an FP/SIMD instruction (any mnemonic objdump prints with a
    leading v: vadd.f32, vldr, vmov, vpush, vmrs, vmsr, ...; coprocessor 10/11
    operations; an undecodable instruction),
  - makes an indirect call or jump (blx rN, bx rN other than lr, ldr pc /
    mov pc / ldm {pc} not from the stack): its targets are unknown, so it is
    a failure unless the function is given with --allow-indirect (and then
    whatever it calls is not checked: the summary says so).
Each failure names a shortest chain root -> ... -> caller -> helper.
With --whole-image every function in the image is checked (roots optional),
every helper present counts, called or not, and indirect calls are reported
but pass (all their possible targets are in the image, and checked).
Integer helpers (__aeabi_ldivmod, __aeabi_uldivmod, __aeabi_llsl, ...) are
allowed. Exit status: 0 float-free, 1 a failure above, 2 the check could not
run (tool missing, root not found, unparsable output).
"""
import argparse
import bisect
import collections
import os
import re
import shutil
import subprocess
import sys

CONDS = {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le", "al"}
CONDS_OR_NONE = CONDS | {""}

# Soft-float helpers: the run-time ABI's (RTABI s.4.1.2) and libgcc's names.
HELPER_PATTERNS = [re.compile(p) for p in (
    r"^__aeabi_[fd]",                                  # fadd fmul fdiv fcmpeq f2iz f2d d2f dadd ...
    r"^__aeabi_u?[il]2[fd]$",                          # i2f ui2f l2f ul2f i2d ui2d l2d ul2d
    r"^__aeabi_c[fd]r?cmp",                            # cfcmpeq cfcmple cfrcmple cdcmpeq ...
    r"^__(add|sub|mul|div|neg)[sdtx]f[23]$",          # __addsf3 __mulsf3 __negsf2 __adddf3 ...
    r"^__(extend|trunc)[sdthbx]f[sdthbx]f2$",          # __extendsfdf2 __truncdfsf2 __extendhfsf2 ...
    r"^__fix(uns)?[sdthx]f[sdt]i$",                    # __fixsfsi __fixunsdfdi ...
    r"^__float(un)?[sdt]i[sdthx]f$",                   # __floatsisf __floatundidf ...
    r"^__(eq|ne|lt|le|gt|ge|unord|cmp)[sdtx]f2$",      # __eqsf2 ... __unorddf2
    r"^__powi[sdtx]f2$",
    r"^__(mul|div)[sdtx]c3$",                          # complex multiply / divide
    r"^__gnu_(h2f|f2h|d2h)_",                          # half-precision conversions
    r"^__aeabi_(h2f|f2h|d2h)",
)]
# libm: the C99 <math.h> functions (float, double, long double forms) and
# newlib's internals; --libm adds every function the multilib's libm.a defines.
LIBM_PATTERNS = [re.compile(p) for p in (
    r"^(a?sin|a?cos|a?tan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|exp|exp2|exp10|expm1|log|log2|log10|log1p|logb|"
    r"pow|pow10|sqrt|cbrt|hypot|fabs|floor|ceil|trunc|round|lround|llround|rint|lrint|llrint|nearbyint|fmod|"
    r"remainder|remquo|drem|fmin|fmax|fdim|fma|frexp|ldexp|modf|scalbn|scalbln|scalb|ilogb|significand|copysign|"
    r"nan|nextafter|nexttoward|erf|erfc|tgamma|lgamma|gamma|lgamma_r|gamma_r|sincos|j0|j1|jn|y0|y1|yn|"
    r"finite|isinf|isnan|infinity)[fl]?$",
    r"^__(ieee754|kernel)_",
    r"^__(fpclassify|isinf|isnan|signbit|finite|isfinite)[fdl]?$",
    r"^(matherr|__math_)",
)]

CALL, BRANCH, REF = "call", "branch", "ref"
INSN = re.compile(r"^\s*([0-9a-f]+):\t(.*)$")
TARGET = re.compile(r"^([0-9a-f]+)\s+<([^>]+)>")
REG = r"(r1[0-5]|r[0-9]|sb|sl|fp|ip|sp|lr|pc)"
COPROC_FP = re.compile(r"\bp1[01]\b")
MNEMONIC = re.compile(r"^[a-z][a-z0-9]*(\.[a-z0-9.]+)?$")


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except FileNotFoundError:
        raise SystemExit(f"float-free: {cmd[0]} not found") from None
    except subprocess.CalledProcessError as e:
        sys.stderr.write(e.stderr)
        raise SystemExit(f"float-free: {' '.join(cmd)} failed ({e.returncode})") from None


class Func:
    def __init__(self, start):
        self.start = start
        self.end = start
        self.names = []
        self.edges = {}           # target start address -> kind (call / branch / ref)
        self.fp = []              # (address, mnemonic) of FP instructions
        self.undecodable = []
        self.indirect = []        # (address, instruction text)
        self.unresolved = []      # (address, target) calls into no known function

    def is_helper(self):
        return any(p.match(n) for n in self.names for p in HELPER_PATTERNS)

    def is_libm(self, libm_names):
        return any(n in libm_names or any(p.match(n) for p in LIBM_PATTERNS) for n in self.names)


def load_functions(objdump, nm, elf):
    """Function symbols (ELF type FUNC) grouped by address, with their extent."""
    func_names = set()
    for line in run([objdump, "-t", elf]).splitlines():
        # 00000080 g     F .text	0000008c Reset_Handler
        m = re.match(r"^([0-9a-f]+)\s+(.{7})\s+(\S+)\s+([0-9a-f]+)\s+(.+)$", line)
        if m and "F" in m.group(2):
            func_names.add(m.group(5).split()[-1])  # "name" or ".hidden name"
    sized = {}
    all_names = set()
    for line in run([nm, "-S", "--defined-only", elf]).splitlines():
        parts = line.split()
        if len(parts) == 4:
            addr, size, _, name = parts
        elif len(parts) == 3:
            addr, _, name = parts
            size = "0"
        else:
            continue
        all_names.add(name)
        if name in func_names:
            start = int(addr, 16) & ~1
            sized.setdefault(start, []).append((name, int(size, 16)))
    funcs = {}
    starts = sorted(sized)
    for i, start in enumerate(starts):
        f = Func(start)
        f.names = [n for n, _ in sorted(sized[start], key=lambda x: (not x[0].startswith("__aeabi_"), x[0]))]
        size = max(s for _, s in sized[start])
        nxt = starts[i + 1] if i + 1 < len(starts) else None
        f.end = start + size if size > 0 else (nxt if nxt is not None else start + 2)
        funcs[start] = f
    return funcs, starts, all_names


def owner(funcs, starts, addr):
    """The function whose extent holds addr (an entry point nested in a bigger asm function: the innermost)."""
    i = bisect.bisect_right(starts, addr) - 1
    for j in range(i, max(i - 8, -1), -1):
        f = funcs[starts[j]]
        if f.start <= addr < f.end:
            return f
    return None


def returns(mn, ops):
    if mn.startswith("bx") and ops.strip() == "lr":
        return True
    if mn.startswith(("pop", "ldm")) and "pc" in ops and (mn.startswith("pop") or ops.startswith("sp!")):
        return True
    if mn.startswith("ldr") and re.match(r"^pc,\s*\[sp\]", ops):
        return True  # ldr.w pc, [sp], #4: pop {pc}
    if mn.startswith("mov") and re.match(r"^pc,\s*lr$", ops):
        return True
    return False


def analyse(objdump, elf, funcs, starts):
    text = run([objdump, "-d", "--no-show-raw-insn", elf])
    movw = {}
    current = None
    for line in text.splitlines():
        m = INSN.match(line)
        if not m:
            continue
        addr = int(m.group(1), 16)
        fields = m.group(2).split("\t")
        mn = fields[0].strip()
        ops = fields[1].strip() if len(fields) > 1 else ""
        if current is None or not (current.start <= addr < current.end) or (addr in funcs and addr != current.start):
            current = owner(funcs, starts, addr)
            movw = {}
        if current is None:
            continue  # read-only data placed in .text (strings, tables): not code
        f = current
        if mn in (".word", ".short", ".byte", ".2byte", ".4byte"):
            if mn in (".word", ".4byte"):
                try:
                    value = int(ops.split()[0], 16)
                except ValueError:
                    continue
                if value & 1 and (value & ~1) in funcs and (value & ~1) != f.start:
                    f.edges.setdefault(value & ~1, REF)
            continue
        if mn.startswith(("<UNDEFINED>", "<illegal", ".inst")):
            f.undecodable.append((addr, m.group(2).strip()))
            continue
        if mn.startswith(".") or not MNEMONIC.match(mn):
            continue
        base = mn.split(".")[0]
        # FP / SIMD: every v-mnemonic, and the FP coprocessors (10, 11) by their generic names.
        if base.startswith("v") or (base[:3] in ("mcr", "mrc", "ldc", "stc", "cdp") and COPROC_FP.search(ops)):
            f.fp.append((addr, mn))
            continue
        # movw/movt pairs forming a function address.
        mw = re.match(r"^" + REG + r",\s*#(\d+)", ops)
        if base == "movw" and mw:
            movw[mw.group(1)] = int(mw.group(2))
        elif base == "movt" and mw and mw.group(1) in movw:
            value = (int(mw.group(2)) << 16) | movw.pop(mw.group(1))
            if value & 1 and (value & ~1) in funcs:
                f.edges.setdefault(value & ~1, REF)
        # Calls and branches.
        kind = None
        if base.startswith("blx") and base[3:] in CONDS_OR_NONE:
            kind = CALL
        elif base.startswith("bx") and base[2:] in CONDS_OR_NONE:
            if not returns(base, ops):
                f.indirect.append((addr, f"{mn} {ops}"))
            continue
        elif base.startswith("bl") and base[2:] in CONDS_OR_NONE:
            kind = CALL
        elif base.startswith("b") and base[1:] in CONDS_OR_NONE:
            kind = BRANCH
        elif base in ("cbz", "cbnz"):
            kind = BRANCH
            ops = ops.split(",", 1)[1].strip() if "," in ops else ops
        elif returns(base, ops):
            continue
        elif re.match(r"^pc\b", ops) and (base.startswith(("ldr", "mov", "add", "sub")) or base.startswith("ldm")):
            f.indirect.append((addr, f"{mn} {ops}"))
            continue
        elif base.startswith(("ldm", "pop")) and re.search(r"\bpc\b", ops):
            f.indirect.append((addr, f"{mn} {ops}"))
            continue
        else:
            continue
        t = TARGET.match(ops)
        if not t:
            if re.match(r"^" + REG + r"$", ops):
                f.indirect.append((addr, f"{mn} {ops}"))  # blx rN
            else:
                raise SystemExit(f"float-free: cannot parse branch at {addr:#x}: {m.group(2)}")
            continue
        target = int(t.group(1), 16)
        if kind == BRANCH and f.start <= target < f.end:
            continue  # a branch inside the function
        g = owner(funcs, starts, target)
        if g is None:
            f.unresolved.append((addr, t.group(2)))
            continue
        if g is f and kind == BRANCH:
            continue
        if kind == CALL or f.edges.get(g.start) != CALL:
            f.edges[g.start] = kind


class Names:
    """Readable names: demangled, parameter lists dropped (c++filt next to objdump)."""

    def __init__(self, objdump, funcs):
        self.short = {}
        raw = sorted({n for f in funcs.values() for n in f.names})
        demangled = raw
        cxxfilt = None
        cand = re.sub(r"objdump(\.exe)?$", r"c++filt\1", objdump)
        for c in (cand, "arm-none-eabi-c++filt", "c++filt"):
            if shutil.which(c):
                cxxfilt = c
                break
        if cxxfilt and raw:
            out = subprocess.run([cxxfilt], input="\n".join(raw) + "\n", capture_output=True, text=True)
            lines = out.stdout.splitlines()
            if out.returncode == 0 and len(lines) == len(raw):
                demangled = lines
        self.full = dict(zip(raw, demangled))
        for r, d in self.full.items():
            self.short[r] = strip_params(d)

    def of(self, f):
        seen = []
        for n in f.names:
            s = self.short.get(n, n)
            if s not in seen:
                seen.append(s)
        return "/".join(seen[:2])


def strip_params(d):
    clone = ""
    m = re.search(r"( \[clone [^\]]+\])+$", d)
    if m:
        clone = "".join(re.findall(r"\[clone ([^\]]+)\]", m.group(0)))
        d = d[:m.start()]
    d = re.sub(r"\s+const$", "", d)
    if d.endswith(")"):
        depth = 0
        for i in range(len(d) - 1, -1, -1):
            if d[i] == ")":
                depth += 1
            elif d[i] == "(":
                depth -= 1
                if depth == 0:
                    if i > 0:
                        d = d[:i]
                    break
    return d + clone


def matches(f, names, wanted):
    for n in f.names:
        base = re.sub(r"\.(constprop|part|isra|cold|lto_priv)(\.\d+)*$", "", n)
        short = names.short.get(n, n)
        short_base = re.sub(r"(\.(constprop|part|isra|cold)(\.\d+)*)+$", "", short)
        if wanted in (n, base, short, short_base) or short_base.endswith("::" + wanted):
            return True
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--elf", required=True)
    ap.add_argument("--objdump", default="arm-none-eabi-objdump")
    ap.add_argument("--nm", default="arm-none-eabi-nm")
    ap.add_argument("--root", action="append", default=[], help="a function the check starts from (repeatable)")
    ap.add_argument("--whole-image", action="store_true", help="check every function in the image")
    ap.add_argument("--allow-indirect", action="append", default=[], metavar="SYMBOL",
                    help="a function whose indirect calls are accepted (repeatable)")
    ap.add_argument("--libm", help="libm.a of the image's multilib: every function it defines is forbidden")
    ap.add_argument("--max-chains", type=int, default=40, help="failure lines printed per kind")
    a = ap.parse_args()
    if not a.root and not a.whole_image:
        ap.error("give at least one --root, or --whole-image")
    if not os.path.exists(a.elf):
        print(f"float-free: {a.elf} missing", file=sys.stderr)
        return 2

    funcs, starts, _ = load_functions(a.objdump, a.nm, a.elf)
    if not funcs:
        print(f"float-free: no function symbols in {a.elf}", file=sys.stderr)
        return 2
    analyse(a.objdump, a.elf, funcs, starts)
    names = Names(a.objdump, funcs)
    libm_names = set()
    if a.libm:
        for line in run([a.nm, "--defined-only", a.libm]).splitlines():
            p = line.split()
            if len(p) == 3 and p[1] in "TW":
                libm_names.add(p[2])

    def forbidden(f):
        return f.is_helper() or f.is_libm(libm_names)

    roots = []
    for r in a.root:
        found = [f for f in funcs.values() if matches(f, names, r)]
        if not found:
            print(f"float-free: root {r} not found in {a.elf}", file=sys.stderr)
            return 2
        roots += found
    allowed = [w for w in a.allow_indirect]
    for w in allowed:
        if not any(matches(f, names, w) for f in funcs.values()):
            print(f"float-free: note: --allow-indirect {w} names no function in the image")
    if a.whole_image:
        roots += [f for f in funcs.values() if f not in roots and not forbidden(f)]

    # Breadth first from the roots: parent pointers give a shortest chain to every function.
    parent = {f.start: None for f in roots}
    queue = collections.deque(f.start for f in roots)
    while queue:
        s = queue.popleft()
        f = funcs[s]
        if forbidden(f):
            continue  # a helper is the end of a chain
        for t, _ in sorted(f.edges.items()):
            if t not in parent:
                parent[t] = s
                queue.append(t)

    def chain(s):
        out = []
        while s is not None:
            out.append(s)
            s = parent[s]
        out.reverse()
        parts = [names.of(funcs[out[0]])]
        for prev, cur in zip(out, out[1:]):
            arrow = " -(address)-> " if funcs[prev].edges.get(cur) == REF else " -> "
            parts.append(arrow + names.of(funcs[cur]))
        return "".join(parts)

    if a.whole_image:
        # Present counts, called or not: a helper nobody calls still ends its chain at itself.
        for f in funcs.values():
            if forbidden(f) and f.start not in parent:
                parent[f.start] = None
    reachable = [funcs[s] for s in parent]
    code = [f for f in reachable if not forbidden(f)]
    helpers = sorted((f for f in reachable if forbidden(f)), key=lambda f: f.names[0])
    fp_funcs = [f for f in code if f.fp]
    bad_decode = [f for f in code if f.undecodable]
    indirect = [f for f in code if f.indirect]
    # In --whole-image mode every possible target of an indirect call is checked anyway.
    indirect_bad = [] if a.whole_image else [f for f in indirect if not any(matches(f, names, w) for w in allowed)]
    unresolved = [f for f in code if f.unresolved]

    name = os.path.basename(a.elf)
    root_text = ", ".join(sorted({names.of(f) for f in roots})) if not a.whole_image else \
        f"every function ({len(funcs)})"
    print(f"float-free: {name}: roots: {root_text}")
    print(f"float-free: {len(code)} function(s) reachable (of {len(funcs)} in the image), "
          f"{sum(len(f.edges) for f in code)} call/branch/address edges")
    failed = False
    shown, hidden = 0, 0

    def report(text):
        nonlocal shown, hidden
        if shown < a.max_chains:
            print(text)
            shown += 1
        else:
            hidden += 1

    for h in helpers:
        callers = [f for f in code if h.start in f.edges]
        kind = "soft-float helper" if h.is_helper() else "libm function"
        report(f"float-free: FAIL {kind} {'/'.join(h.names)} ({len(callers)} reachable caller(s)): {chain(h.start)}")
        failed = True
    for f in fp_funcs:
        first = ", ".join(f"{mn} at {ad:#x}" for ad, mn in f.fp[:3])
        report(f"float-free: FAIL {len(f.fp)} FP instruction(s) in {names.of(f)} ({first}): {chain(f.start)}")
        failed = True
    for f in bad_decode:
        ad, txt = f.undecodable[0]
        report(f"float-free: FAIL {len(f.undecodable)} undecodable instruction(s) in {names.of(f)} "
               f"({txt} at {ad:#x}): {chain(f.start)}")
        failed = True
    for f in indirect:
        ok = f not in indirect_bad
        where = ", ".join(f"{txt} at {ad:#x}" for ad, txt in f.indirect[:3])
        verdict = "FAIL" if not ok else ("checked (whole image)" if a.whole_image else "allowed")
        report(f"float-free: {verdict} {len(f.indirect)} indirect call(s)/jump(s) in "
               f"{names.of(f)} ({where}): {chain(f.start)}")
        failed = failed or not ok
    for f in unresolved:
        ad, t = f.unresolved[0]
        report(f"float-free: FAIL {len(f.unresolved)} call(s) to no known function in {names.of(f)} "
               f"({t} at {ad:#x}): {chain(f.start)}")
        failed = True
    if hidden:
        print(f"float-free: ... {hidden} more line(s) not shown (--max-chains)")

    helper_names = ", ".join(h.names[0] for h in helpers) or "none"
    n_fp = sum(len(f.fp) for f in fp_funcs)
    n_ind = sum(len(f.indirect) for f in indirect)
    n_allowed = sum(len(f.indirect) for f in indirect if f not in indirect_bad)
    print(f"float-free: summary: roots {len(roots) if not a.whole_image else 'all'}; reachable functions "
          f"{len(code)}; helpers found {len(helpers)} ({helper_names}); FP instructions found {n_fp}"
          f"{f' in {len(fp_funcs)} function(s)' if fp_funcs else ' (none)'}; indirect calls {n_ind}"
          f"{f' ({n_allowed} allowed: their targets are not checked)' if n_allowed and not a.whole_image else ''}"
          f" -> {'FAIL' if failed else 'PASS'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
