#!/usr/bin/env python3
"""The crack pictures (apps/crack_plots.py) draw the run's numbers, checked against numbers
computed here independently of the plotting code.

usage: plot_pictures_test.py SOURCE_DIR BRAZILIAN_2D HYBRID_2D BRAZILIAN_3D

On each finished example output (figures kept: plt.close intercepted):
- crack_pattern: one segment per break of each type in events.csv, and as many crack cells of that
  type in the last cracks frame, of the same bonds (particle id pairs through the first bonds and
  particles frames); each segment is its bond's crack cell (2D: the same end points; 3D: through
  the polygon's centre, perpendicular to the cell normal projected on x-y), 2 R_bar long
  (without VTU frames: through the event's contact point, perpendicular to its normal); the particle circles are the last frame's (centre, radius) and their
  colours partition them as the connected components (of >= 5 particles) of the last bonds frame,
  found here by breadth-first search; hybrid: the region panel's circles are dem_region.csv's;
- crack_rose: each bar is the count of breaks in its 10 degree bin of the crack-trace angle, by
  type and before/after peak_step, so the bars sum to the events of each class;
- crack_activity: the cumulative break curve ends at the number of breaks; crack_activity.json's
  initiation load is the one recomputed here (a sliding window over the break displacements), and
  the marker is drawn at it; the rate bars sum to the breaks.
Synthetic cases: a 3D output directory with zlib-compressed VTU frames (two clusters and a loose
particle: 2 fragments), one with no events and no VTU (every picture written, initiation null), a
2D one with uncompressed frames and softening onsets but no break ('no cracks', 1 fragment),
isolated early breaks then a burst (the initiation is the burst's first break), and the VTU
reader on uncompressed and compressed arrays (several blocks, a partial last one).
"""
import base64
import bisect
import csv
import json
import math
import os
import sys
import tempfile
import zlib
from collections import deque

