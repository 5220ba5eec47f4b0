#!/usr/bin/env python3
"""What a Brazilian run writes for later reading holds the run's numbers.

usage: output_record_test.py OUTPUT_DIR [STATISTICS_INTERVAL]

Checks, on a finished run (the brazilian_2d example):
- results.h5 holds every column of statistics.csv (/statistics/<name>) and of
  events.csv (/events/: step, time_s, type as its code, x_m/y_m[/z_m] as
  position_m, nx/ny[/nz] as normal, bond_radius_m, id_a, id_b,
  platen_displacement_m, load_N) with the same values, each dataset with a
  "units" attribute equal to the unit written here by hand for each name;
- the VTU frames of the moments: vtu/*_first_break.vtu is the state one step
  after the first break of events.csv (frames carry the step count after the
  step, events the step they happened in), vtu/*_peak.vtu is at most one
  statistics interval before the step of P_f (summary.json peak_step); every
  .pvd lists its frames in time order, these two included;
- the frame arrays decode (zlib-compressed VTK layout, decoded here with zlib
  independently of the writer): particle diameter = 2 radius; bond damage 0
  for intact bonds and within [0, 1] for softening ones, tension at most the
  bond strength sigma_c A_bar (from the run's parameters.prm); contact normal
  forces positive;
- stress_during_loading.csv: at 50 and 90 % the first statistics row of the loading
  branch at or above that fraction of P_f, at 100 % the last row before the peak; 9
  circles on each diameter, the centre on both and equal to statistics.csv's centre
  columns; sigma0 = 2P/(pi D t); the Hondros circle mean of sigma_xx + sigma_yy at the
  centre is -2 sigma0 for any contact angle (the first invariant is harmonic: its circle
  mean is its centre value); the summary's centre ratio is the 100 % row's; the picture's
  centre curve is statistics.csv over sigma0.
"""
import base64
import csv
import json
import math
import os
import re
import struct
import sys
import zlib

import h5py

out = sys.argv[1]
interval = int(sys.argv[2]) if len(sys.argv) > 2 else 100
errors = []


def check(condition, message):
    if not condition:
        errors.append(message)


def close(a, b, rel=1e-9):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-300


def rows(name):
    with open(os.path.join(out, name), newline="") as f:
        return list(csv.DictReader(f))


summary = json.load(open(os.path.join(out, "summary.json")))
stats = rows("statistics.csv")
events = rows("events.csv")
h5 = h5py.File(os.path.join(out, "results.h5"), "r")

# --- results.h5 against the CSV files ----------------------------------------------
UNITS = {"step": "1", "time_s": "s", "displacement_top_m": "m", "displacement_bottom_m": "m",
         "platen_displacement_m": "m", "load_top_N": "N", "load_bottom_N": "N", "load_N": "N",
         "nominal_stress_Pa": "Pa", "bonds_intact": "1", "bonds_softening": "1", "bonds_broken": "1",
         "kinetic_J": "J", "stored_J": "J", "boundary_work_J": "J", "dissipated_J": "J",
         "dissipated_local_damping_J": "J", "dissipated_viscous_J": "J", "dissipated_friction_J": "J",
         "dissipated_bond_damage_J": "J", "energy_balance_error": "1", "centre_sigma_xx_Pa": "Pa",
         "centre_sigma_yy_Pa": "Pa", "contact_half_width_m": "m"}


def units(dataset):
    u = dataset.attrs.get("units")
    return u.decode() if isinstance(u, bytes) else u


for name in stats[0].keys():
    check(name in h5["statistics"], "results.h5 lacks /statistics/" + name)
    if name not in h5["statistics"]:
        continue
    d = h5["statistics"][name]
    check(units(d) == UNITS.get(name, "?"), "/statistics/%s units %r, expected %r" % (name, units(d), UNITS.get(name)))
    values = d[()]
    check(len(values) == len(stats), "/statistics/%s has %d rows, statistics.csv %d" % (name, len(values), len(stats)))
    bad = [k for k, r in enumerate(stats[:len(values)]) if not close(float(r[name]), float(values[k]))]
    check(not bad, "/statistics/%s differs from statistics.csv in %d rows (first %s)" % (name, len(bad), bad[:1]))

ev = h5["events"]
dim = 3 if "z_m" in events[0] else 2
codes = {"soft_onset": 0, "break_tensile": 1, "break_shear": 2}
columns = {"step": ("step", None, "1"), "time_s": ("time_s", None, "s"), "bond_radius_m": ("bond_radius_m", None, "m"),
           "id_a": ("id_a", None, "1"), "id_b": ("id_b", None, "1"),
           "platen_displacement_m": ("platen_displacement_m", None, "m"), "load_N": ("load_N", None, "N"),
           "type": ("type", None, "1")}
for k, c in enumerate("xyz"[:dim]):
    columns[c + "_m"] = ("position_m", k, "m")
    columns["n" + c] = ("normal", k, "1")
