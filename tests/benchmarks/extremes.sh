#!/usr/bin/env bash
# Parameters at their extremes: runs carneiro on the example scenes with one
# entry (or a few together) set to an extreme value that the parameter
# patterns ACCEPT, and classifies every run:
#   clean      exit 0, finite outputs, nothing suspicious
#   refused    exit 1 with a message naming the entry (bad input, nothing run)
#   refused?   exit 1 but the message does not name the entry of the case
#   watch      exit 2 (the run failed/was stopped with a message)
#   crash      killed by a signal or an unexpected exit code
#   hang       still running after the timeout
#   nan        NaN/Inf in summary.json or statistics.csv
#   suspicious exit 0 but the numbers make no sense (zero peak load, energy
#              balance error of O(1) without a warning, failure at step 1, ...)
# All of it is not a ctest (minutes of runs): a tool to look for crashes, hangs
# and garbage. A CI-sized subset is (--ci, the ctests extremes_ci.*).
#
# Environment: EXTREMES_TIMEOUT (s, default 120), EXTREMES_MEMORY_GB (default 6).
# usage: extremes.sh [--ci LIST] CARNEIRO APPS_DIR WORK_DIR [FILTER]
#   FILTER: only the cases whose label matches this extended regex
#   --ci LIST: only the cases listed in LIST (tests/extremes_ci.txt), each
#     checked against the class the list expects; exit 1 if one differs.
#     Refused (exit 1) and watch (exit 2) cases must print the list's text and
#     write no summary.json; clean cases need a summary.json that python3's json
#     module reads, without null, NaN or inf anywhere, with the scene's main keys
#     and the list's bounds (key<=value ...); warn cases are clean ones (no
#     bounds) whose run.log contains the list's text (the warning).
# Output: WORK_DIR/extremes.tsv (one row per case) and WORK_DIR/<label>/ with
# the run's output and run.log.
set -uo pipefail
ci_list=""
if [ "${1:-}" = "--ci" ]; then
  ci_list=$(readlink -f "$2")
  shift 2
fi
declare -A ci_class ci_check
ci_failures=0 ci_ran=0
if [ -n "$ci_list" ]; then
  # LIST lines: label class [text | bounds]; '#' starts a comment
  while read -r label class rest; do
    [ -z "$label" ] || [ "${label:0:1}" = "#" ] && continue
    case $class in
      clean) ;;
      refused | watch | warn) [ -n "$rest" ] || { echo "$ci_list: $label: $class needs the text the message must contain"; exit 1; } ;;
      *) echo "$ci_list: $label: class '$class' is not clean, warn, refused or watch"; exit 1 ;;
    esac
    ci_class[$label]=$class
    ci_check[$label]=$rest
  done < "$ci_list"
fi
carneiro=$(readlink -f "$1")
apps=$(readlink -f "$2")
work=$3
filter=${4:-.}
mkdir -p "$work"
work=$(readlink -f "$work")
timeout_s=${EXTREMES_TIMEOUT:-120}
# address-space cap of each run (a run that asks for more gets bad_alloc
# instead of pushing the machine into the OOM killer)
memory_gb=${EXTREMES_MEMORY_GB:-6}
table="$work/extremes.tsv"
[ -z "$ci_list" ] || rm -f "$table"
[ -f "$table" ] || printf 'label\tscene\tsettings\toutcome\texit\tseconds\tdetail\n' > "$table"

# small and short versions of the example scenes (a few seconds each)
common=(--set "Output/Write VTU=false" --set "Output/Plots=false" --set "Output/Quiet=true")
declare -A small
small[brazilian_2d]="Disk/Diameter=0.02;Platens/Speed=0.1;Loading/Maximum steps=40000"
small[brazilian_isrm_2d]="Disk/Diameter=0.02;Platens/Speed=0.1;Loading/Maximum steps=40000"
small[brazilian_fe_platens_2d]="Disk/Diameter=0.015;Platens/Speed=0.05;Loading/Maximum steps=40000"
small[brazilian_hybrid_2d]="Disk/Diameter=0.03;Far field/Stop on damage=false;DEM region/Band width=0.018;DEM region/Zone radius=0.008;Platens/Speed=0.1;Loading/Maximum steps=40000"
small[brazilian_hybrid_3d]="Loading/Maximum steps=3000"
small[brazilian_3d]="Disk/Diameter=0.01;Disk/Thickness=0.004;Platens/Speed=0.1;Loading/Maximum steps=40000"
small[uniaxial_2d]="Specimen/Width=0.01;Specimen/Height=0.02;Platens/Speed=0.1;Loading/Maximum steps=40000"
small[direct_tension_2d]="Specimen/Width=0.01;Specimen/Height=0.02;Platens/Speed=0.02;Loading/Maximum steps=40000"
small[hondros_dem_2d]="Disk/Diameter=0.03;Elastic verification/DEM/Maximum steps=20000"
small[hondros_fe_2d]=""
small[hondros_hybrid_2d]="Elastic verification/DEM/Maximum steps=20000"
small[packing_2d]="Disk/Diameter=0.02;Specimen/Width=0.01;Specimen/Height=0.02"

