#!/usr/bin/env python3
"""The elastic verification reports the overlaps of an imported packing like the Brazilian and
calibration scenes (issue 12): a packing of the packing scene read back (Packing/Source = hdf5)
carries the imported_* keys, finite, with the genesis's small overlaps (its 0.1 MPa isotropic stress
leaves every contact slightly overlapped) and no bond broken by the check (the genesis passed the same
check); a generated packing carries none.
usage: imported_summary_test.py CARNEIRO SOURCE_DIR WORKDIR"""
import json, math, os, shutil, subprocess, sys
carneiro, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
q = ["--threads", "1", "--set", "Output/Write VTU=false", "--set", "Output/Quiet=true", "--set", "Output/Plots=false",
     "--set", "Disk/Diameter=0.03"]
def run(prm, out, *extra):
    r = subprocess.run([carneiro, os.path.join(src, "apps", prm), "--output", os.path.join(work, out)] + q + list(extra),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"{prm} failed:\n{r.stdout}")
    return json.load(open(os.path.join(work, out, "summary.json")))
run("packing_2d.prm", "packing")
h5 = os.path.join(work, "packing", "packing.h5")
imported = run("hondros_dem_2d.prm", "imported", "--set", "Packing/Source=hdf5", "--set", f"Packing/File={h5}")
generated = run("hondros_dem_2d.prm", "generated")
errors = []
keys = ["imported_overlapping_pairs", "imported_median_overlap", "imported_p95_overlap", "imported_max_overlap",
        "imported_mean_stress_Pa", "imported_check_broken_bonds", "imported_check_broken_fraction"]
for k in keys:
    v = imported.get(k)
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        errors.append(f"imported packing: {k} = {v!r}, expected a finite number")
if not errors:
    if not imported["imported_overlapping_pairs"] > 0:
        errors.append("imported packing: no overlapping pair, but the genesis leaves its contacts overlapped")
    if not 0 < imported["imported_median_overlap"] <= imported["imported_p95_overlap"] <= imported["imported_max_overlap"]:
        errors.append("imported packing: overlap quantiles out of order")
    if imported["imported_check_broken_bonds"] != 0:
        errors.append(f"imported packing: the check broke {imported['imported_check_broken_bonds']} bonds of a genesis packing")
extra = [k for k in generated if k.startswith("imported_")]
if extra:
    errors.append(f"generated packing: {extra} present")
print(f"imported: {imported.get('imported_overlapping_pairs')} overlapping pairs, max overlap "
      f"{imported.get('imported_max_overlap')} of the smaller radius; generated: no imported_* keys: {not extra}")
if errors:
    sys.exit("\n".join(errors))
