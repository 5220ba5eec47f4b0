#!/usr/bin/env python3
"""Does an automatic DEM region hold the damage of the all-particle disk before its peak?

usage: automatic_region_coverage.py WHOLE_RUN_DIR REGION_RUN_DIR [REGION_RUN_DIR ...]

WHOLE_RUN_DIR: an all-particle Brazilian run (DEM region/Shape = whole disk): its events.csv
and summary.json (peak_step).  Each REGION_RUN_DIR: a run of the same packing (Packing/Source =
hdf5, the same file, so the particle ids agree) set up with DEM region/Shape = automatic: its
dem_region.csv (id, x, y, radius, alpha of the particles kept) and summary.json.

For every bond event of the all-particle run up to its peak step (soft onsets and breaks), by
the particle ids of the bond (events.csv id_a, id_b):
  DEM-only  both particles kept with alpha = 1: the hybrid would have modelled it;
  overlap   both kept, one with alpha < 1: the hybrid's damage watch would stop the run;
  far field a particle not kept: the bond is not in the hybrid at all.
Prints one line per region (threshold, strength ratio, area fractions, particles kept, the
three fractions of the pre-peak events and the first step at which an event falls outside the
DEM-only region, as a fraction of the peak step) and writes them to WHOLE_RUN_DIR/coverage.csv.
"""
import csv
import json
import os
import sys


def main(whole, regions):
    summary = json.load(open(os.path.join(whole, "summary.json")))
    peak = int(summary["peak_step"])
    events = [e for e in csv.DictReader(open(os.path.join(whole, "events.csv"))) if int(e["step"]) <= peak]
    rows = []
    for d in regions:
        s = json.load(open(os.path.join(d, "summary.json")))
        alpha = {int(r["id"]): float(r["alpha"]) for r in csv.DictReader(open(os.path.join(d, "dem_region.csv")))}
        counts = {"dem": 0, "overlap": 0, "far": 0}
        first_outside = None
        for e in events:
            a, b = alpha.get(int(e["id_a"])), alpha.get(int(e["id_b"]))
            where = "far" if a is None or b is None else "dem" if a == 1. and b == 1. else "overlap"
            counts[where] += 1
            if where != "dem" and first_outside is None:
                first_outside = int(e["step"])
        n = max(len(events), 1)
        rows.append({
            "region_run": d,
            "threshold": s.get("automatic_threshold"),
            "strength_ratio": s.get("automatic_strength_ratio"),
            "area_fraction": s.get("hybrid_region_area_fraction"),
            "area_fraction_with_overlap": s.get("hybrid_region_area_fraction_with_overlap"),
            "kept_fraction": s.get("hybrid_kept_fraction"),
            "pre_peak_events": len(events),
            "in_dem_only": counts["dem"] / n,
            "in_overlap": counts["overlap"] / n,
            "in_far_field": counts["far"] / n,
            "first_outside_over_peak_step": (first_outside / peak) if first_outside is not None else None,
        })
    with open(os.path.join(whole, "coverage.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print("threshold %-5s m %-4s: region %.3f (%.3f with overlap), kept %.3f; %d pre-peak events: "
              "%.3f DEM-only, %.3f overlap, %.3f far field; first outside at %s of the peak step"
              % (r["threshold"], r["strength_ratio"], r["area_fraction"], r["area_fraction_with_overlap"],
                 r["kept_fraction"], r["pre_peak_events"], r["in_dem_only"], r["in_overlap"], r["in_far_field"],
                 "%.3f" % r["first_outside_over_peak_step"] if r["first_outside_over_peak_step"] is not None
                 else "never"))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
