#!/usr/bin/env python3
"""Crack pictures of a Brazilian run (2D and 3D), into DIR/plots/ (called by plot_results.py).

  crack_pattern.png   the crack pattern as PFC draws it: the particles of the last frame of
                      particles.pvd as circles of their radius, coloured by fragment (connected
                      components of at least FRAGMENT_MIN_PARTICLES particles of the intact +
                      softening bond network of the last frame of bonds.pvd; smaller clusters and
                      loose particles light grey), and every broken bond of events.csv as a segment
                      of its bond diameter 2 R_bar through its contact point, across the bond
                      (perpendicular to its normal), red tensile, blue dashed shear; contact point
                      and normal those of the bond's two particles in that last frame, as the
                      cells of cracks.pvd (so the segments stay between the particles drawn after
                      the disk opens; without VTU frames: the event's); 3D: the particles, contact
                      points and segments projected onto the loading plane x-y.
                      Hybrid runs (dem_region.csv) get a second panel: the DEM region's particles
                      (DEM only dark, the overlap shaded by the bridging weight alpha) under the
                      same segments.
  crack_rose.png      half rose diagrams (polar histograms over [0, 180) degrees, 10 degree bins) of
                      the crack orientation: the angle of the crack trace in the x-y plane (the
                      direction perpendicular to the event normal (nx, ny)) from the x axis, folded
                      to [0, 180); 90 degrees is a crack along the load axis y (3D: a normal along
                      z, whose trace is undefined, counts as 0). Tensile and shear
                      breaks (rows), before and after the failure load (columns: event step <=
                      summary.json peak_step, or later).
  crack_activity.png  cumulative breaks (tensile, shear, all) and softening onsets against the load of
                      the event and against the platen displacement, and the breaks (and onsets) per
                      displacement increment (1/50 of the run's last displacement): the acoustic-
                      emission analogue, with the crack-initiation load marked.
  crack_activity.json crack_initiation_load_N and its definition's parameters.

Crack-initiation load (first sustained departure of the break count): the load at the first
break (in step order) that is followed by at least k further breaks within a platen-displacement
window w after it (displacement of the later break - its displacement <= w), with
  w = INITIATION_WINDOW_FRACTION (5 %) of the platen displacement at the failure load, and
  k = max(INITIATION_MIN_FURTHER (3), ceil(2 * w / d_peak * n_prepeak)),
n_prepeak the breaks up to the failure load. k + 1 breaks in w is a break rate at least twice the
run's mean rate before the failure load, and at least 4 breaks: the breaks of a bond and of its
one or two neighbours that unload onto each other are not yet sustained cracking. Isolated early
breaks of weak bonds are skipped. null when no break satisfies it (or there are no breaks).
"""
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402

import vtu_read  # noqa: E402

FRAGMENT_MIN_PARTICLES = 5
INITIATION_WINDOW_FRACTION = 0.05
INITIATION_MIN_FURTHER = 3
ACTIVITY_BINS = 50
ROSE_BIN_DEG = 10
BREAK_STYLES = {"break_tensile": ("tab:red", "tensile break"), "break_shear": ("tab:blue", "shear break")}
GREY = (0.85, 0.85, 0.85, 1.0)


def breaks_of(events, kind=None):
    """The break events (of one type if kind is given), in step order."""
    sel = [e for e in events if e["type"] != "soft_onset" and (kind is None or e["type"] == kind)]
    return sorted(sel, key=lambda e: int(e["step"]))


def crack_direction(nx, ny):
    """Unit vector of the crack trace in the x-y plane: perpendicular to the normal's (nx, ny)."""
    length = math.hypot(nx, ny)
    return (1.0, 0.0) if length < 1e-12 else (-ny / length, nx / length)


def crack_angle_deg(event):
    """Orientation of the crack trace from the x axis, folded to [0, 180)."""
    tx, ty = crack_direction(float(event["nx"]), float(event["ny"]))
    return math.degrees(math.atan2(ty, tx)) % 180.0


