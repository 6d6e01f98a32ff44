// UNTANGLE_SETUP marks set-up code: configuration, parameter validation,
// defaults, constructors of the core's objects. It runs once, before the
// loop (or when the planner reconfigures), never per tick.
//
// GCC's `cold` puts such a function in .text.unlikely, optimises it for size
// (as -Os would) and treats the paths that call it as unlikely; `noinline`
// keeps it one copy instead of one per call site (BoardCore::configure used
// to inline every leg's set_params, observer, detector and reaction
// configuration). The per-tick code stays -O2. The arithmetic is the same
// either way (no fast-math, -ffp-contract=off everywhere), so the values a
// configuration forms do not depend on the attribute: the float board and
// the host still agree bit for bit (tests/firmware: the replay checks).
#pragma once

#if defined(__GNUC__)
#define UNTANGLE_SETUP __attribute__((cold, noinline))
#else
#define UNTANGLE_SETUP
#endif
