#!/usr/bin/env python3
"""Regression check of the failure-scenario classifier on the labelled runs (issue 19).

usage: failure_verdicts_test.py CLASSIFY_LABELLED_RUNS DATA_DIR

Runs build/classify_labelled_runs on DATA_DIR (tests/data/failure_scenarios: 23 real runs and
5 synthetic event sets, b = 0 as the scene passes it) and compares its verdict for every run
with DATA_DIR/verdicts_expected.csv (columns run,verdict), exactly.  Fails (exit 1) on any
run whose verdict changed, on a run missing from either side, or when the program fails.  The
agreement with the hand labels is printed (tests/failure_labels_report.py --split), not
asserted: the expected verdicts are those of the classifier when this check was written, right
or wrong, so a change of the classifier that moves any verdict must update
verdicts_expected.csv and say why (and report the new agreement in BENCHMARKS.md).
"""
import csv
import io
import os
import subprocess
import sys


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    program, data = sys.argv[1], sys.argv[2]
    run = subprocess.run([program, data], capture_output=True, text=True)
    if run.returncode != 0:
        print(f"{program} failed ({run.returncode}): {run.stderr}")
        return 1
    got = {r["run"]: r["verdict"] for r in csv.DictReader(io.StringIO(run.stdout))}
    with open(os.path.join(data, "verdicts_expected.csv"), newline="") as f:
        expected = {r["run"]: r["verdict"] for r in csv.DictReader(f)}
    with open(os.path.join(data, "labels.csv"), newline="") as f:
        labelled = [r["run"] for r in csv.DictReader(f)]
    problems = []
    for name in labelled:
        if name not in expected:
            problems.append(f"{name}: labelled but not in verdicts_expected.csv")
        elif name not in got:
            problems.append(f"{name}: no verdict from {program}")
        elif got[name] != expected[name]:
            problems.append(f"{name}: verdict {got[name]}, expected {expected[name]}")
    for name in sorted(set(expected) - set(labelled)):
        problems.append(f"{name}: in verdicts_expected.csv but not in labels.csv")
    report = os.path.join(os.path.dirname(os.path.abspath(__file__)), "failure_labels_report.py")
    with open(os.path.join(os.environ.get("TMPDIR", "/tmp"), f"verdicts_{os.getpid()}.csv"), "w") as f:
        f.write(run.stdout)
        verdict_file = f.name
    # the Python mirror behind BENCHMARKS.md's candidate scores: reported, not asserted
    mirror = os.path.join(os.path.dirname(report), "benchmarks", "failure_classifier_candidates.py")
    try:
        print(subprocess.run([sys.executable, report, data, "--verdicts", verdict_file, "--split"],
                             capture_output=True, text=True).stdout)
        if os.path.exists(mirror):
            print(subprocess.run([sys.executable, mirror, data, "--check", verdict_file],
                                 capture_output=True, text=True).stdout.strip())
    finally:
        os.remove(verdict_file)
    for p in problems:
        print("changed:", p)
    print(f"{len(labelled) - len(problems)} of {len(labelled)} verdicts as expected")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
