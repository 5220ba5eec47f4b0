#!/usr/bin/env bash
# carneiro calibrate end to end (TESTING.md "calibration"):
# 1. the CI-sized calibration tests/calibration/ci_targets.prm (12.5 x 25 mm specimens, one
#    packing seed as a stated exception to the 3-seed rule, loose tolerances): exit 0, every
#    achieved mean within the tolerance of its target, both read from ci_targets.prm itself (not
#    from what the run wrote); material.prm included in a scene gives those entries; the report,
#    the plots, history.csv and summary.json are there; CPU time within 3 min;
# 2. an unreachable target (UCS/UTS = 40 with the shear strength capped at 40 MPa): refused
#    (exit 3) with the reason and closest achievable values below the target ratio;
# 3. a tolerance below the seed-to-seed scatter (two seeds, E to 0.01 %): refused naming it;
# 4. bad entries: refused before anything runs (exit 1), naming the entry and the fix.
# usage: calibrate_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
ci=$src/tests/calibration/ci_targets.prm
# variant NAME SED_SCRIPT: ci_targets.prm with absolute scene paths, edited
variant() {
  sed -e "s#\.\./\.\./apps/#$src/apps/#" -e "$2" "$ci" > "$work/$1.prm"
}

# 1. the CI calibration
"$carneiro" calibrate "$ci" --jobs 2 --output "$work/ci" > "$work/ci.log" 2>&1
rc=$?; cat "$work/ci.log"
[ $rc -eq 0 ] || fail "the CI calibration exited with $rc"
for f in material.prm calibration.md convergence.png stress_strain.png summary.json history.csv; do
  [ -s "$work/ci/$f" ] || fail "no $f"
done
python3 - "$ci" "$work/ci/summary.json" "$work/ci/history.csv" <<'PY' || fail "the CI calibration's results"
import csv, json, re, sys
prm = open(sys.argv[1]).read()
def entry(name):
    return float(re.search(r"set\s+" + re.escape(name) + r"\s*=\s*([^\s#]+)", prm).group(1))
s = json.load(open(sys.argv[2]))
assert s["status"] == "calibrated", s["status"]
names = {"E": "Young's modulus", "nu": "Poisson's ratio", "UCS": "UCS", "UTS": "UTS"}
for key, name in names.items():
    target, tol = entry(name), entry(name + " tolerance")
    got = s["achieved"][key]["mean"]
    err = abs(got / target - 1)
    print(f"{key}: target {target:.4g}, achieved {got:.4g} ({100 * err:.2f} %, tolerance {100 * tol:.0f} %)")
    assert err <= tol, key
    assert s["targets"][key]["value"] == target
assert s["validated"] and s["validation"]["E"]["mean"] > 0
assert s["iterations"] >= 2 and s["cpu_time_s"] <= 180, (s["iterations"], s["cpu_time_s"])
rows = list(csv.DictReader(open(sys.argv[3])))
assert len(rows) == s["iterations"] + 1 and rows[-1]["stage"] == "validation", len(rows)
print(f"{s['iterations']} evaluations, CPU {s['cpu_time_s']:.1f} s")
PY
grep -q '| UCS (Pa) |' "$work/ci/calibration.md" || fail "calibration.md has no UCS row"
# material.prm included in a scene (absolute path) sets the calibrated entries: the packing
# scene (a second or two) writes the values it used to parameters.prm
(cat "$src/apps/uniaxial_2d.prm"; echo "include $work/ci/material.prm") > "$work/with_material.prm"
"$carneiro" "$work/with_material.prm" --output "$work/with_material" --set Scene=packing \
  --set Specimen/Width=0.0125 --set Specimen/Height=0.025 > "$work/with_material.log" 2>&1 \
  || { cat "$work/with_material.log"; fail "a scene including material.prm did not run"; }
python3 - "$work/ci/material.prm" "$work/with_material/parameters.prm" <<'PY' || fail "material.prm not applied"
import re, sys
def entries(path):
    out, sections = {}, []
    for line in open(path):
        line = line.split("#")[0].strip()
        if line.startswith("subsection "):
            sections.append(line[11:].strip())
        elif line == "end":
            sections.pop()
        elif line.startswith("set ") and "=" in line:
            k, v = line[4:].split("=", 1)
            out["/".join(sections + [k.strip()])] = v.strip()
    return out
