#!/usr/bin/env python3
"""tests/benchmarks/damage_extent.py on synthetic run outputs with closed-form answers.

usage: damage_extent_test.py SOURCE_DIR WORK_DIR

Each case writes a run directory (summary.json, parameters.prm, statistics.csv, events.csv in
the columns of the Brazilian scene), runs the script and compares its fractions with the exact
area fractions of discs of radius 2 d̄ clipped to the disk:
- one pre-peak event at the centre of a disk of radius R = 10 d̄: (2 d̄)^2 / R^2 = 0.04, and a
  post-peak event elsewhere that must not count before the peak (it does after it);
- two far-apart pre-peak events, a break and a soft onset: 0.08 in all, 0.04 of each kind;
- an event 9 d̄ from the centre: the circle-circle intersection (lens) over the disk area;
- the peak from statistics.csv when no event has the load P_f: the largest row up to
  failure_step (a larger row after it, a reloading of the split halves, is ignored);
- the peak pinned by an event at the load P_f between two statistics rows;
- 3D: events at one (x, y) and different z count once (projection onto the x-y plane);
- the step-averaged fraction of a region grown with the events (centre case: an event at step
  300 of 1000 covers 0.04 for 700 steps, the second at step 700 0.04 for 300 more), and of a band grown with them (|x| <= 2 d̄ from step 300, 7 d̄ from step 700);
- d̄ from the porosity: 2D rms diameter of a text packing, the uniform-radius factor of a
  generated one, the 3D cube-mean diameter.
The tolerance is the script's own worst-case grid bound (2 sqrt(2) h L over the area, with
h = d̄/64 here), which the test checks is below 10 % of each exact value: using d̄ instead of
2 d̄ (a quarter of the area) or counting a post-peak event (twice the area) fails every case.
"""
import json
import math
import os
import subprocess
import sys

src, work = sys.argv[1:3]
script = os.path.join(src, "tests", "benchmarks", "damage_extent.py")
os.makedirs(work, exist_ok=True)

DBAR = 1e-3  # m
D = 20 * DBAR
R = D / 2
PHI = 0.2
failures = []


def check(name, got, want, tol):
    ok = abs(got - want) <= tol
    print("%-44s %.6f (exact %.6f, |error| %.2e, bound %.2e) %s" % (name, got, want, abs(got - want), tol,
                                                                    "ok" if ok else "FAIL"))
    if not ok:
        failures.append(name)


def lens(d, r, Rd):
    """Area of the intersection of circles of radii r and Rd with centres d apart."""
    if d <= abs(Rd - r):
        return math.pi * min(r, Rd) ** 2
    a = r * r * math.acos((d * d + r * r - Rd * Rd) / (2 * d * r))
    b = Rd * Rd * math.acos((d * d + Rd * Rd - r * r) / (2 * d * Rd))
    c = 0.5 * math.sqrt((-d + r + Rd) * (d + r - Rd) * (d - r + Rd) * (d + r + Rd))
    return a + b - c


