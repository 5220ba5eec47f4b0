#!/usr/bin/env python3
"""Plots of a Carneiro Brazilian-test output directory (PNG, into DIR/plots/):

  load_displacement.png  load of each platen and nominal stress 2P/(pi D t) against the
                         platen-to-platen displacement, with bond counts by state
  crack_map.png          bond events at their contact points, coloured by type
                         (softening onset, tensile break, shear break) and by time
  energy.png             energy budget: boundary work, stored, kinetic, dissipated terms

usage: plot_results.py OUTPUT_DIR
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows]


def main(directory):
    stats = read_csv(os.path.join(directory, "statistics.csv"))
    events = read_csv(os.path.join(directory, "events.csv"))
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    out = os.path.join(directory, "plots")
    os.makedirs(out, exist_ok=True)
    title = "%dD, D = %g mm, %d particles: sigma_B = %.2f MPa, scenario %s" % (
        summary["dimension"], 1e3 * summary["diameter_m"], summary["n_particles"],
        summary["nominal_strength_Pa"] / 1e6, summary.get("failure_scenario", "?"))

    # load-displacement
    disp = [1e6 * d for d in column(stats, "platen_displacement_m")]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(disp, [p / 1e3 for p in column(stats, "load_top_N")], label="top platen")
    ax.plot(disp, [p / 1e3 for p in column(stats, "load_bottom_N")], "--", label="bottom platen")
    ax.set_xlabel("platen displacement (um)")
    ax.set_ylabel("load P (kN)")
    sec = ax.secondary_yaxis("right", functions=(
        lambda p: 2e3 * p / (3.141592653589793 * summary["diameter_m"] * summary["thickness_m"]) / 1e6,
        lambda s: s * 1e6 * 3.141592653589793 * summary["diameter_m"] * summary["thickness_m"] / 2e3))
    sec.set_ylabel("2P/(pi D t) (MPa)")
    ax2 = ax.twinx()
    ax2.plot(disp, column(stats, "bonds_softening"), ":", color="tab:orange", label="softening bonds")
    ax2.plot(disp, column(stats, "bonds_broken"), ":", color="tab:red", label="broken bonds")
    ax2.set_yticks([])
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper left")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "load_displacement.png"), dpi=120)
    plt.close(fig)

    # crack map
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
    radius = 0.5e3 * summary["diameter_m"]
    for ax in axes:
        ax.add_patch(plt.Circle((0, 0), radius, fill=False, color="grey"))
        ax.set_aspect("equal")
        ax.set_xlim(-1.1 * radius, 1.1 * radius)
        ax.set_ylim(-1.1 * radius, 1.1 * radius)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y, load axis (mm)")
    styles = {"soft_onset": ("tab:orange", "softening onset", 4),
              "break_tensile": ("tab:red", "tensile break", 10),
              "break_shear": ("tab:blue", "shear break", 10)}
    for kind, (colour, label, size) in styles.items():
        sel = [e for e in events if e["type"] == kind]
        axes[0].scatter([1e3 * float(e["x_m"]) for e in sel], [1e3 * float(e["y_m"]) for e in sel],
                        s=size, c=colour, label="%s (%d)" % (label, len(sel)))
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title("bond events by type", fontsize=9)
    breaks = [e for e in events if e["type"] != "soft_onset"]
    if breaks:
        sc = axes[1].scatter([1e3 * float(e["x_m"]) for e in breaks], [1e3 * float(e["y_m"]) for e in breaks],
                             s=10, c=[1e3 * float(e["time_s"]) for e in breaks], cmap="viridis")
        fig.colorbar(sc, ax=axes[1], label="time (ms)")
    axes[1].set_title("breaks by time", fontsize=9)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_map.png"), dpi=120)
    plt.close(fig)

    # energy budget
    t = [1e3 * x for x in column(stats, "time_s")]
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, label in [("boundary_work_J", "work of the platens"), ("stored_J", "stored (contacts + bonds)"),
                        ("kinetic_J", "kinetic"), ("dissipated_local_damping_J", "local damping"),
                        ("dissipated_friction_J", "friction"), ("dissipated_bond_damage_J", "bond damage")]:
        if name in stats[0]:
            ax.plot(t, column(stats, name), label=label)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("energy (J)")
    ax.legend()
    ax.set_title(title + ", balance error %.2g" % summary["energy_balance_error"], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=120)
    plt.close(fig)
    print("plots written to %s/" % out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
