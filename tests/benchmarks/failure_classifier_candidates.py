#!/usr/bin/env python3
"""Candidate failure-scenario rules scored on the labelled runs, split design / held-out (issue 19).

usage: failure_classifier_candidates.py DATA_DIR [--check VERDICTS.csv [--contact-width]]
                                                [--show] [--grid]

DATA_DIR is tests/data/failure_scenarios.  The 23 real runs are split by their number: the
odd-numbered ones (r01, r03, ..., r23; 12 runs) are the DESIGN subset a rule may be tuned on, the
even-numbered ones (r02, ..., r22; 11 runs) are HELD OUT and only scored; the 5 synthetic sets are
a third subset.  This is an experiment script, not the classifier: the program's classifier is
apps/scenes/output/failure_classifier.cc, and build/classify_labelled_runs runs it on the same
files.

- `old`: a line-by-line mirror of the classifier of this build (first cluster of N_n = 10 breaks
  or 0.2 R extent is the nucleus; zones of PHYSICS.md §4.5 item 2, platen zones winning over C;
  counts up to the peak).  `--check FILE` (the output of classify_labelled_runs, with
  `--contact-width` if FILE was made with it) exits 1 unless the mirror gives the same verdict
  on every row, so the candidate numbers below are on the classifier's own footing.
- `candidate`: the four changes issue 19 asks for, each a switch (defaults: the configuration
  picked on the design subset, see BENCHMARKS.md "Failure classifier against the labelled runs"):
  the macro-crack is the cluster that spans the disk (the largest one after the last event if
  none does; clusters ranked by their breaks outside the contact layer); its nucleus is its
  first N_n breaks outside the contact layer (within 2 b + d50 of a contact point); b is the
  measured contact half-width R sin(contact_half_angle_at_peak_rad) (`use_b`); contact-layer
  breaks are left out of the zone counts (`layer_counts_I` for the centre-vs-platen test of I,
  `layer_counts_II` for the "most near the platens" test of II); a nucleus outside both zones
  counts as platen-nucleated when the macro-crack has contact-layer breaks on its side before
  the nucleus is complete (`attach`: "attached to a crushed zone", labelling rule 3); a
  macro-crack with N_n breaks that has fewer than N_n outside the contact layer and is shorter
  than 0.2 R there is an indentation failure, II when most pre-peak damage is near the platens
  (`confined`); the front direction (|y|/R of the last fifth of the macro-crack's non-layer
  breaks minus that of the first fifth, +-0.2) vetoes I when it runs platens -> centre and II
  when it runs centre -> platens (`front` = veto; `none` ignores it; `require` needs the matching
  direction); `window_span` counts damage up to min(peak, span) instead of the peak;
  `frontwin` = span measures the front on the breaks up to the span only.
- `B (span)`: `old` with its pre-peak window ending at min(peak, span time) (the time a cluster
  first spans the disk, b as for `old`), PHYSICS.md §4.5 item 6: the one change of the old rule
  that its design-subset disagreement r23 points to.
`--show` lists every run's verdict and the numbers behind it; `--grid` scores every combination
of the switches and prints, for the best design score, the spread of held-out scores (the
held-out score of a rule picked on the design subset).
"""
import csv
import itertools
import json
import math
import os
import re
import sys
from collections import Counter

LINK_OVER_D50 = 1.5
NUCLEUS_SIZE = 10
NUCLEUS_EXTENT_OVER_R = 0.2
FRONT_FRACTION = 0.2
FRONT_MIN_CHANGE = 0.2


def packing_entry(prm, name, fallback):
    """The first `set NAME = value` after `subsection Packing` (as classify_labelled_runs.cc)."""
    try:
        with open(prm) as f:
            text = f.read()
    except OSError:
        return fallback
    at = text.find("subsection Packing")
    m = re.search(r"set " + name + r"\s*=\s*([^\s#]+)", text if at < 0 else text[at:])
    return float(m.group(1)) if m else fallback