m, p = entries(sys.argv[1]), entries(sys.argv[2])
assert len(m) == 7, m
for k, v in m.items():
    assert abs(float(p[k]) / float(v) - 1) < 1e-9, (k, v, p.get(k))
print("material.prm: the 7 entries applied")
PY

# 2. unreachable: UCS/UTS = 40 with tau_c <= 40 MPa
variant unreachable 's/^  set UCS  .*/  set UCS = 400e6/; s/^  set Shear strength bounds .*/  set Shear strength bounds = 5e6, 40e6/; s/^  set Shear strength  .*/  set Shear strength = 30e6/'
grep -q 'UCS = 400e6' "$work/unreachable.prm" && grep -q 'bounds = 5e6, 40e6' "$work/unreachable.prm" \
  || fail "the unreachable variant was not made"
"$carneiro" calibrate "$work/unreachable.prm" --jobs 2 --output "$work/unreachable" > "$work/unreachable.log" 2>&1
rc=$?; cat "$work/unreachable.log"
[ $rc -eq 3 ] || fail "the unreachable targets exited with $rc, not 3 (refused)"
grep -q 'UCS/UTS = 40 .*is not reachable within the bounds' "$work/unreachable.log" || fail "no reason printed"
python3 - "$work/unreachable/summary.json" <<'PY' || fail "the refusal's summary"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "refused" and "closest achievable" in s["reason"], s
c = s["closest_achievable"]
ratio = c["UCS"] / c["UTS"]
print(f"closest achievable UCS/UTS = {ratio:.3g} (target 40)")
assert 1 < ratio < 40 * 0.95, ratio
assert not s["validated"]
PY

# 3. a tolerance tighter than the seed-to-seed scatter (two seeds)
variant tight 's/^  set Seeds .*/  set Seeds = 1, 2/; s/^  set Young.s modulus tolerance .*/  set Young'"'"'s modulus tolerance = 0.0001/'
"$carneiro" calibrate "$work/tight.prm" --jobs 2 --output "$work/tight" > "$work/tight.log" 2>&1
rc=$?; cat "$work/tight.log"
[ $rc -eq 3 ] || fail "the tight tolerance exited with $rc, not 3 (refused)"
grep -q 'E tolerance 0.01 % is tighter than the seed-to-seed scatter of E (sample standard deviation' \
  "$work/tight.log" || fail "the scatter refusal does not name the scatter"

# 4. bad entries: exit 1 before anything runs, naming the entry
bad() {
  local name=$1 script=$2 expect=$3
  variant "$name" "$script"
  "$carneiro" calibrate "$work/$name.prm" --output "$work/$name" > "$work/$name.log" 2>&1
  rc=$?
  [ $rc -eq 1 ] || { cat "$work/$name.log"; fail "$name: exit code $rc, not 1"; }
  grep -q -- "$expect" "$work/$name.log" || { cat "$work/$name.log"; fail "$name: no '$expect'"; }
  [ ! -d "$work/$name/packings" ] || fail "$name: runs were started"
  echo "refused as expected: $name"
}
bad negative_ucs 's/^  set UCS  .*/  set UCS = -5/' 'UCS'
bad ucs_below_uts 's/^  set UCS  .*/  set UCS = 5e6/' 'Targets/UCS = 5e+06 Pa is not above Targets/UTS'
bad start_outside 's/^  set Softening coefficient  .*/  set Softening coefficient = 5/' \
  'Parameters/Softening coefficient = 5 is outside Parameters/Softening coefficient bounds'
bad fixed_material 's#^  set Validation seeds .*#  set Validation seeds = 7\n  set Fixed = Material/Bond/Modulus=1e9#' \
  'sets Material/Bond/Modulus, which the calibration varies'
bad shared_seed 's/^  set Validation seeds .*/  set Validation seeds = 1/' 'seed 1 is also in Specimens/Seeds'
bad bounds_order 's/^  set Modulus bounds .*/  set Modulus bounds = 300e9, 5e9/' 'Parameters/Modulus bounds'
echo "calibrate_test: all checks passed"
