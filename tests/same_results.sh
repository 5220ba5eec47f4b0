#!/usr/bin/env bash
# Same results from two builds: run the example scenes of ctest (apps/CMakeLists.txt, the
# example_* tests) in each build directory, or use the outputs already there, and require
# bit-identical summaries (every key except the wall times and the provenance block, which
# names the commit) and byte-identical statistics.csv and events.csv.  This is the proof a
# refactoring (issue 13: files moved and split, no model change) owes: the reference
# comparison of the examples tolerates the spread of a 1e-12 perturbation, this tolerates
# nothing.
#
# usage: tests/same_results.sh [--run] BUILD_A BUILD_B
#   --run   first run `ctest -R '^example_'` in both builds (one after the other, -j2 each)
set -u
run=0
if [ "${1:-}" = "--run" ]; then run=1; shift; fi
[ $# -eq 2 ] || { sed -n 2,12p "$0"; exit 1; }
a=$1 b=$2
here=$(cd "$(dirname "$0")" && pwd)
if [ $run = 1 ]; then
  for d in "$a" "$b"; do
    (cd "$d" && ctest -R '^example_' -j2 --output-on-failure > ctest_examples.log 2>&1) ||
      { echo "examples failed in $d (see $d/ctest_examples.log)"; exit 1; }
  done
fi
fail=0 n=0
for s in "$a"/apps/examples/*/summary.json; do
  name=$(basename "$(dirname "$s")")
  t="$b/apps/examples/$name/summary.json"
  if [ ! -f "$t" ]; then echo "$name: no summary in $b"; fail=1; continue; fi
  python3 "$here/json_value.py" --same "$s" "$t" --ignore provenance,packing_file || fail=1  # (packing_file: a path in the build)
  for f in statistics.csv events.csv; do
    if [ -f "$(dirname "$s")/$f" ] && ! cmp -s "$(dirname "$s")/$f" "$(dirname "$t")/$f"; then
      echo "$name: $f differs"; fail=1
    fi
  done
  n=$((n + 1))
done
[ $n -gt 0 ] || { echo "no example outputs in $a/apps/examples"; exit 1; }
if [ $fail = 0 ]; then echo "same results: $n example scenes bit-identical"; else echo "results differ"; fi
exit $fail
