#!/usr/bin/env bash
# Recover a known parameter set with `carneiro calibrate` (issue 18, "recover a known set"):
# 1. the specimens (uniaxial compression, direct tension) are run once with a hidden parameter
#    set on packing seeds 11, 12, 13 (through `carneiro sweep`), generated as any scene does; the
#    means of their E, nu, UCS and UTS are the targets;
# 2. `carneiro calibrate` starts from the default start values (not the hidden set), searches on
#    seeds 1, 2, 3 (disjoint from the targets' seeds) and validates on seed 4;
# 3. printed: achieved against targets (the 5 % criterion), the parameters against the hidden
#    set. Too slow for CI (about 10-20 min on 2 cores at the full 25 x 50 mm size).
# The tolerance of the search is TOL (default 0.05); a TOL below the seed-to-seed scatter of the
# start material is refused by carneiro calibrate (at 25 x 50 mm: nu 6.9 %, UCS 8.4 %), so the
# 5 % criterion is checked on the achieved means whatever TOL the search used.
# usage: calibration_recovery.sh CARNEIRO SOURCE_DIR WORKDIR [WIDTH HEIGHT [JOBS [TOL]]]
set -uo pipefail
carneiro=$1 src=$2 work=$3 width=${4:-0.025} height=${5:-0.05} jobs=${6:-2} tol=${7:-0.05}
rm -rf "$work" && mkdir -p "$work"
hidden="Material/Contact/Contact modulus=35e9; Material/Bond/Modulus=35e9; Material/Contact/Stiffness ratio=1.8; Material/Bond/Stiffness ratio=1.8; Material/Bond/Tensile strength=15e6; Material/Bond/Shear strength=60e6; Material/Bond/Softening coefficient=0.3"
for kind in uniaxial_2d direct_tension_2d; do
  cat > "$work/targets_$kind.prm" <<PRM
set Base scene       = $src/apps/$kind.prm
set Output directory = $work/targets_$kind
set Mode             = list
set Fixed            = Output/Write VTU=false; Output/Plots=false; Specimen/Width=$width; Specimen/Height=$height; $hidden
subsection Variables
  set Variable 1 = Packing/Seed: 11, 12, 13
end
PRM
  # (the sweep exits 2 with "bad summary": its sweep.csv columns are the Brazilian test's; the
  # calibration scenes' summary.json files are read below)
  "$carneiro" sweep "$work/targets_$kind.prm" --jobs "$jobs" > "$work/targets_$kind.log" 2>&1
  [ "$(ls "$work/targets_$kind"/variant_*/summary.json | wc -l)" -eq 3 ] \
    || { cat "$work/targets_$kind.log"; echo "FAIL: the target runs ($kind)"; exit 1; }
done
python3 - "$work" "$src" "$width" "$height" "$tol" <<'PY' || exit 1
import glob, json, statistics, sys
work, src, width, height, tol = sys.argv[1:6]
def values(kind, key):
    return [json.load(open(f))[key] for f in sorted(glob.glob(f"{work}/targets_{kind}/variant_*/summary.json"))]
e, nu, ucs = (values("uniaxial_2d", k) for k in ("youngs_modulus_Pa", "poisson_ratio", "peak_stress_Pa"))
uts = values("direct_tension_2d", "peak_stress_Pa")
for name, v in (("E", e), ("nu", nu), ("UCS", ucs), ("UTS", uts)):
    print(f"target {name}: mean {statistics.mean(v):.5g}, scatter {statistics.stdev(v) / statistics.mean(v) * 100:.1f} % ({len(v)} seeds)")
open(f"{work}/recover.prm", "w").write(f"""set Output directory = {work}/calibration
subsection Targets
  set Young's modulus = {statistics.mean(e)!r}
  set Young's modulus tolerance = {tol}
  set Poisson's ratio = {statistics.mean(nu)!r}
  set Poisson's ratio tolerance = {tol}
  set UCS = {statistics.mean(ucs)!r}
  set UCS tolerance = {tol}
  set UTS = {statistics.mean(uts)!r}
  set UTS tolerance = {tol}
end
subsection Specimens
  set Uniaxial compression scene = {src}/apps/uniaxial_2d.prm
  set Direct tension scene = {src}/apps/direct_tension_2d.prm
  set Width = {width}
  set Height = {height}
  set Seeds = 1, 2, 3
  set Validation seeds = 4
end
subsection Search
  set Maximum optimiser evaluations = 20
  set Maximum rescaling iterations = 8
end
""")
PY
"$carneiro" calibrate "$work/recover.prm" --jobs "$jobs" > "$work/calibration.log" 2>&1
rc=$?; cat "$work/calibration.log"
python3 - "$work/calibration/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
hidden = {"Modulus": 35e9, "Stiffness ratio": 1.8, "Tensile strength": 15e6, "Shear strength": 60e6,
          "Softening coefficient": 0.3}
print(f"status {s['status']}: {s['reason']}")
for k, t in s["targets"].items():
    a = s["achieved"][k]
    print(f"{k}: target {t['value']:.5g}, achieved {a['mean']:.5g} ± {a['scatter']:.2g} "
          f"({100 * (a['mean'] / t['value'] - 1):+.2f} %; within 5 %: {abs(a['mean'] / t['value'] - 1) <= 0.05})")
if s["validated"]:
    print("validation (seed 4): " + ", ".join(f"{k} {100 * (v['mean'] / s['targets'][k]['value'] - 1):+.1f} %"
                                            for k, v in s["validation"].items()))
for k, h in hidden.items():
    print(f"{k}: hidden {h:.4g}, found {s['parameters'][k]:.4g} ({100 * (s['parameters'][k] / h - 1):+.1f} %)")
print(f"{s['iterations']} evaluations, CPU {s['cpu_time_s']:.0f} s, wall {s['wall_time_s']:.0f} s")
PY
exit $rc
