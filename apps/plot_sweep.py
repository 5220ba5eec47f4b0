#!/usr/bin/env python3
"""Plot of a carneiro sweep: nominal strength against the first variable, one line per
combination of the other variables (rows with status ok and valid only).  The quantity is the
first column sweep.csv has of: nominal_strength_Pa (Brazilian), peak_stress_Pa (uniaxial
compression, direct tension), max_error_loaded_diameter (elastic verification), porosity (packing).

- Seeds: a variable whose last path component contains "seed" (Packing/Seed, Disk/Perturbation
  seed) is not a line of its own: the rows that differ only in the seed variables are one point,
  their mean with error bars of +- the sample standard deviation (n - 1; no bar for one seed).
  The x axis is the first variable that is not a seed (a sweep over seeds only: the seed).
- Failure scenario as the marker (I circle, II square, mixed diamond, none cross, other
  triangle); a point of several seeds takes their most frequent scenario.
- Log-log axes when the x variable is the diameter (.../Diameter), for size-effect fits.

usage: plot_sweep.py SWEEP.csv OUT.png N_VARIABLES
"""
import csv
import statistics
import sys
from collections import Counter

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402

SCENARIO_MARKERS = {"I": "o", "II": "s", "mixed": "D", "none": "x"}
OTHER_MARKER = "^"


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


# (column, axis label, scale to the axis unit), in the order they are looked for
QUANTITIES = [("nominal_strength_Pa", "nominal strength 2P/(pi D t) [MPa]", 1e-6),
              ("peak_stress_Pa", "peak stress [MPa]", 1e-6),
              ("max_error_loaded_diameter", "Hondros error on the loaded diameter [sigma0]", 1.),
              ("porosity", "porosity", 1.)]
QUANTITY = QUANTITIES[0]


def value(r):
    x = as_number(r.get(QUANTITY[0], ""))
    return None if x is None else x * QUANTITY[2]


def is_seed(variable):
    return "seed" in variable.split("/")[-1].lower()


def read_rows(csv_path, n_variables):
    """(variable names, usable rows as dicts, number of ok rows left out as not valid)."""
    with open(csv_path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [dict(zip(header, r)) for r in reader if r]
    variables = header[1:1 + n_variables]
    global QUANTITY
    QUANTITY = next((q for q in QUANTITIES if q[0] in header), QUANTITIES[0])
    # runs that are not valid (summary.json "valid": stopped before failing, not quasi-static,
    # energy error) are left out and counted in the title
    ok = [r for r in rows if r["status"] == "ok" and value(r) is not None]
    usable = [r for r in ok if r.get("valid", "true") == "true"]
    return variables, usable, len(ok) - len(usable)


def point_groups(rows, x_var, line_vars):
    """{line key: {x text: [(strength MPa, scenario)]}} in the order of the rows."""
    lines = {}
    for r in rows:
        key = tuple(r[v] for v in line_vars)
        lines.setdefault(key, {}).setdefault(r[x_var], []).append(
            (value(r), r.get("failure_scenario", "")))
    return lines


def mean_std(values):
    return statistics.mean(values), (statistics.stdev(values) if len(values) > 1 else 0.0)


def majority(scenarios):
    counts = Counter(scenarios)
    return sorted(counts, key=lambda s: (-counts[s], s))[0]


def draw_line(ax, label, groups, x_of):
    """One line: mean +- std per x, markers by scenario; returns the scenarios used."""
    points = sorted((x_of(x), mean_std([s for s, _ in g]), majority([c for _, c in g])) for x, g in groups.items())
    xs = [p[0] for p in points]
    bars = ax.errorbar(xs, [p[1][0] for p in points], yerr=[p[1][1] for p in points], fmt="-", capsize=3,
                       label=label)
    colour = bars.lines[0].get_color()
    for scenario in sorted({p[2] for p in points}):
        sel = [p for p in points if p[2] == scenario]
        ax.plot([p[0] for p in sel], [p[1][0] for p in sel], ls="none", color=colour, ms=7,
                marker=SCENARIO_MARKERS.get(scenario, OTHER_MARKER), gid="scenario " + scenario)
    return {p[2] for p in points}


def main(csv_path, png_path, n_variables):
    variables, rows, n_invalid = read_rows(csv_path, n_variables)
    seeds = [v for v in variables if is_seed(v)]
    non_seed = [v for v in variables if not is_seed(v)]
    x_var = non_seed[0] if non_seed else (variables[0] if variables else None)
    line_vars = [v for v in non_seed if v != x_var]
    xs_all = [r[x_var] for r in rows] if x_var else ["" for _ in rows]
    numeric = all(as_number(x) is not None for x in xs_all)
    categories = sorted(set(xs_all), key=xs_all.index)

    def x_of(text):
        return as_number(text) if numeric else categories.index(text)

    lines = point_groups(rows, x_var, line_vars) if x_var else {(): {"": [
        (value(r), r.get("failure_scenario", "")) for r in rows]}}
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    scenarios = set()
    for key, groups in lines.items():
        label = ", ".join(f"{v.split('/')[-1]} = {k}" for v, k in zip(line_vars, key)) or None
        scenarios |= draw_line(ax, label, groups, x_of)
    if not numeric:
        ax.set_xticks(range(len(categories)), categories)
    elif x_var and x_var.split("/")[-1] == "Diameter" and rows:
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):  # plain numbers, not powers of ten, on the short decades
            axis.set_major_formatter(FuncFormatter(lambda v, _: "%g" % v))
            axis.set_minor_formatter(FuncFormatter(lambda v, _: "%g" % v))
    ax.set_xlabel(x_var or "variant")
    ax.set_ylabel(QUANTITY[1])
    title = f"sweep: {len(rows)} variants ok" + (f", {n_invalid} not valid (left out)" if n_invalid else "")
    if seeds and x_var not in seeds:
        title += "\nmean +- sample std over " + ", ".join(seeds)
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3, which="both")
    handles = [Line2D([], [], ls="none", color="k", marker=SCENARIO_MARKERS.get(s, OTHER_MARKER),
                      label="scenario " + s) for s in sorted(scenarios) if s]
    if len(lines) > 1 or handles:
        ax.legend(handles=ax.get_legend_handles_labels()[0] + handles, fontsize="small")
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