json_number() { # file key
  sed -n "s/^ *\"$2\": *\([^,]*\),*$/\1/p" "$1" | head -1
}

# clean_summary SUMMARY "key<=bound ...": a summary.json that a JSON reader takes
# (no NaN/inf/null anywhere), with the main keys of its scene, within the bounds
clean_summary() {
  python3 - "$1" "$2" <<'PY'
import json, math, operator, re, sys
path, bounds = sys.argv[1], sys.argv[2].split()
def refuse(constant):
    raise ValueError(constant + " in the file")
try:
    with open(path) as f:
        summary = json.load(f, parse_constant=refuse)
except (OSError, ValueError) as e:
    sys.exit("summary.json unreadable: %s" % e)
problems = []
def walk(value, where):
    if value is None:
        problems.append(where + " = null")
    elif isinstance(value, float) and not math.isfinite(value):  # 1e999 reads as inf
        problems.append("%s = %r" % (where, value))
    elif isinstance(value, dict):
        for k, v in value.items():
            walk(v, where + "/" + k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            walk(v, "%s[%d]" % (where, i))
walk(summary, "")
main_keys = {
    "brazilian": ["n_particles", "n_bonds", "steps", "time_step_s", "peak_load_N", "nominal_strength_Pa",
                  "platen_displacement_at_peak_m", "broken_bonds_at_end", "energy_balance_error"],
    "elastic verification": ["n_particles", "n_bonds", "n_loaded_particles", "steps", "time_step_s",
                             "max_error_loaded_diameter", "max_error_horizontal_diameter", "broken_bonds",
                             "energy_balance_error"],
    "packing": ["n_particles", "n_bonds", "porosity", "mean_coordination", "isotropic_stress_Pa",
                "genesis_steps", "time_step_s"],
}
scene = summary.get("scene") if isinstance(summary, dict) else None
if scene not in main_keys:
    problems.append("scene %r: no list of main keys in extremes.sh" % scene)
for k in main_keys.get(scene, []):
    if k not in summary:
        problems.append(k + " missing")
    elif isinstance(summary[k], bool) or not isinstance(summary[k], (int, float)):
        problems.append("%s = %r is not a number" % (k, summary[k]))
ops = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt, "==": operator.eq}
for b in bounds:
    m = re.fullmatch(r"(\w+)(<=|>=|==|<|>)(\S+)", b)
    if not m:
        problems.append("bound %r not understood" % b)
        continue
    k, op, limit = m.group(1), m.group(2), float(m.group(3))
    v = summary.get(k)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        problems.append("%s = %r, expected %s%s" % (k, v, op, m.group(3)))
    elif not ops[op](v, limit):
        problems.append("%s = %r, expected %s%s" % (k, v, op, m.group(3)))
if problems:
    sys.exit("; ".join(problems))
PY
}

