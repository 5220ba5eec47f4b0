#!/usr/bin/env python3
"""Plots of `carneiro calibrate` (apps/calibrate.h):

- OUT/convergence.png: each target (E, nu, UCS, UTS) against the evaluation, the mean over
  the seeds with error bars of +- the seed-to-seed sample standard deviation, the target as a
  line and its tolerance as a band; the stage of each evaluation as the marker;
- OUT/stress_strain.png: the stress-strain curves (axial_strain, axial_stress_Pa of
  statistics.csv) of the uniaxial-compression and direct-tension runs of the final evaluation,
  every seed, with the target UCS and UTS as lines and the target E as the slope of a line
  through the origin.

usage: plot_calibration.py OUT FINAL_EVALUATION_DIR
"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PROPERTIES = [("E", "E (GPa)", 1e-9), ("nu", "Poisson's ratio", 1.0), ("UCS", "UCS (MPa)", 1e-6),
              ("UTS", "UTS (MPa)", 1e-6)]
STAGE_MARKERS = {"rescale": "o", "corner": "^", "optimise": "s", "final": "D", "validation": "*"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def convergence(out, rows):
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, (key, label, scale) in zip(axes.flat, PROPERTIES):
        target = float(rows[0][key + "_target"]) * scale
        tol = float(rows[0][key + "_tolerance"])
        ax.axhspan(target * (1 - tol), target * (1 + tol), color="tab:green", alpha=0.2,
                   label="target ± tolerance")
        ax.axhline(target, color="tab:green")
        for stage, marker in STAGE_MARKERS.items():
            sel = [r for r in rows if r["stage"] == stage]
            if not sel:
                continue
            ax.errorbar([int(r["iteration"]) for r in sel], [float(r[key + "_mean"]) * scale for r in sel],
                        yerr=[float(r[key + "_scatter"]) * scale for r in sel], fmt=marker, capsize=3,
                        label=stage)
        ax.plot([int(r["iteration"]) for r in rows], [float(r[key + "_mean"]) * scale for r in rows], "k-",
                lw=0.5)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("evaluation")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("calibration: mean over the seeds (bars: ± seed-to-seed standard deviation)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "convergence.png"), dpi=110)
    plt.close(fig)


def stress_strain(out, final_dir, rows):
    ucs = float(rows[0]["UCS_target"])
    uts = float(rows[0]["UTS_target"])
    e_target = float(rows[0]["E_target"])
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, kind, target, title in ((a, "ucs", ucs, "uniaxial compression"), (b, "tension", uts, "direct tension")):
        emax = 0.0
        for run in sorted(glob.glob(os.path.join(final_dir, kind + "_seed_*"))):
            stats = os.path.join(run, "statistics.csv")
            if not os.path.exists(stats):
                continue
            series = read_csv(stats)
            eps = [float(r["axial_strain"]) for r in series]
            sig = [float(r["axial_stress_Pa"]) * 1e-6 for r in series]
            emax = max(emax, max(eps) if eps else 0.0)
            ax.plot(eps, sig, label=os.path.basename(run))
        ax.axhline(target * 1e-6, color="k", ls="--", label="target strength")
        if kind == "ucs" and emax > 0:
            e_end = min(emax, 1.2 * ucs / e_target)
            ax.plot([0, e_end], [0, e_target * e_end * 1e-6], "g:", label="target E")
        ax.set_xlabel("axial strain (platen)")
        ax.set_ylabel("axial stress (MPa)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stress_strain.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, final_dir = sys.argv[1], sys.argv[2]
    rows = read_csv(os.path.join(out, "history.csv"))
    if not rows:
        sys.exit("history.csv has no rows")
    convergence(out, rows)
    stress_strain(out, final_dir, rows)
    print("plots: " + os.path.join(out, "convergence.png") + ", " + os.path.join(out, "stress_strain.png"))


if __name__ == "__main__":
    main()