src = sys.argv[1]
sys.path.insert(0, os.path.join(src, "apps"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import crack_plots  # noqa: E402
import plot_results  # noqa: E402
import vtu_read  # noqa: E402

figures = {}
_savefig = matplotlib.figure.Figure.savefig


def savefig(fig, path, *args, **kwargs):
    figures[os.path.basename(path)] = fig
    return _savefig(fig, path, *args, **kwargs)


matplotlib.figure.Figure.savefig = savefig
plt.close = lambda fig=None: None
plt.rcParams["figure.max_open_warning"] = 0  # the figures are kept on purpose
errors = []


def check(ok, message):
    if not ok:
        errors.append(message)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# ---------------------------------------------------------------- independent computations
def bfs_components(n, pairs):
    """Components (sets of point indices) by breadth-first search."""
    neighbours = [[] for _ in range(n)]
    for a, b in pairs:
        neighbours[a].append(b)
        neighbours[b].append(a)
    seen, out = [False] * n, []
    for start in range(n):
        if seen[start]:
            continue
        seen[start], queue, comp = True, deque([start]), set()
        while queue:
            i = queue.popleft()
            comp.add(i)
            for j in neighbours[i]:
                if not seen[j]:
                    seen[j] = True
                    queue.append(j)
        out.append(comp)
    return out


def initiation_here(events, summary):
    """Crack initiation recomputed: first break with >= k later breaks within w of displacement."""
    br = sorted([e for e in events if e["type"].startswith("break")], key=lambda e: int(e["step"]))
    d = [float(e["platen_displacement_m"]) for e in br]
    n_pre = sum(1 for e in br if int(e["step"]) <= summary["peak_step"])
    w = 0.05 * summary["platen_displacement_at_peak_m"]
    k = max(3, -(-n_pre // 10))  # ceil(n_pre / 10) in integers
    for i, di in enumerate(d):
        if bisect.bisect_right(d, di + w) - (i + 1) >= k:
            return float(br[i]["load_N"]), k
    return None, k


def trace_angle(e):
    return (math.degrees(math.atan2(float(e["nx"]), -float(e["ny"])))) % 180.0


# ---------------------------------------------------------------- checks of the drawn figures
def labelled(ax, prefix, kind):
    return [c for c in ax.collections if isinstance(c, kind) and str(c.get_label()).startswith(prefix)]


def crack_cells_by_pair(directory):
    """{particle id pair: (centre mm (x, y), normal (nx, ny), cell points mm)} of the last cracks frame,
    None without VTU frames; the bond -> id pair map from the first bonds and particles frames."""
    if not os.path.exists(os.path.join(directory, "cracks.pvd")):
        return None
    ids = vtu_read.read_vtu(vtu_read.read_pvd(os.path.join(directory, "particles.pvd"))[0][1])["point_data"]["id"]
    first = vtu_read.read_vtu(vtu_read.read_pvd(os.path.join(directory, "bonds.pvd"))[0][1])
    ends = first["connectivity"].reshape(-1, 2)
    pair_of = {int(b): frozenset((int(ids[ends[i][0]]), int(ids[ends[i][1]])))
               for i, b in enumerate(first["cell_data"]["bond"])}
    cracks = vtu_read.last_frame(directory, "cracks")
    out, start = {}, 0
    for c, end in enumerate(cracks["offsets"]):
        pts = 1e3 * cracks["points"][cracks["connectivity"][start:int(end)]][:, :2]
        start = int(end)
        out[pair_of[int(cracks["cell_data"]["bond"][c])]] = (pts.mean(axis=0), cracks["cell_data"]["normal"][c][:2],
                                                             pts)
    return out


def check_segments(ax, events, name, cells=None):
    """Drawn segments against the crack cells of the last frame (same bond), or without VTU frames
    against the event: midpoint, length 2 R_bar, perpendicular to the normal."""
    from matplotlib.collections import LineCollection
    for kind, prefix in (("break_tensile", "tensile break"), ("break_shear", "shear break")):
        sel = [e for e in events if e["type"] == kind]
        drawn = labelled(ax, prefix, LineCollection)
        segs = drawn[0].get_segments() if drawn else []
        check(len(drawn) == 1 and len(segs) == len(sel), f"{name}: {prefix} segments {len(segs)}, events {len(sel)}")
        if len(segs) != len(sel):
            continue
        for s, e in zip(segs, sorted(sel, key=lambda e: int(e["step"]))):
            mid, vec = (s[0] + s[1]) / 2, s[1] - s[0]
            want_mid = np.array([1e3 * float(e["x_m"]), 1e3 * float(e["y_m"])])
            n = np.array([float(e["nx"]), float(e["ny"])])
            cell = cells.get(frozenset((int(e["id_a"]), int(e["id_b"])))) if cells is not None else None
            if cells is not None and cell is None:
                errors.append(f"{name}: no crack cell for event {e}")
                break
            if cell is not None:
                want_mid, n = cell[0], cell[1]
                if len(cell[2]) == 2 and not (np.allclose(s, cell[2], atol=1e-9) or np.allclose(s, cell[2][::-1],
                                                                                              atol=1e-9)):
                    errors.append(f"{name}: segment {s.tolist()}, crack cell {cell[2].tolist()}")
                    break
            ok = (np.allclose(mid, want_mid, atol=1e-9)
                  and math.isclose(np.linalg.norm(vec), 2e3 * float(e["bond_radius_m"]), rel_tol=1e-9)
                  and abs(vec @ n) <= 1e-9 * np.linalg.norm(vec) * max(np.linalg.norm(n), 1))
            if not ok:
                errors.append(f"{name}: segment {s.tolist()} does not fit event {e} / crack cell {cell}")
                break


def check_cracks_frame(directory, events, name):
    """The last cracks frame has the breaks of events.csv (by type and by particle id pair)."""
    cracks = vtu_read.last_frame(directory, "cracks")
    pairs = list(crack_cells_by_pair(directory))
    for code, kind in ((1, "break_tensile"), (2, "break_shear")):
        cells = {p for p, t in zip(pairs, cracks["cell_data"]["type"]) if t == code}
        ev = {frozenset((int(e["id_a"]), int(e["id_b"]))) for e in events if e["type"] == kind}
        check(cells == ev, f"{name}: {kind}: {len(cells)} crack cells in the last frame, {len(ev)} events, "
                           f"{len(cells ^ ev)} bonds differ")


def circles_of(collection):
    """(x, y, r) of each circle path of a PatchCollection (data coordinates)."""
    out = []
    for p in collection.get_paths():
        box = p.get_extents()
        out.append(((box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2, (box.x1 - box.x0) / 2))
    return np.array(out).reshape(-1, 3)


def check_fragments(ax, directory, name):
    from matplotlib.collections import PatchCollection
    particles = vtu_read.last_frame(directory, "particles")
    bonds = vtu_read.last_frame(directory, "bonds")
    drawn = [c for c in ax.collections if isinstance(c, PatchCollection) and c.get_gid() == "particles"]
    if len(drawn) != 1:
        errors.append(f"{name}: {len(drawn)} particle collections")
        return None
    circ = circles_of(drawn[0])
    want = np.column_stack([1e3 * particles["points"][:, :2], 1e3 * particles["point_data"]["radius"]])
    check(circ.shape == want.shape and np.allclose(circ, want, rtol=1e-6, atol=1e-9),
          f"{name}: the circles are not the last frame's particles")
    comps = [c for c in bfs_components(len(want), bonds["connectivity"].reshape(-1, 2).tolist()) if len(c) >= 5]
    colours = [tuple(c) for c in drawn[0].get_facecolors()]
    by_colour = {}
    for i, c in enumerate(colours):
        by_colour.setdefault(c, set()).add(i)
    fragments = [s for c, s in by_colour.items() if c != crack_plots.GREY]
    check(sorted(map(sorted, fragments)) == sorted(map(sorted, comps)),
          f"{name}: {len(fragments)} coloured fragments, {len(comps)} components of >= 5 particles here")
    check(f", {len(comps)} fragments" in ax.get_title(), f"{name}: title '{ax.get_title()}', {len(comps)} fragments")
    return len(comps)


def check_rose(fig, events, summary, name):
    for kind in ("break_tensile", "break_shear"):
        for when in ("before", "after"):
            sel = [e for e in events if e["type"] == kind and (int(e["step"]) <= summary["peak_step"]) == (
                when == "before")]
            want = np.histogram([trace_angle(e) for e in sel], np.arange(0, 181, 10))[0]
            bars = [c for ax in fig.axes for c in ax.containers if c.get_label() == f"{kind} {when}"]
            got = [p.get_height() for p in bars[0].patches] if len(bars) == 1 else []
            check(list(got) == list(want), f"{name}: rose {kind} {when}: bars {got}, here {list(want)}")
            check(sum(got) == len(sel), f"{name}: rose {kind} {when} sums to {sum(got)}, {len(sel)} events")


def check_activity(fig, directory, events, summary, name):
    from matplotlib.lines import Line2D
    n_breaks = sum(1 for e in events if e["type"].startswith("break"))
    curve = [line for line in fig.axes[1].get_lines() if line.get_label().startswith("all breaks")]
    end = curve[0].get_ydata()[-1] if curve and len(curve[0].get_ydata()) else 0
    check(len(curve) == 1 and end == n_breaks, f"{name}: cumulative breaks end at {end}, events {n_breaks}")
    record = json.load(open(os.path.join(directory, "plots", "crack_activity.json")))
    load, k = initiation_here(events, summary)
    got = record["crack_initiation_load_N"]
    check((got is None and load is None) or (got is not None and load is not None and math.isclose(got, load)),
          f"{name}: crack initiation {got} N in crack_activity.json, {load} N here")
    check(record["further_breaks_k"] == k, f"{name}: k {record['further_breaks_k']}, here {k}")
    marks = [line for line in fig.axes[0].get_lines() if isinstance(line, Line2D) and
             line.get_label().startswith("crack initiation")]
    if load is not None:
        check(len(marks) == 1 and math.isclose(marks[0].get_xdata()[0], load / 1e3),
              f"{name}: initiation marker not at {load / 1e3} kN")
    bars = [c for c in fig.axes[2].containers if c.get_label().startswith("breaks per")]
    total = sum(p.get_height() for p in bars[0].patches) if bars else -1
    check(total == n_breaks, f"{name}: rate bars sum to {total}, events {n_breaks}")
    return got


def check_region(ax, directory, name):
    from matplotlib.collections import PatchCollection
    drawn = [c for c in ax.collections if isinstance(c, PatchCollection) and c.get_gid() == "dem_region"]
    region = rows(os.path.join(directory, "dem_region.csv"))
    want = np.array(sorted((1e3 * float(r["x"]), 1e3 * float(r["y"]), 1e3 * float(r["radius"])) for r in region))
    got = np.array(sorted(map(tuple, circles_of(drawn[0])))) if len(drawn) == 1 else np.zeros((0, 3))
    check(got.shape == want.shape and np.allclose(got, want, rtol=1e-6, atol=1e-9),
          f"{name}: region panel has {len(got)} particles, dem_region.csv {len(want)}")


def check_run(directory, name, vtu=True):
    figures.clear()
    plot_results.main(directory)
    summary = json.load(open(os.path.join(directory, "summary.json")))
    events = rows(os.path.join(directory, "events.csv"))
    for png in ("crack_pattern.png", "crack_rose.png", "crack_activity.png"):
        check(png in figures and os.path.exists(os.path.join(directory, "plots", png)), f"{name}: no {png}")
    if len(figures) < 3 or "crack_pattern.png" not in figures:
        return None, None
    pattern = figures["crack_pattern.png"]
    cells = crack_cells_by_pair(directory) if vtu else None
    check_segments(pattern.axes[0], events, name, cells)
    n_fragments = check_fragments(pattern.axes[0], directory, name) if vtu else None
    if vtu:
        check_cracks_frame(directory, events, name)
    if os.path.exists(os.path.join(directory, "dem_region.csv")):
        check_region(pattern.axes[1], directory, name)
        check_segments(pattern.axes[1], events, name + " region panel", cells)
    check_rose(figures["crack_rose.png"], events, summary, name)
    return n_fragments, check_activity(figures["crack_activity.png"], directory, events, summary, name)


# ---------------------------------------------------------------- synthetic output directories
def b64_array(values, dtype, compress, block=64):
    raw = np.ascontiguousarray(values, dtype=dtype).tobytes()
    if not compress:
        return base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode()
    blocks = [raw[i:i + block] for i in range(0, len(raw), block)]
    packed = [zlib.compress(b) for b in blocks]
    last = len(raw) % block  # as VTK writes it: 0 when the last block is full
    header = np.array([len(blocks), block, last] + [len(p) for p in packed], dtype=np.uint64)
    return base64.b64encode(header.tobytes()).decode() + base64.b64encode(b"".join(packed)).decode()


def vtu_text(points, point_data, cell_data, cells, cell_type, compress):
    def array(name, values, vtk, dtype, comps=1):
        return (f'<DataArray type="{vtk}" Name="{name}" NumberOfComponents="{comps}" format="binary">'
                f"{b64_array(values, dtype, compress)}</DataArray>\n")

    offsets = np.cumsum([len(c) for c in cells]) if cells else np.zeros(0)
    comp = ' compressor="vtkZLibDataCompressor"' if compress else ""
    body = "".join(array(n, v, t, d, c) for n, (v, t, d, c) in point_data.items())
    cbody = "".join(array(n, v, t, d, c) for n, (v, t, d, c) in cell_data.items())
    return (f'<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
            f'header_type="UInt64"{comp}>\n<UnstructuredGrid><Piece NumberOfPoints="{len(points)}" '
            f'NumberOfCells="{len(cells)}">\n<PointData>{body}</PointData><CellData>{cbody}</CellData>\n'
            f'<Points>{array("Points", points, "Float64", "<f8", 3)}</Points><Cells>'
            + array("connectivity", [i for c in cells for i in c], "Int64", "<i8")
            + array("offsets", offsets, "Int64", "<i8") + array("types", [cell_type] * len(cells), "UInt8", "u1")
            + "</Cells></Piece></UnstructuredGrid></VTKFile>\n")


def write_pvd(path, files):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1"><Collection>\n')
        for t, name in enumerate(files):
            f.write(f'<DataSet timestep="{t}" group="" part="0" file="{name}"/>\n')
        f.write("</Collection></VTKFile>\n")


EVENT_COLUMNS = ["step", "time_s", "type", "x_m", "y_m", "z_m", "nx", "ny", "nz", "bond_radius_m", "id_a", "id_b",
                 "platen_displacement_m", "load_N"]


def synthetic_run(directory, events, dimension=3, vtu=None):
    """A minimal Brazilian output directory; vtu = (points, radius, bonds, compress) adds one frame each."""
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "statistics.csv"), "w") as f:
        f.write("step,time_s,platen_displacement_m,load_top_N,load_bottom_N,bonds_softening,bonds_broken,"
                "boundary_work_J\n")
        for i in range(11):
            f.write(f"{100 * i},{1e-5 * i},{1e-6 * i},{100. * i},{100. * i},0,0,{1e-4 * i * i}\n")
    with open(os.path.join(directory, "events.csv"), "w") as f:
        f.write(",".join(EVENT_COLUMNS) + "\n")
        for e in events:
            f.write(",".join(str(e.get(c, 0)) for c in EVENT_COLUMNS) + "\n")
    summary = {"scene": "brazilian", "dimension": dimension, "diameter_m": 0.01, "thickness_m": 0.005,
               "n_particles": 12, "nominal_strength_Pa": 1e6, "failure_scenario": "none", "peak_load_N": 1000.,
               "platen_displacement_at_peak_m": 1e-5, "peak_step": 1000, "energy_balance_error": 0.}
    json.dump(summary, open(os.path.join(directory, "summary.json"), "w"))
    if vtu is None:
        return
    points, radius, bonds, compress = vtu
    os.makedirs(os.path.join(directory, "vtu"), exist_ok=True)
    frames = {"particles": vtu_text(points, {"radius": (radius, "Float64", "<f8", 1),
                                             "id": (range(len(points)), "Int64", "<i8", 1)},
                                    {}, [[i] for i in range(len(points))], 1, compress),
              "bonds": vtu_text(points, {}, {"status": ([0] * len(bonds), "Int64", "<i8", 1),
                                             "bond": (range(len(bonds)), "Int64", "<i8", 1)}, bonds, 3, compress),
              "cracks": vtu_text(np.zeros((0, 3)), {}, {"type": ([], "Int64", "<i8", 1)}, [], 7, compress)}
    for name, text in frames.items():
        open(os.path.join(directory, "vtu", name + "_0.vtu"), "w").write(text)
        write_pvd(os.path.join(directory, name + ".pvd"), ["vtu/%s_0.vtu" % name])


def event(step, kind, x, y, n, d, load=500., radius=2e-4):
    return {"step": step, "type": kind, "x_m": x, "y_m": y, "z_m": 0.001, "nx": n[0], "ny": n[1], "nz": n[2],
            "bond_radius_m": radius, "id_a": step, "id_b": step + 1, "platen_displacement_m": d, "load_N": load}


def test_reader(tmp):
    rng = np.random.default_rng(7)
    for n in (37, 8, 0):  # partial last blocks; one full 64-byte block per Float64 array; empty arrays
        points, values = rng.normal(size=(n, 3)), rng.normal(size=n)
        for compress in (False, True):
            path = os.path.join(tmp, "reader_%d.vtu" % compress)
            open(path, "w").write(vtu_text(points, {"radius": (values, "Float64", "<f8", 1),
                                                    "id": (range(n), "Int32", "<i4", 1)}, {},
                                           [[i] for i in range(n)], 1, compress))
            grid = vtu_read.read_vtu(path)
            check(np.array_equal(grid["points"], points) and np.array_equal(grid["point_data"]["radius"], values)
                  and list(grid["point_data"]["id"]) == list(range(n))
                  and list(grid["connectivity"]) == list(range(n)) and list(grid["offsets"]) == list(range(1, n + 1)),
                  f"VTU reader, {n} points, compressed {compress}: arrays differ from those written")
    # a real frame (as the scene writes it), rewritten compressed here, reads the same
    frame = vtu_read.last_frame(sys.argv[2], "particles")
    path = os.path.join(tmp, "reader_real.vtu")
    open(path, "w").write(vtu_text(frame["points"], {"radius": (frame["point_data"]["radius"], "Float64", "<f8", 1)},
                                   {}, [[i] for i in range(len(frame["points"]))], 1, True))
    again = vtu_read.read_vtu(path)
    check(np.array_equal(again["points"], frame["points"]) and np.array_equal(
        again["point_data"]["radius"], frame["point_data"]["radius"]), "VTU reader: a real frame, compressed, differs")


def test_synthetic_3d(tmp):
    # two clusters (5 and 6 particles in chains) and a loose particle: 2 fragments
    points = np.array([[1e-3 * i, 1e-3 * (i // 6), 1e-4 * i] for i in range(12)])
    bonds = [[0, 1], [1, 2], [2, 3], [3, 4], [5, 6], [6, 7], [7, 8], [8, 9], [9, 10]]
    evs = [event(200 + i, "break_tensile" if i % 3 else "break_shear", 1e-4 * i, 2e-4, (0.6, 0.0, 0.8),
                 1e-6 * (2 + i)) for i in range(5)] + [event(150, "soft_onset", 0., 0., (1, 0, 0), 1e-6)]
    directory = os.path.join(tmp, "synthetic_3d")
    synthetic_run(directory, evs, 3, (points, np.full(12, 4e-4), bonds, True))
    figures.clear()
    plot_results.main(directory)
    n = check_fragments(figures["crack_pattern.png"].axes[0], directory, "synthetic 3D")
    check(n == 2, f"synthetic 3D: {n} fragments, built with 2")
    check_segments(figures["crack_pattern.png"].axes[0], evs, "synthetic 3D")
    check_rose(figures["crack_rose.png"], evs, json.load(open(os.path.join(directory, "summary.json"))),
               "synthetic 3D")


def test_no_events(tmp):
    directory = os.path.join(tmp, "no_events")
    synthetic_run(directory, [], 2)
    figures.clear()
    plot_results.main(directory)
    for png in ("crack_pattern.png", "crack_rose.png", "crack_activity.png"):
        check(os.path.exists(os.path.join(directory, "plots", png)), f"no events: {png} not written")
    record = json.load(open(os.path.join(directory, "plots", "crack_activity.json")))
    check(record["crack_initiation_load_N"] is None and record["breaks"] == 0,
          f"no events: crack_activity.json {record}")
    texts = [t.get_text() for f in figures.values() for a in f.axes for t in a.texts]
    check("no cracks" in texts, "no events: no 'no cracks' note")


def test_no_breaks(tmp):
    # 2D, uncompressed frames: a chain of 6 bonded particles, softening onsets but no break
    points = np.array([[1e-3 * i, 0.0, 0.0] for i in range(6)])
    evs = [event(100 + i, "soft_onset", 1e-3 * i, 0., (1, 0, 0), 1e-6 * i) for i in range(3)]
    directory = os.path.join(tmp, "no_breaks")
    synthetic_run(directory, evs, 2, (points, np.full(6, 5e-4), [[i, i + 1] for i in range(5)], False))
    figures.clear()
    plot_results.main(directory)
    pattern = figures["crack_pattern.png"].axes[0]
    check("no cracks" in [t.get_text() for t in pattern.texts], "no breaks: crack_pattern.png has no 'no cracks' note")
    check(check_fragments(pattern, directory, "no breaks") == 1, "no breaks: the chain is not one fragment")
    check_segments(pattern, evs, "no breaks")
    check_rose(figures["crack_rose.png"], evs, json.load(open(os.path.join(directory, "summary.json"))), "no breaks")
    check_activity(figures["crack_activity.png"], directory, evs, json.load(open(os.path.join(directory,
                                                                                              "summary.json"))),
                   "no breaks")


def test_burst(tmp):
    # d_peak = 10 um, w = 0.5 um; 3 isolated breaks (one pair 0.3 um apart), then a burst of 6 in 0.25 um
    d = [1.0, 3.0, 3.3, 8.0, 8.05, 8.10, 8.15, 8.20, 8.25, 9.5]
    evs = [event(10 * (i + 1), "break_tensile", 0., 0., (1, 0, 0), 1e-6 * x, load=100. * (i + 1))
           for i, x in enumerate(d)]
    i, w, k = crack_plots.crack_initiation(evs, 1e-5, len(evs))
    check(i == 3 and math.isclose(w, 5e-7) and k == 3, f"burst: initiation at break {i} (w {w}, k {k}), expected 3")
    directory = os.path.join(tmp, "burst")
    synthetic_run(directory, evs, 2)
    plot_results.main(directory)
    record = json.load(open(os.path.join(directory, "plots", "crack_activity.json")))
    check(record["crack_initiation_load_N"] == 400., f"burst: initiation {record['crack_initiation_load_N']} N, "
                                                     "the burst's first break carries 400 N")


measured = {}
for name, directory in zip(("brazilian_2d", "hybrid_2d", "brazilian_3d"), sys.argv[2:5]):
    measured[name] = check_run(directory, name)
with tempfile.TemporaryDirectory() as tmp:
    test_reader(tmp)
    test_synthetic_3d(tmp)
    test_no_events(tmp)
    test_no_breaks(tmp)
    test_burst(tmp)

if errors:
    sys.exit("\n".join(errors))
print("crack pictures agree with events.csv, the VTU frames and dem_region.csv; fragments and crack initiation:",
      {k: {"fragments": v[0], "crack_initiation_load_N": v[1]} for k, v in measured.items()})
