#!/usr/bin/env bash
# The DEM disk's Hondros error against resolution, with contacts (E_c = E_bond = 50 GPa, the
# examples' bimodular packing: contacts stiffen compression only) and a bonds-only control
# (E_c = 1 MPa), on the same packings: each generated once per seed by the packing scene and
# read from HDF5 with its overlaps stress free (issue 15). Elastic verification at the
# example's settings (apps/hondros_dem_2d.prm: D = 50 mm, alpha = 10 deg, circles of 5 mean
# diameters, errors over rho <= 0.5 normalised by sigma0).
# usage: tests/benchmarks/hondros_resolution.sh BUILD_DIR OUTDIR [SEEDS]
set -u
build=$1 out=$2 seeds=${3:-"1 2 3"}
src=$(cd "$(dirname "$0")/../.." && pwd)
C=$build/carneiro A=$src/apps
mkdir -p "$out" && cd "$out" || exit 1
radii="1.0e-3 0.5e-3 0.35e-3 0.25e-3"
for rmin in $radii; do
  for seed in $seeds; do
    pk=pk_${rmin}_$seed
    [ -f $pk/packing.h5 ] || $C $A/packing_2d.prm --output $pk --set "Packing/Minimum radius=$rmin" \
      --set Packing/Seed=$seed --threads 1 > $pk.log 2>&1 || echo "packing $rmin seed $seed failed"
    for ec in 50e9 1e6; do
      $C $A/hondros_dem_2d.prm --output hd_${rmin}_${seed}_$ec --threads 1 --set Packing/Source=hdf5 \
        --set Packing/File=$pk/packing.h5 --set "Packing/Imported overlaps=stress free" \
        --set "Material/Contact/Contact modulus=$ec" --set "Output/Write VTU=false" --set Output/Plots=false \
        > hd_${rmin}_${seed}_$ec.log 2>&1 || echo "hondros $rmin seed $seed E_c $ec: $(grep -m1 'failed' hd_${rmin}_${seed}_$ec.log | cut -c1-120)"
    done
  done
done
python3 - "$radii" "$seeds" << 'EOT'
import json, os, statistics, sys
radii, seeds = sys.argv[1].split(), sys.argv[2].split()
print("| min radius (mm) | particles | E_c | error loaded (mean ± sd over seeds) | error horizontal | runs |")
print("|---|---|---|---|---|---|")
for rmin in radii:
    for ec in ("50e9", "1e6"):
        loaded, horizontal, n = [], [], []
        for seed in seeds:
            p = "hd_%s_%s_%s/summary.json" % (rmin, seed, ec)
            if os.path.exists(p):
                s = json.load(open(p))
                loaded.append(s["max_error_loaded_diameter"]); horizontal.append(s["max_error_horizontal_diameter"])
                n.append(s["n_particles"])
        if not loaded:
            print("| %.2f | - | %s | no run finished | | 0 |" % (float(rmin) * 1e3, ec)); continue
        sd = lambda v: statistics.stdev(v) if len(v) > 1 else float("nan")
        print("| %.2f | %d | %s | %.3f ± %.3f | %.3f ± %.3f | %d |" % (float(rmin) * 1e3, round(statistics.mean(n)), ec,
              statistics.mean(loaded), sd(loaded), statistics.mean(horizontal), sd(horizontal), len(loaded)))
EOT
