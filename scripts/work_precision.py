#!/usr/bin/python3
"""Work-precision report: error against run time for every scheme, integrator and resolution.

Usage:  /usr/bin/python3 scripts/work_precision.py [--build] [--bin build/release/bin]
            [--out results/work-precision] [--doc docs/WORK-PRECISION.md]
            [--only coupled,permeable,gas,flow,g3,g4,solid,s1] [--quick] [--resume] [--timeout 1800]

Runs the coupler on families of scenes derived from the shipped examples (the window, the
G-mesh spacing, the solid element size, the time-step safety factors; serial-explicit,
parallel-explicit, implicit with each accelerator, the adaptive window where the build has it;
the explicit and the implicit gas integrators on a sealed and on a flooded rock; the
verification cases G3, G4, S1 and S3 of docs/PHYSICS.md §4 as scenes), measures each run's wall time and CPU time
(user + system of the coupler and its participants, from getrusage of the reaped children),
takes the quantities of interest from its histories.csv, run.json and field files, and
writes a Markdown page with its plots (docs/WORK-PRECISION.md and docs/work-precision/*.png):
the error of each quantity against the scene's reference (exact where one exists, else the
finest run of the family, named), the observed orders, the conservation figures beside each
point, failed runs marked, the machine, its load and the build flags. What each family is and
how its reference is chosen: docs/WORK-PRECISION.md, "How the report is made".

--build configures and builds the release preset's three programs first (a clean build when
build/release does not exist). --resume reuses a run whose record matches the scene and the
programs' version (for regenerating the page after an interrupted sweep); without it every
run is made again. --quick runs three points per family at short end times, to try the script.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from work_precision_lib import families, report, runner  # noqa: E402


def build_release(root):
    subprocess.run(["cmake", "--preset", "release"], cwd=root, check=True)
    subprocess.run(["cmake", "--build", "--preset", "release", "-j", str(os.cpu_count() or 2),
                    "--target", "coupler", "gas_solver", "solid_solver"], cwd=root, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/release/bin")
    ap.add_argument("--out", default="results/work-precision")
    ap.add_argument("--doc", default="docs/WORK-PRECISION.md")
    ap.add_argument("--only", default=",".join(families.SCENES))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--build", action="store_true")
    ap.add_argument("--timeout", type=float, default=1800.0, help="seconds per run")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(root)
    if args.build:
        build_release(root)
    coupler = os.path.join(args.bin, "coupler")
    if not os.access(coupler, os.X_OK):
        sys.exit(f"work_precision: {coupler} is not an executable: build the release preset "
                 f"(--build) or give --bin")
    env = runner.Environment.probe(coupler, args.bin)
    scenes = []
    for name in args.only.split(","):
        if name not in families.SCENES:
            sys.exit(f"work_precision: --only {name}: no such scene family; "
                     f"choose from {', '.join(families.SCENES)}")
        scenes.append(families.SCENES[name](env, args.quick))
    records = {}
    for k, scene in enumerate(scenes, 1):  # the page after each scene: a partial sweep is read
        records.update(runner.run_all([scene], env, args.out, args.resume, args.timeout))
        report.write(scenes[:k], records, env, args.doc, args.quick)
    failed = sum(1 for r in records.values() if r["status"] != "completed")
    print(f"work_precision: {len(records)} runs, {failed} did not complete (marked in the report); "
          f"wrote {args.doc}")


if __name__ == "__main__":
    main()