def contact_in_frame(event, frame, index):
    """(x, y, nx, ny) of the bond's contact point and normal between its two particles in a particle
    frame, as the cracks frame places them; None if a particle is not in the frame."""
    ia, ib = index.get(int(event["id_a"])), index.get(int(event["id_b"]))
    if ia is None or ib is None:
        return None
    pa, pb = frame["points"][ia], frame["points"][ib]
    ra, rb = frame["point_data"]["radius"][ia], frame["point_data"]["radius"][ib]
    distance = float(np.linalg.norm(pb - pa))
    if distance == 0.0:
        return None
    n = (pb - pa) / distance
    centre = pa + (ra + 0.5 * (distance - ra - rb)) * n
    return centre[0], centre[1], n[0], n[1]


def crack_segments(breaks, frame=None):
    """One segment (mm) per break, length 2 R_bar, along the crack trace: through the contact point
    in the particle frame given (the last one: the segments sit between the particles drawn), else
    (no frame, or a particle missing from it) at the event's contact point and normal."""
    ids = [] if frame is None else frame["point_data"].get("id", [])
    index = {int(i): k for k, i in enumerate(ids)}
    segments = []
    for e in breaks:
        place = contact_in_frame(e, frame, index) if index else None
        x, y, nx, ny = place or (float(e["x_m"]), float(e["y_m"]), float(e["nx"]), float(e["ny"]))
        r = float(e["bond_radius_m"])
        tx, ty = crack_direction(nx, ny)
        segments.append([(1e3 * (x - r * tx), 1e3 * (y - r * ty)), (1e3 * (x + r * tx), 1e3 * (y + r * ty))])
    return segments


def components(n_points, pairs):
    """Union-find over the bond lines: the component root of each point."""
    parent = list(range(n_points))  # a list: element access in the loop is much faster than numpy's

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in pairs:
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[ra] = rb
    return np.array([root(i) for i in range(n_points)], dtype=int)


def fragment_labels(n_points, pairs, min_size=FRAGMENT_MIN_PARTICLES):
    """Fragment number of each point (0 = largest), -1 for clusters smaller than min_size."""
    roots = components(n_points, pairs)
    unique, counts = np.unique(roots, return_counts=True)
    big = [u for c, u in sorted(zip(-counts, unique)) if -c >= min_size]
    number = {u: i for i, u in enumerate(big)}
    return np.array([number.get(r, -1) for r in roots], dtype=int)


def fragment_colour(i):
    """Distinct pale colours for any number of fragments (golden-ratio hues)."""
    return matplotlib.colors.hsv_to_rgb(((0.6 + 0.618034 * i) % 1.0, 0.45, 0.95)).tolist() + [1.0]


def disk_axes(ax, summary, particles=None):
    """The disk outline; the limits also hold the particles of the frame (the opened disk)."""
    radius = 0.5e3 * summary["diameter_m"]
    ax.add_patch(plt.Circle((0, 0), radius, fill=False, color="grey", lw=0.8))
    ax.set_aspect("equal")
    if particles is not None and len(particles["points"]):
        extent = np.abs(particles["points"][:, :2]).max(axis=1) + particles["point_data"]["radius"]
        radius = max(radius, 1e3 * extent.max() / 1.06)
    ax.set_xlim(-1.08 * radius, 1.08 * radius)
    ax.set_ylim(-1.08 * radius, 1.08 * radius)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y, load axis (mm)")


def draw_circles(ax, xy, radius, colours, gid):
    """Circles of their radius; gid names the collection for readers of the figure."""
    circles = [plt.Circle((x, y), r) for (x, y), r in zip(xy, radius)]
    ax.add_collection(PatchCollection(circles, facecolors=colours, edgecolors="white", linewidths=0.3,
                                     gid=gid))


