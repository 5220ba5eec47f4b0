#!/usr/bin/env bash
# UCS, UTS and UCS/UTS against the softening coefficient beta for the two softening onsets
# (Material/Bond/Softening onset = normal | peripheral, PHYSICS.md 2.4), on the 2D calibration
# examples at their ctest size (12.5 x 25 mm, about 300 particles, one packing), plus brittle bonds.
# usage: tests/benchmarks/onset_beta.sh BUILD_DIR OUTDIR [JOBS]
# Writes OUTDIR/onset_beta.md (the table of BENCHMARKS.md) and the two sweeps' directories.
set -euo pipefail
build=$1 out=$2 jobs=${3:-2}
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
for scene in uniaxial_2d direct_tension_2d; do
  cat > "$out/$scene.sweep.prm" << EOT
set Base scene       = $src/apps/$scene.prm
set Output directory = $out/$scene
set Mode             = grid
set Fixed            = Specimen/Width=0.0125; Specimen/Height=0.025; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true
subsection Variables
  set Variable 1 = Material/Bond/Softening onset: normal, peripheral
  set Variable 2 = Material/Bond/Softening coefficient: 10000, 1, 0.1, 0.01
end
EOT
  "$build/carneiro" sweep "$out/$scene.sweep.prm" --jobs "$jobs" > "$out/$scene.log" 2>&1 || true
  "$build/carneiro" "$src/apps/$scene.prm" --output "$out/${scene}_brittle" --set Specimen/Width=0.0125 \
    --set Specimen/Height=0.025 --set Material/Bond/Brittle=true --set Output/Write\ VTU=false \
    --set Output/Plots=false --set Output/Quiet=true > "$out/${scene}_brittle.log" 2>&1
done
python3 - "$out" << 'EOT'
import csv, json, os, sys
out = sys.argv[1]
def rows(scene):
    # the sweep's own columns are the Brazilian scene's: read each variant's summary.json
    with open(os.path.join(out, scene, "sweep.csv")) as f:
        table = {}
        for r in csv.DictReader(f):
            path = os.path.join(out, scene, r["variant"], "summary.json")
            s = json.load(open(path)) if os.path.exists(path) else {}
            table[(r["Material/Bond/Softening onset"], float(r["Material/Bond/Softening coefficient"]))] = s
        return table
def brittle(scene):
    return abs(json.load(open(os.path.join(out, scene + "_brittle", "summary.json")))["peak_stress_Pa"])
u, t = rows("uniaxial_2d"), rows("direct_tension_2d")
lines = ["| onset | beta | UCS (MPa) | UTS (MPa) | UCS/UTS |", "|---|---|---|---|---|"]
bu, bt = brittle("uniaxial_2d"), brittle("direct_tension_2d")
lines.append("| brittle | inf | %.2f | %.2f | %.2f |" % (bu / 1e6, bt / 1e6, bu / bt))
for onset in ("normal", "peripheral"):
    for beta in (10000., 1., 0.1, 0.01):
        a, b = u.get((onset, beta)), t.get((onset, beta))
        def val(r):
            v = (r or {}).get("peak_stress_Pa")
            return abs(v) if isinstance(v, (int, float)) else float("nan")
        ucs, uts = val(a), val(b)
        lines.append("| %s | %g | %.2f | %.2f | %.2f |" % (onset, beta, ucs / 1e6, uts / 1e6, ucs / uts))
open(os.path.join(out, "onset_beta.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOT
