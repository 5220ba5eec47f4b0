#!/usr/bin/env bash
# The command line of carneiro and of carneiro sweep: --help lists every option
# the parser takes, --version prints the commit this was built from (that of
# SOURCE_DIR when it is a git checkout), the build type, the compiler and the
# threads, --print-parameters lists every entry of the example scenes, and
# every refusal (an unknown option, bad --threads and --jobs values, --resume
# with --output or of a missing directory, a missing parameter or sweep file,
# and every error of a sweep file) exits 1, names what it refuses and runs
# nothing.
# usage: cli_test.sh CARNEIRO SOURCE_DIR WORKDIR
set -uo pipefail
carneiro=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 checks=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }

# expect NAME CODE TEXT... -- ARGS...: carneiro ARGS exits with CODE and its
# output (stdout and stderr) contains every TEXT (fixed strings); for CODE 1
# the message is on stderr and $work/NAME.run (given as --output where a case
# passes it) is not created
expect() {
  local name=$1 code=$2; shift 2
  local texts=()
  while [ "$1" != "--" ]; do texts+=("$1"); shift; done
  shift
  checks=$((checks + 1))
  "$carneiro" "$@" > "$work/$name.out" 2> "$work/$name.err" < /dev/null
  local rc=$? t
  cat "$work/$name.out" "$work/$name.err" > "$work/$name.log"
  if [ $rc -ne "$code" ]; then fail "$name: exit code $rc, expected $code"; cat "$work/$name.log"; return; fi
  for t in "${texts[@]}"; do
    grep -q -F -- "$t" "$work/$name.log" || { fail "$name: output does not name '$t'"; cat "$work/$name.log"; return; }
  done
  if [ "$code" -eq 1 ]; then
    [ -s "$work/$name.err" ] || { fail "$name: no message on stderr"; return; }
    [ ! -e "$work/$name.run" ] || { fail "$name: $work/$name.run was created although the input was refused"; return; }
  fi
  echo "ok   $name: $(tail -1 "$work/$name.log" | cut -c1-150)"
}

scene=$src/apps/brazilian_2d.prm

# --- carneiro ----------------------------------------------------------------
# --help lists every option the parser compares an argument with
expect help 0 "Usage: carneiro" "Exit codes" -- --help
expect help_short 0 "Usage: carneiro" -- -h
options=$(grep -o 'a == "-[-a-z]*"' "$src/apps/carneiro.cc" | sed 's/a == "\(.*\)"/\1/' | sort -u)
[ "$(echo "$options" | wc -w)" -ge 8 ] || fail "found only '$options' as options in apps/carneiro.cc"
for o in $options; do
  checks=$((checks + 1))
  grep -q -E -- "(^|[ ,|])$o([ ,|]|$)" "$work/help.out" || fail "--help does not list $o"
done

# --version: commit, build type, compiler, threads (OMP_NUM_THREADS sets them)
checks=$((checks + 1))
OMP_NUM_THREADS=3 "$carneiro" --version > "$work/version.out" 2>&1
rc=$?
cat "$work/version.out"
[ $rc -eq 0 ] || fail "--version exited with $rc"
commit=$(sed -n 's/^commit //p' "$work/version.out")
if head=$(git -C "$src" rev-parse --short=12 HEAD 2> /dev/null); then
  [ "$commit" = "$head" ] || [ "$commit" = "$head-modified" ] || fail "--version: commit '$commit', the source is at $head"
else
  [ "$commit" = unknown ] || fail "--version: commit '$commit' outside a git checkout, expected unknown"
fi
grep -q -E '^carneiro [0-9]+\.[0-9]+' "$work/version.out" || fail "--version: no 'carneiro VERSION' line"
grep -q -E '^build type (Release|Debug|RelWithDebInfo|MinSizeRel)$' "$work/version.out" || fail "--version: no build type"
grep -q -E '^compiler [A-Za-z]+ [0-9]+\.' "$work/version.out" || fail "--version: no compiler id and version"
grep -q -E '^threads 3( |$)' "$work/version.out" || fail "--version: does not print the 3 threads of OMP_NUM_THREADS=3"