# run_case LABEL SCENE "Entry=value;Entry=value" ["Entry=value;..."]
#   the fourth argument: read the packing from HDF5 (stress-free overlaps), made first by the
#   packing scene (small[packing_2d] and these entries), as tests/benchmarks/hondros_resolution.sh
run_case() {
  local label=$1 scene=$2 settings=$3 packing=${4:-}
  [[ "$label" =~ $filter ]] || return 0
  [ -z "$ci_list" ] || [ -n "${ci_class[$label]:-}" ] || return 0
  local out="$work/$label"
  rm -rf "$out"
  mkdir -p "$out"
  local args=("$apps/$scene.prm" "${common[@]}" --output "$out/run")
  local IFS_old=$IFS item
  IFS=';'
  for item in ${small[$scene]}; do [ -n "$item" ] && args+=(--set "$item"); done
  for item in $settings; do [ -n "$item" ] && args+=(--set "$item"); done
  local pargs=()
  if [ -n "$packing" ]; then
    pargs=("$apps/packing_2d.prm" "${common[@]}" --output "$out/packing")
    for item in ${small[packing_2d]} $packing; do [ -n "$item" ] && pargs+=(--set "$item"); done
    args+=(--set "Packing/Source=hdf5" --set "Packing/File=$out/packing/packing.h5"
      --set "Packing/Imported overlaps=stress free")
  fi
  IFS=$IFS_old
  local t0 rc
  t0=$(date +%s.%N)
  (
    ulimit -v $((memory_gb * 1024 * 1024))
    if [ ${#pargs[@]} -gt 0 ] && ! OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 timeout -k 10 "$timeout_s" \
      "$carneiro" "${pargs[@]}" --threads 1 > "$out/packing.log" 2>&1; then
      echo "the packing run failed: $(tail -1 "$out/packing.log")"
      exit 125
    fi
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 exec timeout -k 10 "$timeout_s" "$carneiro" "${args[@]}" --threads 1
  ) > "$out/run.log" 2>&1
  rc=$?
  local secs
  secs=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  local outcome detail="" summary="$out/run/summary.json" stats="$out/run/statistics.csv"
  local entry=${settings%%;*}
  entry=${entry%%=*}
  entry=${entry##*/}
  local last
  last=$(grep -v '^ *$' "$out/run.log" | tail -1 | tr '\t' ' ' | cut -c1-300)
  case $rc in
    0)
      outcome=clean
      if [ ! -f "$summary" ]; then
        outcome=suspicious
        detail="no summary.json"
      elif grep -qiE '(^|[^a-z])(-?nan|-?inf)([^a-z]|$)' "$summary" ||
        { [ -f "$stats" ] && grep -qiE '(^|,)(-?nan|-?inf)(,|$)' "$stats"; }; then
        outcome=nan
        detail=$(grep -iE '(^|[^a-z])(-?nan|-?inf)([^a-z]|$)' "$summary" | head -3 | tr -s ' \n' ' ')
        [ -z "$detail" ] && detail="in statistics.csv: $(grep -m1 -iE '(^|,)(-?nan|-?inf)(,|$)' "$stats" | cut -c1-120)"
      else
        local peak steps err failed warn
        peak=$(json_number "$summary" peak_load_N)
        steps=$(json_number "$summary" steps)
        err=$(json_number "$summary" energy_balance_error)
        failed=$(json_number "$summary" failed)
        warn=$(grep -ciE 'warning' "$out/run.log")
        detail="peak=${peak:-} steps=${steps:-} err=${err:-} failed=${failed:-} warnings=$warn"
        for k in ucs_Pa uts_Pa youngs_modulus_Pa max_error_loaded_diameter porosity n_particles; do
          local v
          v=$(json_number "$summary" $k)
          [ -n "$v" ] && detail="$detail $k=$v"
        done
        if [ -n "$peak" ] && awk -v p="$peak" 'BEGIN { exit !(p <= 0) }'; then
          outcome=suspicious
          detail="zero peak load; $detail"
        fi
        if [ -n "$steps" ] && [ -n "$failed" ] && [ "$failed" = true ] && [ "$steps" -lt 100 ]; then
          outcome=suspicious
          detail="failed after $steps steps; $detail"
        fi
        if [ -n "$err" ] && [ "$warn" -eq 0 ] && awk -v e="$err" 'BEGIN { exit !(e > 0.05 || e < -0.05) }'; then
          outcome=suspicious
          detail="energy balance error $err without a warning; $detail"
        fi
        for k in ucs_Pa uts_Pa; do
          local v
          v=$(json_number "$summary" $k)
          if [ -n "$v" ] && awk -v p="$v" 'BEGIN { exit !(p <= 0) }'; then
            outcome=suspicious
            detail="$k = $v; $detail"
          fi
        done
      fi
      ;;
    1)
      if [ -n "$entry" ] && grep -qF -- "$entry" "$out/run.log"; then outcome=refused; else outcome="refused?"; fi
      detail=$last
      ;;
    2)
      outcome=watch
      detail=$last
      ;;
    124 | 137)
      outcome=hang
      detail="no result after ${timeout_s} s; $last"
      ;;
    *)
      outcome=crash
      detail="exit $rc; $last"
      ;;
  esac
  if [ -n "$ci_list" ]; then
    # the class the list expects; "named" is the list's text (the entry at fault
    # need not be the one the case sets)
    local expected=${ci_class[$label]} check=${ci_check[$label]} why=""
    case $outcome in
      clean)
        if [ "$expected" = clean ] && ! why=$(clean_summary "$summary" "$check" 2>&1); then
          outcome=suspicious
        elif [ "$expected" = warn ]; then
          if ! why=$(clean_summary "$summary" "" 2>&1); then
            outcome=suspicious
          elif grep -qF -- "$check" "$out/run.log"; then
            outcome=warn
          else
            why="run.log does not contain '$check'"
          fi
        fi
        ;;
      refused | "refused?" | watch)
        if [ -f "$summary" ]; then
          why="a summary.json was written"
        elif [ "$expected" = refused ] || [ "$expected" = watch ]; then
          if grep -qF -- "$check" "$out/run.log"; then
            [ "$outcome" = watch ] || outcome=refused
          else
            why="the message does not contain '$check'"
            [ "$outcome" = watch ] || outcome="refused?"
          fi
        fi
        ;;
    esac
    # whatever the class, no NaN or inf in what the run wrote (a watch stops before it gets there)
    local bad
    bad=$(grep -rliE '(^|[^a-z])(-?nan|-?inf)([^a-z]|$)' --include='*.json' --include='*.csv' "$out/run" 2>/dev/null | head -3 | tr '\n' ' ')
    if [ -n "$bad" ] && [ -z "$why" ]; then
      why="NaN or inf in $bad"
    fi
    ci_ran=$((ci_ran + 1))
    if [ "$outcome" = "$expected" ] && [ -z "$why" ]; then
      outcome="ok:$outcome"
    else
      ci_failures=$((ci_failures + 1))
      detail="expected $expected${check:+ ($check)}${why:+; $why}; $detail"
      outcome="FAIL:$outcome"
      sed 's/^/    | /' "$out/run.log" | tail -20
    fi
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$label" "$scene" "$settings" "$outcome" "$rc" "$secs" "$detail" >> "$table"
  printf '%-44s %-10s %5ss  %s\n' "$label" "$outcome" "$secs" "$(echo "$detail" | cut -c1-150)"
}

