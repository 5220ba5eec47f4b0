#!/usr/bin/env python3
"""Compare a run of an example scene with its reference results.

usage: compare_reference.py OUTPUT_DIR REFERENCE.json

REFERENCE.json (written by tests/update_references.sh) holds, for selected
summary.json keys and statistics.csv values at fixed steps, the value of the
unperturbed run and its measured spread: the largest deviation from it over
runs whose particle positions were perturbed by 1e-12 of a radius
(Packing/Position perturbation).  Runs are deterministic at one thread, so a
value that moves beyond what such a perturbation can do is a regression.

Tolerance of each number (see tolerance() below):
    tol = max(K * spread, RELATIVE_FLOOR * |reference|, ABSOLUTE_FLOOR)
- K = 4: the spread is the largest of a few (update_references.sh: 3) perturbed
  deviations; a fresh rounding difference (a reordered sum, another compiler)
  acts on a chaotic quantity like one more perturbation, and the maximum of n
  samples of a spread-out deviation underestimates the next one by about the
  factor (n+1)/n on a uniform law and more on a heavy-tailed one: 4 keeps a
  false alarm rare without letting a real change of a few per cent through
  where the spread is per mille.
- RELATIVE_FLOOR = 1e-9: quantities the perturbation does not move (elastic
  moduli, pre-peak loads, particle counts) are compared to 1e-9, far above the
  1e-12 perturbation's effect on a linear response and far below any physical
  change.
- ABSOLUTE_FLOOR = 1e-300 keeps zero references comparable (0 must stay 0 to
  rounding: tol is then 1e-300, i.e. exact).
A null (a NaN or inf written by the scene), a missing key, a non-numeric value
where a number is expected, or a step missing from statistics.csv fails.
Strings and booleans must be equal unless a perturbed run changed them
("stable": false), in which case they are reported but not compared.
"""
import csv
import json
import math
import sys

K = 4.0
RELATIVE_FLOOR = 1e-9
ABSOLUTE_FLOOR = 1e-300


def tolerance(reference, spread):
    return max(K * spread, RELATIVE_FLOOR * abs(reference), ABSOLUTE_FLOOR)


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def read_statistics(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    by_step = {}
    for r in rows:
        by_step[int(float(r["step"]))] = r
    return by_step


def compare(out_dir, reference_file):
    with open(reference_file) as f:
        ref = json.load(f)
    with open(out_dir + "/summary.json") as f:
        summary = json.load(f)
    failures, lines = [], []

    def check_number(name, got, entry):
        want, spread = entry["value"], entry["spread"]
        if not is_number(got):
            failures.append(f"{name}: {got!r} is not a finite number (reference {want})")
            return
        tol = tolerance(want, spread)
        dev = abs(got - want)
        status = "ok" if dev <= tol else "FAIL"
        lines.append(f"{status:4} {name}: {got!r} (reference {want!r}, |diff| {dev:.3g}, tolerance {tol:.3g}, "
                     f"perturbation spread {spread:.3g})")
        if dev > tol:
            failures.append(f"{name} = {got!r}, reference {want!r}: |diff| {dev:.3g} > tolerance {tol:.3g}")

    for key, entry in ref.get("summary", {}).items():
        if key not in summary:
            failures.append(f"summary.json has no key {key}")
            continue
        got = summary[key]
        if "spread" in entry:
            check_number(key, got, entry)
        else:  # a string or a boolean
            if not entry.get("stable", True):
                lines.append(f"skip {key}: {got!r} (reference {entry['value']!r}; changes under the perturbation)")
            elif got != entry["value"]:
                failures.append(f"{key} = {got!r}, reference {entry['value']!r}")
            else:
                lines.append(f"ok   {key}: {got!r}")

    if ref.get("statistics"):
        rows = read_statistics(out_dir + "/statistics.csv")
        for name, entry in ref["statistics"].items():
            column, step = name.rsplit("@", 1)
            row = rows.get(int(step))
            if row is None:
                failures.append(f"statistics.csv has no row at step {step} (for {column})")
                continue
            try:
                got = float(row[column])
            except (KeyError, ValueError):
                failures.append(f"statistics.csv: {column} at step {step} is {row.get(column)!r}")
                continue
            check_number(f"statistics {name}", got, entry)
    return failures, lines


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    failures, lines = compare(sys.argv[1], sys.argv[2])
    print("\n".join(lines))
    if failures:
        print("\n".join(["differences from " + sys.argv[2] + ":"] + ["  " + f for f in failures]))
        sys.exit(1)
    print(f"{len(lines)} quantities within their reference tolerances")


if __name__ == "__main__":
    main()
