#!/usr/bin/env bash
# The run as a record (apps/run_record.h), and the program installed:
#  (a) DIR/log.txt is the command line, then exactly what the run printed (stdout and
#      stderr); a resumed run appends its own part under a second command line;
#  (b) DIR/original.prm is the parameter file byte for byte, and every file it includes
#      (two levels) is copied beside it byte for byte;
#  (c) an output directory with a space and a quote in its name works, plots included;
#  (d) --validate: a valid scene and a valid sweep exit 0 and create nothing; a value
#      out of range (scene) and a bad variable value (sweep) exit 1 naming the entry;
#  (e) --print-parameters json parses and has one entry per `set` line of the text
#      (PRM) listing of the same program; markdown has one table row per entry;
#  (f) cmake --install into a prefix: the installed program runs an installed example
#      from an unrelated folder and finds its installed plot script.
# usage: run_record_test.sh CARNEIRO BUILD_DIR WORKDIR PYTHON
set -uo pipefail
carneiro=$1 build=$2 work=$3 python=$4
rm -rf "$work" && mkdir -p "$work/inc"
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
src=$(cd "$(dirname "$0")/.." && pwd)

# a scene in three files: scene.prm includes the example and inc/material.prm, which
# includes inc/platens.prm (deal.II resolves include paths from the working directory)
cat > "$work/inc/platens.prm" << 'EOF'
subsection Platens
  set Friction coefficient = 0.3   # rock on steel
end
EOF
cat > "$work/inc/material.prm" << 'EOF'
# the lab's numbers
include inc/platens.prm
subsection Material
  subsection Bond
    set Tensile strength = 25e6
  end
end
EOF
cat > "$work/scene.prm" << EOF
# a small disk, run to a step limit
include $src/apps/brazilian_2d.prm
include inc/material.prm
subsection Disk
  set Diameter = 0.02
end
EOF
cd "$work" || exit 1
out="$work/it's a run dir"
"$carneiro" scene.prm --output "$out" --set "Loading/Maximum steps=20000" > run.out 2> run.err
rc=$?
[ $rc -eq 0 ] || { fail "run: exit code $rc"; cat run.err; }
# (a) the log: first line the command, then what was printed (stdout and stderr interleave
# in the log as they came; compare as sorted lines)
head -1 "$out/log.txt" | grep -q "^# carneiro 'scene.prm' '--output'" || fail "log.txt: first line is not the command"
diff <(tail -n +2 "$out/log.txt" | sort) <(cat run.out run.err | sort) > /dev/null ||
  fail "log.txt differs from what the run printed"
[ "$(wc -l < run.out)" -gt 10 ] || fail "the run printed almost nothing"
# (b) the input as given
cmp -s scene.prm "$out/original.prm" || fail "original.prm differs from scene.prm"
cmp -s inc/material.prm "$out/material.prm" || fail "the included inc/material.prm was not copied"
cmp -s inc/platens.prm "$out/platens.prm" || fail "inc/platens.prm (included by an included file) was not copied"
cmp -s "$src/apps/brazilian_2d.prm" "$out/brazilian_2d.prm" || fail "the included example was not copied"
grep -q "set Tensile strength *= 25e6" "$out/parameters.prm" || fail "parameters.prm lacks the included value"
# (c) the plots of that directory
[ -s "$out/plots/load_displacement.png" ] || fail "no plots in a directory named with a quote and a space"
# (a) a resumed run appends
"$carneiro" --resume "$out" --set "Loading/Maximum steps=25000" > resume.out 2> resume.err ||
  fail "resume: exit code $?"
[ "$(grep -c '^# carneiro ' "$out/log.txt")" -eq 2 ] || fail "log.txt of the resumed run has not two command lines"
grep -q "resuming from step 20000" "$out/log.txt" || fail "log.txt lacks the resumed part"

# (d) --validate
"$carneiro" --validate scene.prm --output "$work/v1" > v1.out 2>&1 || fail "--validate of a valid scene: $(cat v1.out)"
grep -q "is valid" v1.out || fail "--validate says nothing"
[ ! -e "$work/v1" ] || fail "--validate created the output directory"
"$carneiro" --validate scene.prm --output "$work/v2" --set "Disk/Diameter=-1" > v2.out 2>&1
[ $? -eq 1 ] || fail "--validate of Diameter = -1 does not exit 1"
grep -q "Diameter" v2.out || fail "--validate does not name Disk/Diameter"
"$carneiro" --validate "$src/apps/sweep_beta.prm" > v3.out 2>&1 || fail "--validate of sweep_beta.prm: $(cat v3.out)"
grep -q "valid sweep" v3.out || fail "--validate of a sweep says nothing"
sed 's/^\( *set Variable 1 *= *[^:]*:\).*/\1 -5/' "$src/apps/sweep_beta.prm" |
  sed "s|set Base scene *=.*|set Base scene = $src/apps/brazilian_2d.prm|" > bad_sweep.prm
"$carneiro" --validate bad_sweep.prm > v4.out 2>&1
[ $? -eq 1 ] || fail "--validate of a sweep with a bad value does not exit 1: $(cat v4.out)"
grep -q "\-5" v4.out || fail "--validate of the bad sweep does not name the value: $(cat v4.out)"

# (e) the parameter listings
"$carneiro" --print-parameters json > p.json || fail "--print-parameters json"
"$carneiro" --print-parameters markdown > p.md || fail "--print-parameters markdown"
n_prm=$(grep -c "^ *set " "$out/parameters.prm")
"$python" - p.json p.md "$n_prm" << 'EOF' || fail "parameter listings"
import json, sys
tree = json.load(open(sys.argv[1]))
def count(node):
    return sum(1 if "value" in v else count(v) for v in node.values() if isinstance(v, dict))
n_json, n_prm = count(tree), int(sys.argv[3])
rows = [l for l in open(sys.argv[2]) if l.startswith("| ") and not l.startswith("| entry |")]
print("entries: json %d, markdown %d, parameters.prm %d" % (n_json, len(rows), n_prm))
sys.exit(0 if n_json == n_prm == len(rows) and "Far field" in tree else 1)
EOF

# (f) installed
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > install.log 2>&1 || { fail "cmake --install"; cat install.log; }
mkdir -p "$work/elsewhere" && cd "$work/elsewhere" || exit 1
"$prefix/bin/carneiro" "$prefix/share/carneiro/examples/brazilian_2d.prm" --output installed_run \
  --set "Disk/Diameter=0.02" --set "Loading/Maximum steps=5000" > installed.out 2>&1 ||
  fail "the installed program: $(tail -3 installed.out)"
[ -s installed_run/plots/load_displacement.png ] || fail "the installed program made no plots: $(tail -3 installed.out)"
[ -s "$prefix/share/carneiro/plot_results.py" ] || fail "plot_results.py not installed"

if [ $failures -eq 0 ]; then echo "run record: log, original input and includes, quoting, --validate, listings, install"; fi
exit $((failures > 0))