# --- the cases ---------------------------------------------------------------
# Each: label, scene, "Entry=value;..." (values accepted by the patterns).
B=brazilian_2d
run_case b2-baseline $B ""
# DEM settings
run_case b2-damping-0 $B "DEM/Local damping=0"
run_case b2-damping-0.99 $B "DEM/Local damping=0.99"
run_case b2-safety-0.01 $B "DEM/Time step safety factor=0.01;Loading/Maximum steps=2000"
run_case b2-safety-1 $B "DEM/Time step safety factor=1"
run_case b2-safety-0.99 $B "DEM/Time step safety factor=0.99"
run_case b2-dt-tiny $B "DEM/Time step=1e-12;Loading/Maximum steps=2000"
run_case b2-dt-huge $B "DEM/Time step=1"
run_case b2-dt-above $B "DEM/Time step=1e-7"
run_case b2-dt-edge $B "DEM/Time step=6.5e-8"
run_case b2-skin-0.01 $B "DEM/Verlet skin=0.01"
run_case b2-skin-2 $B "DEM/Verlet skin=2"
run_case b2-check-1 $B "DEM/Stability check interval=1;Loading/Maximum steps=3000"
run_case b2-check-100000 $B "DEM/Stability check interval=100000"
# packing
run_case b2-ratio-1 $B "Packing/Radius ratio=1"
run_case b2-ratio-3 $B "Packing/Radius ratio=3"
run_case b2-ratio-10 $B "Packing/Radius ratio=10"
run_case b2-porosity-0.12 $B "Packing/Porosity=0.12"
run_case b2-porosity-0.6 $B "Packing/Porosity=0.6"
run_case b2-stress-0 $B "Packing/Isotropic stress=0"
run_case b2-stress-huge $B "Packing/Isotropic stress=1e9"
run_case b2-floater-0 $B "Packing/Floater contacts=0"
run_case b2-floater-12 $B "Packing/Floater contacts=12"
run_case b2-floaterfrac-0 $B "Packing/Maximum floater fraction=0"
run_case b2-gap-0 $B "Packing/Bond gap tolerance=0"
run_case b2-gap-1 $B "Packing/Bond gap tolerance=1"
run_case b2-seed-0 $B "Packing/Seed=0"
run_case b2-seed-huge $B "Packing/Seed=2147483647"
run_case b2-rmin-tiny $B "Packing/Minimum radius=1e-9"
run_case b2-rmin-huge $B "Packing/Minimum radius=0.01"
run_case b2-rmin-few $B "Packing/Minimum radius=0.003"
run_case b2-rmin-half-disk $B "Packing/Minimum radius=0.005"
# disk
run_case b2-diameter-tiny $B "Disk/Diameter=1e-4"
run_case b2-diameter-huge $B "Disk/Diameter=100"
run_case b2-thickness-tiny $B "Disk/Thickness=1e-9"
run_case b2-thickness-huge $B "Disk/Thickness=1000"
# material
run_case b2-density-1 $B "Material/Density=1"
run_case b2-density-huge $B "Material/Density=1e12"
run_case b2-cmod-min $B "Material/Contact/Contact modulus=1e3"
run_case b2-cmod-huge $B "Material/Contact/Contact modulus=1e15"
run_case b2-ckappa-0.1 $B "Material/Contact/Stiffness ratio=0.1"
run_case b2-ckappa-100 $B "Material/Contact/Stiffness ratio=100"
run_case b2-cfric-0 $B "Material/Contact/Friction coefficient=0"
run_case b2-cfric-10 $B "Material/Contact/Friction coefficient=10"
run_case b2-ndamp-1 $B "Material/Contact/Normal viscous damping=1"
run_case b2-sdamp-1 $B "Material/Contact/Shear viscous damping=1"
run_case b2-bmod-min $B "Material/Bond/Modulus=1e3"
run_case b2-bmod-huge $B "Material/Bond/Modulus=1e15"
run_case b2-bkappa-0.1 $B "Material/Bond/Stiffness ratio=0.1"
run_case b2-bkappa-100 $B "Material/Bond/Stiffness ratio=100"
run_case b2-lambda-0.01 $B "Material/Bond/Radius multiplier=0.01"
run_case b2-lambda-2 $B "Material/Bond/Radius multiplier=2"
run_case b2-sigma-tiny $B "Material/Bond/Tensile strength=1e-3"
run_case b2-sigma-huge $B "Material/Bond/Tensile strength=1e15"
run_case b2-tau-tiny $B "Material/Bond/Shear strength=1e-3"
run_case b2-tau-huge $B "Material/Bond/Shear strength=1e15"
run_case b2-beta-min $B "Material/Bond/Softening coefficient=1e-3"
run_case b2-beta-huge $B "Material/Bond/Softening coefficient=1e12"
run_case b2-beta-1e6 $B "Material/Bond/Softening coefficient=1e6"
run_case b2-brittle $B "Material/Bond/Brittle=true"
run_case b2-peri-elastic $B "Material/Bond/Softening onset=peripheral;Material/Bond/Unloading=elastic"
run_case b2-peri-beta-min $B "Material/Bond/Softening onset=peripheral;Material/Bond/Softening coefficient=1e-3"
run_case b2-peri-beta-huge $B "Material/Bond/Softening onset=peripheral;Material/Bond/Softening coefficient=1e12"
run_case b2-peri-beta-1e6 $B "Material/Bond/Softening onset=peripheral;Material/Bond/Softening coefficient=1e6"
run_case b2-unloading-elastic $B "Material/Bond/Unloading=elastic"
run_case b2-bending-scaled $B "Material/Bond/Bending softening=scaled"
run_case b2-moment-0 $B "Material/Bond/Moment contribution factor=0"
# platens and loading
run_case b2-pfric-0 $B "Platens/Friction coefficient=0"
run_case b2-pfric-10 $B "Platens/Friction coefficient=10"
run_case b2-speed-tiny $B "Platens/Speed=1e-9;Loading/Maximum steps=2000"
run_case b2-speed-max $B "Platens/Speed=10"
run_case b2-speed-fast $B "Platens/Speed=2"
run_case b2-ramp-0 $B "Platens/Ramp time=0"
run_case b2-ramp-huge $B "Platens/Ramp time=1e3;Loading/Maximum steps=2000"
run_case b2-stopfrac-0 $B "Loading/Stop load fraction=0"
run_case b2-stopfrac-1 $B "Loading/Stop load fraction=1"
run_case b2-strain-0 $B "Loading/Maximum platen strain=0"
run_case b2-strain-1 $B "Loading/Maximum platen strain=1;Loading/Maximum steps=60000"
run_case b2-steps-1 $B "Loading/Maximum steps=1"
run_case b2-statint-1 $B "Output/Statistics interval=1;Loading/Maximum steps=3000"
run_case b2-statint-huge $B "Output/Statistics interval=100000000"
run_case b2-vtu-1 $B "Output/Write VTU=true;Output/VTU interval=1;Loading/Maximum steps=20"
run_case b2-checkpoint-1 $B "Output/Checkpoint interval=1;Loading/Maximum steps=20"
# combinations
run_case b2-combo-undamped-brittle $B "DEM/Local damping=0;Material/Bond/Brittle=true"
run_case b2-combo-soft-fast $B "Material/Bond/Modulus=1e6;Material/Contact/Contact modulus=1e6;Platens/Speed=10"
run_case b2-combo-few-ratio1 $B "Packing/Minimum radius=0.003;Packing/Radius ratio=1"
run_case b2-combo-frictionless $B "Platens/Friction coefficient=0;Material/Contact/Friction coefficient=0"
run_case b2-combo-stiff-contact-soft-bond $B "Material/Contact/Contact modulus=1e13;Material/Bond/Modulus=1e7"

