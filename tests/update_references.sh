#!/usr/bin/env bash
# Regenerate the reference results of the example scenes (tests/reference/*.json)
# from a Release build: every example ctest runs once as it is and three times with
# the particle positions perturbed by 1e-12 of a radius, to measure the spread that
# bounds each tolerance (tests/compare_reference.py).  About 15 min on 2 cores.
# Use it only when a change of the results is intended, and say in the commit
# message why the results changed (which quantities, by how much, and why).
# usage: tests/update_references.sh [BUILD_DIR] [--only NAME,...] [--jobs N]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
shift || true
exec python3 "$here/update_references.py" "$build" "$@"
