#!/usr/bin/env bash
# The Accuracy presets (issue 15): what they set, what overrides them, and the draft preset's claim
# checked on a packing seed that the table of docs/tradeoff.md did not use (seeds 1-3 built it).
#  1. Accuracy = draft gives DEM/Time step safety factor the preset's value and multiplies
#     Platens/Speed; an entry given with --set overrides the preset; another scene refuses it.
#  2. On the table's scene (apps/brazilian_2d.prm, D = 50 mm, packing seed 4 made by the packing
#     scene and read with its overlaps kept, as apps/tradeoff.py does) draft and fine run side by
#     side: draft's sigma_B lies within draft's stated band of fine's (summary.json
#     accuracy_band_sigma_B, the largest paired error the table measured), and draft is at least 5x
#     cheaper than fine, counted in time steps (same particles, so the cost of a step is the same:
#     a deterministic count instead of a timing).
# usage: accuracy_preset_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -euo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
quiet=(--threads 1 --set "Output/Write VTU=false" --set "Output/Quiet=true" --set "Output/Plots=false")
fail() { echo "FAIL: $*"; exit 1; }
used() { # dir entry: the value written into dir/parameters.prm
  sed -n "s/^ *set $2 *= *\([^ #]*\).*/\1/p" "$1/parameters.prm" | head -1
}
# 1. what the preset sets (a run of 10 steps writes parameters.prm)
short=(--set "Loading/Maximum steps=10" --set "Disk/Diameter=0.025")
"$carneiro" "$src/apps/brazilian_2d.prm" --output "$work/draft_short" "${quiet[@]}" "${short[@]}" \
  --set Accuracy=draft > "$work/draft_short.log" 2>&1 || [ $? -eq 2 ] || fail "draft short run: $(tail -3 "$work/draft_short.log")"
grep -q "Accuracy = draft: Platens/Speed x 2 = 0.025 m/s, DEM/Time step safety factor = 0.95" "$work/draft_short.log" ||
  fail "the draft preset did not announce speed x 2 and safety 0.95: $(grep Accuracy "$work/draft_short.log")"
[ "$(used "$work/draft_short" "Time step safety factor")" = "0.95" ] || fail "draft: the safety factor used is not 0.95"
"$carneiro" "$src/apps/brazilian_2d.prm" --output "$work/draft_override" "${quiet[@]}" "${short[@]}" \
  --set Accuracy=draft --set "DEM/Time step safety factor=0.6" > "$work/draft_override.log" 2>&1 || [ $? -eq 2 ] ||
  fail "draft override run: $(tail -3 "$work/draft_override.log")"
[ "$(used "$work/draft_override" "Time step safety factor")" = "0.6" ] || fail "an explicit safety factor did not override the preset"
if "$carneiro" "$src/apps/uniaxial_2d.prm" --output "$work/ucs" --set Accuracy=fine > "$work/ucs.log" 2>&1; then
  fail "Accuracy = fine was accepted by the uniaxial scene"
fi
grep -q "Accuracy = fine is measured for Scene = brazilian only" "$work/ucs.log" || fail "refusal text: $(cat "$work/ucs.log")"

# 2. draft against fine on seed 4
"$carneiro" "$src/apps/packing_2d.prm" --output "$work/packing" --threads 1 --set Packing/Seed=4 > "$work/packing.log" 2>&1 ||
  fail "packing: $(tail -3 "$work/packing.log")"
for preset in draft fine; do
  "$carneiro" "$src/apps/brazilian_2d.prm" --output "$work/$preset" "${quiet[@]}" --set Accuracy=$preset \
    --set Packing/Source=hdf5 --set "Packing/File=$work/packing/packing.h5" --set "Packing/Imported overlaps=keep" \
    > "$work/$preset.log" 2>&1 || fail "$preset: $(tail -3 "$work/$preset.log")"
done
python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
def summary(name):
    s = json.load(open(f"{work}/{name}/summary.json"))
    for k in ("nominal_strength_Pa", "steps", "n_particles", "accuracy_band_sigma_B", "accuracy_cost_over_fine"):
        v = s.get(k)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            sys.exit(f"{name}: {k} = {v!r} is not a finite number")
    if s.get("valid") is not True or s.get("accuracy_preset") != name:
        sys.exit(f"{name}: valid {s.get('valid')}, preset {s.get('accuracy_preset')}")
    return s
d, f = summary("draft"), summary("fine")
err = abs(d["nominal_strength_Pa"] / f["nominal_strength_Pa"] - 1.)
band = d["accuracy_band_sigma_B"]
steps = f["steps"] / d["steps"]
print(f"seed 4: sigma_B draft {d['nominal_strength_Pa'] / 1e6:.4f} MPa, fine {f['nominal_strength_Pa'] / 1e6:.4f} MPa, "
      f"error {100 * err:.3f} % against the band {100 * band:.3f} %; {d['steps']} against {f['steps']} steps "
      f"({steps:.1f}x), band applies: {d.get('accuracy_band_applies')}")
errors = []
if d["n_particles"] != f["n_particles"]:
    errors.append("draft and fine did not run the same packing")
if not err <= band:
    errors.append(f"draft's sigma_B is {100 * err:.3f} % from fine's, outside its stated band {100 * band:.3f} %")
if not steps >= 5.:
    errors.append(f"draft takes {steps:.2f}x fewer steps than fine (at least 5x)")
if d.get("accuracy_band_applies") is not True:
    errors.append("on the table's own scene the draft band must apply")
if errors:
    sys.exit("FAIL: " + "; ".join(errors))
PY
echo "accuracy presets: OK"
