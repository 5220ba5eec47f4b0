#!/usr/bin/env python3
"""How much of a Brazilian disk lies near a bond event (issue 14, first step).

usage: damage_extent.py RUN_DIR [--radius-diameters 2] [--cells-per-diameter 16]
                        [--mean-diameter M] [--json FILE] [--png FILE]
                        [--csv FILE [--csv-header]] [--label NAME]

Reads the output directory of a finished Brazilian run (summary.json, statistics.csv,
events.csv, parameters.prm; python3 standard library only, --png needs matplotlib) and
prints the area fraction of the disk that lies within r = 2 d̄ (--radius-diameters) of a
bond event, i.e. of the union of the discs of radius r around the events' contact points,
clipped to the disk. The DEM region of a hybrid disk must hold at least this area to keep
every bond that damages before the peak among particles (issue 14).

Windows and kinds of event (events.csv `type`: soft_onset, break_tensile, break_shear):
  before_peak   events with step <= the peak step          (the headline number: "any")
  after_peak    events with step >  the peak step, to the end of the run
  whole_run     every event
each for "any" (all three types), "breaks" (break_tensile + break_shear) and "soft_onsets".

The peak. P_f = summary.json `peak_load_N` (the maximum before failure; README "The failure
load"). The step of P_f is summary.json `peak_step` when the scene wrote it (runs since
2026-12-18); for older outputs this script takes it as
  1. the first event whose `load_N` (the load of the step it happened in) equals P_f to
     1e-9 relative (events.csv has 10 significant digits), if there is one; otherwise
  2. the first statistics.csv row (every `Output/Statistics interval` steps) whose load_N is
     the largest of the rows up to `failure_step` (all rows if no failure was declared).
In case 2 the true peak step lies between the neighbouring rows; the events in that window
are reported (`events_in_peak_window`) together with the fraction counting all of them as
pre-peak (`before_peak_upper`), so the sensitivity to this choice is visible.

Mean particle diameter d̄ (no radii are written by the Brazilian scene): from the packing's
solid fraction, which summary.json gives as `packing_porosity` of the disk (cylinder):
  2D: sum(pi r_i^2) = (1 - porosity) A,  A = pi D^2/4   ->  d_rms = sqrt(4 (1-porosity) A / (pi N))
  3D: sum(4/3 pi r_i^3) = (1 - porosity) A t            ->  d_3 = 2 (3 (1-porosity) A t / (4 pi N))^(1/3)
and, for a generated packing (Packing/Source = generate: radii uniform in [R_min, rho R_min],
all scaled alike by the servo of dem/packing.cc), d̄ = d_rms E[r]/sqrt(E[r^2]) (2D) or
d_3 E[r]/E[r^3]^(1/3) (3D), with rho = Packing/Radius ratio from parameters.prm (2D, rho = 1.66:
a factor 0.9899). For a packing read from a file, d_rms (d_3) is used and said so.
--mean-diameter M (metres) overrides both.

3D runs (cylinders, axis z): events are projected onto the x-y plane and the fraction is of the
disk's area: the DEM region of the 3D hybrid is an extrusion through the thickness
(README "Hybrid disk"), so a column that holds one event must be DEM throughout.

The grid. Square cells of h = d̄ / --cells-per-diameter (default 16) over the disk; a cell
belongs to a set when its centre does (disk: |c| <= R; covered: within r of an event and in
the disk). The fraction is covered cells / disk cells. A cell can be misclassified only if the
set's boundary crosses it, so it lies within h sqrt(2) of the boundary: the area error is at
most 2 sqrt(2) h L for a boundary of length L. The script bounds L by the cells' own boundary
length (edges between a covered and an uncovered cell, times h: the Manhattan length, which is
>= the Euclidean one for these curves) and reports
  error_bound = (dA_covered + f dA_disk) / (A_disk - dA_disk),  dA = 2 sqrt(2) h L,
a worst case: the errors of the boundary cells cancel on average, and the typical error is two
orders of magnitude smaller; `error_estimate` = |f(h) - f(2h)| shows it.

Also reported: `band_fraction` (the area of the smallest band |x| <= a along the loaded
diameter that holds every pre-peak disc, the shape of `DEM region/Shape = band` without its
crushed zones and overlap), the fraction before the peak for r = 1, 2, 3, 5 d̄ (`by_radius`),
and `particles_equivalent` = fraction * N; `growing_region_mean_fraction` {"2", "5"} {"to_peak",
"whole_run"}: the step-averaged fraction of a region that holds, at each step, the discs of
r = 2 d̄ (5 d̄: 2 d̄ plus an overlap of 3 d̄) around the events so far and never shrinks, over
steps [0, peak] and [0, end of the run] — a growing DEM region costs about this fraction of the
all-particle DEM work (the bound on the CPU gain of a region grown exactly as needed, before the
cost of the initial region, the FE far field and the constraints); `growing_band_mean_fraction`:
the same for a band |x| <= max |x_event| + r grown with the events (band_area_fraction closed form). The output is a JSON (--json), one human-readable
line on stdout, optionally a CSV row (--csv, appending; --csv-header writes the header first)
and a PNG of the disk, the events and the covered area (--png).
"""
import argparse
import csv
import json
import math
import os
import sys

