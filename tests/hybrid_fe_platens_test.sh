#!/usr/bin/env bash
# Hybrid disk (DEM band and crushed zones, FE far field) between FE (steel)
# platens, against the all-particle disk of the same packing between the same
# platens: the peak load within 3 %, the same failure scenario, both energy
# balances closed within 5e-3 (apps/brazilian_hybrid_2d.prm with
# Platens/Type = FE flat, at twice its platen speed).
# usage: hybrid_fe_platens_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "Platens/Type=FE flat" --set "Platens/Speed=0.025"
        --set "Output/Write VTU=false" --set "Output/Plots=false" --set "Output/Quiet=true")
value() { # value KEY FILE: a value of summary.json (fails on a missing key, null, NaN or inf)
  python3 "$src/tests/json_value.py" "$2" "$1" || kill -TERM $$
}
for model in hybrid whole; do
  shape=band; [ $model = whole ] && shape="whole disk"
  "$carneiro" "$src/apps/brazilian_hybrid_2d.prm" "${common[@]}" --set "DEM region/Shape=$shape" \
    --output "$work/$model" > "$work/$model.log" 2>&1
  rc=$?; tail -n 25 "$work/$model.log"
  [ $rc -eq 0 ] || { echo "FAIL: the $model run exited with $rc"; exit 1; }
done
h=$work/hybrid/summary.json w=$work/whole/summary.json
ph=$(value peak_load_N "$h") pw=$(value peak_load_N "$w")
sh=$(value failure_scenario "$h") sw=$(value failure_scenario "$w")
eh=$(value energy_balance_error "$h") ew=$(value energy_balance_error "$w")
nh=$(value n_particles "$h") nw=$(value n_particles "$w")
echo "hybrid: $nh particles, P_max $ph N, scenario $sh, energy error $eh"
echo "whole:  $nw particles, P_max $pw N, scenario $sw, energy error $ew"
[ "$(value hybrid "$h")" = true ] || { echo "FAIL: the hybrid run reports no far field"; exit 1; }
[ "$nh" -lt "$nw" ] || { echo "FAIL: the hybrid keeps $nh particles of $nw"; exit 1; }
awk -v a="$ph" -v b="$pw" 'BEGIN { d = a / b - 1; printf "peak difference %+.3f %%\n", 100 * d; exit (d < -0.03 || d > 0.03) }' ||
  { echo "FAIL: the peak loads differ by more than 3 %"; exit 1; }
[ "$sh" = "$sw" ] || { echo "FAIL: failure scenarios differ ($sh against $sw)"; exit 1; }
for e in "$eh" "$ew"; do
  awk -v e="$e" 'BEGIN { exit !(e < 5e-3) }' || { echo "FAIL: energy balance error $e"; exit 1; }
done
echo ok