def load_run(run_dir, contact_width):
    """Classifier input of one stored run, read as classify_labelled_runs.cc reads it."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        s = json.load(f)
    radius = 0.5 * s["diameter_m"]
    rmin = packing_entry(os.path.join(run_dir, "parameters.prm"), "Minimum radius", 0.5e-3)
    ratio = packing_entry(os.path.join(run_dir, "parameters.prm"), "Radius ratio", 1.66)
    alpha = s.get("contact_half_angle_at_peak_rad")
    alpha = alpha if isinstance(alpha, (int, float)) else 0.0
    codes = {"soft_onset": 0, "break_tensile": 1, "break_shear": 2}
    breaks = []
    with open(os.path.join(run_dir, "events.csv")) as f:
        for e in csv.DictReader(f):
            x, y = float(e["x_m"]), float(e["y_m"])
            if x * x + y * y > 1.05 ** 2 * radius * radius or codes[e["type"]] == 0:
                continue  # thrown-out fragments; soft onsets are never clustered
            breaks.append((float(e["time_s"]), x, y))
    return dict(R=radius, d50=s.get("d50_m", rmin * (1.0 + ratio)),
                b_measured=radius * math.sin(alpha), b=radius * math.sin(alpha) if contact_width else 0.0,
                peak=max(s["peak_step"] * s["time_step_s"], 1e-300), breaks=breaks)


class Geometry:
    """Zones of PHYSICS.md §4.5 item 2 and the contact layer of item 3."""

    def __init__(self, radius, d50, b):
        self.R = radius
        self.w = max(0.1 * radius, 3.0 * d50)
        self.rp = max(0.2 * radius, 2.0 * b + 3.0 * d50)
        self.layer = 2.0 * b + d50
        self.link = LINK_OVER_D50 * d50

    def contact_distance(self, x, y):
        return min(math.hypot(x, y - self.R), math.hypot(x, y + self.R))

    def zone(self, x, y):
        dt, db = math.hypot(x, y - self.R), math.hypot(x, y + self.R)
        if min(dt, db) <= self.rp:
            return "platen_top" if dt <= db else "platen_bottom"
        if abs(x) <= self.w and abs(y) <= 0.5 * self.R:
            return "centre"
        return "elsewhere"

    def in_layer(self, x, y):
        return self.contact_distance(x, y) <= self.layer

    def top(self, x, y):
        return math.hypot(x, y - self.R) <= self.rp or y > 0.8 * self.R

    def bottom(self, x, y):
        return math.hypot(x, y + self.R) <= self.rp or y < -0.8 * self.R


class Clusters:
    """Incremental union-find over breaks linked within the link distance (a hash grid)."""

    def __init__(self, geometry):
        self.g, self.parent, self.points, self.grid, self.agg = geometry, [], [], {}, {}

    def find(self, i):
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def add(self, x, y):
        """Add a break; return its root's aggregate [size, sum x, sum y, x0, x1, y0, y1, top, bottom]."""
        i = len(self.parent)
        self.parent.append(i)
        self.points.append((x, y))
        self.agg[i] = [1, x, y, x, x, y, y, self.g.top(x, y), self.g.bottom(x, y)]
        link, ci, cj = self.g.link, math.floor(x / self.g.link), math.floor(y / self.g.link)
        for a in range(ci - 1, ci + 2):
            for c in range(cj - 1, cj + 2):
                for j in self.grid.get((a, c), []):
                    px, py = self.points[j]
                    if (px - x) ** 2 + (py - y) ** 2 <= link * link:
                        ra, rb = self.find(i), self.find(j)
                        if ra != rb:
                            A, B = self.agg[ra], self.agg[rb]
                            merged = [A[0] + B[0], A[1] + B[1], A[2] + B[2], min(A[3], B[3]), max(A[4], B[4]),
                                      min(A[5], B[5]), max(A[6], B[6]), A[7] or B[7], A[8] or B[8]]
                            self.parent[max(ra, rb)] = min(ra, rb)
                            self.agg[min(ra, rb)] = merged
        self.grid.setdefault((ci, cj), []).append(i)
        return self.agg[self.find(i)]


def old(run):
    """The classifier of this build (failure_classifier.cc), verdict only."""
    g = Geometry(run["R"], run["d50"], run["b"])
    cl = Clusters(g)
    nucleus = None
    pre = centre = platens = 0
    for t, x, y in run["breaks"]:
        z = g.zone(x, y)
        if t <= run["peak"]:
            pre += 1
            centre += z == "centre"
            platens += z.startswith("platen")
        a = cl.add(x, y)
        if nucleus is None and (a[0] >= NUCLEUS_SIZE or
                                math.hypot(a[4] - a[3], a[6] - a[5]) >= NUCLEUS_EXTENT_OVER_R * run["R"]):
            nucleus = (a[1] / a[0], a[2] / a[0])
    if nucleus is None:
        return "none", {}
    nz = g.zone(*nucleus)
    if nz == "centre" and centre > platens:
        v = "I"
    elif nz.startswith("platen") and 2 * platens > pre:
        v = "II"
    else:
        v = "mixed"
    return v, dict(nucleus_zone=nz, prepeak=pre, centre=centre, platens=platens)