KINDS = {
    "any": ("soft_onset", "break_tensile", "break_shear"),
    "breaks": ("break_tensile", "break_shear"),
    "soft_onsets": ("soft_onset",),
}


def read_prm(path):
    """Section/Entry -> value from a parameters.prm (nested subsections joined by '/')."""
    values, stack = {}, []
    if not os.path.exists(path):
        return values
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("subsection "):
                stack.append(line[len("subsection "):].strip())
            elif line == "end":
                if stack:
                    stack.pop()
            elif line.startswith("set ") and "=" in line:
                key, value = line[4:].split("=", 1)
                values["/".join(stack + [key.strip()])] = value.strip()
    return values


def mean_diameter(summary, prm, dim):
    """(d̄, d_moment, how) from the porosity of the packing; see the module docstring."""
    D = summary["diameter_m"]
    N = summary["n_particles"]
    phi = summary["packing_porosity"]
    area = math.pi * D * D / 4.
    if dim == 2:
        d_moment = math.sqrt(4. * (1. - phi) * area / (math.pi * N))
    else:
        t = summary["thickness_m"]
        d_moment = 2. * (3. * (1. - phi) * area * t / (4. * math.pi * N)) ** (1. / 3.)
    source = prm.get("Packing/Source", "generate")
    rho = float(prm.get("Packing/Radius ratio", "1"))
    if source == "generate":
        # radii uniform in [a, rho a]: E[r^k] = a^k (rho^(k+1) - 1) / ((k+1)(rho - 1))
        def moment(k):
            return (rho ** (k + 1) - 1.) / ((k + 1) * (rho - 1.)) if rho > 1. else 1.

        factor = moment(1) / moment(dim) ** (1. / dim)
        how = ("from packing_porosity, radii uniform with ratio %g (generated packing): "
               "d_%s x %.4f" % (rho, "rms" if dim == 2 else "3", factor))
        return d_moment * factor, d_moment, how
    return d_moment, d_moment, "from packing_porosity (%s packing): the %s diameter" % (
        source, "rms" if dim == 2 else "cube-mean")


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def peak_step(summary, stats, events):
    """(step, how, window (lo, hi) of steps that may hold the true peak, exclusive)."""
    P = summary["peak_load_N"]
    if summary.get("peak_step") is not None:  # written by the scene since issue 13's session
        s = int(summary["peak_step"])
        return s, "summary.json peak_step (step %d)" % s, (s, s)
    for e in events:
        if abs(float(e["load_N"]) - P) <= 1e-9 * abs(P):
            s = int(e["step"])
            return s, "the first event at the load P_f (step %d)" % s, (s, s)
    fail = summary.get("failure_step", -1)
    fail = -1 if fail is None else int(fail)
    rows = [r for r in stats if fail < 0 or int(r["step"]) <= fail]
    if not rows:
        raise SystemExit("statistics.csv has no row before the failure step")
    best = max(float(r["load_N"]) for r in rows)
    k = next(i for i, r in enumerate(rows) if float(r["load_N"]) == best)
    s = int(rows[k]["step"])
    lo = int(stats[k - 1]["step"]) if k > 0 else 0
    hi = int(stats[k + 1]["step"]) if k + 1 < len(stats) else s
    return s, ("the statistics row of the largest load up to the failure step (step %d; "
               "the true peak lies in steps (%d, %d))" % (s, lo, hi)), (lo, hi)


