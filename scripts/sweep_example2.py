#!/usr/bin/python3
"""Sweeps Example 2 (configs/examples/example2-gmesh3.json) over the charge's loading density
and the block's size, runs the coupler on each scene and tables what the model responds with:
peak gas pressure, work done by the gas, escaped gas mass, crack count.

Usage:  /usr/bin/python3 scripts/sweep_example2.py [--coupler build/release/bin/coupler]
            [--end-time 1e-3] [--out results/sweep-example2]

The G-mesh keeps G-mesh 3's spacing (1/12 m) and always covers twice the block's size, so the
hole keeps its nine gas nodes; the hole stays 0.33 m. Writes <out>/sweep.md (a Markdown table,
docs/EXAMPLES.md quotes it) and <out>/sweep.csv, and says whether peak pressure and work rise
monotonically over the charge sweep.
"""
import argparse
import copy
import csv
import json
import os
import subprocess
import sys
import time

from work_precision_lib.runner import read_histories  # one reader of histories.csv

DENSITIES = [700.0, 850.0, 1000.0]  # kg/m^3: ANFO's loading densities span about 0.7-1.1 g/cm^3
SIZES = [0.75, 1.0, 1.5]  # m, the side of the square block


def first(h, names, reduce):
    for n in names:
        if n in h:
            return reduce(h[n])
    return float("nan")


def scene_for(base, density, size, end_time, folder):
    s = copy.deepcopy(base)
    name = f"sweep-rho{int(density)}-L{size:g}"
    s["scene"]["name"] = name
    s["scene"]["end_time"] = end_time
    s["scene"]["output"] = {"every": end_time, "folder": os.path.join(folder, name)}
    a = 1.0 / 12.0
    cells = int(round(2.0 * size / a))
    s["grid"] = {"origin": [-size, -size], "cell_size": 2.0 * size / cells, "cells": [cells, cells]}
    s["gas"]["explosive"]["density"] = density
    s["solid"]["geometry"]["size"] = [size, size]
    return name, s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--coupler", default="build/release/bin/coupler")
    ap.add_argument("--base", default="configs/examples/example2-gmesh3.json")
    ap.add_argument("--end-time", type=float, default=1e-3)
    ap.add_argument("--out", default="results/sweep-example2")
    args = ap.parse_args()
    if not os.path.exists(args.coupler):
        sys.exit(f"sweep_example2.py: {args.coupler} not found: build first "
                 "(cmake --preset release && cmake --build --preset release)")
    with open(args.base) as f:
        base = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    runs = [(d, 1.0) for d in DENSITIES] + [(850.0, L) for L in SIZES if L != 1.0]
    for density, size in runs:
        name, scene = scene_for(base, density, size, args.end_time, os.path.abspath(args.out))
        path = os.path.join(args.out, name + ".json")
        with open(path, "w") as f:
            json.dump(scene, f, indent=2)
        t0 = time.time()
        # a sweep explores settings beyond the targets: a missed one is a result, not a failure
        r = subprocess.run([args.coupler, "--quiet", "--accept-missed-targets", path],
                           capture_output=True, text=True)
        wall = time.time() - t0
        if r.returncode != 0:
            print(f"{name}: FAILED (exit {r.returncode})\n{r.stdout}\n{r.stderr}", file=sys.stderr)
            rows.append({"run": name, "density": density, "size": size, "status": "failed"})
            continue
        h = read_histories(os.path.join(args.out, name, "histories.csv"))
        row = {
            "run": name, "density": density, "size": size, "status": "ok", "wall_s": wall,
            "peak_pressure_MPa": first(h, ["gas.peak_pressure"], max) / 1e6,
            "gas_work_MJ": first(h, ["gas.work"], lambda v: v[-1]) / 1e6,
            "escaped_mass_kg": first(h, ["gas.escaped_mass"], lambda v: v[-1]),
            "cracked_elements": first(h, ["solid.cracked_elements"], lambda v: v[-1]),
            "crack_edges": first(h, ["solid.crack_edges", "solid.crack_faces"], lambda v: v[-1]),
        }
        rows.append(row)
        print(f"{name}: peak {row['peak_pressure_MPa']:.0f} MPa, work {row['gas_work_MJ']:.3f} MJ, "
              f"escaped {row['escaped_mass_kg']:.3g} kg, {row['crack_edges']:.0f} crack edges, "
              f"{wall:.1f} s")
    keys = ["run", "density", "size", "status", "wall_s", "peak_pressure_MPa", "gas_work_MJ",
            "escaped_mass_kg", "cracked_elements", "crack_edges"]
    with open(os.path.join(args.out, "sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    lines = ["| charge density (kg/m³) | block (m) | peak pressure (MPa) | work by the gas (MJ) | "
             "escaped gas (kg) | cracked elements | crack-face edges | wall (s) |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {r['density']:.0f} | {r['size']:g} | failed | | | | | |")
            continue
        lines.append(f"| {r['density']:.0f} | {r['size']:g} | {r['peak_pressure_MPa']:.0f} | "
                     f"{r['gas_work_MJ']:.3f} | {r['escaped_mass_kg']:.3g} | "
                     f"{r['cracked_elements']:.0f} | {r['crack_edges']:.0f} | {r['wall_s']:.1f} |")
    charge = [r for r in rows if r["size"] == 1.0 and r["status"] == "ok"]
    charge.sort(key=lambda r: r["density"])
    mono_p = all(a["peak_pressure_MPa"] < b["peak_pressure_MPa"] for a, b in zip(charge, charge[1:]))
    mono_w = all(a["gas_work_MJ"] < b["gas_work_MJ"] for a, b in zip(charge, charge[1:]))
    lines.append("")
    lines.append(f"Over the charge sweep the peak pressure {'rises' if mono_p else 'does NOT rise'} "
                 f"monotonically and the work {'rises' if mono_w else 'does NOT rise'} monotonically.")
    with open(os.path.join(args.out, "sweep.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if (mono_p and mono_w and len(charge) == len(DENSITIES)) else 1


if __name__ == "__main__":
    sys.exit(main())
