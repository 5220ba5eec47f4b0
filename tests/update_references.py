#!/usr/bin/env python3
"""Regenerate tests/reference/NAME.json for every example scene ctest runs.

usage: update_references.py BUILD_DIR [--jobs N] [--perturbations M] [--only NAME,...]

For each ctest `example_NAME` (its scene file, kind and overrides are read from
`ctest --show-only=json-v1`, so the reference runs are exactly the ctest runs),
run the scene once as it is and M times with Packing/Position perturbation =
1e-12 (seeds 1..M), and store for each selected quantity the unperturbed value
and its spread (largest deviation of a perturbed run).  tests/compare_reference.py
turns the spread into the tolerance.  Called by tests/update_references.sh.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

PERTURBATION = 1e-12
# summary keys never compared: times of this machine, provenance, and the steps of the labelled
# VTU frames (the references are made with Output/Write VTU = false, the example ctests write VTU)
EXCLUDED = ("wall_time", "provenance", "timings", "vtu_")
# statistics.csv columns kept, by kind, at 1/4, 1/2, 3/4 of the peak step and at the peak
COLUMNS = {
    "brazilian": ["load_N", "platen_displacement_m", "bonds_broken", "stored_J"],
    "calibration": ["axial_stress_Pa", "axial_strain", "bonds_broken", "stored_J"],
}
FRACTIONS = (0.25, 0.5, 0.75, 1.0)


def examples(build_dir):
    out = subprocess.run(["ctest", "--test-dir", build_dir, "--show-only=json-v1", "-R", "^example_"],
                         check=True, capture_output=True, text=True).stdout
    result = {}
    for t in json.loads(out)["tests"]:
        d = {}
        for a in t["command"]:
            if a.startswith("-D") and "=" in a:
                k, v = a[2:].split("=", 1)
                d[k] = v
        name = t["name"][len("example_"):]
        args = [a for a in d.get("ARGS", "").split(";") if a]
        result[name] = {"carneiro": d["CARNEIRO"], "prm": d["PRM"], "kind": d.get("KIND", "brazilian"), "args": args}
    return result


def run(example, out_dir, seed):
    cmd = [example["carneiro"], example["prm"], "--output", out_dir, "--threads", "1",
           "--set", "Output/Plots=false", "--set", "Output/Write VTU=false"]
    for a in example["args"]:
        cmd += ["--set", a]
    if seed:
        cmd += ["--set", f"Packing/Position perturbation={PERTURBATION}", "--set", f"Packing/Perturbation seed={seed}"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {p.returncode}:\n{p.stderr}")
    with open(out_dir + "/summary.json") as f:
        summary = json.load(f)
    stats = {}
    path = out_dir + "/statistics.csv"
    if os.path.exists(path):
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                stats[int(float(r["step"]))] = r
    return summary, stats


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def reference_of(name, example, runs):
    (summary, stats), perturbed = runs[0], runs[1:]
    ref = {"example": name, "regenerate": "tests/update_references.sh",
           "commit": summary.get("provenance", {}).get("commit", "unknown"),
           "perturbation": {"fraction_of_radius": PERTURBATION, "runs": len(perturbed)},
           "summary": {}, "statistics": {}}
    for key, v in summary.items():
        if any(x in key for x in EXCLUDED) or isinstance(v, (list, dict)):
            continue
        if v is None or (is_number(v) and not math.isfinite(v)):
            raise RuntimeError(f"{name}: the reference run has {key} = null: fix the scene before storing it")
        if is_number(v):
            spread = 0.0
            for s, _ in perturbed:
                w = s.get(key)
                if not is_number(w) or not math.isfinite(w):
                    raise RuntimeError(f"{name}: a perturbed run has {key} = {w!r}")
                spread = max(spread, abs(w - v))
            ref["summary"][key] = {"value": v, "spread": spread}
        else:
            ref["summary"][key] = {"value": v, "stable": all(s.get(key) == v for s, _ in perturbed)}
    columns = COLUMNS.get(example["kind"], [])
    if columns and stats:
        steps = sorted(stats)
        peak = max(steps, key=lambda k: abs(float(stats[k][columns[0]])))  # load or axial stress
        chosen = sorted({max(k for k in steps if k <= f * peak) for f in FRACTIONS if any(k <= f * peak for k in steps)})
        for step in chosen:
            for c in columns:
                v = float(stats[step][c])
                spread = 0.0
                for _, st in perturbed:
                    if step not in st:
                        raise RuntimeError(f"{name}: a perturbed run has no statistics row at step {step}")
                    spread = max(spread, abs(float(st[step][c]) - v))
                ref["statistics"][f"{c}@{step}"] = {"value": v, "spread": spread}
    return ref


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build_dir")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--perturbations", type=int, default=3)
    ap.add_argument("--only", default="")
    ap.add_argument("--output", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference"))
    a = ap.parse_args()
    ex = examples(a.build_dir)
    if a.only:
        ex = {k: v for k, v in ex.items() if k in a.only.split(",")}
    work = tempfile.mkdtemp(prefix="carneiro_references_")
    jobs = {}
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for name, e in ex.items():
            # an FE-only scene has no particles to perturb
            n = 0 if e["kind"] == "hondros_fe" else a.perturbations
            for seed in range(n + 1):
                jobs[(name, seed)] = pool.submit(run, e, f"{work}/{name}/{seed}", seed)
        results = {}
        for (name, seed), fut in jobs.items():
            results.setdefault(name, {})[seed] = fut.result()
    os.makedirs(a.output, exist_ok=True)
    for name, r in sorted(results.items()):
        ref = reference_of(name, ex[name], [r[s] for s in sorted(r)])
        with open(f"{a.output}/{name}.json", "w") as f:
            json.dump(ref, f, indent=1)
            f.write("\n")
        moved = {k: e for k, e in ref["summary"].items() if e.get("spread", 0) > 0 or not e.get("stable", True)}
        print(f"{name}: {len(ref['summary'])} summary values ({len(moved)} moved by the perturbation), "
              f"{len(ref['statistics'])} statistics values -> {a.output}/{name}.json")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
