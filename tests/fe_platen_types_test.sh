#!/usr/bin/env bash
# Platens/Type = mesh and FE jaw end to end, each run to failure on the small
# 2D disk of tests/resume_small.prm (D = 20 mm, 286 particles, steel platens,
# friction 0.3, 0.025 m/s) and checked against an independent run:
#  * mesh: meshes/flat_platen_2d.msh (gmsh, 50 x 10 mm, 1 mm cells at the
#    contact face, 3676 dofs) against the built-in FE flat platen of the same
#    block (Platens/FE/Width = 2.5 D, Height = 0.5 D, 648 dofs): the same
#    geometry from another mesh source gives the same load at the first break
#    (events.csv) within 1 %.  Measured: 2041.43 N against 2041.48 N (0.002 %),
#    while the platens' compliance differs by the mesh (displacement at that
#    load 28.82 um against 28.08 um, 2.6 %): the load at a break is set by the
#    disk, the platen only shifts when it comes; a contact face or a back face
#    read from the wrong physical group, or a mirrored mesh, carries no load.
#    Not the peak: at this size the largest back-face load is the ringing of
#    the undamped platens right after that break (2465 N against 2289 N: the
#    two meshes ring differently; see the report of issue 12).
#  * FE jaw against the rigid jaw (both R_j = 1.5 R, 200 GPa steel on 50 GPa
#    bonds): peak within 5 %.  Measured 7559.4 N against 7531.1 N (0.38 %;
#    with Platens/FE/Local damping = 0.7: 7447.9 N, 1.1 %).  The steel jaw's
#    compliance adds 8 % to the displacement at the peak (96.1 um against
#    88.8 um) and moves the break sequence (50 breaks against 49); the peak of
#    this 286-particle disk follows that sequence, so 5 % is four times the
#    largest measured difference, while a jaw that does not carry the load, or
#    the stop on the ringing back face that ended this run at its first break
#    before (2075.6 N), is off by a factor 3.6.
# usage: fe_platen_types_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -euo pipefail
carneiro=$1 src=$2 work=$3
json=$src/tests/json_value.py
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "Output/Write VTU=false" --set "Output/Quiet=true" --set "Output/Plots=false" --set "Packing/Save to=")
run() { # NAME PRM SETS...
  local n=$1 p=$2; shift 2
  "$carneiro" "$src/tests/$p" --output "$work/$n" "${common[@]}" "$@" > "$work/$n.log" 2>&1 ||
    { echo "the $n run failed"; cat "$work/$n.log"; exit 1; }
  [ "$(python3 "$json" "$work/$n/summary.json" failed)" = true ] || { echo "the $n run did not fail"; exit 1; }
}
# relative difference |a - b| / b within tol (python3: exact arithmetic on the printed reprs)
close() { python3 -c 'import sys; a, b, t = map(float, sys.argv[1:4]); sys.exit(0 if abs(a - b) <= t * abs(b) else 1)' "$@"; }

run mesh resume_mesh_small.prm --set "Platens/FE/Mesh file=$src/meshes/flat_platen_2d.msh"
run fe_flat resume_mesh_small.prm --set "Platens/Type=FE flat" --set "Platens/FE/Width=2.5" --set "Platens/FE/Height=0.5"
[ "$(python3 "$json" "$work/mesh/summary.json" platens)" = mesh ] || { echo "the mesh run is not Type = mesh"; exit 1; }
first_break_load() { # the load_N of the first break_* row of events.csv (fails without one or on a non-finite load)
  python3 - "$1" <<'PY'
import csv, math, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["type"].startswith("break")]
if not rows:
    sys.exit(f"{sys.argv[1]}: no break event")
v = float(rows[0]["load_N"])
if not math.isfinite(v) or v <= 0:
    sys.exit(f"{sys.argv[1]}: the first break's load_N is {v}")
print(repr(v))
PY
}
p_mesh=$(first_break_load "$work/mesh/events.csv") || exit 1
p_flat=$(first_break_load "$work/fe_flat/events.csv") || exit 1
close "$p_mesh" "$p_flat" 0.01 ||
  { echo "load at the first break: mesh platen $p_mesh N, FE flat of the same block $p_flat N: more than 1 % apart"; exit 1; }
echo "load at the first break: mesh platen $p_mesh N, FE flat of the same block $p_flat N (within 1 %)"

run fe_jaw resume_fe_jaw_small.prm
run rigid_jaw resume_isrm_small.prm
[ "$(python3 "$json" "$work/fe_jaw/summary.json" platens)" = "FE jaw" ] || { echo "the FE jaw run is not Type = FE jaw"; exit 1; }
p_fe=$(python3 "$json" "$work/fe_jaw/summary.json" peak_load_N)
p_rigid=$(python3 "$json" "$work/rigid_jaw/summary.json" peak_load_N)
close "$p_fe" "$p_rigid" 0.05 || { echo "FE jaw peak $p_fe N, rigid jaw $p_rigid N: more than 5 % apart"; exit 1; }
echo "FE jaw peak $p_fe N, rigid jaw $p_rigid N (within 5 %)"
