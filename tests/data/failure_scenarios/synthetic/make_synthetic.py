#!/usr/bin/env python3
"""Write the hand-made event sets of this folder (events.csv + summary.json each).

2D disk, D = 50 mm (R = 25 mm), y = load axis.  Each break is preceded by a
softening onset at the same place 200 steps earlier.  The load rises linearly to
P_peak = 30 kN at the peak step and falls by 80 % to the last event.
Run: python3 make_synthetic.py  (from anywhere; writes next to this file)
"""
import json
import os

R = 0.025
D50 = 1.33e-3  # mean particle diameter the sets are drawn for (the default packing's): breaks of one
               # crack lie within the classifier's link distance 1.5 d50 of each other
DT = 5e-8
SPEED = 0.0125
PEAK_LOAD = 30000.0
HEADER = ("step,time_s,type,x_m,y_m,nx,ny,bond_radius_m,id_a,id_b,"
          "platen_displacement_m,load_N")


def centre_out(step0, step1, y_from, y_to, n, x=0.0004):
    """Breaks along the load axis from y_from to y_to (in units of R), at least n and at most
    0.8 d50 apart along the axis (with the +-x zigzag: within 1.5 d50 of the next one)."""
    n = max(n, int(abs(y_to - y_from) * R / (0.8 * D50)) + 2)
    return [(step0 + (step1 - step0) * i // max(n - 1, 1),
             x * (-1) ** i, R * (y_from + (y_to - y_from) * i / max(n - 1, 1)))
            for i in range(n)]


def crush(step0, step1, side, n):
    """n breaks scattered within 0.15 R of the contact point (0, side R), neighbours within 1.5 d50."""
    return [(step0 + (step1 - step0) * i // max(n - 1, 1),
             0.7 * D50 * ((i % 3) - 1), side * (R - 0.5 * D50 - 0.7 * D50 * (i % 4)))
            for i in range(n)]


SETS = {
    # label, peak step, span step, breaks
    "syn_centre_split": ("I", 100000, 104000,
                         centre_out(92000, 104000, 0.0, 0.95, 12)
                         + centre_out(92500, 104000, -0.05, -0.95, 12)),
    "syn_platen_split": ("II", 100000, 104000,
                         crush(60000, 90000, 1, 8) + crush(62000, 90000, -1, 8)
                         + centre_out(91000, 104000, 0.8, 0.02, 12)
                         + centre_out(91500, 104000, -0.8, -0.02, 12)),
    "syn_early_crush_then_centre": ("I", 100000, 104000,
                                    crush(40000, 60000, 1, 6)
                                    + centre_out(93000, 104000, 0.0, 0.8, 12)
                                    + centre_out(93500, 104000, -0.05, -0.95, 12)),
    "syn_platen_and_centre_together": ("mixed", 100000, 104000,
                                       centre_out(92000, 104000, 0.9, 0.5, 8)
                                       + centre_out(92000, 104000, 0.0, 0.45, 8)
                                       + centre_out(92000, 104000, -0.05, -0.95, 12)),
    "syn_no_macro_crack": ("none", 100000, -1,
                           crush(60000, 100000, 1, 4)
                           + [(80000, 0.012, 0.003), (90000, -0.010, -0.006)]),
}


def load_at(step, peak, last):
    if step <= peak:
        return PEAK_LOAD * step / peak
    return PEAK_LOAD * (1.0 - 0.8 * (step - peak) / max(last - peak, 1))


def write(name, peak, span, breaks):
    folder = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    os.makedirs(folder, exist_ok=True)
    last = max(b[0] for b in breaks)
    rows = []
    for i, (step, x, y) in enumerate(breaks):
        for s, kind in ((step - 200, "soft_onset"), (step, "break_tensile")):
            rows.append((s, kind, x, y, 2 * i, 2 * i + 1))
    rows.sort()
    with open(os.path.join(folder, "events.csv"), "w") as f:
        f.write(HEADER + "\n")
        for s, kind, x, y, a, b in rows:
            f.write(f"{s},{s * DT:.9g},{kind},{x:.9g},{y:.9g},1,0,0.0005,{a},{b},"
                    f"{s * DT * SPEED:.9g},{load_at(s, peak, last):.6g}\n")
    summary = {"scene": "brazilian", "dimension": 2, "platens": "rigid flat",
               "synthetic": True, "diameter_m": 2 * R, "thickness_m": 0.025,
               "time_step_s": DT, "steps": last + 1, "peak_step": peak,
               "peak_load_N": PEAK_LOAD, "crack_span_step": span, "d50_m": D50,
               "failure_step": span, "failed": span > 0}
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    for name, (label, peak, span, breaks) in SETS.items():
        write(name, peak, span, breaks)
        print(name, label)
