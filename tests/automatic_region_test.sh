#!/usr/bin/env bash
# DEM region/Shape = automatic (coupling/automatic_region.h) as a user runs it:
# apps/brazilian_hybrid_2d.prm set up with the automatic region and stepped briefly.
#  - the particles kept are those of dem_region.csv, each with alpha > 0, and the
#    particles at the platen contacts are DEM-only (alpha = 1);
#  - the fraction of the packing's particles kept equals the area fraction of the
#    region with its overlap measured on the region's grid (a second measure of the
#    same area): within 3 binomial standard errors sqrt(f (1 - f) / N) of the
#    particle count (a packing is more even than random points, so this is wide);
#  - summary.json reports the trial load, which is T0 pi D t / (2 c(alpha)) with
#    c = sin(2 alpha)/alpha - 1 the Hondros centre factor (PHYSICS.md §5.3), to 1e-9;
#  - the picture of the region is drawn (plots/dem_region.png);
#  - an out-of-range entry stops before the run, naming the entry.
# usage: automatic_region_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "DEM region/Shape=automatic" --set "Loading/Maximum steps=200"
        --set "Output/Write VTU=false" --set "Output/Quiet=true")
python=python3
[ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2>/dev/null && python=/usr/bin/python3
"$carneiro" "$src/apps/brazilian_hybrid_2d.prm" "${common[@]}" --set "Output/Plots=true" \
  --output "$work/auto" > "$work/auto.log" 2>&1
rc=$?; tail -n 5 "$work/auto.log"
[ $rc -eq 0 ] || { echo "FAIL: the automatic run exited with $rc"; exit 1; }
"$python" - "$work/auto" <<'EOF' || exit 1
import csv, json, math, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
def num(k):
    v = s.get(k)
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        sys.exit("FAIL: summary.json %s = %r" % (k, v))
    return float(v)
assert s.get("hybrid_region") == "automatic", s.get("hybrid_region")
rows = list(csv.DictReader(open(os.path.join(d, "dem_region.csv"))))
kept, whole = int(num("hybrid_kept_particles")), int(num("hybrid_particles_of_the_whole_disk"))
if len(rows) != kept:
    sys.exit("FAIL: dem_region.csv has %d particles, summary.json %d kept" % (len(rows), kept))
if any(not float(r["alpha"]) > 0. for r in rows):
    sys.exit("FAIL: a kept particle has alpha = 0")
R, b = 0.5 * num("diameter_m"), num("automatic_contact_half_width_m")
rmax = max(float(r["radius"]) for r in rows)
contact = [r for r in rows if abs(float(r["x"])) <= b and abs(float(r["y"])) >= R - 2.5 * rmax]
if not contact or any(float(r["alpha"]) != 1. for r in contact):
    sys.exit("FAIL: %d particles at the platen contacts, not all DEM-only" % len(contact))
f_particles = kept / whole
f_area = num("hybrid_region_area_fraction_with_overlap")
se = math.sqrt(f_area * (1. - f_area) / whole)
print("kept %d of %d particles (%.4f); region with overlap %.4f of the disk; bound %.4f"
      % (kept, whole, f_particles, f_area, 3. * se))
if abs(f_particles - f_area) > 3. * se:
    sys.exit("FAIL: particle fraction and area fraction differ by more than 3 standard errors")
a = math.radians(num("automatic_contact_half_angle_deg"))
T0, D, t = num("automatic_tensile_strength_Pa"), num("diameter_m"), num("thickness_m")
expected = T0 * math.pi * D * t / (2. * (math.sin(2. * a) / a - 1.))
if abs(num("automatic_trial_load_N") / expected - 1.) > 1e-9:
    sys.exit("FAIL: trial load %g N, Hondros centre gives %g N" % (num("automatic_trial_load_N"), expected))
if abs(b - R * math.sin(a)) > 1e-12 * R:
    sys.exit("FAIL: contact half-width and half-angle disagree")
if not os.path.getsize(os.path.join(d, "plots", "dem_region.png")) > 10000:
    sys.exit("FAIL: no picture of the region")
EOF
# an entry out of range: named, nothing run
"$carneiro" "$src/apps/brazilian_hybrid_2d.prm" "${common[@]}" --set "DEM region/Margin=60" \
  --output "$work/bad" > "$work/bad.log" 2>&1
rc=$?; cat "$work/bad.log"
[ $rc -eq 1 ] || { echo "FAIL: Margin = 60 exited with $rc, expected 1"; exit 1; }
grep -q "Margin" "$work/bad.log" || { echo "FAIL: the message does not name DEM region/Margin"; exit 1; }
[ ! -f "$work/bad/summary.json" ] || { echo "FAIL: a summary was written"; exit 1; }
echo ok