def draw_particles(ax, particles, bonds):
    """The last particle frame by fragment; returns the fragment count (None without VTU)."""
    if particles is None or bonds is None:
        ax.text(0.02, 0.02, "no VTU frames: particles not drawn", transform=ax.transAxes, fontsize=8)
        return None
    n = len(particles["points"])
    pairs = [(int(c[0]), int(c[-1])) for c in vtu_read.cell_point_lists(bonds)]
    labels = fragment_labels(n, pairs)
    n_fragments = int(labels.max()) + 1 if n else 0
    colours = [GREY if f < 0 else fragment_colour(f) for f in labels]
    draw_circles(ax, 1e3 * particles["points"][:, :2], 1e3 * particles["point_data"]["radius"], colours, "particles")
    return n_fragments


def draw_segments(ax, events, particles):
    for kind, (colour, label) in BREAK_STYLES.items():
        sel = breaks_of(events, kind)
        ax.add_collection(LineCollection(crack_segments(sel, particles), colors=colour, linewidths=1.4,
                                         linestyles="solid" if kind == "break_tensile" else "dashed",
                                         label="%s (%d)" % (label, len(sel))))
    if not breaks_of(events):
        ax.text(0.5, 0.5, "no cracks", transform=ax.transAxes, ha="center", fontsize=12, color="grey")


def draw_region(ax, path):
    """The DEM region of a hybrid run: its particles, alpha = 1 dark, the overlap by alpha."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    alpha = np.array([float(r["alpha"]) for r in rows])
    xy = [(1e3 * float(r["x"]), 1e3 * float(r["y"])) for r in rows]
    colours = plt.get_cmap("Greys")(0.1 + 0.35 * alpha)
    draw_circles(ax, xy, [1e3 * float(r["radius"]) for r in rows], colours, "dem_region")
    return "DEM region: %d particles, %d in the overlap (lighter by alpha)" % (len(rows), int(np.sum(alpha < 1)))


def crack_pattern(directory, summary, events, out, title):
    region = os.path.join(directory, "dem_region.csv")
    hybrid = os.path.exists(region)
    fig, axes = plt.subplots(1, 2 if hybrid else 1, figsize=(13 if hybrid else 7, 6.8), squeeze=False)
    ax = axes[0][0]
    particles = vtu_read.last_frame(directory, "particles")
    disk_axes(ax, summary, particles)
    n_fragments = draw_particles(ax, particles, vtu_read.last_frame(directory, "bonds"))
    draw_segments(ax, events, particles)
    ax.legend(loc="upper right", fontsize=7)
    sub = "crack pattern" + ("" if n_fragments is None else ", %d fragments (>= %d particles, coloured)" % (
        n_fragments, FRAGMENT_MIN_PARTICLES))
    if summary["dimension"] == 3:
        sub += " (projected onto the loading plane x-y)"
    ax.set_title(sub, fontsize=9)
    if hybrid:
        disk_axes(axes[0][1], summary, particles)
        axes[0][1].set_title(draw_region(axes[0][1], region), fontsize=9)
        draw_segments(axes[0][1], events, particles)
        axes[0][1].legend(loc="upper right", fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_pattern.png"), dpi=120)
    plt.close(fig)


def peak_step(summary, events):
    """Step of the failure load; without peak_step in summary.json, the last event at or before
    the displacement at the peak."""
    if summary.get("peak_step") is not None:
        return int(summary["peak_step"])
    d = summary.get("platen_displacement_at_peak_m", float("inf"))
    return max([int(e["step"]) for e in events if float(e["platen_displacement_m"]) <= d], default=-1)


def crack_rose(summary, events, out, title):
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.4), subplot_kw={"projection": "polar"})
    bins = np.radians(np.arange(0, 180 + ROSE_BIN_DEG, ROSE_BIN_DEG))
    last = peak_step(summary, events)
    for row, (kind, (colour, label)) in enumerate(BREAK_STYLES.items()):
        sel = breaks_of(events, kind)
        for col, (when, part) in enumerate([("before", [e for e in sel if int(e["step"]) <= last]),
                                            ("after", [e for e in sel if int(e["step"]) > last])]):
            ax = axes[row][col]
            counts, _ = np.histogram(np.radians([crack_angle_deg(e) for e in part]), bins)
            ax.bar(bins[:-1], counts, width=np.radians(ROSE_BIN_DEG), align="edge", color=colour,
                   edgecolor="k", lw=0.4, label="%s %s" % (kind, when))
            ax.set_thetamin(0)
            ax.set_thetamax(180)
            ax.set_title("%ss %s the failure load: %d" % (label, when, len(part)), fontsize=9)
            ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3, integer=True))
            ax.tick_params(labelsize=7)
            if not part:
                ax.text(0.5, 0.25, "no cracks", transform=ax.transAxes, ha="center", color="grey")
    fig.suptitle(title + "\ncrack trace angle from x (90 deg: along the load axis)", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_rose.png"), dpi=120)
    plt.close(fig)


def crack_initiation(breaks, peak_displacement, n_prepeak):
    """The crack-initiation break of the module docstring's rule: (index into breaks or None, w, k)."""
    w = INITIATION_WINDOW_FRACTION * peak_displacement
    # rounded first: 2 * 0.05 * 30 is 3.0000000000000004 in binary floating point
    k = max(INITIATION_MIN_FURTHER, math.ceil(round(2 * INITIATION_WINDOW_FRACTION * n_prepeak, 9)))
    d = [float(e["platen_displacement_m"]) for e in breaks]
    for i in range(len(d)):
        j = i + k
        if j < len(d) and d[j] - d[i] <= w:
            return i, w, k
    return None, w, k