def write_run(name, events, stats, peak_load, failure_step=-1, dim=2, n=None, source="text", ratio=1.66, t=0.01,
              peak_step=None):
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    if n is None:
        n = round((1 - PHI) * D * D / DBAR ** 2) if dim == 2 else round(1.5 * (1 - PHI) * D * D * t / DBAR ** 3)
    summary = {"scene": "brazilian", "dimension": dim, "diameter_m": D, "thickness_m": t, "n_particles": n,
               "packing_porosity": PHI, "peak_load_N": peak_load, "failure_step": failure_step,
               "steps": stats[-1][0], "failure_scenario": "II"}
    if peak_step is not None:
        summary["peak_step"] = peak_step
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(d, "parameters.prm"), "w") as f:
        f.write("set Dimension = %d\nsubsection Packing\n  set Source = %s\n  set Radius ratio = %g\n"
                "  set Seed = 7\nend\n" % (dim, source, ratio))
    with open(os.path.join(d, "statistics.csv"), "w") as f:
        f.write("step,time_s,platen_displacement_m,load_N,bonds_broken\n")
        for step, load in stats:
            f.write("%d,%.10g,0,%.10g,0\n" % (step, step * 1e-8, load))
    with open(os.path.join(d, "events.csv"), "w") as f:
        cols = ["step", "time_s", "type", "x_m", "y_m"] + (["z_m"] if dim == 3 else []) + \
               ["nx", "ny"] + (["nz"] if dim == 3 else []) + ["bond_radius_m", "id_a", "id_b",
                                                               "platen_displacement_m", "load_N"]
        f.write(",".join(cols) + "\n")
        for e in events:
            step, kind, x, y = e[:4]
            z = e[4] if dim == 3 else None
            load = e[5] if len(e) > 5 else 1.
            row = [str(step), "%.10g" % (step * 1e-8), kind, "%.10g" % x, "%.10g" % y] + \
                  (["%.10g" % z] if dim == 3 else []) + ["1", "0"] + (["0"] if dim == 3 else []) + \
                  ["1e-4", "1", "2", "0", "%.10g" % load]
            f.write(",".join(row) + "\n")
    out = os.path.join(d, "damage_extent.json")
    subprocess.run([sys.executable, script, d, "--cells-per-diameter", "64", "--json", out], check=True)
    with open(out) as f:
        return json.load(f)


def rising(peak_step, peak, last=1000, every=100):
    """Statistics rows: the load rises linearly to peak at peak_step, then falls."""
    return [(s, peak * (s / peak_step if s <= peak_step else max(0., 1 - (s - peak_step) / peak_step)))
            for s in range(0, last + 1, every)]


disk = math.pi * R * R
one = math.pi * (2 * DBAR) ** 2 / disk  # = 0.04


def tol_of(res, key):
    b = res["error_bound"][key]
    if not 0 < b < 0.1 * max(res["fraction"][key], 1e-300):
        failures.append("bound of " + key)
        print("bound %.3g of %s is not below 10 %% of %.4g" % (b, key, res["fraction"][key]))
    return b


# 1. one event at the centre before the peak, one at (5, 0) d̄ after it
res = write_run("centre", [(300, "break_tensile", 0., 0.), (700, "break_tensile", 5 * DBAR, 0.)], rising(500, 1e4), 1e4)
check("centre: mean diameter (rms, text packing)", res["mean_diameter_m"], DBAR, 1e-12)
check("centre: peak step from statistics", res["peak_step"], 500, 0)
check("centre: before the peak", res["fraction"]["before_peak/any"], one, tol_of(res, "before_peak/any"))
check("centre: after the peak", res["fraction"]["after_peak/any"], one, tol_of(res, "after_peak/any"))
check("centre: whole run", res["fraction"]["whole_run/any"], 2 * one, tol_of(res, "whole_run/any"))
g = res["growing_region_mean_fraction"]["2"]
check("centre: growing region, mean to the peak", g["to_peak"], one * (501 - 300) / 501., tol_of(res, "before_peak/any"))
check("centre: growing region, mean over the run", g["whole_run"], one * (1000 - 300) / 1000. + one * 300 / 1000.,
      tol_of(res, "whole_run/any"))
gb = res["growing_band_mean_fraction"]["2"]
band2 = 2 * (2e-3 * math.sqrt(R * R - 4e-6) + R * R * math.asin(0.2)) / disk  # |x| <= 2 d̄
band7 = 2 * (7e-3 * math.sqrt(R * R - 49e-6) + R * R * math.asin(0.7)) / disk  # |x| <= 7 d̄
check("centre: growing band, mean over the run", gb["whole_run"], band2 * 0.4 + band7 * 0.3, 1e-12)
check("centre: soft onsets before the peak", res["fraction"]["before_peak/soft_onsets"], 0., 0.)