J=brazilian_isrm_2d
run_case jaw-baseline $J ""
run_case jaw-radius-1.01 $J "Platens/Jaw radius ratio=1.01"
run_case jaw-radius-100 $J "Platens/Jaw radius ratio=100"
run_case jaw-angle-0.01 $J "Platens/Jaw half angle=0.01"
run_case jaw-angle-1.5 $J "Platens/Jaw half angle=1.5"
run_case jaw-pfric-0 $J "Platens/Friction coefficient=0"

F=brazilian_fe_platens_2d
run_case fe-baseline $F ""
run_case fe-E-min $F "Platens/FE/Young's modulus=1e3"
run_case fe-E-max $F "Platens/FE/Young's modulus=1e15"
run_case fe-E-ratio-0.1 $F "Platens/FE/Young's modulus=5e9;Loading/Maximum steps=400000"
run_case fe-E-ratio-1000 $F "Platens/FE/Young's modulus=5e13;Loading/Maximum steps=400000"
run_case fe-nu-0.49 $F "Platens/FE/Poisson's ratio=0.49"
run_case fe-nu--0.99 $F "Platens/FE/Poisson's ratio=-0.99"
run_case fe-density-1 $F "Platens/FE/Density=1"
run_case fe-density-1e8 $F "Platens/FE/Density=1e8"
run_case fe-degree-2 $F "Platens/FE/Polynomial degree=2"
run_case fe-damping-0.99 $F "Platens/FE/Local damping=0.99"
run_case fe-meshsize-0.05 $F "Platens/FE/Mesh size at contact=0.05"
run_case fe-meshsize-100 $F "Platens/FE/Mesh size at contact=100"
run_case fe-height-0.02 $F "Platens/FE/Height=0.02"
run_case fe-height-10 $F "Platens/FE/Height=10"
run_case fe-width-0.1 $F "Platens/FE/Width=0.1"
run_case fe-width-10 $F "Platens/FE/Width=10"
run_case fe-reduction-1 $F "Platens/FE/Maximum time step reduction=1"
run_case fe-reduction-1e6 $F "Platens/FE/Maximum time step reduction=1e6;Platens/FE/Young's modulus=1e15;Platens/FE/Density=1;Loading/Maximum steps=200"
run_case fe-jaw $F "Platens/Type=FE jaw"
run_case fe-jaw-radius-1.01 $F "Platens/Type=FE jaw;Platens/Jaw radius ratio=1.01"
run_case fe-jaw-radius-100 $F "Platens/Type=FE jaw;Platens/Jaw radius ratio=100"
run_case fe-jaw-angle-0.01 $F "Platens/Type=FE jaw;Platens/Jaw half angle=0.01"
run_case fe-jaw-angle-1.5 $F "Platens/Type=FE jaw;Platens/Jaw half angle=1.5"
run_case fe-pfric-10 $F "Platens/Friction coefficient=10"
run_case fe-thickness-tiny $F "Disk/Thickness=1e-6"