def initiation_record(summary, events):
    breaks = breaks_of(events)
    last = peak_step(summary, events)
    n_pre = sum(1 for e in breaks if int(e["step"]) <= last)
    d_peak = summary["platen_displacement_at_peak_m"]
    i, w, k = crack_initiation(breaks, d_peak, n_pre)
    first = breaks[i] if i is not None else None
    return {"crack_initiation_load_N": float(first["load_N"]) if first else None,
            "crack_initiation_platen_displacement_m": float(first["platen_displacement_m"]) if first else None,
            "crack_initiation_step": int(first["step"]) if first else None,
            "crack_initiation_over_failure_load": float(first["load_N"]) / summary["peak_load_N"] if first else None,
            "failure_load_N": summary["peak_load_N"], "peak_step": last,
            "definition": "load at the first break followed by at least k further breaks within a platen "
                          "displacement w; w = window_fraction * platen displacement at the failure load, "
                          "k = max(min_further_breaks, ceil(2 w / d_peak * prepeak_breaks))",
            "window_fraction": INITIATION_WINDOW_FRACTION, "window_m": w, "min_further_breaks": INITIATION_MIN_FURTHER,
            "further_breaks_k": k, "prepeak_breaks": n_pre, "breaks": len(breaks),
            "soft_onsets": sum(1 for e in events if e["type"] == "soft_onset")}


def cumulative(ax, events, key, scale, record):
    """Cumulative counts against an event column; the initiation marked."""
    series = [("all breaks", breaks_of(events), "k"), ("tensile breaks", breaks_of(events, "break_tensile"), "tab:red"),
              ("shear breaks", breaks_of(events, "break_shear"), "tab:blue"),
              ("softening onsets", sorted([e for e in events if e["type"] == "soft_onset"],
                                          key=lambda e: int(e["step"])), "tab:orange")]
    for label, sel, colour in series:
        count = "%d" % len(sel)
        if key == "load_N":  # the loading branch: after P_f the load falls and the curve would fold back
            count = "%d up to P_f, %d in all" % (sum(1 for e in sel if int(e["step"]) <= record["peak_step"]),
                                                 len(sel))
            sel = [e for e in sel if int(e["step"]) <= record["peak_step"]]
        ax.step([scale * float(e[key]) for e in sel], range(1, len(sel) + 1), where="post", color=colour,
                label="%s (%s)" % (label, count), ls=":" if label == "softening onsets" else "-")
    at = record["crack_initiation_load_N" if key == "load_N" else "crack_initiation_platen_displacement_m"]
    if at is not None:
        ax.axvline(scale * at, color="tab:green", lw=1.2, label="crack initiation %.4g kN (%.0f %% of P_f)" % (
            record["crack_initiation_load_N"] / 1e3, 100 * record["crack_initiation_over_failure_load"]))
    ax.set_ylabel("cumulative count")
    ax.grid(alpha=0.3)


