#!/usr/bin/env python3
"""Agreement of a failure-scenario classifier with the hand labels.

Usage: failure_labels_report.py DATA_DIR [--verdicts FILE.csv] [--kind real|synthetic|all] [--split]

DATA_DIR holds labels.csv (run,dimension,platens,label,reason,
classifier_at_labelling,kind).  By default the verdict compared is the stored
classifier_at_labelling; --verdicts FILE.csv (columns run,verdict) compares a
new classifier's verdicts instead (e.g. recomputed from DATA_DIR/RUN/events.csv).
Rows without a verdict are listed apart.  Prints the confusion table
(rows: label, columns: verdict), the agreement and the disagreements; --split
adds the agreement per subset: design (the odd-numbered real runs r01, r03, ...,
which a classifier change may be tuned on), held-out (the even-numbered real
runs, only scored) and synthetic (BENCHMARKS.md "Failure classifier against the
labelled runs").
Exit status 0 (a report, not a test); 1 for a usage error.
"""
import csv
import os
import sys

CLASSES = ["I", "II", "mixed", "none"]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def option(name, default):
    if name in sys.argv:
        return sys.argv[sys.argv.index(name) + 1]
    return default


def subset(run):
    """design: odd-numbered real runs; held-out: even-numbered ones; synthetic: the hand-made sets."""
    if run.startswith("synthetic/"):
        return "synthetic"
    return "design" if int(run[1:3]) % 2 == 1 else "held-out"


def main():
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        print(__doc__)
        return 1
    labels = read_rows(os.path.join(sys.argv[1], "labels.csv"))
    kind = option("--kind", "all")
    if kind != "all":
        labels = [r for r in labels if r.get("kind", "real") == kind]
    verdict_file = option("--verdicts", None)
    if verdict_file:
        new = {r["run"]: r["verdict"] for r in read_rows(verdict_file)}
        verdicts = {r["run"]: new.get(r["run"], "") for r in labels}
    else:
        verdicts = {r["run"]: r["classifier_at_labelling"] for r in labels}
    judged = [r for r in labels if verdicts[r["run"]]]
    missing = [r["run"] for r in labels if not verdicts[r["run"]]]
    columns = CLASSES + sorted({verdicts[r["run"]] for r in judged} - set(CLASSES))
    table = {(a, b): 0 for a in CLASSES for b in columns}
    for r in judged:
        table[(r["label"], verdicts[r["run"]])] += 1
    source = verdict_file or "classifier_at_labelling"
    print(f"labels: {len(labels)} ({kind}), verdicts from {source}: {len(judged)}")
    print("label \\ verdict " + "".join(f"{c:>8s}" for c in columns) + "   total")
    for a in CLASSES:
        counts = [table[(a, b)] for b in columns]
        print(f"{a:15s} " + "".join(f"{n:8d}" for n in counts) + f"{sum(counts):8d}")
    agree = sum(table[(a, a)] for a in CLASSES)
    share = 100.0 * agree / len(judged) if judged else 0.0
    print(f"agreement: {agree} / {len(judged)} ({share:.0f} %)")
    for r in judged:
        if r["label"] != verdicts[r["run"]]:
            print(f"  disagree: {r['run']}: label {r['label']}, verdict {verdicts[r['run']]}")
    if "--split" in sys.argv:
        for name in ("design", "held-out", "synthetic"):
            rows = [r for r in judged if subset(r["run"]) == name]
            if rows:
                hits = sum(r["label"] == verdicts[r["run"]] for r in rows)
                print(f"  {name}: {hits} / {len(rows)}")
    if missing:
        print("no verdict: " + ", ".join(missing))
    return 0


if __name__ == "__main__":
    sys.exit(main())