# 2. two far-apart events before the peak: a shear break and a soft onset
res = write_run("two", [(100, "break_shear", -5 * DBAR, 0.), (200, "soft_onset", 0., 5 * DBAR)], rising(500, 1e4), 1e4)
check("two: before the peak, any", res["fraction"]["before_peak/any"], 2 * one, tol_of(res, "before_peak/any"))
check("two: before the peak, breaks", res["fraction"]["before_peak/breaks"], one, tol_of(res, "before_peak/breaks"))
check("two: before the peak, soft onsets", res["fraction"]["before_peak/soft_onsets"], one,
      tol_of(res, "before_peak/soft_onsets"))
check("two: band |x| <= 7 d̄", res["band_fraction"],
      2 * (7e-3 * math.sqrt(R * R - 49e-6) + R * R * math.asin(0.7)) / disk, 1e-12)

# 3. an event near the rim: the disc of 2 d̄ clipped by the disk
res = write_run("rim", [(100, "break_tensile", 0., -9 * DBAR)], rising(500, 1e4), 1e4)
check("rim: lens over the disk", res["fraction"]["before_peak/any"], lens(9 * DBAR, 2 * DBAR, R) / disk,
      tol_of(res, "before_peak/any"))

# 4. the peak from statistics up to the failure step: the reloading at step 900 is not the peak
stats = rising(500, 1e4, 800) + [(900, 2e4), (1000, 5e3)]
res = write_run("failure_step", [(400, "soft_onset", 0., 0.), (600, "break_tensile", 5 * DBAR, 0.),
                                 (950, "break_tensile", -5 * DBAR, 0.)], stats, 1e4, failure_step=800)
check("failure step: peak step", res["peak_step"], 500, 0)
check("failure step: before the peak", res["fraction"]["before_peak/any"], one, tol_of(res, "before_peak/any"))
check("failure step: after the peak", res["fraction"]["after_peak/any"], 2 * one, tol_of(res, "after_peak/any"))

# 5. the peak pinned by an event at P_f between statistics rows 500 and 600
P = 1.0123456789e4
stats = [(s, P * s / 600. if s <= 500 else P * (1 - (s - 500) / 1000.)) for s in range(0, 1001, 100)]
res = write_run("event_peak", [(510, "break_tensile", 0., 0., 0., 0.99 * P), (523, "soft_onset", 0., 5 * DBAR, 0., P),
                               (530, "break_tensile", 0., -5 * DBAR, 0., 0.999 * P)], stats, P)
check("event peak: peak step", res["peak_step"], 523, 0)
check("event peak: before the peak", res["fraction"]["before_peak/any"], 2 * one, tol_of(res, "before_peak/any"))

# 6. 3D: two events on one vertical line count once; d̄ from the cube-mean diameter
res = write_run("3d", [(100, "break_tensile", 0., 0., -3e-3), (200, "break_tensile", 0., 0., 3e-3)],
                rising(500, 1e4), 1e4, dim=3)
check("3D: mean diameter (cube mean, text packing)", res["mean_diameter_m"], DBAR, 1e-12)
check("3D: projected onto x-y", res["fraction"]["before_peak/any"], one, tol_of(res, "before_peak/any"))

# 6b. the step the scene wrote wins over what statistics.csv suggests: the peak at step 450 (between
# rows) puts the event at step 480 after it, although the largest row is at step 500
res = write_run("summary_peak", [(400, "soft_onset", 0., 0.), (480, "break_tensile", 5 * DBAR, 0.)],
                rising(500, 1e4), 1e4, peak_step=450)
check("summary peak: peak step", res["peak_step"], 450, 0)
check("summary peak: before the peak", res["fraction"]["before_peak/any"], one, tol_of(res, "before_peak/any"))
check("summary peak: after the peak", res["fraction"]["after_peak/any"], one, tol_of(res, "after_peak/any"))

# 7. generated packing: d̄ = d_rms E[r] / sqrt(E[r^2]) for radii uniform with ratio 1.66
res = write_run("generated", [(100, "break_tensile", 0., 0.)], rising(500, 1e4), 1e4, source="generate")
rho = 1.66
check("generated: mean diameter", res["mean_diameter_m"],
      DBAR * (1 + rho) / 2 / math.sqrt((1 + rho + rho * rho) / 3), 1e-12)

if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
print("all cases agree with the closed forms within the grid bound")
