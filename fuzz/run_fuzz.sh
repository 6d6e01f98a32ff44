#!/bin/sh
# make fuzz: build the libFuzzer targets (fuzz/CMakeLists.txt, clang) into
# build/fuzz, replay fuzz/regressions/<target>/ first, then fuzz each target
# for FUZZ_SECONDS from its seed corpus. Prints executions, coverage and
# crashes per target; exits non-zero on any crash or sanitizer report.
#   FUZZ_SECONDS (60)  FUZZ_JOBS (2)  FUZZ_CXX (clang++)  FUZZ_TARGETS (all)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/fuzz"
seconds=${FUZZ_SECONDS:-60}
jobs=${FUZZ_JOBS:-2}
cxx=${FUZZ_CXX:-clang++}
targets=${FUZZ_TARGETS:-"fuzz_cobs fuzz_link_receiver fuzz_frame_roundtrip fuzz_board_tick fuzz_replay_reader fuzz_scenario_reader fuzz_capture_decoder fuzz_robot_file"}

cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" >/dev/null || exit 1
# shellcheck disable=SC2086
cmake --build "$build" -j "$jobs" --target $targets || exit 1

failed=0
summary=""
for t in $targets; do
  bin="$build/$t"
  artifacts="$build/artifacts/$t"
  work="$build/corpus/$t"   # the growing corpus stays in the build tree
  log="$build/$t.log"
  rm -rf "$artifacts"
  mkdir -p "$artifacts" "$work"

  regress="$root/fuzz/regressions/$t"
  if [ -d "$regress" ] && [ -n "$(ls -A "$regress" 2>/dev/null)" ]; then
    n=$(ls "$regress" | wc -l)
    # -timeout: a regression that hangs again (the scenario reader's was a hang)
    # fails in seconds, not after libFuzzer's default 20 minutes.
    if "$bin" -runs=1 -timeout=10 "$regress"/* >"$build/$t.regressions.log" 2>&1; then
      echo "fuzz: $t: $n regression input(s) pass"
    else
      echo "fuzz: $t: a regression input FAILS (see $build/$t.regressions.log)"
      tail -n 20 "$build/$t.regressions.log"
      failed=1
      summary="$summary\n$t: REGRESSION FAILED"
      continue
    fi
  fi

  dict="$root/fuzz/link.dict"   # a target's own dictionary, where it has one
  [ -f "$root/fuzz/$t.dict" ] && dict="$root/fuzz/$t.dict"
  echo "fuzz: $t for ${seconds}s"
  "$bin" -max_total_time="$seconds" -timeout=10 -max_len=4096 -print_final_stats=1 \
    -dict="$dict" -artifact_prefix="$artifacts/" \
    "$work" "$root/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  cov=$(grep -E '^#[0-9]+[[:space:]].*cov: ' "$log" | tail -n 1 | awk '{for (i = 1; i < NF; i++) if ($i == "cov:" || $i == "ft:" || $i == "corp:") printf "%s %s ", $i, $(i + 1)}' | sed 's/ $//')
  crashes=$(ls -A "$artifacts" | wc -l)
  sanitizer=$(grep -c -E 'ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error:|fuzz property failed' "$log")
  line="$t: executions ${execs:-?}, ${cov:-cov: ?}, crashes $crashes, exit $rc"
  echo "fuzz: $line"
  summary="$summary\n$line"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ] || [ "$sanitizer" -ne 0 ]; then
    failed=1
    echo "fuzz: $t FAILED; log $log, inputs in $artifacts:"
    ls "$artifacts"
    grep -m 5 -E 'ERROR:|runtime error:|fuzz property failed|SUMMARY' "$log"
  fi
done
printf "fuzz summary:%b\n" "$summary"
[ "$failed" -eq 0 ] || { echo "fuzz: FAILED"; exit 1; }
echo "fuzz: all targets clean"