check(set(columns) == set(events[0].keys()), "events.csv columns %s, expected %s" % (sorted(events[0]), sorted(columns)))
for csv_name, (h5_name, component, unit) in columns.items():
    check(h5_name in ev, "results.h5 lacks /events/" + h5_name)
    if h5_name not in ev or csv_name not in events[0]:
        continue
    check(units(ev[h5_name]) == unit, "/events/%s units %r, expected %r" % (h5_name, units(ev[h5_name]), unit))
    data = ev[h5_name][()]
    check(len(data) == len(events), "/events/%s has %d rows, events.csv %d" % (h5_name, len(data), len(events)))
    for k, e in enumerate(events[:len(data)]):
        value = data[k] if component is None else data[k][component]
        expected = codes[e[csv_name]] if csv_name == "type" else float(e[csv_name])
        if not close(float(value), float(expected)):
            check(False, "/events/%s row %d: %r, events.csv %r" % (h5_name, k, value, e[csv_name]))
            break


# --- VTU frames ----------------------------------------------------------------------
def decode(xml, name, kind):
    """The values of DataArray @name (kind: struct code 'd' or 'q' or 'B')."""
    m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>\s*([A-Za-z0-9+/=]*)\s*</DataArray>' % name, xml)
    if m is None:
        check(False, "no DataArray " + name)
        return []
    text = m.group(1)
    if 'compressor="vtkZLibDataCompressor"' not in xml:
        raw = base64.b64decode(text)[8:]
    else:
        n_blocks = struct.unpack("<Q", base64.b64decode(text[:32])[:8])[0]
        header_chars = 4 * ((8 * (3 + n_blocks) + 2) // 3)
        header = struct.unpack("<%dQ" % (3 + n_blocks), base64.b64decode(text[:header_chars]))
        blob = base64.b64decode(text[header_chars:])
        raw, at = b"", 0
        for b in range(n_blocks):
            raw += zlib.decompress(blob[at:at + header[3 + b]])
            at += header[3 + b]
    size = struct.calcsize("<" + kind)
    return list(struct.unpack("<%d%s" % (len(raw) // size, kind), raw))


def pvd_entries(name):
    text = open(os.path.join(out, name + ".pvd")).read()
    return [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


first_break = next((int(e["step"]) for e in events if e["type"] != "soft_onset"), None)
check(first_break is not None, "the run has no break")
check(summary.get("vtu_first_break_step") == first_break + 1,
      "vtu_first_break_step %s, expected the first break's step + 1 = %s" % (summary.get("vtu_first_break_step"),
                                                                            first_break + 1))
peak_frame = summary.get("vtu_peak_step")
check(isinstance(peak_frame, int) and summary["peak_step"] - interval <= peak_frame <= summary["peak_step"],
      "vtu_peak_step %s not within one statistics interval (%d) before peak_step %s" %
      (peak_frame, interval, summary["peak_step"]))
for kind in ("particles", "bonds", "cracks", "contacts"):
    entries = pvd_entries(kind)
    times = [t for t, _ in entries]
    check(times == sorted(times), kind + ".pvd: frames not in time order")
    files = [f for _, f in entries]
    for label in ("peak", "first_break"):
        check("vtu/%s_%s.vtu" % (kind, label) in files, "%s.pvd does not list vtu/%s_%s.vtu" % (kind, kind, label))
        check(os.path.exists(os.path.join(out, "vtu", "%s_%s.vtu" % (kind, label))), "no vtu/%s_%s.vtu" % (kind, label))

particles = open(os.path.join(out, "vtu", "particles_peak.vtu")).read()
radius, diameter = decode(particles, "radius", "d"), decode(particles, "diameter", "d")
check(len(radius) > 0 and diameter == [2. * r for r in radius], "particle diameter is not 2 radius")
bonds = open(os.path.join(out, "vtu", "bonds_peak.vtu")).read()
status, damage, tension = decode(bonds, "status", "q"), decode(bonds, "damage", "d"), decode(bonds, "tension", "d")
check(len(status) == len(damage) == len(tension) > 0, "bond arrays of different lengths")
check(all(d == 0. for s, d in zip(status, damage) if s == 0) or
      max(abs(d) for s, d in zip(status, damage) if s == 0) < 1e-12, "an intact bond has damage")
check(all(0. <= d <= 1. for d in damage), "bond damage outside [0, 1]")


def bond_entry(name):
    """Material/Bond/<name> of the run's parameters.prm."""
    text = open(os.path.join(out, "parameters.prm")).read()
    block = text[text.index("subsection Material"):]
    block = block[block.index("subsection Bond"):]
    return float(re.search(r"set %s\s*=\s*(\S+)" % name, block).group(1))


# the bond strength sigma_c A_bar (A_bar = 2 R_bar t in 2D, pi R_bar^2 in 3D; R_bar = lambda min(R_a, R_b)):
# the largest is that of the largest particle
sigma_c, lam, t = bond_entry("Tensile strength"), bond_entry("Radius multiplier"), summary["thickness_m"]
r_bar = lam * max(radius)
bound = sigma_c * 2. * r_bar * t if dim == 2 else sigma_c * math.pi * r_bar ** 2
check(max(tension) <= bound * (1. + 1e-9), "a bond carries %g N, above the strength bound %g N" % (max(tension), bound))
contacts = open(os.path.join(out, "vtu", "contacts_peak.vtu")).read()
normal = decode(contacts, "normal_force", "d")
check(len(normal) > 0 and min(normal) > 0., "contact normal forces not all compressive (> 0)")


# --- the stresses against Hondros during the loading ------------------------------------
profiles = rows("stress_during_loading.csv")
pf, area = summary["peak_load_N"], math.pi * summary["diameter_m"] * summary["thickness_m"]
by_step = {int(r["step"]): r for r in stats}
branch = [r for r in stats if int(r["step"]) <= summary["peak_step"]]
for percent in ("50", "90", "100"):
    sel = [r for r in profiles if r["percent_of_failure_load"] == percent]
    check(len(sel) == 18, "stress_during_loading.csv: %d rows at %s %%, expected 9 on each diameter" % (len(sel), percent))
    if not sel:
        continue
    step, load = int(sel[0]["step"]), float(sel[0]["load_N"])
    check(step in by_step and close(float(by_step[step]["load_N"]), load),
          "%s %%: step %d is not a statistics row with that load" % (percent, step))
    if percent == "100":
        check(step == int(branch[-1]["step"]), "100 %%: step %d is not the last row before the peak" % step)
    else:
        f = int(percent) / 100.
        first = next(r for r in branch if float(r["load_N"]) >= f * pf)
        check(int(first["step"]) == step, "%s %%: step %d, but the first row at or above %.0f %% of P_f is %s" %
              (percent, step, 100 * f, first["step"]))
    check(all(r["dem_only"] == "1" for r in sel), "%s %%: a circle of an all-particle disk is not DEM-only" % percent)
    s0 = float(sel[0]["sigma0_Pa"])
    check(close(s0, 2. * load / area), "%s %%: sigma0 %g is not 2P/(pi D t)" % (percent, s0))
    centre = [r for r in sel if float(r["rho"]) == 0.]
    check(len(centre) == 2, "%s %%: the centre is not on both diameters" % percent)
    if centre and step in by_step:
        c = centre[0]
        check(close(float(c["sigma_xx_Pa"]), float(by_step[step]["centre_sigma_xx_Pa"])) and
              close(float(c["sigma_yy_Pa"]), float(by_step[step]["centre_sigma_yy_Pa"])),
              "%s %%: the centre circle differs from statistics.csv" % percent)
        # Hondros: the first invariant is harmonic, so its mean over the centre circle is its centre
        # value, sigma0 (sin 2a/a - 1) - sigma0 (sin 2a/a + 1) = -2 sigma0 for every contact angle a
        trace = (float(c["hondros_xx_Pa"]) + float(c["hondros_yy_Pa"])) / s0
        check(abs(trace + 2.) < 1e-6, "%s %%: Hondros circle mean of the first invariant %.9g sigma0, not -2" %
              (percent, trace))
        if percent == "100":
            ratio = summary["centre_stress_over_sigma0_at_peak"]
            check(close(ratio[0], float(c["sigma_xx_Pa"]) / s0) and close(ratio[1], float(c["sigma_yy_Pa"]) / s0),
                  "summary centre_stress_over_sigma0_at_peak differs from the CSV")

# the picture draws those numbers (the centre curves are statistics.csv over sigma0)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "apps"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import plot_results  # noqa: E402

kept = []
plt.close = lambda fig=None: kept.append(fig) if isinstance(fig, matplotlib.figure.Figure) else None
import tempfile  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    plot_results.stress_against_hondros(out, stats, summary, os.path.join(tmp, "s.png"), "")
    check(os.path.exists(os.path.join(tmp, "s.png")), "stress_vs_hondros.png not written")
check(len(kept) == 1, "the stress picture made %d figures" % len(kept))
if kept:
    line = kept[0].axes[0].lines[0]
    shown = [r for r in branch if float(r["load_N"]) > 0.02 * pf]
    expected = [float(r["centre_sigma_xx_Pa"]) / (2. * float(r["load_N"]) / area) for r in shown]
    check(len(line.get_ydata()) == len(expected) and all(close(a, b) for a, b in zip(line.get_ydata(), expected)),
          "the centre sigma_xx curve is not statistics.csv over sigma0")

if errors:
    print("\n".join(errors))
    sys.exit(1)
print("output record: results.h5 = statistics.csv + events.csv with units; frames at the first break (step %d) and "
      "the peak (step %d, P_f at %d); %d particles, %d bonds, %d contacts in the peak frame" %
      (first_break + 1, peak_frame, summary["peak_step"], len(radius), len(status), len(normal)))
