#!/usr/bin/env bash
# carneiro sweep: runs the example sweep with --jobs 2, skips finished variants
# on a restart but runs again those whose resolved parameters changed (a
# variable's value, the base scene's content), stops before running anything
# on an invalid value, keeps going (exit 2) when one variant fails at run time,
# reports a summary.json that does not parse or holds null/NaN/inf as such, and
# a sweep interrupted by SIGTERM stops its variants (checkpoints, exit 2) and a
# restart completes it with the same sweep.csv as the uninterrupted sweep.
# usage: sweep_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
col() { head -1 "$1" | tr ',' '\n' | grep -n -x "$2" | cut -d: -f1; }
# cell CSV VARIANT COLUMN: one cell of sweep.csv (parsed as CSV)
cell() {
  python3 -c 'import csv, sys
rows = {r["variant"]: r for r in csv.DictReader(open(sys.argv[1]))}
print(rows[sys.argv[2]][sys.argv[3]])' "$@"
}
# same_table A B: the two sweep.csv files agree in every column but the
# wall time and whether a row was skipped
same_table() {
  python3 -c 'import csv, sys
drop = {"wall_time_s", "skipped"}
a, b = ([{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(open(f))] for f in sys.argv[1:3])
if a != b:
    print("sweep.csv differs:", *a, "---", *b, sep="\n")
    sys.exit(1)' "$1" "$2"
}

# 1. the example sweep, two variants at once
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/beta" > "$work/beta.log" 2>&1
rc=$?; cat "$work/beta.log"
[ $rc -eq 0 ] || fail "example sweep exited with $rc"
csv=$work/beta/sweep.csv
[ -f "$csv" ] || fail "no sweep.csv"
[ "$(tail -n +2 "$csv" | wc -l)" -eq 2 ] || fail "sweep.csv does not have 2 data rows"
st=$(col "$csv" status) ns=$(col "$csv" nominal_strength_Pa)
tail -n +2 "$csv" | awk -F, -v st="$st" -v ns="$ns" '$st != "ok" || !($ns > 0) { bad = 1 } END { exit bad }' \
  || { cat "$csv"; fail "a row is not ok with a positive nominal strength"; }
for v in variant_001 variant_002; do [ -s "$work/beta/$v/run.log" ] || fail "no $v/run.log"; done

# 2. restart: both variants finished, nothing runs
start=$(date +%s)
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/beta" > "$work/again.log" 2>&1
rc=$?; cat "$work/again.log"
[ $rc -eq 0 ] || fail "restarted sweep exited with $rc"
[ "$(grep -c 'skipped (finished earlier)' "$work/again.log")" -eq 2 ] || fail "both variants not skipped"
[ $(( $(date +%s) - start )) -le 10 ] || fail "restart took too long"
[ "$(tail -n +2 "$csv" | awk -F, -v st="$st" '$st == "ok"' | wc -l)" -eq 2 ] || fail "restart lost ok rows"
cp "$csv" "$work/beta_full.csv"

# 2a. a summary.json that does not parse (NaN is not JSON), or that holds null
# (a non-finite number as the scenes write it), a value of another type or
# lacks a key: the cell stays empty, status "bad summary", problem names the
# key, exit code 2
for v in variant_001 variant_002; do cp "$work/beta/$v/summary.json" "$work/$v.summary.json"; done
python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
d["peak_load_N"] = None
d["failed"] = "yes"
del d["platen_displacement_at_peak_m"]
json.dump(d, open(sys.argv[1], "w"), indent=2)' "$work/beta/variant_001/summary.json"
python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
d["nominal_strength_Pa"] = float("nan")
json.dump(d, open(sys.argv[1], "w"), indent=2)' "$work/beta/variant_002/summary.json"
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/beta" > "$work/bad_summary.log" 2>&1
rc=$?; cat "$work/bad_summary.log"; cat "$csv"
[ $rc -eq 2 ] || fail "sweep with bad summaries exited with $rc, expected 2"
for v in variant_001 variant_002; do
  [ "$(cell "$csv" $v status)" = "bad summary" ] || fail "$v: status is not 'bad summary'"
done
[ -z "$(cell "$csv" variant_001 peak_load_N)" ] || fail "variant_001: a null peak_load_N gave a number"
[ -z "$(cell "$csv" variant_001 failed)" ] || fail "variant_001: failed = \"yes\" gave a cell"
[ "$(cell "$csv" variant_001 n_particles)" = "$(cell "$work/beta_full.csv" variant_001 n_particles)" ] ||
  fail "variant_001: the good values of a bad summary are lost"
grep -q "peak_load_N is null" <<< "$(cell "$csv" variant_001 problem)" || fail "variant_001: problem does not name peak_load_N"
grep -q "failed" <<< "$(cell "$csv" variant_001 problem)" || fail "variant_001: problem does not name failed"
grep -q "platen_displacement_at_peak_m missing" <<< "$(cell "$csv" variant_001 problem)" ||
  fail "variant_001: problem does not name the missing key"
[ -z "$(cell "$csv" variant_002 nominal_strength_Pa)" ] || fail "variant_002: NaN gave a number"
grep -q "does not parse" <<< "$(cell "$csv" variant_002 problem)" || fail "variant_002: problem does not say the summary does not parse"
for v in variant_001 variant_002; do cp "$work/$v.summary.json" "$work/beta/$v/summary.json"; done

# 2b. a restart compares the whole resolved parameter set with each variant's
# parameters.prm: the same base scene under another name with a comment added
# runs nothing, a changed value of a variable runs that variant again, and a
# changed entry of the base scene runs every variant again
mkdir -p "$work/src"
cp "$src/apps/brazilian_2d.prm" "$work/src/base.prm"
echo "# a comment changes no parameter" >> "$work/src/base.prm"
sed 's|^set Base scene .*|set Base scene = base.prm|' "$src/apps/sweep_beta.prm" > "$work/src/sweep.prm"
"$carneiro" sweep "$work/src/sweep.prm" --jobs 2 --output "$work/beta" > "$work/renamed.log" 2>&1
rc=$?; cat "$work/renamed.log"
[ $rc -eq 0 ] || fail "sweep of the renamed base scene exited with $rc"
[ "$(grep -c 'skipped (finished earlier)' "$work/renamed.log")" -eq 2 ] || fail "the renamed, unchanged base scene ran variants again"
sed -i 's/0.05, 0.2$/0.05, 0.3/' "$work/src/sweep.prm"
grep -q '0.05, 0.3$' "$work/src/sweep.prm" || fail "sweep_beta.prm no longer has the values 0.05, 0.2"
"$carneiro" sweep "$work/src/sweep.prm" --jobs 2 --output "$work/beta" > "$work/value.log" 2>&1
rc=$?; cat "$work/value.log"
[ $rc -eq 0 ] || fail "sweep with a changed value exited with $rc"
grep -q 'variant_001.*skipped (finished earlier)' "$work/value.log" || fail "variant_001 (unchanged) was not skipped"
grep -q -F 'variant_002: the parameters changed since the earlier run (Material/Bond/Softening coefficient: 0.2 -> 0.3)' \
  "$work/value.log" || fail "the changed value is not named"
[ "$(cell "$csv" variant_002 status)" = ok ] && [ "$(cell "$csv" variant_002 skipped)" = no ] ||
  { cat "$csv"; fail "variant_002 was not run again"; }
[ "$(cell "$csv" variant_002 nominal_strength_Pa)" != "$(cell "$work/beta_full.csv" variant_002 nominal_strength_Pa)" ] ||
  { cat "$csv"; fail "variant_002 still has the strength of beta = 0.2"; }
# an entry no override sets (fails at once at run time: a quick run)
printf '%s\n' "subsection Packing" "  set Source = hdf5" "  set File = $work/nonexistent.h5" "end" >> "$work/src/base.prm"
"$carneiro" sweep "$work/src/sweep.prm" --jobs 2 --output "$work/beta" > "$work/base.log" 2>&1
rc=$?; cat "$work/base.log"
[ $rc -eq 2 ] || fail "sweep with a changed base scene exited with $rc, expected 2 (its variants fail)"
[ "$(grep -c -F 'Packing/Source: generate -> hdf5' "$work/base.log")" -eq 2 ] || fail "the base scene's change is not named for both variants"
[ "$(cell "$csv" variant_001 status)" = failed ] && [ "$(cell "$csv" variant_002 status)" = failed ] ||
  { cat "$csv"; fail "the variants of the changed base scene were not run again"; }
grep -q -F "$work/nonexistent.h5" <<< "$(cell "$csv" variant_001 problem)" || { cat "$csv"; fail "problem does not name the packing file"; }


# 3. an invalid value: exit 1 before anything runs, naming the entry
cat > "$work/bad.prm" <<PRM
set Base scene = $src/apps/brazilian_2d.prm
set Fixed = Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true
subsection Variables
  set Variable 1 = Material/Bond/Softening coefficient: 0.1, 1e-9
end
PRM
"$carneiro" sweep "$work/bad.prm" --output "$work/bad" > "$work/bad.log" 2>&1
rc=$?; cat "$work/bad.log"
[ $rc -eq 1 ] || fail "invalid sweep exited with $rc, expected 1"
grep -q "Softening coefficient" "$work/bad.log" || fail "message does not name the entry"
grep -q "1e-9" "$work/bad.log" || fail "message does not name the value"
[ ! -d "$work/bad/variant_001" ] || fail "a variant ran although the sweep was invalid"

# 4. one variant fails at run time (list mode): exit 2, the other row is ok
cat > "$work/broken.prm" <<PRM
set Base scene = $src/apps/brazilian_2d.prm
set Mode = list
set Fixed = Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true; Packing/File=/nonexistent.h5
subsection Variables
  set Variable 1 = Packing/Source: generate, hdf5
  set Variable 2 = Material/Bond/Softening coefficient: 0.2, 0.2
end
PRM
"$carneiro" sweep "$work/broken.prm" --jobs 2 --output "$work/broken" > "$work/broken.log" 2>&1
rc=$?; cat "$work/broken.log"
[ $rc -eq 2 ] || fail "sweep with a failing variant exited with $rc, expected 2"
grep -q "variant_002.*FAILED" "$work/broken.log" || fail "the failing variant is not reported"
csv=$work/broken/sweep.csv
st=$(col "$csv" status)
[ "$(awk -F, -v st="$st" '$1 == "variant_001" { print $st }' "$csv")" = ok ] || { cat "$csv"; fail "variant_001 not ok"; }
[ "$(awk -F, -v st="$st" '$1 == "variant_002" { print $st }' "$csv")" = failed ] || { cat "$csv"; fail "variant_002 not failed"; }

# 5. SIGTERM to a sweep running two variants at once, both in their loading
# stage: each variant gets the signal and writes a checkpoint, sweep.csv says
# "interrupted", exit code 2; the same command again resumes both from their
# checkpoints and gives the sweep.csv of the uninterrupted sweep (1.)
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/cut" > "$work/cut.log" 2>&1 &
pid=$!
for i in $(seq 1 300); do
  sleep 0.1
  [ -s "$work/cut/variant_001/events.csv" ] && [ -s "$work/cut/variant_002/events.csv" ] && break
done
sleep 0.5
kill -TERM $pid
rc=0; wait $pid || rc=$?
cat "$work/cut.log"
[ $rc -eq 2 ] || fail "interrupted sweep exited with $rc, expected 2"
grep -q "SIGTERM received: stopping the 2 running variants" "$work/cut.log" || fail "no message about stopping the variants"
pgrep -f -- "--output $work/cut/variant_" > /dev/null && fail "a variant still runs after the sweep exited"
for v in variant_001 variant_002; do
  [ "$(cell "$work/cut/sweep.csv" $v status)" = interrupted ] || { cat "$work/cut/sweep.csv"; fail "$v: status not interrupted"; }
  [ -f "$work/cut/$v/checkpoint.h5" ] || fail "$v: no checkpoint written"
  grep -q "interrupted at step" "$work/cut/$v/run.log" || fail "$v: its log does not show the interruption"
  [ ! -f "$work/cut/$v/summary.json" ] || fail "$v: a summary.json although interrupted"
done
"$carneiro" sweep "$src/apps/sweep_beta.prm" --jobs 2 --output "$work/cut" > "$work/cut_again.log" 2>&1
rc=$?; cat "$work/cut_again.log"
[ $rc -eq 0 ] || fail "restarted interrupted sweep exited with $rc"
[ "$(grep -c 'continuing the interrupted run from its checkpoint' "$work/cut_again.log")" -eq 2 ] ||
  fail "the interrupted variants did not continue from their checkpoints"
same_table "$work/beta_full.csv" "$work/cut/sweep.csv" || fail "the completed sweep differs from the uninterrupted one"

# 6. SIGTERM while the first of two variants starts (--jobs 1; a missing packing
# file keeps the runs short): the second is "not run" and never started
cat > "$work/short.prm" <<PRM
set Base scene = $src/apps/brazilian_2d.prm
set Fixed = Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true; Packing/Source=hdf5; Packing/File=$work/nonexistent.h5
subsection Variables
  set Variable 1 = Material/Bond/Softening coefficient: 0.05, 0.2
end
PRM
"$carneiro" sweep "$work/short.prm" --jobs 1 --output "$work/short" > "$work/short.log" 2>&1 &
pid=$!
for i in $(seq 1 200); do [ -e "$work/short/variant_001/run.log" ] && break; sleep 0.02; done
kill -TERM $pid
rc=0; wait $pid || rc=$?
cat "$work/short.log"
[ $rc -eq 2 ] || fail "sweep interrupted during its first variant exited with $rc, expected 2"
[ "$(cell "$work/short/sweep.csv" variant_001 status)" = interrupted ] || { cat "$work/short/sweep.csv"; fail "variant_001 not interrupted"; }
[ "$(cell "$work/short/sweep.csv" variant_002 status)" = "not run" ] || { cat "$work/short/sweep.csv"; fail "variant_002 not 'not run'"; }
[ ! -e "$work/short/variant_002" ] || fail "variant_002 was started after the signal"
# a sweep of another scene reads that scene's summary: direct tension (two packings) gives ok rows
# with its peak stress and E, not "bad summary" for the Brazilian columns it does not write
cat > "$work/tension.prm" <<PRM
set Base scene       = $src/apps/direct_tension_2d.prm
set Output directory = $work/tension
set Fixed            = Output/Write VTU=false; Output/Plots=false; Output/Quiet=true; Specimen/Width=0.0125; Specimen/Height=0.025
subsection Variables
  set Variable 1 = Packing/Seed: 1, 2
end
PRM
"$carneiro" sweep "$work/tension.prm" --jobs 2 > "$work/tension.log" 2>&1 || { cat "$work/tension.log"; fail "the direct-tension sweep failed"; }
for v in variant_001 variant_002; do
  [ "$(cell "$work/tension/sweep.csv" $v status)" = ok ] || { cat "$work/tension/sweep.csv"; fail "direct tension $v is not ok"; }
  python3 -c 'import csv, json, sys
r = {r["variant"]: r for r in csv.DictReader(open(sys.argv[1]))}[sys.argv[2]]
s = json.load(open(sys.argv[3]))
if "nominal_strength_Pa" in r or float(r["peak_stress_Pa"]) != s["peak_stress_Pa"] or float(r["youngs_modulus_Pa"]) != s["youngs_modulus_Pa"]:
    sys.exit("direct-tension columns differ from the summary: %s" % r)' "$work/tension/sweep.csv" $v "$work/tension/$v/summary.json" || fail "direct tension $v columns"
done
grep -q "plot: " "$work/tension.log" || [ ! -x /usr/bin/python3 ] || { cat "$work/tension.log"; fail "no plot of the direct-tension sweep"; }
echo "sweep test passed"