H=brazilian_hybrid_2d
run_case hy-baseline $H ""
run_case hy-refine-1 $H "Far field/Mesh refinements=1"
run_case hy-refine-2 $H "Far field/Mesh refinements=2"
run_case hy-refine-6 $H "Far field/Mesh refinements=6;Loading/Maximum steps=6000"  # 55k steps (100 s) to failure
run_case hy-refine-8 $H "Far field/Mesh refinements=8;Loading/Maximum steps=200"
run_case hy-weak $H "Far field/Constraint=weak"
run_case hy-E-given $H "Far field/Young's modulus=1e3"
run_case hy-E-huge $H "Far field/Young's modulus=1e15"
run_case hy-nu-0.49 $H "Far field/Poisson's ratio=0.49"
run_case hy-nu--0.99 $H "Far field/Poisson's ratio=-0.99"
run_case hy-calstrain-1e-7 $H "Far field/Calibration strain=1e-7"
run_case hy-calstrain-1e-3 $H "Far field/Calibration strain=1e-3"
run_case hy-caldiam-0 $H "Far field/Calibration diameter=0"
run_case hy-caldiam-20 $H "Far field/Calibration diameter=20"
run_case hy-caldiam-huge $H "Far field/Calibration diameter=1e6"
run_case hy-band-0 $H "DEM region/Band width=0"
run_case hy-band-huge $H "DEM region/Band width=1"
run_case hy-zone-0 $H "DEM region/Zone radius=0"
run_case hy-zone-huge $H "DEM region/Zone radius=1"
run_case hy-overlap-0 $H "DEM region/Overlap width=0"
run_case hy-overlap-3d $H "DEM region/Overlap width=0.0035"
run_case hy-overlap-huge $H "DEM region/Overlap width=1"
run_case hy-linear $H "DEM region/Ramp=linear"
run_case hy-stop $H "Far field/Stop on damage=true;DEM region/Band width=0.006"  # narrow: the damage reaches the overlap before the peak
run_case hy-damping-0 $H "DEM/Local damping=0"
run_case hy-fe-platens $H "Platens/Type=FE flat"