# --print-parameters (its only format: every entry with its documentation and
# allowed values): every entry set in an example scene is there, in its subsection
expect print_parameters 0 "Scene" "Dimension" -- --print-parameters
checks=$((checks + 1))
python3 - "$work/print_parameters.out" "$src"/apps/*_[23]d.prm << 'PY' || fail "--print-parameters misses entries"
import sys
def listed(lines):
    # (section path, entry) of every entry of --print-parameters: 'subsection'
    # and 'set NAME = allowed values' lines nested by indentation
    out, stack = {}, []
    for raw in lines:
        line = raw.strip()
        if not (line.startswith("subsection ") or line.startswith("set ")):
            continue
        indent = len(raw) - len(raw.lstrip())
        while stack and stack[-1][0] >= indent:
            stack.pop()
        if line.startswith("subsection "):
            stack.append((indent, line[len("subsection "):].strip()))
        else:
            name, _, allowed = line[4:].partition("=")
            out["/".join([s for _, s in stack] + [name.strip()])] = allowed.strip()
    return out
def set_in_file(lines):
    out, stack = set(), []
    for raw in lines:
        line = raw.split("#")[0].strip()
        if line.startswith("subsection "):
            stack.append(line[len("subsection "):].strip())
        elif line == "end" and stack:
            stack.pop()
        elif line.startswith("set "):
            out.add("/".join(stack + [line[4:].split("=")[0].strip()]))
    return out
have = listed(open(sys.argv[1]).read().splitlines())
missing = [f"{f}: {e}" for f in sys.argv[2:] for e in sorted(set_in_file(open(f).read().splitlines()) - set(have))]
missing += [f"{e}: no allowed values printed" for e, allowed in have.items() if not allowed]
if len(have) < 50:
    missing.append(f"only {len(have)} entries printed")
print("\n".join(missing) if missing else f"--print-parameters: {len(have)} entries, every example entry among them")
sys.exit(1 if missing else 0)
PY

expect unknown_option 1 "unknown option --bogus" -- "$scene" --bogus --output "$work/unknown_option.run"
for v in 0 -1 abc 1.5 2x ""; do
  expect "threads_${v:-empty}" 1 "--threads $v" "positive integer" -- "$scene" --threads "$v" --output "$work/threads_${v:-empty}.run"
done
expect threads_no_value 1 "--threads needs a value" -- "$scene" --output "$work/threads_no_value.run" --threads
expect set_no_value 1 "--set needs a value" -- "$scene" --output "$work/set_no_value.run" --set
expect no_file 1 "no parameter file given" -- --output "$work/no_file.run"
expect missing_prm 1 "$work/missing.prm" -- "$work/missing.prm" --output "$work/missing_prm.run"
expect two_files 1 "more than one parameter file" "$scene" "$work/other.prm" -- "$scene" "$work/other.prm"
# --resume takes the parameters and the output directory from DIR: a second
# output directory would split the run's files, so --output (and a file) is refused
mkdir -p "$work/resume_dir"
expect resume_with_output 1 "--resume" "--output" -- --resume "$work/resume_dir" --output "$work/resume_with_output.run"
expect resume_with_file 1 "--resume" "no parameter file" -- --resume "$work/resume_dir" "$scene"
expect resume_missing 1 "--resume $work/no_such_run" "no such directory" -- --resume "$work/no_such_run"
expect resume_no_parameters 1 "$work/resume_dir/parameters.prm" -- --resume "$work/resume_dir"
cp "$src/tests/resume_small.prm" "$work/resume_dir/parameters.prm"
expect resume_no_checkpoint 1 "no checkpoint '$work/resume_dir/checkpoint.h5'" -- --resume "$work/resume_dir"

# --- carneiro sweep: the command line ---------------------------------------
expect sweep_help 0 "Usage: carneiro sweep" -- sweep --help
options=$(grep -o 'a == "-[-a-z]*"' "$src/apps/sweep.cc" | sed 's/a == "\(.*\)"/\1/' | sort -u)
for o in $options; do
  checks=$((checks + 1))
  grep -q -E -- "(^|[ ,|\[])$o([] ,|]|$)" "$work/sweep_help.out" || fail "sweep --help does not list $o"
done
expect sweep_no_file 1 "no sweep file given" -- sweep
expect sweep_missing_file 1 "$work/missing_sweep.prm" -- sweep "$work/missing_sweep.prm"
expect sweep_unknown_option 1 "unknown option --bogus" -- sweep "$src/apps/sweep_beta.prm" --bogus
for v in 0 -2 abc 1.5; do
  expect "sweep_jobs_$v" 1 "--jobs $v" "positive integer" -- sweep "$src/apps/sweep_beta.prm" --jobs "$v" --output "$work/sweep_jobs_$v.run"
done
expect sweep_jobs_no_value 1 "--jobs needs a value" -- sweep "$src/apps/sweep_beta.prm" --jobs
expect sweep_output_no_value 1 "--output needs a value" -- sweep "$src/apps/sweep_beta.prm" --output
expect sweep_two_files 1 "more than one sweep file" -- sweep "$src/apps/sweep_beta.prm" "$src/apps/sweep_platens.prm"

# --- carneiro sweep: every error of the sweep file ---------------------------
fixed="Disk/Diameter=0.02; Output/Write VTU=false; Output/Plots=false; Output/Quiet=true"
# sweep_case NAME TEXT... -- LINES: a sweep file of LINES (with 'Base scene' =
# the example scene unless LINES set one) is refused naming every TEXT
sweep_case() {
  local name=$1; shift
  local texts=()
  while [ "$1" != "--" ]; do texts+=("$1"); shift; done
  shift
  local f=$work/$name.sweep.prm
  printf '%s\n' "$@" > "$f"
  grep -q "Base scene" "$f" || sed -i "1i set Base scene = $scene" "$f"
  expect "$name" 1 "${texts[@]}" -- sweep "$f" --output "$work/$name.run"
}
var1="subsection Variables
  set Variable 1 = Material/Bond/Softening coefficient: 0.05, 0.2
end"
sweep_case sweep_parse_error "Bogus entry" -- "set Bogus entry = 1" "$var1"
sweep_case sweep_bad_mode "Mode" "cube" -- "set Mode = cube" "$var1"
sweep_case sweep_no_base "'Base scene' is empty" -- "set Base scene =" "$var1"
sweep_case sweep_missing_base "Base scene = 'nowhere.prm'" "no such file" -- "set Base scene = nowhere.prm" "$var1"
sweep_case sweep_fixed_no_equals "Fixed: 'Disk/Diameter'" "Section/Entry=value" -- "set Fixed = Disk/Diameter" "$var1"
sweep_case sweep_variable_no_colon "Variable 1 = 'Material/Bond/Softening coefficient 0.05'" -- \
  "subsection Variables" "  set Variable 1 = Material/Bond/Softening coefficient 0.05" "end"
sweep_case sweep_variable_no_path "Variable 2 = ': 0.1'" -- \
  "subsection Variables" "  set Variable 2 = : 0.1" "end"
sweep_case sweep_empty_value "Variable 1 (Material/Bond/Softening coefficient): empty value" -- \
  "subsection Variables" "  set Variable 1 = Material/Bond/Softening coefficient: 0.05, , 0.2" "end"
sweep_case sweep_same_path "Variable 3 and Variable 1 both vary Disk/Diameter" -- \
  "subsection Variables" "  set Variable 1 = Disk/Diameter: 0.02" "  set Variable 3 = Disk/Diameter: 0.03" "end"
sweep_case sweep_no_variables "no variables" -- "set Fixed = $fixed"
sweep_case sweep_list_lengths "Mode = list: Variable 2 (Disk/Diameter) has 1 values" "Variable 1 has 2" -- \
  "set Mode = list" "subsection Variables" "  set Variable 1 = Material/Bond/Softening coefficient: 0.05, 0.2" \
  "  set Variable 2 = Disk/Diameter: 0.02" "end"
sweep_case sweep_fixed_bad_value "with the Fixed overrides" "Disk/Diameter" -- "set Fixed = Disk/Diameter=-1" "$var1"
sweep_case sweep_fixed_unknown_entry "with the Fixed overrides" "Disk/Colour" -- "set Fixed = Disk/Colour=red" "$var1"
sweep_case sweep_variable_unknown_entry "Variable 1 = Disk/Colour" -- \
  "subsection Variables" "  set Variable 1 = Disk/Colour: red" "end"
sweep_case sweep_bad_value "Variable 1 = Material/Bond/Softening coefficient: value '1e-9'" -- \
  "subsection Variables" "  set Variable 1 = Material/Bond/Softening coefficient: 0.1, 1e-9" "end"
# each value is valid alone (with the defaults), the pair is not: D = 2 mm, 2 m/s
sweep_case sweep_bad_variant "variant_004 (Disk/Diameter=0.002, Platens/Speed=2)" "Platens/Speed" -- \
  "subsection Variables" "  set Variable 1 = Disk/Diameter: 0.05, 0.002" "  set Variable 2 = Platens/Speed: 0.0125, 2" "end"
touch "$work/a_file"
printf '%s\n' "set Base scene = $scene" "$var1" > "$work/unwritable.sweep.prm"
expect sweep_unwritable 1 "Output directory = '$work/a_file/out' is not writable" -- \
  sweep "$work/unwritable.sweep.prm" --output "$work/a_file/out"

echo "$((checks - failures)) passed, $failures failed"
[ $failures -eq 0 ]
