#!/usr/bin/env python3
"""The peripheral softening onset tends to the brittle bond (issue 19, PHYSICS.md §2.4).

usage: peripheral_limit_test.py CARNEIRO SOURCE_DIR WORKDIR

Runs the uniaxial-compression and direct-tension examples (the ctest size) three
times each: brittle bonds (Material/Bond/Brittle = true), the peripheral onset
with Softening coefficient = 1e4 (a softening branch 1e-4 u_c long), and the
paper-literal normal onset with the same coefficient.  The issue's target: the
peripheral mode at beta = 1e4 gives the brittle UCS and UTS within 2 %.  (The
example's own spread under a 1e-12 position perturbation is about 1e-4 of
these strengths, tests/reference/; 2 % is the issue's bound.)  The normal onset
is printed beside it: its bonds carry any moment until they break in shear, so
it need not meet the brittle strengths.
"""
import json
import os
import subprocess
import sys

carneiro, src, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
size = ["--set", "Specimen/Width=0.0125", "--set", "Specimen/Height=0.025", "--set", "Output/Write VTU=false",
        "--set", "Output/Plots=false"]
modes = {"brittle": ["--set", "Material/Bond/Brittle=true"],
         "peripheral 1e4": ["--set", "Material/Bond/Softening onset=peripheral",
                            "--set", "Material/Bond/Softening coefficient=1e4"],
         "normal 1e4": ["--set", "Material/Bond/Softening coefficient=1e4"]}
errors = []
for scene in ("uniaxial_2d", "direct_tension_2d"):
    strength = {}
    for mode, sets in modes.items():
        out = os.path.join(work, scene + "_" + mode.replace(" ", "_"))
        cmd = [carneiro, os.path.join(src, "apps", scene + ".prm"), "--output", out, "--threads", "1"] + size + sets
        run = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if run.returncode != 0:
            errors.append("%s %s: exit code %d\n%s" % (scene, mode, run.returncode, run.stdout[-2000:]))
            continue
        s = json.load(open(os.path.join(out, "summary.json")))
        value = s.get("peak_stress_Pa")
        if not isinstance(value, (int, float)) or not abs(value) > 0:
            errors.append("%s %s: peak_stress_Pa %r" % (scene, mode, value))
            continue
        strength[mode] = abs(value)
    if len(strength) == 3:
        b = strength["brittle"]
        print("%s: brittle %.4g MPa, peripheral beta 1e4 %.4g MPa (%+.2f %%), normal beta 1e4 %.4g MPa (%+.2f %%)" % (
            scene, b / 1e6, strength["peripheral 1e4"] / 1e6, 100 * (strength["peripheral 1e4"] / b - 1),
            strength["normal 1e4"] / 1e6, 100 * (strength["normal 1e4"] / b - 1)))
        if abs(strength["peripheral 1e4"] / b - 1) > 0.02:
            errors.append("%s: the peripheral onset at beta = 1e4 is %.2f %% from the brittle strength (> 2 %%)" % (
                scene, 100 * (strength["peripheral 1e4"] / b - 1)))
if errors:
    print("\n".join(errors))
    sys.exit(1)
