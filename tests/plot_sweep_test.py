#!/usr/bin/env python3
"""apps/plot_sweep.py draws the sweep's numbers: synthetic sweep.csv files written here.

usage: plot_sweep_test.py SOURCE_DIR

1. Disk/Diameter x Packing/Seed x Platens/Type (grid, 3 x 3 x 2, one failed and one not valid
   row): two lines (one per platen type), each point the mean of its seeds with error bars of
   +- the sample standard deviation (computed here with the statistics module), the marker of
   the most frequent failure scenario, log-log axes (x is the diameter);
2. Material/Bond/Softening coefficient without a seed variable: linear axes, one point per row,
   no error bar (zero length), markers by scenario.
"""
import csv
import os
import statistics
import sys
import tempfile

src = sys.argv[1]
sys.path.insert(0, os.path.join(src, "apps"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.container import ErrorbarContainer  # noqa: E402

import plot_sweep  # noqa: E402

kept = []
plt.close = lambda fig=None: kept.append(fig) if isinstance(fig, matplotlib.figure.Figure) else None
errors = []
SUMMARY = ["n_particles", "peak_load_N", "nominal_strength_Pa", "platen_displacement_at_peak_m", "failure_scenario",
           "failed", "valid", "wall_time_s"]
MARKERS = {"I": "o", "II": "s", "mixed": "D"}


def write_sweep(path, variables, rows):
    """rows: (values of the variables, status, strength Pa, scenario, valid)."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["variant"] + variables + ["status", "skipped", "exit_code", "problem"] + SUMMARY)
        for i, (values, status, strength, scenario, valid) in enumerate(rows):
            out.writerow([f"variant_{i:03d}"] + list(values) + [status, "no", 0 if status == "ok" else 1, ""]
                         + [1000, 1.0, strength if status == "ok" else "", 1e-4, scenario, "true", valid, 1.0])


def drawn_points(ax):
    """{(x, y): (error half-length, marker)} from the error bar containers and the scenario markers."""
    out = {}
    for c in ax.containers:
        if not isinstance(c, ErrorbarContainer):
            continue
        line, _, bar_cols = c.lines
        segs = bar_cols[0].get_segments() if bar_cols else []
        for i, (x, y) in enumerate(zip(line.get_xdata(), line.get_ydata())):
            half = (segs[i][1][1] - segs[i][0][1]) / 2 if segs else 0.0
            out[(round(x, 12), round(y, 9))] = [half, None]
    for line in ax.get_lines():
        if str(line.get_gid()).startswith("scenario "):
            for x, y in zip(line.get_xdata(), line.get_ydata()):
                key = (round(x, 12), round(y, 9))
                if key in out:
                    out[key][1] = line.get_marker()
                else:
                    errors.append(f"a scenario marker at ({x}, {y}) without a point")
    return out


def check_points(ax, want, name):
    got = drawn_points(ax)
    if sorted(got) != sorted(want):
        errors.append(f"{name}: points {sorted(got)}, expected {sorted(want)}")
        return
    for key, (half, marker) in want.items():
        g_half, g_marker = got[key]
        if abs(g_half - half) > 1e-9 * max(1, half) or g_marker != marker:
            errors.append(f"{name}: point {key}: error {g_half}, marker {g_marker}; expected {half}, {marker}")


def seeds_case(tmp):
    rows, want = [], {}
    for platens, factor in (("rigid flat", 1.0), ("rigid jaw", 1.2)):
        for d in (0.01, 0.02, 0.04):
            strengths, scenarios = [], []
            for seed in (1, 2, 3):
                s = factor * 12e6 * (d / 0.01) ** -0.2 * (1 + 0.03 * seed * seed)
                scenario = "mixed" if (seed * round(d * 100)) % 4 == 0 else "I"
                rows.append(((d, seed, platens), "ok", s, scenario, "true"))
                strengths.append(s / 1e6)
                scenarios.append(scenario)
            top = max(set(scenarios), key=scenarios.count)  # 3 seeds, 2 scenarios: no tie
            want[(round(d, 12), round(statistics.mean(strengths), 9))] = [statistics.stdev(strengths), MARKERS[top]]
    rows.append(((0.02, 4, "rigid flat"), "failed", 0, "", "true"))
    rows.append(((0.02, 5, "rigid flat"), "ok", 99e6, "II", "false"))
    path = os.path.join(tmp, "seeds.csv")
    write_sweep(path, ["Disk/Diameter", "Packing/Seed", "Platens/Type"], rows)
    kept.clear()
    plot_sweep.main(path, os.path.join(tmp, "seeds.png"), 3)
    ax = kept[0].axes[0]
    check_points(ax, want, "seeds")
    if ax.get_xscale() != "log" or ax.get_yscale() != "log":
        errors.append(f"seeds: axes {ax.get_xscale()}-{ax.get_yscale()}, the diameter sweep wants log-log")
    n_lines = sum(isinstance(c, ErrorbarContainer) for c in ax.containers)
    if n_lines != 2:
        errors.append(f"seeds: {n_lines} lines, expected 2 (one per platen type)")
    if not os.path.exists(os.path.join(tmp, "seeds.png")):
        errors.append("seeds: no PNG")


def no_seed_case(tmp):
    rows = [((beta,), "ok", 10e6 + 1e7 * beta, scenario, "true")
            for beta, scenario in ((0.05, "II"), (0.1, "mixed"), (0.2, "I"))]
    path = os.path.join(tmp, "beta.csv")
    write_sweep(path, ["Material/Bond/Softening coefficient"], rows)
    kept.clear()
    plot_sweep.main(path, os.path.join(tmp, "beta.png"), 1)
    ax = kept[0].axes[0]
    check_points(ax, {(round(v[0], 12), round(s / 1e6, 9)): [0.0, MARKERS[c]] for v, _, s, c, _ in rows}, "beta")
    if ax.get_xscale() != "linear" or ax.get_yscale() != "linear":
        errors.append("beta: log axes for a sweep that is not over the diameter")


with tempfile.TemporaryDirectory() as tmp:
    seeds_case(tmp)
    no_seed_case(tmp)
if errors:
    sys.exit("\n".join(errors))
print("sweep plot: means, sample standard deviations, scenario markers and axes as computed here")
