#!/usr/bin/env bash
# carneiro sweep: runs the example sweep with --jobs 2, skips finished variants
# on a restart, stops before running anything on an invalid value, and keeps
# going (exit 2) when one variant fails at run time.
# usage: sweep_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
col() { head -1 "$1" | tr ',' '\n' | grep -n -x "$2" | cut -d: -f1; }

# 1. the example sweep, two variants at once
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/beta" > "$work/beta.log" 2>&1
rc=$?; cat "$work/beta.log"
[ $rc -eq 0 ] || fail "example sweep exited with $rc"
csv=$work/beta/sweep.csv
[ -f "$csv" ] || fail "no sweep.csv"
[ "$(tail -n +2 "$csv" | wc -l)" -eq 2 ] || fail "sweep.csv does not have 2 data rows"
st=$(col "$csv" status) ns=$(col "$csv" nominal_strength_Pa)
tail -n +2 "$csv" | awk -F, -v st="$st" -v ns="$ns" '$st != "ok" || !($ns > 0) { bad = 1 } END { exit bad }' \
  || { cat "$csv"; fail "a row is not ok with a positive nominal strength"; }
for v in variant_001 variant_002; do [ -s "$work/beta/$v/run.log" ] || fail "no $v/run.log"; done

# 2. restart: both variants finished, nothing runs
start=$(date +%s)
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/beta" > "$work/again.log" 2>&1
rc=$?; cat "$work/again.log"
[ $rc -eq 0 ] || fail "restarted sweep exited with $rc"
[ "$(grep -c 'skipped (finished earlier)' "$work/again.log")" -eq 2 ] || fail "both variants not skipped"
[ $(( $(date +%s) - start )) -le 10 ] || fail "restart took too long"
[ "$(tail -n +2 "$csv" | awk -F, -v st="$st" '$st == "ok"' | wc -l)" -eq 2 ] || fail "restart lost ok rows"

# 3. an invalid value: exit 1 before anything runs, naming the entry
cat > "$work/bad.prm" <<PRM
set Base scene = $src/apps/brazilian_2d.prm
set Fixed = Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true
subsection Variables
  set Variable 1 = Material/Bond/Softening coefficient: 0.1, 1e-9
end
PRM
"$carneiro" sweep "$work/bad.prm" --output "$work/bad" > "$work/bad.log" 2>&1
rc=$?; cat "$work/bad.log"
[ $rc -eq 1 ] || fail "invalid sweep exited with $rc, expected 1"
grep -q "Softening coefficient" "$work/bad.log" || fail "message does not name the entry"
grep -q "1e-9" "$work/bad.log" || fail "message does not name the value"
[ ! -d "$work/bad/variant_001" ] || fail "a variant ran although the sweep was invalid"

# 4. one variant fails at run time (list mode): exit 2, the other row is ok
cat > "$work/broken.prm" <<PRM
set Base scene = $src/apps/brazilian_2d.prm
set Mode = list
set Fixed = Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true; Packing/File=/nonexistent.h5
subsection Variables
  set Variable 1 = Packing/Source: generate, hdf5
  set Variable 2 = Material/Bond/Softening coefficient: 0.2, 0.2
end
PRM
"$carneiro" sweep "$work/broken.prm" --jobs 2 --output "$work/broken" > "$work/broken.log" 2>&1
rc=$?; cat "$work/broken.log"
[ $rc -eq 2 ] || fail "sweep with a failing variant exited with $rc, expected 2"
grep -q "variant_002.*FAILED" "$work/broken.log" || fail "the failing variant is not reported"
csv=$work/broken/sweep.csv
st=$(col "$csv" status)
[ "$(awk -F, -v st="$st" '$1 == "variant_001" { print $st }' "$csv")" = ok ] || { cat "$csv"; fail "variant_001 not ok"; }
[ "$(awk -F, -v st="$st" '$1 == "variant_002" { print $st }' "$csv")" = failed ] || { cat "$csv"; fail "variant_002 not failed"; }
echo "sweep test passed"
