#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (CMake
# option CARNEIRO_SANITIZE; TESTING.md "Sanitizers" has the last clean run).
# Not in CI: the instrumented build alone is ~1 h of one core here.
#
# usage: tests/run_sanitizers.sh [BUILD_DIR [GTEST_FILTER]]
#   BUILD_DIR     default: build-asan in the source tree
#   GTEST_FILTER  default: all tests (e.g. 'PackingTest.*')
#   SANITIZE_JOBS build jobs (default 1; the build runs under nice -n 10)
#
# Configures BUILD_DIR (Release, -O1 -g1 on our code: see CMakeLists.txt),
# builds dem_tests, fem_tests, coupling_tests and scenes_tests, runs each binary once with
# the options below, and exits 1 if a test fails or a sanitizer reports
# anything. Logs: BUILD_DIR/sanitizers/<binary>.log
set -uo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$src/build-asan}
filter=${2:-*}
jobs=${SANITIZE_JOBS:-1}
supp=$src/tests/sanitizers
mkdir -p "$build" && build=$(cd "$build" && pwd)
export CCACHE_BASEDIR=$src CCACHE_NOHASHDIR=1

t0=$(date +%s)
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCARNEIRO_SANITIZE=ON > /dev/null || exit 1
nice -n 10 cmake --build "$build" -j"$jobs" --target dem_tests fem_tests coupling_tests scenes_tests || exit 1
t1=$(date +%s)

# ASan: stop at the first error; leaks are checked (detect_leaks=1) because
# our own code owns its memory through containers and smart pointers, so a
# leak there is a bug; the leaks of OpenMPI's initialisation are suppressed by
# function name (tests/sanitizers/lsan.supp), which needs full stacks through
# the uninstrumented libraries (fast_unwind_on_malloc=0: slower allocations).
# Stack use after return and initialisation order are checked as well.
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0:malloc_context_size=30:halt_on_error=1:abort_on_error=0\
:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=1"
# UBSan: built with -fno-sanitize-recover=undefined (the first report aborts
# the binary); the stack says which test
export UBSAN_OPTIONS="suppressions=$supp/ubsan.supp:print_stacktrace=1:halt_on_error=1"
# as ctest runs the unit tests (CMakeLists.txt): two OpenMP threads, passive
export OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive OPENBLAS_NUM_THREADS=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

mkdir -p "$build/sanitizers"
fail=0
for t in dem_tests fem_tests coupling_tests scenes_tests; do
  log=$build/sanitizers/$t.log
  s0=$(date +%s)
  (cd "$build" && "./$t" --gtest_filter="$filter" --gtest_brief=1) > "$log" 2>&1
  rc=$?
  s1=$(date +%s)
  reports=$(grep -cE 'ERROR: (Address|Leak)Sanitizer|runtime error:' "$log")
  passed=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log")
  if [ "$rc" -ne 0 ] || [ "$reports" -ne 0 ]; then
    fail=1
    echo "FAIL $t: exit $rc, $reports sanitizer reports, ${passed:-0} tests passed ($((s1 - s0)) s); $log:"
    grep -E -A30 'ERROR: (Address|Leak)Sanitizer|runtime error:|^\[  FAILED  \]' "$log" | head -60
  else
    echo "ok   $t: ${passed:-0} tests passed, no sanitizer report ($((s1 - s0)) s)"
  fi
  # LSan's table of what the suppressions matched (count, bytes, pattern)
  awk '/^Suppressions used:/ { on = 1; next } on && /^ +[0-9]+ +[0-9]+ +[^ ]+$/ { print } /^-+$/ { on = 0 }' "$log" |
    sed 's/^ */     suppressed leaks (count bytes pattern): /'
done
t2=$(date +%s)
echo "commit $(git -C "$src" rev-parse --short HEAD)$(git -C "$src" diff --quiet HEAD || echo '+changes'), build $((t1 - t0)) s, tests $((t2 - t1)) s"
exit $fail