def old_span_window(run):
    """Candidate B: the classifier of this build with its pre-peak window cut at the span.

    Breaks count as pre-peak up to min(peak time, the time a cluster first spans the disk),
    PHYSICS.md §4.5 item 6 (P_max is the largest load before the splitting crack spans); the
    nucleus, zones and tests are those of `old`."""
    g = Geometry(run["R"], run["d50"], run["b"])
    cl = Clusters(g)
    span_time = -1.0
    for t, x, y in run["breaks"]:
        a = cl.add(x, y)
        if span_time < 0 and a[7] and a[8]:
            span_time = t
    cut = dict(run)
    cut["peak"] = min(run["peak"], span_time) if span_time >= 0 else run["peak"]
    return old(cut)


DEFAULTS = dict(use_b=True, layer_counts_I=True, layer_counts_II=True, window_span=False, front="veto",
                attach=True, frontwin="all", confined=True)


def candidate(run, use_b, layer_counts_I, layer_counts_II, window_span, front, attach, frontwin, confined):
    """Issue 19's classifier changes, each a switch (see the module docstring)."""
    R, breaks = run["R"], run["breaks"]
    g = Geometry(R, run["d50"], run["b_measured"] if use_b else 0.0)
    cl = Clusters(g)
    span_time = -1.0
    for t, x, y in breaks:
        a = cl.add(x, y)
        if span_time < 0 and a[7] and a[8]:
            span_time = t
    if not breaks:
        return "none", {}
    roots = [cl.find(i) for i in range(len(breaks))]
    size, spans, outside = Counter(roots), {}, Counter()
    for i, r in enumerate(roots):
        _, x, y = breaks[i]
        s = spans.setdefault(r, [False, False])
        s[0] |= g.top(x, y)
        s[1] |= g.bottom(x, y)
        outside[r] += not g.in_layer(x, y)
    spanning = [r for r in size if spans[r][0] and spans[r][1]]
    main = max(spanning or list(size), key=lambda r: (outside[r], size[r], -r))
    members = [i for i in range(len(breaks)) if roots[i] == main]
    crack = [i for i in members if not g.in_layer(*breaks[i][1:])]
    cutoff = min(run["peak"], span_time) if window_span and span_time >= 0 else run["peak"]
    counts = {True: [0, 0, 0], False: [0, 0, 0]}  # layer left out?  [pre-peak, centre, platens]
    for t, x, y in breaks:
        if t > cutoff:
            continue
        z = g.zone(x, y)
        for leave_out in (True, False):
            if leave_out and g.in_layer(x, y):
                continue
            counts[leave_out][0] += 1
            counts[leave_out][1] += z == "centre"
            counts[leave_out][2] += z.startswith("platen")

    def is_crack(ids):
        if not ids:
            return False
        xs, ys = [breaks[i][1] for i in ids], [breaks[i][2] for i in ids]
        return len(ids) >= NUCLEUS_SIZE or math.hypot(max(xs) - min(xs), max(ys) - min(ys)) >= NUCLEUS_EXTENT_OVER_R * R

    pre2, _, platens2 = counts[layer_counts_II]
    if not is_crack(members):
        return "none", dict(why="no cluster of N_n breaks or 0.2 R", macro=len(members))
    if not is_crack(crack):
        if confined:
            return ("II" if 2 * platens2 > pre2 else "mixed"), dict(why="macro-crack confined to the contact layer",
                                                                     macro=len(members))
        return "none", dict(why="macro-crack inside the contact layer", macro=len(members))
    nucleus = crack[:NUCLEUS_SIZE]
    nx = sum(breaks[i][1] for i in nucleus) / len(nucleus)
    ny = sum(breaks[i][2] for i in nucleus) / len(nucleus)
    nz = g.zone(nx, ny)
    t_nucleus = breaks[nucleus[-1]][0]
    crushed = sum(1 for i in members if g.in_layer(*breaks[i][1:]) and breaks[i][0] <= t_nucleus and breaks[i][2] * ny > 0)
    front_ids = crack
    if frontwin == "span" and span_time >= 0:
        front_ids = [i for i in crack if breaks[i][0] <= span_time] or crack
    k = max(1, int(FRONT_FRACTION * len(front_ids)))
    abs_y = [abs(breaks[i][2]) for i in front_ids]
    change = (sum(abs_y[-k:]) - sum(abs_y[:k])) / (k * R) if len(front_ids) >= 2 else 0.0
    direction = "c2p" if change >= FRONT_MIN_CHANGE else "p2c" if change <= -FRONT_MIN_CHANGE else "unclear"
    pre1, centre1, platens1 = counts[layer_counts_I]
    ok_I = {"veto": direction != "p2c", "none": True, "require": direction == "c2p"}[front]
    ok_II = {"veto": direction != "c2p", "none": True, "require": direction == "p2c"}[front]
    at_platen = nz.startswith("platen") or (attach and nz == "elsewhere" and crushed > 0)
    if nz == "centre" and centre1 > platens1 and ok_I:
        v = "I"
    elif at_platen and 2 * platens2 > pre2 and ok_II:
        v = "II"
    else:
        v = "mixed"
    return v, dict(nucleus_zone=nz, nucleus=(round(nx / R, 2), round(ny / R, 2)), crushed_before=crushed,
                   counts_I=counts[layer_counts_I], counts_II=counts[layer_counts_II], front=direction,
                   front_change=round(change, 2), macro=len(members), macro_outside_layer=len(crack))