class Grid:
    """Cell-centre grid over the disk of radius R centred at the origin."""

    def __init__(self, R, h):
        self.R, self.h = R, h
        self.n = int(math.ceil(2. * R / h))
        self.x0 = -0.5 * self.n * h  # the grid is centred on the disk
        self.disk_spans = []  # per row: [i0, i1) of the cells whose centres are in the disk
        self.n_disk = 0
        for j in range(self.n):
            y = self.x0 + (j + 0.5) * h
            i0, i1 = self.span(0., R, y)
            self.disk_spans.append((i0, i1))
            self.n_disk += i1 - i0

    def span(self, cx, r, y):
        """[i0, i1) of the cells in row y whose centres x satisfy |x - cx| <= sqrt(r^2 - y^2)."""
        if abs(y) > r:
            return 0, 0
        w = math.sqrt(r * r - y * y)
        # centre x_i = x0 + (i + 0.5) h in [cx - w, cx + w]
        i0 = max(0, int(math.ceil((cx - w - self.x0) / self.h - 0.5)))
        i1 = min(self.n, int(math.floor((cx + w - self.x0) / self.h - 0.5)) + 1)
        return i0, max(i0, i1)

    def cover(self, points, r):
        """The mask (one bytearray per row) of disk cells within r of any point."""
        rows = [bytearray(self.n) for _ in range(self.n)]
        for (px, py) in points:
            j0 = max(0, int(math.floor((py - r - self.x0) / self.h - 0.5)))
            j1 = min(self.n - 1, int(math.ceil((py + r - self.x0) / self.h - 0.5)))
            for j in range(j0, j1 + 1):
                y = self.x0 + (j + 0.5) * self.h
                i0, i1 = self.span(px, r, y - py)
                d0, d1 = self.disk_spans[j]
                i0, i1 = max(i0, d0), min(i1, d1)
                if i1 > i0:
                    rows[j][i0:i1] = b"\x01" * (i1 - i0)
        return rows

    def growth(self, events, r, t_end):
        """Mean over steps [0, t_end) of the covered fraction of the events so far (a region that
        only grows): events is a list of (step, x, y) sorted by step."""
        rows = [bytearray(self.n) for _ in range(self.n)]
        covered, integral, last = 0, 0., 0
        for (step, px, py) in events:
            if step >= t_end:
                break
            integral += covered * (step - last)
            last = step
            j0 = max(0, int(math.floor((py - r - self.x0) / self.h - 0.5)))
            j1 = min(self.n - 1, int(math.ceil((py + r - self.x0) / self.h - 0.5)))
            for j in range(j0, j1 + 1):
                y = self.x0 + (j + 0.5) * self.h
                i0, i1 = self.span(px, r, y - py)
                d0, d1 = self.disk_spans[j]
                i0, i1 = max(i0, d0), min(i1, d1)
                if i1 > i0:
                    covered += rows[j].count(0, i0, i1)
                    rows[j][i0:i1] = b"\x01" * (i1 - i0)
        integral += covered * (t_end - last)
        return integral / (t_end * self.n_disk) if t_end > 0 else 0.

    def measure(self, rows):
        """(covered cells, Manhattan boundary length of the covered set in cell edges)."""
        covered = sum(row.count(1) for row in rows)
        edges = 0
        prev = 0
        for row in rows:
            v = int.from_bytes(bytes(row), "big")  # one byte (0 or 1) per cell
            edges += bin(v ^ (v >> 8)).count("1") + (row[-1] if row else 0)  # within the row
            edges += bin(v ^ prev).count("1")  # against the row below
            prev = v
        edges += bin(prev).count("1")  # the top row against the outside
        return covered, edges


def fraction(grid, points, r):
    """(fraction, error bound) of the disk within r of the points."""
    if not points:
        return 0., 0.
    covered, edges = grid.measure(grid.cover(points, r))
    h = grid.h
    f = covered / grid.n_disk
    area_disk = grid.n_disk * h * h
    dA_cov = 2. * math.sqrt(2.) * h * edges * h
    dA_disk = 2. * math.sqrt(2.) * h * 2. * math.pi * grid.R
    return f, (dA_cov + f * dA_disk) / (area_disk - dA_disk)


def band_area_fraction(R, a):
    """Area fraction of the disk of radius R with |x| <= a (closed form)."""
    a = min(max(a, 0.), R)
    return 2. * (a * math.sqrt(R * R - a * a) + R * R * math.asin(a / R)) / (math.pi * R * R)


