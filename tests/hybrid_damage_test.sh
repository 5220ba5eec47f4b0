#!/usr/bin/env bash
# Hybrid disk (DEM band + FE far field): a band too narrow for the process zone
# must stop the run (exit code 2) when a bond softens in the overlap, with a
# message naming the entries to widen; a band that is wide enough builds.
# usage: hybrid_damage_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "DEM region/Shape=band" --set "Far field/Mesh refinements=3"
        --set "Output/Write VTU=false" --set "Output/Plots=false" --set "Output/Quiet=true")
"$carneiro" "$src/apps/brazilian_2d.prm" "${common[@]}" --set "DEM region/Band width=0.01" \
  --output "$work/narrow" > "$work/narrow.log" 2>&1
rc=$?; cat "$work/narrow.log"
[ $rc -eq 2 ] || { echo "FAIL: narrow band exited with $rc, expected 2"; exit 1; }
grep -q "softening inside the overlap" "$work/narrow.log" || { echo "FAIL: no damage message"; exit 1; }
grep -q "Widen 'DEM region/Band width' to at least" "$work/narrow.log" || { echo "FAIL: no advice"; exit 1; }
# a mesh too fine for the weak constraints is refused before stepping (exit 1)
"$carneiro" "$src/apps/brazilian_2d.prm" "${common[@]}" --set "Far field/Mesh refinements=5" \
  --output "$work/fine" > "$work/fine.log" 2>&1
rc=$?; cat "$work/fine.log"
[ $rc -eq 1 ] || { echo "FAIL: too fine a far-field mesh exited with $rc, expected 1"; exit 1; }
grep -q "singular" "$work/fine.log" || { echo "FAIL: no singular-system message"; exit 1; }
echo ok