run_case hy3-baseline brazilian_hybrid_3d ""

T=brazilian_3d
run_case b3-baseline $T ""
run_case b3-ratio-1 $T "Packing/Radius ratio=1"
run_case b3-porosity-0.12 $T "Packing/Porosity=0.12"
run_case b3-porosity-0.6 $T "Packing/Porosity=0.6"
run_case b3-thin $T "Disk/Thickness=1e-3"
run_case b3-damping-0 $T "DEM/Local damping=0"
run_case b3-jaw $T "Platens/Type=rigid jaw"
run_case b3-few $T "Packing/Minimum radius=0.002"
run_case b3-pfric-0 $T "Platens/Friction coefficient=0"
run_case b3-lambda-2 $T "Material/Bond/Radius multiplier=2"
run_case b3-brittle $T "Material/Bond/Brittle=true"

U=uniaxial_2d
run_case ucs-baseline $U ""
run_case ucs-width-tiny $U "Specimen/Width=1e-4"
run_case ucs-height-eq-width $U "Specimen/Height=0.01"
run_case ucs-huge $U "Specimen/Width=10;Specimen/Height=20"
run_case ucs-disk $U "Specimen/Shape=disk"
run_case ucs-cylinder $U "Specimen/Shape=cylinder"
run_case ucs-pfric-10 $U "Platens/Friction coefficient=10"
run_case ucs-speed-max $U "Platens/Speed=10"
run_case ucs-stopfrac-1 $U "Loading/Stop load fraction=1"
run_case ucs-strain-0 $U "Loading/Maximum platen strain=0"
run_case ucs-damping-0 $U "DEM/Local damping=0"
run_case ucs-ratio-10 $U "Packing/Radius ratio=10"

D=direct_tension_2d
run_case dt-baseline $D ""
run_case dt-grip-1 $D "Specimen/Grip thickness=1"
run_case dt-grip-20 $D "Specimen/Grip thickness=20"
run_case dt-speed-max $D "Platens/Speed=10"
run_case dt-ramp-0 $D "Platens/Ramp time=0"
run_case dt-stopfrac-0 $D "Loading/Stop load fraction=0"
run_case dt-strain-0 $D "Loading/Maximum platen strain=0"
run_case dt-damping-0 $D "DEM/Local damping=0"
run_case dt-beta-huge $D "Material/Bond/Softening coefficient=1e12"
run_case dt-sigma-tiny $D "Material/Bond/Tensile strength=1e-3"