def band_growth(R, events, r, t_end):
    """Mean over steps [0, t_end) of the area fraction of the band |x| <= max |x_event| + r of the
    events so far (0 before the first): a band-shaped region grown with the damage."""
    integral, last, f, a = 0., 0, 0., -1.
    for (step, px, _) in events:
        if step >= t_end:
            break
        integral += f * (step - last)
        last = step
        if abs(px) + r > a:
            a = abs(px) + r
            f = band_area_fraction(R, a)
    integral += f * (t_end - last)
    return integral / t_end if t_end > 0 else 0.


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--radius-diameters", type=float, default=2.)
    ap.add_argument("--cells-per-diameter", type=float, default=16.)
    ap.add_argument("--mean-diameter", type=float, default=None)
    ap.add_argument("--json")
    ap.add_argument("--png")
    ap.add_argument("--csv")
    ap.add_argument("--csv-header", action="store_true")
    ap.add_argument("--label", default=None)
    args = ap.parse_args()

    d = args.run_dir
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    prm = read_prm(os.path.join(d, "parameters.prm"))
    dim = int(summary.get("dimension", 2))
    stats = read_rows(os.path.join(d, "statistics.csv"))
    events = read_rows(os.path.join(d, "events.csv"))
    for e in events:
        if e["type"] not in KINDS["any"]:
            raise SystemExit("events.csv: unknown event type '%s'" % e["type"])

    if args.mean_diameter:
        dbar, d_moment, how_d = args.mean_diameter, None, "given (--mean-diameter)"
    else:
        dbar, d_moment, how_d = mean_diameter(summary, prm, dim)
    D = summary["diameter_m"]
    R = 0.5 * D
    r = args.radius_diameters * dbar
    step_p, how_p, (lo, hi) = peak_step(summary, stats, events)

    def pts(select):
        return [(float(e["x_m"]), float(e["y_m"])) for e in events if select(e)]

    windows = {
        "before_peak": lambda e: int(e["step"]) <= step_p,
        "after_peak": lambda e: int(e["step"]) > step_p,
        "whole_run": lambda e: True,
    }
    grid = Grid(R, dbar / args.cells_per_diameter)
    coarse = Grid(R, 2. * dbar / args.cells_per_diameter)
    out = {
        "run_dir": os.path.abspath(d),
        "label": args.label,
        "dimension": dim,
        "diameter_m": D,
        "thickness_m": summary.get("thickness_m"),
        "n_particles": summary["n_particles"],
        "seed": int(prm["Packing/Seed"]) if "Packing/Seed" in prm else None,
        "mean_diameter_m": dbar,
        "moment_diameter_m": d_moment,
        "mean_diameter_rule": how_d,
        "diameter_over_mean_diameter": D / dbar,
        "radius_m": r,
        "radius_over_mean_diameter": args.radius_diameters,
        "grid_spacing_m": grid.h,
        "grid_cells_in_disk": grid.n_disk,
        "peak_load_N": summary["peak_load_N"],
        "failure_step": summary.get("failure_step"),
        "steps": summary.get("steps"),
        "peak_step": step_p,
        "peak_step_rule": how_p,
        "failure_scenario": summary.get("failure_scenario"),
        "projected_onto_xy": dim == 3,
        "events": {},
        "fraction": {},
        "error_bound": {},
        "error_estimate": {},
    }
    for w, in_w in windows.items():
        for k, types in KINDS.items():
            p = pts(lambda e: in_w(e) and e["type"] in types)
            f, bound = fraction(grid, p, r)
            f2, _ = fraction(coarse, p, r)
            key = w + "/" + k
            out["events"][key] = len(p)
            out["fraction"][key] = f
            out["error_bound"][key] = bound
            out["error_estimate"][key] = abs(f - f2)
    window = [e for e in events if lo < int(e["step"]) < hi and int(e["step"]) > step_p]
    out["events_in_peak_window"] = len(window)
    out["before_peak_upper"] = fraction(grid, pts(lambda e: int(e["step"]) < hi), r)[0] if window else \
        out["fraction"]["before_peak/any"]
    pre = pts(windows["before_peak"])
    out["by_radius"] = {("%g" % m): fraction(grid, pre, m * dbar)[0] for m in (1, 2, 3, 5)}
    out["band_half_width_m"] = max((abs(x) for x, _ in pre), default=-r) + r if pre else 0.
    out["band_fraction"] = band_area_fraction(R, out["band_half_width_m"]) if pre else 0.
    timed = sorted((int(e["step"]), float(e["x_m"]), float(e["y_m"])) for e in events)
    n_steps = int(summary.get("steps") or 0) or (timed[-1][0] if timed else 0)
    out["growing_region_mean_fraction"] = {
        ("%g" % m): {"to_peak": grid.growth(timed, m * dbar, step_p + 1),
                     "whole_run": grid.growth(timed, m * dbar, max(n_steps, step_p + 1))} for m in (2, 5)}
    out["growing_band_mean_fraction"] = {
        ("%g" % m): {"to_peak": band_growth(R, timed, m * dbar, step_p + 1),
                     "whole_run": band_growth(R, timed, m * dbar, max(n_steps, step_p + 1))} for m in (2, 5)}
    out["particles_equivalent"] = out["fraction"]["before_peak/any"] * summary["n_particles"]

    F = out["fraction"]
    B = out["error_bound"]
    print("%s: D = %.1f d̄ (d̄ = %.4g mm), N = %d, P_f = %.5g N at step %d: within %g d̄ of an event "
          "before the peak %.4f ± %.4f of the disk (breaks %.4f, soft onsets %.4f; %d events), "
          "after the peak %.4f, whole run %.4f; band |x| <= %.2f d̄: %.4f"
          % (args.label or d, D / dbar, dbar * 1e3, summary["n_particles"], summary["peak_load_N"], step_p,
             args.radius_diameters, F["before_peak/any"], B["before_peak/any"], F["before_peak/breaks"],
             F["before_peak/soft_onsets"], out["events"]["before_peak/any"], F["after_peak/any"],
             F["whole_run/any"], out["band_half_width_m"] / dbar, out["band_fraction"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")
    if args.csv:
        cols = ["label", "D_over_dbar", "seed", "n_particles", "peak_load_N", "scenario", "events_before_peak",
                "before_any", "before_breaks", "before_soft", "error_bound", "after_any", "whole_any",
                "band_fraction", "peak_window_events", "before_any_upper", "before_any_5dbar",
                "growing_mean_2dbar_run", "growing_mean_5dbar_run", "growing_band_2dbar_run",
                "growing_band_5dbar_run"]
        vals = [args.label or d, "%.2f" % (D / dbar), out["seed"], out["n_particles"], "%.6g" % out["peak_load_N"],
                out["failure_scenario"], out["events"]["before_peak/any"], "%.4f" % F["before_peak/any"],
                "%.4f" % F["before_peak/breaks"], "%.4f" % F["before_peak/soft_onsets"],
                "%.4f" % B["before_peak/any"], "%.4f" % F["after_peak/any"], "%.4f" % F["whole_run/any"],
                "%.4f" % out["band_fraction"], out["events_in_peak_window"], "%.4f" % out["before_peak_upper"],
                "%.4f" % out["by_radius"]["5"], "%.4f" % out["growing_region_mean_fraction"]["2"]["whole_run"],
                "%.4f" % out["growing_region_mean_fraction"]["5"]["whole_run"],
                "%.4f" % out["growing_band_mean_fraction"]["2"]["whole_run"],
                "%.4f" % out["growing_band_mean_fraction"]["5"]["whole_run"]]
        with open(args.csv, "w" if args.csv_header else "a", newline="") as f:
            w = csv.writer(f)
            if args.csv_header:
                w.writerow(cols)
            w.writerow(vals)
    if args.png:
        try:
            draw(args.png, grid, events, step_p, r, out)
        except ImportError as e:
            print("no PNG (%s): run the script with a python3 that has matplotlib, e.g. /usr/bin/python3" % e)


def draw(path, grid, events, step_p, r, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = 1e3  # mm
    pre = [(float(e["x_m"]), float(e["y_m"])) for e in events if int(e["step"]) <= step_p]
    rows = grid.cover(pre, r)
    img = [[1. if v else float("nan") for v in row] for row in rows]
    ext = [s * grid.x0, -s * grid.x0, s * grid.x0, -s * grid.x0]
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    ax.imshow(img, origin="lower", extent=ext, cmap="Oranges", vmin=0., vmax=2., interpolation="nearest")
    ax.add_patch(plt.Circle((0, 0), s * grid.R, fill=False, color="k", lw=1))
    style = {"soft_onset": ("o", "tab:blue"), "break_tensile": ("x", "tab:red"), "break_shear": ("+", "tab:purple")}
    for t, (m, c) in style.items():
        for before, alpha in ((True, 1.), (False, 0.25)):
            p = [(float(e["x_m"]), float(e["y_m"])) for e in events
                 if e["type"] == t and (int(e["step"]) <= step_p) == before]
            if p:
                ax.plot([s * x for x, _ in p], [s * y for _, y in p], m, color=c, ms=2.5, alpha=alpha,
                        label="%s %s the peak (%d)" % (t, "before" if before else "after", len(p)))
    a = s * out["band_half_width_m"]
    if out["band_fraction"] > 0.:
        for x in (-a, a):
            ax.axvline(x, color="gray", ls="--", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm; loading axis)")
    ax.set_title("%s: within %g d̄ of a pre-peak event: %.3f of the disk\n(band |x| ≤ %.1f mm: %.3f)"
                 % (out["label"] or "", out["radius_over_mean_diameter"], out["fraction"]["before_peak/any"], a,
                    out["band_fraction"]), fontsize=9)
    ax.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
