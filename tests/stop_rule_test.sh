#!/usr/bin/env bash
# The stop rule does not end a test at a contact failure (brazilian_scene.cc check_stop(),
# Loading/Stop drop displacement).  A brittle 25 mm disk of packing seed 2 breaks the bonds of
# the particle it stands on at about 620 N: the released energy throws the intact disk between
# the platens (the load falls to zero), and the old rule (the first drop below the stop fraction
# ends the run; Stop drop displacement = 0) reported that as its failure load.  With the default
# the run goes on until the platens clamp the disk again; it reloads and splits.
# usage: stop_rule_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -euo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
common=(--threads 1 --set "Output/Write VTU=false" --set "Output/Quiet=true" --set "Output/Plots=false"
        --set "Material/Bond/Brittle=true" --set "Disk/Diameter=0.025")
run() { # name, extra arguments
  local name=$1; shift
  "$carneiro" "$src/apps/brazilian_2d.prm" --output "$work/$name" "${common[@]}" "$@" > "$work/$name.log" 2>&1 ||
    { echo "the run $name failed"; cat "$work/$name.log"; exit 1; }
}
run seed1 --set "Packing/Seed=1"
run seed2 --set "Packing/Seed=2"
run seed2_first_drop --set "Packing/Seed=2" --set "Loading/Stop drop displacement=0"
python3 - "$work" <<'PY'
import csv, json, math, sys
work = sys.argv[1]
def summary(name):
    s = json.load(open(f"{work}/{name}/summary.json"))
    for k in ("peak_load_N", "broken_bonds_at_end", "steps"):
        v = s.get(k)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            sys.exit(f"{name}: {k} = {v!r} is not a finite number")
    return s
one, new, old = summary("seed1"), summary("seed2"), summary("seed2_first_drop")
errors = []
# the case: under the old rule the run ends with an intact disk (a handful of bonds broken, no span)
# at a small fraction of what a sibling packing carries
if not (old["broken_bonds_at_end"] <= 5 and old["crack_span_step"] < 0 and old["peak_load_N"] < 0.2 * one["peak_load_N"]):
    errors.append(f"the case does not show the contact failure: {old['broken_bonds_at_end']} bonds broken, span "
                  f"{old['crack_span_step']}, P_f {old['peak_load_N']:.0f} N against seed 1's {one['peak_load_N']:.0f} N")
# what the new rule must do there: the load fell to nothing with a platen out of contact (statistics.csv,
# sampled independently of the stop rule), and the run went on through it
rows = list(csv.DictReader(open(f"{work}/seed2/statistics.csv")))
lost = [int(float(r["step"])) for r in rows if int(float(r["step"])) > old["steps"] and
        min(float(r["load_top_N"]), float(r["load_bottom_N"])) <= 0.]
if not lost:
    errors.append("seed 2: no row with a platen out of contact after the old stop: the case is gone")
if not (new["steps"] > old["steps"] and new["peak_load_N"] > old["peak_load_N"]):
    errors.append(f"seed 2: stopped at step {new['steps']} with P_f {new['peak_load_N']:.0f} N, the old rule's "
                  f"{old['steps']} / {old['peak_load_N']:.0f} N: the contact failure still ends the run")
# the reloaded disk fails as a disk: valid, and its strength that of its sibling within a factor 2 (the
# seed-to-seed scatter of sigma_B on ctest-sized disks is about 20 %, issue 12)
ratio = new["peak_load_N"] / one["peak_load_N"]
if not (new.get("valid") is True and 0.5 < ratio < 2.):
    errors.append(f"seed 2 reloaded: valid {new.get('valid')} ({new.get('validity_reasons')}), P_f / seed 1 = {ratio:.2f}")
print(f"seed 1 P_f {one['peak_load_N']:.0f} N; seed 2: first drop {old['peak_load_N']:.0f} N at step {old['steps']} "
      f"({old['broken_bonds_at_end']} bonds broken), with the rule P_f {new['peak_load_N']:.0f} N ({ratio:.2f} of seed 1), "
      f"{len(lost)} rows with a platen out of contact, stop: {new['stop_reason']}")
if errors:
    sys.exit("\n".join(errors))
PY
