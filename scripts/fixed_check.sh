#!/bin/sh
# The fixed-point board against the double one on the paper's scenarios
# (issue 6): every scenario `sim_host paper` runs is recorded with
# `sim_host run --record` (the float board in the loop, as the paper runs),
# then untangle_fixed_check replays each file through the Q20 and the double
# board cores and compares them by the decision rule.
#   scripts/fixed_check.sh [OUT]     (default OUT: out/fixed; make fixed-check)
# Writes OUT/scenarios/*.yaml, OUT/replays/<scenario>/trial_K.replay and
# OUT/fixed_check.txt (the table); exit status that of the check.
set -eu
OUT=${1:-out/fixed}
BIN=${BIN:-build/host-release}
SIM="$BIN/bin/sim_host"
CHECK="$BIN/firmware/untangle_fixed_check"
for tool in "$SIM" "$CHECK"; do
  [ -x "$tool" ] || { echo "fixed_check: $tool missing (run make build)" >&2; exit 2; }
done
rm -rf "$OUT/replays" "$OUT/paper"
mkdir -p "$OUT/replays"
# The paper's scenario files (its run also prints the tables, kept beside).
"$SIM" paper --out "$OUT/paper" > "$OUT/paper.txt"
total=$(ls "$OUT"/paper/scenarios/*.yaml | wc -l)
done_count=0
for f in "$OUT"/paper/scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  done_count=$((done_count + 1))
  echo "fixed_check: recording $done_count/$total $name" >&2
  # Trials as the paper's tables run them: 3 each, 4 on the net; one free walk
  # per strategy is enough for the comparison.
  case "$name" in
    free_*) trials=1 ;;
    table2_net*) trials=4 ;;
    *) trials=3 ;;
  esac
  "$SIM" run "$f" --trials "$trials" --record --log none --out "$OUT/replays/$name" > /dev/null
done
status=0
"$CHECK" "$OUT"/replays/*/trial_*.replay > "$OUT/fixed_check.txt" || status=$?
cat "$OUT/fixed_check.txt"
echo "fixed_check: table in $OUT/fixed_check.txt"
exit $status
