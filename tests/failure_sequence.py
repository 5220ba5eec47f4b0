#!/usr/bin/env python3
"""Print the crack sequence of a Brazilian run for hand labelling.

Usage: failure_sequence.py RUN_DIR [--all]

Reads RUN_DIR/events.csv and RUN_DIR/summary.json (only the geometry and the
peak/span steps, never the classifier's verdict) and lists the bond breaks in
time order with |x|/R, y/R and a zone: C = centre region (|y| < 0.5 R and
|x| < 0.25 R), P+ / P- = within 0.2 R of the contact point (0, +R) / (0, -R),
O = elsewhere.  Then counts per zone before the peak, between the peak and the
crack span, and after it, and the zone sequence of the first breaks.
"""
import csv
import json
import math
import os
import sys


def zone(x, y, r):
    if math.hypot(x, y - r) < 0.2 * r:
        return "P+"
    if math.hypot(x, y + r) < 0.2 * r:
        return "P-"
    if abs(y) < 0.5 * r and abs(x) < 0.25 * r:
        return "C"
    return "O"


def load(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    radius = 0.5 * summary["diameter_m"]
    breaks = []
    onsets = []
    with open(os.path.join(run_dir, "events.csv")) as f:
        for row in csv.DictReader(f):
            x, y = float(row["x_m"]), float(row["y_m"])
            item = (int(row["step"]), x, y, zone(x, y, radius), float(row["load_N"]))
            (breaks if row["type"].startswith("break") else onsets).append(item)
    breaks.sort()
    onsets.sort()
    return summary, radius, breaks, onsets


def phase_counts(breaks, lo, hi):
    counts = {"C": 0, "P+": 0, "P-": 0, "O": 0}
    for b in breaks:
        if lo <= b[0] < hi:
            counts[b[3]] += 1
    return counts


def main():
    run_dir = sys.argv[1]
    summary, radius, breaks, onsets = load(run_dir)
    peak = summary.get("peak_step") or 0
    span = summary.get("crack_span_step") or -1
    if span < 0:
        span = summary["steps"]
    print(f"{run_dir}: D = {summary['diameter_m']} m, peak step {peak}, "
          f"span step {span}, end step {summary['steps']}, "
          f"{len(breaks)} breaks, {len(onsets)} onsets")
    print("onsets by zone:", phase_counts(onsets, 0, 1 << 62))
    print("breaks before peak:", phase_counts(breaks, 0, peak + 1))
    print("breaks peak..span:", phase_counts(breaks, peak + 1, span + 1))
    print("breaks after span:", phase_counts(breaks, span + 1, 1 << 62))
    limit = len(breaks) if "--all" in sys.argv else 60
    print("first breaks: " + " ".join(b[3] for b in breaks[:limit]))
    for i, (step, x, y, z, p) in enumerate(breaks[:limit]):
        print(f"{i:3d} step {step:8d} ({(step - peak) / max(peak, 1):+.3f} peak) "
              f"|x|/R {abs(x) / radius:.2f} y/R {y / radius:+.2f} {z:2s} load {p:.0f}")


if __name__ == "__main__":
    main()