def activity_rate(ax, events, summary, record):
    """Breaks and softening onsets per displacement increment (bars)."""
    d_all = [float(e["platen_displacement_m"]) for e in events]
    end = max(d_all + [summary.get("platen_displacement_at_end_m", 0.0), summary["platen_displacement_at_peak_m"]])
    edges = np.linspace(0.0, end if end > 0 else 1.0, ACTIVITY_BINS + 1) * 1e6
    width = edges[1] - edges[0]
    for label, sel, colour in [("breaks", breaks_of(events), "tab:red"),
                               ("softening onsets", [e for e in events if e["type"] == "soft_onset"], "tab:orange")]:
        counts, _ = np.histogram([1e6 * float(e["platen_displacement_m"]) for e in sel], edges)
        ax.bar(edges[:-1], counts, width=width, align="edge", color=colour, alpha=0.6 if label == "breaks" else 0.35,
               label="%s per %.3g um" % (label, width))
    ax.axvline(1e6 * summary["platen_displacement_at_peak_m"], color="k", ls=":", lw=1, label="failure load")
    if record["crack_initiation_platen_displacement_m"] is not None:
        ax.axvline(1e6 * record["crack_initiation_platen_displacement_m"], color="tab:green", lw=1.2,
                   label="crack initiation")
    ax.set_xlabel("platen displacement (um)")
    ax.set_ylabel("events per increment")
    ax.legend(fontsize=7, loc="upper left")


def crack_activity(summary, events, out, title):
    record = initiation_record(summary, events)
    with open(os.path.join(out, "crack_activity.json"), "w") as f:
        json.dump(record, f, indent=2)
    fig, axes = plt.subplots(3, 1, figsize=(8, 9.5))
    cumulative(axes[0], events, "load_N", 1e-3, record)
    axes[0].axvline(summary["peak_load_N"] / 1e3, color="k", ls=":", lw=1, label="failure load P_f")
    axes[0].set_xlabel("load P at the event (kN), up to the failure load")
    axes[0].legend(fontsize=7, loc="upper left")
    cumulative(axes[1], events, "platen_displacement_m", 1e6, record)
    axes[1].axvline(1e6 * summary["platen_displacement_at_peak_m"], color="k", ls=":", lw=1)
    axes[1].set_xlabel("platen displacement (um)")
    activity_rate(axes[2], events, summary, record)
    if not events:
        axes[0].text(0.5, 0.5, "no cracks", transform=axes[0].transAxes, ha="center", fontsize=12, color="grey")
    initiation = ("crack initiation %.4g kN" % (record["crack_initiation_load_N"] / 1e3)
                  if record["crack_initiation_load_N"] is not None else "no sustained cracking")
    axes[0].set_title("%s (w = %.3g um, k = %d further breaks)" % (initiation, 1e6 * record["window_m"],
                                                                   record["further_breaks_k"]), fontsize=9)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crack_activity.png"), dpi=120)
    plt.close(fig)


def draw_all(directory, summary, events, out, title):
    crack_pattern(directory, summary, events, out, title)
    crack_rose(summary, events, out, title)
    crack_activity(summary, events, out, title)
