#!/usr/bin/env python3
"""Every bounded entry refuses a value just beyond its upper bound.

usage: entry_bounds_test.py CARNEIRO SCENE.prm

Reads every entry and its pattern from `carneiro --print-parameters`; for each
number entry with a finite upper bound B (integers: B + 1; floating point:
B (1 + 1e-6), or 1e-6 for B = 0) runs `carneiro SCENE.prm --set Entry=value`
and requires exit code 1 (bad input, nothing run), a message naming the entry
and the value, and no summary.json.  The lower bounds and values inside the
range but extreme are tests/bad_input_test.sh's and extremes_ci's.
"""
import os
import re
import subprocess
import sys
import tempfile

carneiro, prm = sys.argv[1:3]
listing = subprocess.run([carneiro, "--print-parameters"], capture_output=True, text=True, check=True).stdout
pattern = re.compile(r"^( *)set (.+?) += +(An integer n such that|A floating point number v such that) "
                     r"(\S+) <= [nv] <= (\S+)")
stack, entries = [], []
for line in listing.splitlines():
    m = re.match(r"^( *)subsection (.+)$", line)
    if m:
        depth = len(m.group(1)) // 2
        stack = stack[:depth] + [m.group(2).strip()]
        continue
    m = pattern.match(line)
    if m:
        depth = len(m.group(1)) // 2
        upper = m.group(5)
        if upper in ("MAX_DOUBLE", "2147483647"):
            continue
        path = "/".join(stack[:depth] + [m.group(2).strip()])
        if m.group(3).startswith("An integer"):
            value = str(int(upper) + 1)
        else:
            b = float(upper)
            value = repr(b * (1 + 1e-6) if b > 0 else b + 1e-6)
        entries.append((path, value))
if len(entries) < 20:
    sys.exit(f"only {len(entries)} bounded entries found in --print-parameters: the listing format changed")
failures = []
work = tempfile.mkdtemp(prefix="carneiro_bounds_")
for k, (path, value) in enumerate(entries):
    out = f"{work}/{k}"
    p = subprocess.run([carneiro, prm, "--output", out, "--threads", "1", "--set", f"{path}={value}"],
                       capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    name = path.split("/")[-1]
    text = p.stdout + p.stderr
    if p.returncode != 1:
        failures.append(f"{path} = {value}: exit {p.returncode}, expected 1")
    elif name not in text or value not in text:
        failures.append(f"{path} = {value}: the message does not name the entry and the value: {text.strip()[:200]}")
    elif os.path.exists(out + "/summary.json"):
        failures.append(f"{path} = {value}: a summary.json was written")
print(f"{len(entries)} bounded entries, each refused just above its upper bound" if not failures else "")
if failures:
    sys.exit("\n".join(failures))
