#!/usr/bin/env python3
"""Print one value of a JSON file (a summary.json) for the shell tests.

usage: json_value.py FILE KEY [KEY ...]     (nested keys: json_value.py FILE provenance commit)
       json_value.py --same A B [--ignore KEY,...]   (exit 1 unless A and B hold the same object;
                                                      keys holding "wall_time" are always ignored)

Exits 1 with a message naming the file and key when the file is not JSON, the key
is missing, or the value is null (how a NaN or inf is written) or not finite.
Strings print bare, booleans as true/false, numbers with full precision.
"""
import json
import math
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"{path}: cannot be read as JSON ({e})")


def main():
    a = sys.argv[1:]
    if len(a) >= 3 and a[0] == "--same":
        ignore = set(a[4].split(",")) if len(a) >= 5 and a[3] == "--ignore" else set()
        x, y = load(a[1]), load(a[2])
        for d in (x, y):
            for k in list(d):
                if k in ignore or "wall_time" in k:
                    d.pop(k)
        if x != y:
            keys = sorted(set(x) | set(y))
            diff = [f"  {k}: {x.get(k)!r} against {y.get(k)!r}" for k in keys if x.get(k) != y.get(k)]
            sys.exit(f"{a[1]} and {a[2]} differ:\n" + "\n".join(diff))
        return
    if len(a) < 2:
        sys.exit(__doc__)
    v = load(a[0])
    for k in a[1:]:
        if not isinstance(v, dict) or k not in v:
            sys.exit(f"{a[0]}: no key {'/'.join(a[1:])}")
        v = v[k]
    if v is None:
        sys.exit(f"{a[0]}: {'/'.join(a[1:])} is null (a NaN or inf)")
    if isinstance(v, bool):
        print("true" if v else "false")
    elif isinstance(v, (int, float)):
        if not math.isfinite(v):
            sys.exit(f"{a[0]}: {'/'.join(a[1:])} is {v}")
        print(repr(v))
    elif isinstance(v, str):
        print(v)
    else:
        print(json.dumps(v))


if __name__ == "__main__":
    main()
