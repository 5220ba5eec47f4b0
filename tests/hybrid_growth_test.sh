#!/usr/bin/env bash
# A hybrid disk whose damage reaches the edge of its automatic DEM region
# (apps/brazilian_hybrid_2d.prm, D = 50 mm, Threshold = 1.5: a region of 25 % of
# the disk, 474 of 1150 particles): with DEM region/Growth = false the damage
# watch stops it (exit 2) when a bond softens in the overlap, before the peak;
# with Growth = true the region grows ahead of the damage and the run ends with
# no bond event in the overlap before P_f, a valid run, a failure load within
# 2 % of the all-particle disk's (30.59 kN on this packing: the issue's bound)
# and the same scenario; and the grown run gives bit-identical results on 1
# and 2 threads (1150 particles: min_parallel_size is lowered so that the
# second thread takes part).
# usage: hybrid_growth_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
json=$src/tests/json_value.py
rm -rf "$work" && mkdir -p "$work"
common=(--set "DEM region/Shape=automatic" --set "DEM region/Threshold=1.5"
        --set "Output/Write VTU=false" --set "Output/Plots=false" --set "Output/Quiet=true")
prm=$src/apps/brazilian_hybrid_2d.prm
"$carneiro" "$prm" "${common[@]}" --threads 1 --output "$work/fixed" > "$work/fixed.log" 2>&1
rc=$?; tail -3 "$work/fixed.log"
[ $rc -eq 2 ] || { echo "FAIL: the fixed region exited with $rc, expected 2 (the damage watch)"; exit 1; }
grep -q "started softening inside the overlap" "$work/fixed.log" || { echo "FAIL: no watch message"; exit 1; }
grep -q "DEM region/Growth = true" "$work/fixed.log" || { echo "FAIL: the message does not name Growth"; exit 1; }
for t in 1 2; do
  OMP_NUM_THREADS=$t "$carneiro" "$prm" "${common[@]}" --set "DEM region/Growth=true" --threads $t \
    --set "DEM/Minimum parallel size=256" --output "$work/grown$t" > "$work/grown$t.log" 2>&1 ||
    { echo "FAIL: the grown run on $t threads failed"; cat "$work/grown$t.log"; exit 1; }
done
s=$work/grown1/summary.json
v() { python3 "$json" "$s" "$1"; }
echo "grown: $(v hybrid_growth_events) growth events, $(v hybrid_active_particles_at_peak) of" \
     "$(v hybrid_particles_of_the_whole_disk) particles active at the peak, P_f = $(v peak_load_N) N," \
     "scenario $(v failure_scenario), overlap events before P_f $(v hybrid_overlap_damage_events_before_peak)"
[ "$(v hybrid_growth_events)" -ge 1 ] || { echo "FAIL: the region did not grow"; exit 1; }
[ "$(v hybrid_overlap_damage_events_before_peak)" = 0 ] || { echo "FAIL: bond events in the overlap before P_f"; exit 1; }
[ "$(v valid)" = true ] || { echo "FAIL: the grown run is not valid"; exit 1; }
python3 - "$s" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
whole = 30592.16  # the all-particle disk of this packing (same prm, DEM region/Shape = whole disk)
err = s["peak_load_N"] / whole - 1.
print(f"P_f {s['peak_load_N']:.1f} N against the all-particle {whole} N: {100 * err:+.2f} %")
if abs(err) > 0.02:
    sys.exit("FAIL: P_f of the grown run is more than 2 % from the all-particle disk's")
if s["failure_scenario"] != "mixed":  # the all-particle disk's verdict
    sys.exit("FAIL: scenario " + s["failure_scenario"] + ", the all-particle disk's is mixed")
PY
python3 "$json" --same "$work/grown1/summary.json" "$work/grown2/summary.json" --ignore provenance ||
  { echo "FAIL: 1 and 2 threads differ (summary.json)"; exit 1; }
diff "$work/grown1/statistics.csv" "$work/grown2/statistics.csv" > /dev/null || { echo "FAIL: statistics.csv differs"; exit 1; }
diff "$work/grown1/events.csv" "$work/grown2/events.csv" > /dev/null || { echo "FAIL: events.csv differs"; exit 1; }
# between FE platens (their contact forces act outside the DEM's own force loop and must survive
# the rebuild at a growth event): the small disk of tests/resume_hybrid_fe_platens_small.prm grows
# twice, stays valid (energy balance within Validity/Maximum energy error) and peaks within 2 % of
# its all-particle disk (2315.05 N, same prm with DEM region/Shape = whole disk)
"$carneiro" "$src/tests/resume_hybrid_fe_platens_small.prm" --threads 1 --set "DEM region/Shape=automatic" \
  --set "DEM region/Threshold=2" --set "DEM region/Crushed zone=2" --set "DEM region/Margin=1" \
  --set "DEM region/Growth=true" --set "Far field/Stop on damage=true" --set "Output/Write VTU=false" \
  --set "Output/Plots=false" --set "Output/Quiet=true" --output "$work/fe" > "$work/fe.log" 2>&1 ||
  { echo "FAIL: the grown run between FE platens failed"; cat "$work/fe.log"; exit 1; }
python3 - "$work/fe/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
whole = 2315.05
print(f"FE platens: {s['hybrid_growth_events']} growth events, P_f {s['peak_load_N']:.1f} N against {whole} N, "
      f"energy balance error {s['energy_balance_error']:.2e}, valid {s['valid']}")
if s["hybrid_growth_events"] < 1 or not s["valid"] or abs(s["peak_load_N"] / whole - 1.) > 0.02:
    sys.exit("FAIL: the grown run between FE platens did not grow, is not valid or is more than 2 % off")
PY
echo ok
