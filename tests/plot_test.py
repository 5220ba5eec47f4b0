#!/usr/bin/env python3
"""The plots show the run's numbers, not only that a PNG exists.

usage: plot_test.py SOURCE_DIR BRAZILIAN_OUTPUT CALIBRATION_OUTPUT

Runs apps/plot_results.py on finished example outputs with the figures kept
(plt.close intercepted) and checks what is drawn against summary.json,
statistics.csv and events.csv read here independently:
- load-displacement: the failure-load marker sits at (platen_displacement_at_peak_m,
  peak_load_N); the platen curves are the statistics columns; the bond panel's
  broken count ends at the last row's bonds_broken;
- crack map: one point per event of each type in events.csv;
- stress-strain: the curve is axial_stress_Pa against axial_strain and its
  maximum equals peak_stress_Pa within the statistics sampling (the scene tracks
  the peak every step; the rows sample it: the curve's maximum may only be lower).
"""
import csv
import json
import math
import os
import sys

src, brazilian_dir, calibration_dir = sys.argv[1:4]
sys.path.insert(0, os.path.join(src, "apps"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import plot_results  # noqa: E402

kept = []
plt.close = lambda fig=None: kept.append(fig) if isinstance(fig, matplotlib.figure.Figure) else None
errors = []


def near(a, b, rel=1e-9):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# --- Brazilian
plot_results.main(brazilian_dir)
s = json.load(open(os.path.join(brazilian_dir, "summary.json")))
stats = rows(os.path.join(brazilian_dir, "statistics.csv"))
events = rows(os.path.join(brazilian_dir, "events.csv"))
load_fig, crack_fig = kept[0], kept[1]
ax = load_fig.axes[0]
markers = [l for l in ax.get_lines() if l.get_marker() == "v"]
if len(markers) != 1:
    errors.append(f"{len(markers)} failure-load markers, expected 1")
else:
    x, y = markers[0].get_xdata()[0], markers[0].get_ydata()[0]
    if not near(y, s["peak_load_N"] / 1e3) or not near(x, 1e6 * s["platen_displacement_at_peak_m"]):
        errors.append(f"failure-load marker at ({x}, {y}), summary ({1e6 * s['platen_displacement_at_peak_m']}, "
                      f"{s['peak_load_N'] / 1e3})")
top = ax.get_lines()[0].get_ydata()
want = [float(r["load_top_N"]) / 1e3 for r in stats]
if len(top) != len(want) or not all(near(a, b) for a, b in zip(top, want)):
    errors.append("the top-platen curve is not statistics.csv's load_top_N")
broken = [l for l in load_fig.axes[1].get_lines() if "broken" in l.get_label()]
if not broken or not near(broken[0].get_ydata()[-1], float(stats[-1]["bonds_broken"])):
    errors.append("the broken-bond curve does not end at the last bonds_broken")
for kind in ("soft_onset", "break_tensile", "break_shear"):
    n = sum(1 for e in events if e["type"] == kind)
    drawn = [c for c in crack_fig.axes[0].collections if c.get_label().startswith(
        {"soft_onset": "softening onset", "break_tensile": "tensile break", "break_shear": "shear break"}[kind])]
    if not drawn or len(drawn[0].get_offsets()) != n:
        errors.append(f"crack map: {kind} points {len(drawn[0].get_offsets()) if drawn else None}, events.csv {n}")

# --- calibration (uniaxial compression or direct tension)
kept.clear()
plot_results.main(calibration_dir)
c = json.load(open(os.path.join(calibration_dir, "summary.json")))
cstats = rows(os.path.join(calibration_dir, "statistics.csv"))
curve = kept[0].axes[0].get_lines()[0]
stress = [float(r["axial_stress_Pa"]) / 1e6 for r in cstats]
if not all(near(a, b) for a, b in zip(curve.get_ydata(), stress)) or len(curve.get_ydata()) != len(stress):
    errors.append("the stress-strain curve is not statistics.csv's axial_stress_Pa")
peak = max(curve.get_ydata())
# the rows sample the load every Output/Statistics interval steps: their maximum is at most the
# scene's peak, and (loading at a constant rate near a smooth maximum) within 2 % of it
if not (peak <= c["peak_stress_Pa"] / 1e6 * (1 + 1e-12) and peak >= 0.98 * c["peak_stress_Pa"] / 1e6):
    errors.append(f"stress-strain maximum {peak} MPa against peak_stress_Pa {c['peak_stress_Pa'] / 1e6} MPa")

if errors:
    sys.exit("\n".join(errors))
print("plots agree with summary.json, statistics.csv and events.csv")