V=hondros_fe_2d
run_case hfe-baseline $V ""
run_case hfe-refine-0 $V "Elastic verification/FE/Global refinements=0"
run_case hfe-refine-0-q1 $V "Elastic verification/FE/Global refinements=0;Elastic verification/FE/Degree=1"
run_case hfe-arc-1 $V "Elastic verification/FE/Elements per arc=1"
run_case hfe-arc-200 $V "Elastic verification/FE/Elements per arc=200"
run_case hfe-angle-min $V "Elastic verification/Half angle=0.001"
run_case hfe-angle-max $V "Elastic verification/Half angle=0.7853981633974483"
run_case hfe-points-2 $V "Elastic verification/Profile points=2"
run_case hfe-points-1000 $V "Elastic verification/Profile points=1000"
run_case hfe-rho-0 $V "Elastic verification/Maximum rho=0"
run_case hfe-rho-0.99 $V "Elastic verification/Maximum rho=0.99"
run_case hfe-nu-0.49-strain $V "Elastic verification/FE/Poisson ratio=0.49;Elastic verification/FE/Plane model=plane strain"
run_case hfe-nu--0.99 $V "Elastic verification/FE/Poisson ratio=-0.99"
run_case hfe-E-tiny $V "Elastic verification/FE/Youngs modulus=1e-300"
run_case hfe-p-tiny $V "Elastic verification/Arc pressure=1e-300"

W=hondros_dem_2d
run_case hdem-baseline $W ""
run_case hdem-mradius-1 $W "Elastic verification/DEM/Measurement radius=1"
run_case hdem-ramp-0 $W "Elastic verification/DEM/Ramp time=0"
run_case hdem-tol-0 $W "Elastic verification/DEM/Equilibrium tolerance=0"
run_case hdem-tol-1 $W "Elastic verification/DEM/Equilibrium tolerance=1"
run_case hdem-steps-1 $W "Elastic verification/DEM/Maximum steps=1"
run_case hdem-angle-min $W "Elastic verification/Half angle=0.001"
run_case hdem-angle-max $W "Elastic verification/Half angle=0.7853981633974483"
run_case hdem-p-huge $W "Elastic verification/Arc pressure=1e12"
run_case hdem-damping-0 $W "DEM/Local damping=0"
# the bonds-only control of tests/benchmarks/hondros_resolution.sh (contacts 1 MPa against bonds
# of 50 GPa) on a packing whose outermost particle under an arc was unbonded: its arc force
# pushed it through the disk (stopped by the watch before the loaded particles had to be bonded)
run_case hdem-bonds-only $W "Material/Contact/Contact modulus=1e6" "Disk/Diameter=0.03;Packing/Seed=5"
# a packing read from a file with particles half the size the Packing entries give: the circles of
# 8 mean diameters are 8 of its own (5.3 mm, inside the 30 mm disk), not of the entries' (10.6 mm:
# refused as leaving no profile in the disk before the check waited for the packing)
run_case hdem-imported-fine $W "Elastic verification/DEM/Measurement radius=8" "Disk/Diameter=0.03;Packing/Minimum radius=0.25e-3"

X=hondros_hybrid_2d
run_case hhy-baseline $X ""
run_case hhy-refine-1 $X "Far field/Mesh refinements=1"
run_case hhy-weak $X "Far field/Constraint=weak"
run_case hhy-arc-1 $X "Elastic verification/FE/Elements per arc=1"
run_case hhy-overlap-huge $X "DEM region/Overlap width=0.02"

P=packing_2d
run_case pack-baseline $P ""
run_case pack-ratio-1 $P "Packing/Radius ratio=1"
run_case pack-ratio-10 $P "Packing/Radius ratio=10"
run_case pack-porosity-0.12 $P "Packing/Porosity=0.12"
run_case pack-porosity-0.6 $P "Packing/Porosity=0.6"
run_case pack-box $P "Specimen/Shape=box"
run_case pack-box-thin $P "Specimen/Shape=box;Specimen/Width=1e-3"
run_case pack-floaterfrac-0 $P "Packing/Maximum floater fraction=0"
run_case pack-stress-0 $P "Packing/Isotropic stress=0"
run_case pack-3d-cyl $P "Dimension=3;Specimen/Shape=cylinder;Specimen/Width=0.008;Specimen/Height=0.008;Packing/Porosity=0.4"

echo "table: $table"
if [ -n "$ci_list" ]; then
  if [ "$ci_ran" -eq 0 ]; then
    echo "FAIL: no case of $ci_list matches '$filter'"
    exit 1
  fi
  [ "$ci_failures" -eq 0 ] || { echo "FAIL: $ci_failures of $ci_ran cases not as $ci_list expects"; exit 1; }
  echo "ok: $ci_ran cases as $ci_list expects"
fi
