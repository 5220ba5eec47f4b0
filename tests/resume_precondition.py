#!/usr/bin/env python3
"""Check that the events a resume test's stop was placed after happened before it.

usage: resume_precondition.py FULL CUT STOP CONDITION [CONDITION ...]

FULL is the uninterrupted run's output directory, CUT a copy of the
interrupted run's output taken before the resume (events.csv, summary.json,
statistics.csv as the interruption left them), STOP the step it stopped at.
Conditions:
  breaks>=N         at least N break events (type break_*) in CUT/events.csv, all at steps <= STOP
  events>=N         at least N events of any type there
  TYPE>=N           at least N events of type TYPE (soft_onset, break_tensile, break_shear)
  summary:KEY>=N    CUT/summary.json KEY (a finite number) is at least N
  peak              the peak is behind the stop: CUT/summary.json peak_load_N equals FULL's
                    (the maximum of the whole run was reached before STOP) and the full run's
                    statistics.csv row of the largest load (load_N; calibration scenes: the
                    mean of load_top_N and load_bottom_N) comes at a step <= STOP with a
                    later row below it
Exits 1 naming the unmet condition; a missing file or key, a null, NaN or inf fails too.
"""
import csv
import json
import math
import re
import sys


def fail(msg):
    sys.exit("precondition not met: " + msg)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: cannot be read as JSON ({e})")


def number(d, key, path):
    v = d.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        fail(f"{path}: {key} is {v!r}, not a finite number")
    return v


def rows(path):
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: cannot be read ({e})")


def main():
    a = sys.argv[1:]
    if len(a) < 4:
        sys.exit(__doc__)
    full, cut, stop = a[0], a[1], int(a[2])
    events = None
    for cond in a[3:]:
        if cond == "peak":
            s_full = load_json(f"{full}/summary.json")
            s_cut = load_json(f"{cut}/summary.json")
            p_full = number(s_full, "peak_load_N", f"{full}/summary.json")
            p_cut = number(s_cut, "peak_load_N", f"{cut}/summary.json")
            if p_cut != p_full:
                fail(f"peak_load_N = {p_cut!r} N at the stop (step {stop}), {p_full!r} N in the full run: "
                     "the peak comes after the stop")
            st = rows(f"{full}/statistics.csv")
            # load_N (Brazilian), the mean of the platens' loads (calibration scenes, as their peak)
            loads = [(float(r["load_N"]) if "load_N" in r else 0.5 * (float(r["load_top_N"]) + float(r["load_bottom_N"])),
                      int(r["step"])) for r in st]
            if not loads or not all(math.isfinite(x) for x, _ in loads):
                fail(f"{full}/statistics.csv: no finite load_N column")
            i = max(range(len(loads)), key=lambda k: loads[k][0])
            if loads[i][1] > stop:
                fail(f"the full run's largest load_N row is at step {loads[i][1]}, after the stop {stop}")
            if not any(x < loads[i][0] for x, s in loads[i + 1:] if s <= stop):
                fail(f"no statistics row between the peak (step {loads[i][1]}) and the stop {stop} has a lower load")
            print(f"peak {p_cut:.6g} N at step {loads[i][1]} (statistics row), before the stop {stop}")
            continue
        m = re.fullmatch(r"summary:(\w+)>=([0-9.eE+-]+)", cond)
        if m:
            key, n = m.group(1), float(m.group(2))
            v = number(load_json(f"{cut}/summary.json"), key, f"{cut}/summary.json")
            if v < n:
                fail(f"{key} = {v!r} at the stop (step {stop}), expected at least {m.group(2)}")
            print(f"{key} = {v!r} at the stop (>= {m.group(2)})")
            continue
        m = re.fullmatch(r"(breaks|events|soft_onset|break_tensile|break_shear)>=([0-9]+)", cond)
        if not m:
            sys.exit(f"unknown condition {cond!r}\n" + __doc__)
        if events is None:
            events = rows(f"{cut}/events.csv")
            late = [int(r["step"]) for r in events if int(r["step"]) > stop]
            if late:
                fail(f"{cut}/events.csv has events after the stop step {stop} (step {late[0]})")
        kind, n = m.group(1), int(m.group(2))
        match = {"events": lambda t: True, "breaks": lambda t: t.startswith("break")}.get(kind, lambda t: t == kind)
        got = [int(r["step"]) for r in events if match(r["type"])]
        if len(got) < n:
            fail(f"{len(got)} {kind} event(s) before the stop step {stop}, expected at least {n}")
        print(f"{len(got)} {kind} event(s) before the stop step {stop} (>= {n}; the {n}th at step {got[n - 1]})"
              if n > 0 else f"{len(got)} {kind} event(s)")


if __name__ == "__main__":
    main()
