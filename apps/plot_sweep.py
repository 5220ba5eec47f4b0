#!/usr/bin/env python3
"""Plot of a carneiro sweep: nominal strength against the first variable, one
line per combination of the other variables (rows with status ok only).

usage: plot_sweep.py SWEEP.csv OUT.png N_VARIABLES
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main(csv_path, png_path, n_variables):
    with open(csv_path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [r for r in reader if r]
    variables = header[1:1 + n_variables]
    status = header.index("status")
    strength = header.index("nominal_strength_Pa")
    # runs that are not valid (summary.json "valid": stopped before failing, not quasi-static,
    # energy error) are left out and counted in the title
    valid = header.index("valid") if "valid" in header else None
    ok = [r for r in rows if r[status] == "ok" and as_number(r[strength]) is not None]
    rows = [r for r in ok if valid is None or r[valid] == "true"]
    n_invalid = len(ok) - len(rows)
    xs_all = [r[1] for r in rows]
    numeric = all(as_number(x) is not None for x in xs_all)
    categories = sorted(set(xs_all), key=xs_all.index)

    def x_of(text):
        return as_number(text) if numeric else categories.index(text)

    lines = {}
    for r in rows:
        key = tuple(r[2:1 + n_variables])
        lines.setdefault(key, []).append((x_of(r[1]), as_number(r[strength]) / 1e6))
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for key, points in lines.items():
        points.sort()
        label = ", ".join(f"{v.split('/')[-1]} = {k}" for v, k in zip(variables[1:], key)) or None
        ax.plot([p[0] for p in points], [p[1] for p in points], "o-", label=label)
    if not numeric:
        ax.set_xticks(range(len(categories)), categories)
    ax.set_xlabel(variables[0] if variables else "variant")
    ax.set_ylabel("nominal strength 2P/(pi D t) [MPa]")
    ax.set_title(f"sweep: {len(rows)} variants ok" + (f", {n_invalid} not valid (left out)" if n_invalid else ""))
    ax.grid(alpha=0.3)
    if len(lines) > 1:
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
