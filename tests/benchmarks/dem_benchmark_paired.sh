#!/usr/bin/env bash
# Paired, interleaved repeats of two dem_benchmark binaries (before and after a kernel change),
# and the table of BENCHMARKS.md made from them: median (min-max) particle-steps/s of each case,
# the ratio of the medians and of the best runs, whether the --check state hashes agree, and the
# two-thread speed-up of each binary.  This VM's speed varies by +-20 % from run to run, so the
# two binaries run in turn, one process per repeat and binary, every case in each process.
#
#   tests/benchmarks/dem_benchmark_paired.sh BEFORE AFTER [REPEATS] [OUTPUT_DIR] [-- dem_benchmark options]
#
# BEFORE and AFTER are dem_benchmark executables (copy the old one away before rebuilding);
# REPEATS defaults to 5; OUTPUT_DIR (default dem_benchmark_paired) keeps the raw rows (raw.txt)
# and the tables (table.md).  Options after -- go to both binaries (default: --check --no-triad).
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
before=$(realpath "$1") after=$(realpath "$2")
shift 2
repeats=5
out=dem_benchmark_paired
if [[ $# -gt 0 && $1 != -- ]]; then repeats=$1; shift; fi
if [[ $# -gt 0 && $1 != -- ]]; then out=$1; shift; fi
opts=(--check --no-triad)
if [[ $# -gt 0 && $1 == -- ]]; then shift; opts=("$@"); fi
for b in "$before" "$after"; do
  [[ -x $b ]] || { echo "dem_benchmark_paired.sh: $b is not an executable" >&2; exit 2; }
done
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "dem_benchmark_paired.sh: REPEATS must be a positive integer, not '$repeats'" >&2; exit 2; }
mkdir -p "$out"
raw="$out/raw.txt"
: > "$raw"
echo "# $(date -u +%Y-%m-%dT%H:%MZ) $(uname -n) before=$before after=$after options: ${opts[*]}" >> "$raw"
for ((rep = 1; rep <= repeats; ++rep)); do
  for which in before after; do
    bin=$before
    [[ $which == after ]] && bin=$after
    # the random case's packing file is shared: both binaries read the same spheres
    (cd "$out" && "$bin" "${opts[@]}") 2>&1 | grep '^| [a-z]' | grep -v '^| case' | sed "s/^/$which $rep /" >> "$raw"
    echo "repeat $rep/$repeats: $which done" >&2
  done
done
python3 - "$raw" > "$out/table.md" <<'PY'
import collections, statistics as st, sys
rate = collections.defaultdict(list)
hashes = collections.defaultdict(set)
for line in open(sys.argv[1]):
    if line.startswith('#'):
        continue
    which, rep, rest = line.split(' ', 2)
    f = [x.strip() for x in rest.split('|')[1:-1]]
    key = (f[0], int(f[1]), int(f[2]))
    rate[which, key].append(float(f[3]))
    if len(f) > 10:
        hashes[which, key].add(f[10])
keys = sorted({k for (_, k) in rate})
fmt = lambda v: '%.2fe6 (%.2f–%.2f)' % (st.median(v) / 1e6, min(v) / 1e6, max(v) / 1e6)
print('| case | N | threads | before: median (min–max) | after: median (min–max) | after/before (medians) | best after/best before | state hash same |')
print('|---|---|---|---|---|---|---|---|')
for k in keys:
    b, a = rate['before', k], rate['after', k]
    if not b or not a:
        continue
    hb, ha = hashes['before', k], hashes['after', k]
    same = 'no hash (run with --check)' if not hb else ('yes' if hb == ha and len(ha) == 1 else 'NO')
    print('| %s | %d | %d | %s | %s | %.2f | %.2f | %s |' % (k + (fmt(b), fmt(a), st.median(a) / st.median(b),
                                                              max(a) / max(b), same)))
print()
print('| case | N | before 2 threads / 1 thread (medians) | after |')
print('|---|---|---|---|')
for k in keys:
    k2 = (k[0], k[1], 2)
    if k[2] != 1 or not rate['before', k2] or not rate['after', k2]:
        continue
    print('| %s | %d | %.2f | %.2f |' % (k[0], k[1], st.median(rate['before', k2]) / st.median(rate['before', k]),
                                         st.median(rate['after', k2]) / st.median(rate['after', k])))
PY
cat "$out/table.md"