def subset(run):
    if run.startswith("synthetic"):
        return "synthetic"
    return "design" if int(run[1:3]) % 2 == 1 else "held-out"


SUBSETS = ("design", "held-out", "synthetic")


def score(rows, runs, rule, show=False):
    agree = Counter()
    for r in rows:
        v, info = rule(runs[r["run"]])
        agree[subset(r["run"])] += v == r["label"]
        if show:
            print(f"  {r['run']:40s} {subset(r['run']):9s} label {r['label']:5s} verdict {v:5s} "
                  f"{'ok' if v == r['label'] else 'DIFFERS'} {info}")
    return agree


def main():
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        print(__doc__)
        return 1
    data = sys.argv[1]
    with open(os.path.join(data, "labels.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    totals = Counter(subset(r["run"]) for r in rows)
    contact_width = "--contact-width" in sys.argv
    runs = {r["run"]: load_run(os.path.join(data, r["run"]), contact_width) for r in rows}
    if "--check" in sys.argv:
        with open(sys.argv[sys.argv.index("--check") + 1], newline="") as f:
            built = {r["run"]: r["verdict"] for r in csv.DictReader(f)}
        wrong = [(r["run"], old(runs[r["run"]])[0], built.get(r["run"])) for r in rows
                 if old(runs[r["run"]])[0] != built.get(r["run"])]
        for run, mine, theirs in wrong:
            print(f"mirror differs from the build on {run}: {mine} against {theirs}")
        print(f"mirror of the classifier: {len(rows) - len(wrong)} of {len(rows)} verdicts as the build's")
        return 1 if wrong else 0

    def line(name, agree):
        return f"{name:10s} " + "  ".join(f"{s} {agree[s]}/{totals[s]}" for s in SUBSETS) + \
            f"  real {agree['design'] + agree['held-out']}/{totals['design'] + totals['held-out']}"

    show = "--show" in sys.argv
    print(line("old", score(rows, runs, old, show)))
    print(line("candidate", score(rows, runs, lambda run: candidate(run, **DEFAULTS), show)))
    print(line("B (span)", score(rows, runs, old_span_window, show)))
    if "--grid" in sys.argv:
        choices = dict(use_b=[True, False], layer_counts_I=[True, False], layer_counts_II=[True, False],
                       window_span=[True, False], front=["veto", "none", "require"], attach=[True, False],
                       frontwin=["all", "span"], confined=[True, False])
        results = []
        for values in itertools.product(*choices.values()):
            kw = dict(zip(choices, values))
            results.append((score(rows, runs, lambda run: candidate(run, **kw)), kw))
        best = max(a["design"] for a, _ in results)
        tied = [(a, kw) for a, kw in results if a["design"] == best]
        print(f"grid: {len(results)} configurations; best design score {best}/{totals['design']} "
              f"reached by {len(tied)}; their held-out scores: "
              + ", ".join(f"{k}/{totals['held-out']} x{n}" for k, n in sorted(Counter(a['held-out'] for a, _ in tied).items()))
              + "; synthetic: "
              + ", ".join(f"{k}/{totals['synthetic']} x{n}" for k, n in sorted(Counter(a['synthetic'] for a, _ in tied).items())))
        print("every configuration, (design, held-out) -> how many: "
              + ", ".join(f"({d}, {h}) x{n}" for (d, h), n in
                          sorted(Counter((a["design"], a["held-out"]) for a, _ in results).items())))
        for a, kw in tied:
            print("  tied:", line("", a), {k: v for k, v in kw.items() if v != DEFAULTS[k]} or "(the defaults)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
