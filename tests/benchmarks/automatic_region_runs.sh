#!/bin/bash
# Issue 14: the automatic DEM region (DEM region/Shape = automatic) against the all-particle disk.
#
# The 2D disk of the hybrid headline (BENCHMARKS.md "Hybrid Brazilian disk against the all-particle
# disk"): apps/brazilian_hybrid_2d.prm with D = 100 mm, R_min = 0.375 mm (d̄ ≈ 1 mm, 8253 particles
# for seed 1), rigid flat platens at 12.5 mm/s each, friction 0.3, strong constraints.  The packing
# is generated once and saved (OUTDIR/packing_s<seed>.h5; its genesis CPU is reported separately),
# then every run reads it (Packing/Source = hdf5), as a study reuses one packing:
#   whole       DEM region/Shape = whole disk
#   t<T>r<N>[c<C>][g]  DEM region/Shape = automatic, DEM region/Threshold = T, Far field/Mesh refinements = N
#               (and DEM region/Crushed zone = C; a final g[S]: DEM region/Growth = true, the region grown
#               during the run, with S steps of relaxation of the activated particles (DEM region/Growth
#               relaxation steps))
# Runs go two at a time, each on one core (JOBS), in the order given, so that list the pairs to
# compare next to each other (default: whole t0.5r4, then t0.7r4 t0.9r4).  Then the region set-ups
# alone (Loading/Maximum steps = 1) for each threshold, and
# tests/benchmarks/automatic_region_coverage.py: which of the all-particle disk's pre-peak events
# each region holds (OUTDIR/s<seed>/whole/coverage.csv).  Prints one line per run: particles, P_f,
# scenario, overlap damage events before and after the failure, CPU (user + sys) and peak memory of
# the whole process (/usr/bin/time), the loading's time split.
#
# usage: tests/benchmarks/automatic_region_runs.sh OUTDIR [SEED] [RUN...]
#   CARNEIRO (default build/carneiro), JOBS (default 2).  Runs whose summary.json exists are kept.
#   CPU on the 2-core AMD EPYC: about 4 min per all-particle run, 3-4 min per automatic one.
set -u
here=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: automatic_region_runs.sh OUTDIR [SEED] [RUN...]}
seed=${2:-1}
shift $(( $# >= 2 ? 2 : 1 ))
runs=("$@")
[ ${#runs[@]} -eq 0 ] && runs=(whole t0.5r4 t0.7r4 t0.9r4)
carneiro=${CARNEIRO:-$here/build/carneiro}
jobs=${JOBS:-2}
export OPENBLAS_NUM_THREADS=1
dir=$out/s$seed
mkdir -p "$dir"
packing=$out/packing_s$seed.h5
common=(--threads 1 "$here/apps/brazilian_hybrid_2d.prm" --set "Disk/Diameter=0.1"
        --set "Packing/Minimum radius=0.375e-3" --set "Packing/Seed=$seed"
        --set "Output/Write VTU=false" --set "Output/Plots=true" --set "Output/Quiet=true")
if [ ! -f "$packing" ]; then
  /usr/bin/time -v -o "$out/packing_s$seed.time" "$carneiro" "${common[@]}" --set "Packing/Save to=$packing" \
    --set "DEM region/Shape=whole disk" --set "Loading/Maximum steps=1" --output "$out/genesis_s$seed" \
    > "$out/genesis_s$seed.log" 2>&1 || { echo "genesis failed"; exit 1; }
fi
common+=(--set "Packing/Source=hdf5" --set "Packing/File=$packing")

settings() { # settings RUN: the --set list of a run name
  case $1 in
    whole) echo "DEM region/Shape=whole disk" ;;
    t*r*) local n=$1 g= relax=; if [[ $n =~ g([0-9]*)$ ]]; then g=1; relax=${BASH_REMATCH[1]}; n=${n%g*}; fi
          local t=${n#t}; t=${t%%r*}; local r=${n#*r} c=; [ "${r#*c}" != "$r" ] && c=${r#*c}; r=${r%%c*}
          printf '%s\n' "DEM region/Shape=automatic" "DEM region/Threshold=$t" "Far field/Mesh refinements=$r"
          [ -n "$c" ] && echo "DEM region/Crushed zone=$c"
          [ -n "$g" ] && echo "DEM region/Growth=true"
          [ -n "$relax" ] && echo "DEM region/Growth relaxation steps=$relax" ;;
    *) echo "unknown run $1" >&2; return 1 ;;
  esac
}
run() { # run NAME OUTPUT [extra --set ...]
  local name=$1 o=$2; shift 2
  [ -f "$o/summary.json" ] && return 0
  local sets=(); while IFS= read -r s; do sets+=(--set "$s"); done < <(settings "$name")
  /usr/bin/time -v -o "$o.time" "$carneiro" "${common[@]}" "${sets[@]}" "$@" --output "$o" > "$o.log" 2>&1
  echo "$name: exit $? ($(date -u +%H:%M:%S))"
}
running=0
for r in "${runs[@]}"; do
  run "$r" "$dir/$r" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait
# the regions alone, for the coverage of the all-particle disk's events
setups=()
for r in "${runs[@]}"; do
  [ "$r" = whole ] && continue
  run "$r" "$dir/setup_$r" --set "Loading/Maximum steps=1"
  setups+=("$dir/setup_$r")
done
[ -f "$dir/whole/summary.json" ] && [ ${#setups[@]} -gt 0 ] &&
  python3 "$here/tests/benchmarks/automatic_region_coverage.py" "$dir/whole" "${setups[@]}"
for r in "${runs[@]}"; do
  python3 - "$dir/$r" <<'EOF'
import json, os, re, sys
d = sys.argv[1]
t = open(d + ".time").read()
cpu = float(re.search(r"User time \(seconds\): (\S+)", t).group(1)) + float(re.search(r"System time \(seconds\): (\S+)", t).group(1))
mem = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024.
if not os.path.exists(os.path.join(d, "summary.json")):
    print("%-8s failed after %.0f s CPU: %s" % (os.path.basename(d), cpu, open(d + ".log").read().strip()[-300:]))
    sys.exit(0)
s = json.load(open(os.path.join(d, "summary.json")))
g = s.get
grown = ""
if g("hybrid_growth"):
    grown = ", %d growth events, %d active at P_f (%.3f), growth %.1f s" % (
        g("hybrid_growth_events"), g("hybrid_active_particles_at_peak"), g("hybrid_active_fraction_at_peak"),
        g("hybrid_growth_wall_time_s"))
print("%-8s %5d particles (%s of the packing), P_f %.1f N, scenario %s, overlap damage %s before / %s after P_f, "
      "CPU %.1f s, %.0f MiB, valid %s%s" % (os.path.basename(d), g("n_particles"), "%.3f" % g("hybrid_kept_fraction") if g("hybrid") else "all",
      g("peak_load_N"), g("failure_scenario"), g("hybrid_overlap_damage_events_before_peak", "-"),
      g("hybrid_overlap_damage_events_after_peak", "-"), cpu, mem, g("valid"), grown))
EOF
done
