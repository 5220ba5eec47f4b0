#!/bin/bash
# Issue 14, first step: how much of the disk the DEM region of a hybrid must hold.
#
# Runs the all-particle 2D disks of the hybrid headline (BENCHMARKS.md "Hybrid Brazilian disk
# against the all-particle disk": apps/brazilian_hybrid_2d.prm with D = 100 mm, R_min = 0.375 mm
# (d̄ ≈ 1 mm), rigid flat platens at 12.5 mm/s each, friction 0.3, DEM region/Shape = whole disk)
# for several packing seeds, and D = 50, 70 and 150 d̄ disks of the same packing statistics (the same
# entries, only Disk/Diameter changes), then measures
# on each run the area fraction of the disk within 2 d̄ of a bond event before the peak
# (tests/benchmarks/damage_extent.py) and collects the results in OUTDIR/damage_extent.csv.
#
# usage: tests/benchmarks/damage_extent_runs.sh OUTDIR [CASE...]
#   CASE is D<diameter in mm>s<seed>, e.g. D100s1 (D in mm = D/d̄ to 1 %; default: D50s1-3,
#   D70s1-3, D100s1-3, D150s1). D100s1 is the packing of the headline (8253 particles, 45.08 kN).
#   CPU on the 2-core AMD EPYC: D50 ~50 s, D70 ~2 min, D100 ~6 min, D150 ~20 min per run.
#   CARNEIRO (default build/carneiro), JOBS (default 2: runs at once), NICE (default 10),
#   PYTHON (for the analysis; default /usr/bin/python3 if it has matplotlib, else python3).
#   Runs whose OUTDIR/CASE/summary.json exists are not run again (delete it to rerun).
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: damage_extent_runs.sh OUTDIR [CASE...]}
shift
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=(D50s1 D50s2 D50s3 D70s1 D70s2 D70s3 D100s1 D100s2 D100s3 D150s1)
carneiro=${CARNEIRO:-$here/build/carneiro}
jobs=${JOBS:-2}
nice=${NICE:-10}
mkdir -p "$out"
export OPENBLAS_NUM_THREADS=1

run_case() {
  local c=$1 d=${1#D}; d=${d%s*}; local seed=${1##*s}
  local dir=$out/$c
  [ -f "$dir/summary.json" ] && return 0
  local diam; diam=$(python3 -c "print($d * 1e-3)")   # d̄ ≈ 1.0 mm for R_min = 0.375 mm, ratio 1.66
  /usr/bin/time -v -o "$out/$c.time" nice -n "$nice" "$carneiro" --threads 1 \
    "$here/apps/brazilian_hybrid_2d.prm" \
    --set "Disk/Diameter=$diam" \
    --set "Packing/Minimum radius=0.375e-3" \
    --set "Packing/Seed=$seed" \
    --set "DEM region/Shape=whole disk" \
    --set "Output/Directory=$dir" \
    --set "Output/Write VTU=false" --set "Output/Plots=false" --set "Output/Quiet=true" \
    > "$out/$c.log" 2>&1
  echo "$c: exit $? ($(date -u +%H:%M:%S))"
}

running=0
for c in "${cases[@]}"; do
  run_case "$c" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

python=${PYTHON:-python3}   # the PNGs need matplotlib: /usr/bin/python3 has it on this machine
[ -z "${PYTHON:-}" ] && [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2>/dev/null && python=/usr/bin/python3
first=1
for c in "${cases[@]}"; do
  [ -f "$out/$c/summary.json" ] || { echo "$c: no summary.json"; continue; }
  [ -f "$out/$c/statistics.csv" ] || { echo "$c: no statistics.csv"; continue; }
  "$python" "$here/tests/benchmarks/damage_extent.py" "$out/$c" --json "$out/$c/damage_extent.json" \
    --png "$out/$c/damage_extent.png" --csv "$out/damage_extent.csv" --label "$c" \
    $( [ $first -eq 1 ] && echo --csv-header )
  first=0
done

# per disk size: mean and sample standard deviation over the seeds
[ -f "$out/damage_extent.csv" ] && python3 - "$out/damage_extent.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault(r["label"].split("s")[0], []).append(r)
cols = ["peak_load_N", "before_any", "before_breaks", "before_soft", "before_any_5dbar", "band_fraction",
        "after_any", "growing_mean_2dbar_run", "growing_mean_5dbar_run", "growing_band_2dbar_run",
        "growing_band_5dbar_run"]
for g, rs in sorted(groups.items(), key=lambda kv: float(kv[0][1:])):
    parts = []
    for c in cols:
        v = [float(r[c]) for r in rs]
        sd = statistics.stdev(v) if len(v) > 1 else float("nan")
        parts.append("%s %.4g ± %.2g" % (c, statistics.mean(v), sd))
    print("%s (%d seeds): %s" % (g, len(rs), "; ".join(parts)))
PY
