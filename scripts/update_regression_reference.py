#!/usr/bin/python3
"""Regenerates the reference of the Example 2 regression test
(tests/regression/test_example2_regression.cpp): runs the shipped scene
configs/examples/example2-gmesh3.json to 0.2 ms exactly as the test does, and writes the
columns the test compares, at every coupling window, to
tests/regression/data/example2_gmesh3_histories.csv, with a header saying the commit and the
build it came from.

Usage:  /usr/bin/python3 scripts/update_regression_reference.py [--build build/dev]
            [--no-build] [--out tests/regression/data/example2_gmesh3_histories.csv]

Builds the coupler and the participants in the build folder first (cmake --build; a missing
build/dev is configured with `cmake --preset dev`), unless --no-build. Run it when a change of
the physics is intended, look at what moved (git diff of the reference), and commit the new
reference with the change. The tolerances live in the test, not here.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = "configs/examples/example2-gmesh3.json"
END_TIME = 2e-4  # s; the test's kEndTime
OUT = "tests/regression/data/example2_gmesh3_histories.csv"
COLUMNS = [  # the test's kColumns, after the time
    "gas.released_mass", "gas.mass", "gas.internal_energy", "gas.work", "gas.peak_pressure",
    "gas.probe_centre", "gas.probe_hole_wall", "gas.probe_rock", "solid.kinetic_energy",
    "solid.strain_energy", "solid.external_work", "solid.dissipated_energy",
    "solid.cracked_elements", "solid.crack_edges", "solid.fragments",
]


def git(*args):
    r = subprocess.run(["git", "-C", ROOT, *args], capture_output=True, text=True)
    return r.stdout.rstrip() if r.returncode == 0 else "unknown"


def cache(build):
    """The CMakeCache.txt entries of the build folder."""
    entries = {}
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        for line in f:
            if ":" in line and "=" in line and not line.startswith(("//", "#")):
                key, value = line.rstrip("\n").split("=", 1)
                entries[key.split(":")[0]] = value
    return entries


def compiler_version(cxx):
    r = subprocess.run([cxx, "--version"], capture_output=True, text=True)
    return r.stdout.splitlines()[0] if r.returncode == 0 and r.stdout else cxx


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "dev"),
                    help="CMake build folder whose bin/coupler runs the scene (default build/dev)")
    ap.add_argument("--no-build", action="store_true", help="do not run cmake --build first")
    ap.add_argument("--out", default=os.path.join(ROOT, OUT), help="reference file to write")
    args = ap.parse_args()
    build = os.path.abspath(args.build)

    # 1. Build the coupler and its participants.
    if not args.no_build:
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            if build != os.path.join(ROOT, "build", "dev"):
                sys.exit(f"{build} is not a configured CMake build folder")
            subprocess.run(["cmake", "--preset", "dev"], cwd=ROOT, check=True)
        subprocess.run(["cmake", "--build", build, "--target", "coupler", "gas_solver",
                        "solid_solver"], check=True)
    coupler = os.path.join(build, "bin", "coupler")
    if not os.access(coupler, os.X_OK):
        sys.exit(f"no coupler at {coupler}; build it or pass --build")

    # 2. The shipped scene with the test's overrides (tests/regression/test_example2_regression.cpp,
    #    run_scene).
    with open(os.path.join(ROOT, SCENE)) as f:
        scene = json.load(f)
    with tempfile.TemporaryDirectory(prefix="example2-reference-") as tmp:
        scene["scene"]["end_time"] = END_TIME
        scene["scene"]["output"].update({"every": END_TIME, "folder": os.path.join(tmp, "results")})
        path = os.path.join(tmp, "scene.json")
        with open(path, "w") as f:
            json.dump(scene, f, indent=2)

        # 3. Run it.
        start = time.monotonic()
        r = subprocess.run([coupler, "--quiet", path], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"the coupler failed (exit {r.returncode}):\n{r.stdout}{r.stderr}")
        seconds = time.monotonic() - start
        with open(os.path.join(tmp, "results", "histories.csv"), newline="") as f:
            rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    missing = [c for c in ["time"] + COLUMNS if c not in header]
    if missing:
        sys.exit(f"histories.csv lacks the columns {missing}")
    pick = [header.index(c) for c in ["time"] + COLUMNS]

    # 4. Write the reference: the values exactly as histories.csv printed them (17 digits).
    c = cache(build)
    build_type = c.get("CMAKE_BUILD_TYPE", "")
    flags = " ".join(x for x in [c.get("CMAKE_CXX_FLAGS", ""),
                                 c.get(f"CMAKE_CXX_FLAGS_{build_type.upper()}", "")] if x)
    # Uncommitted changes that can move the numbers (tests/, scripts/ and docs/ cannot).
    status = git("status", "--porcelain", "--untracked-files=no")
    dirty = [] if status == "unknown" else [
        line[3:] for line in status.splitlines()
        if not line[3:].startswith(("tests/", "scripts/", "docs/"))]
    lines = [
        "# Reference of tests/regression/test_example2_regression.cpp: the coupler's histories.csv",
        f"# of {SCENE} with scene.end_time = {END_TIME:g} s (output.every = end_time),",
        "# at every coupling window. Tolerances: in the test.",
        f"# commit: {git('rev-parse', 'HEAD')}"
        + (f" with uncommitted changes to {', '.join(dirty)}" if dirty else ""),
        f"# build: {os.path.relpath(build, ROOT)} (CMAKE_BUILD_TYPE={build_type}, CXX flags '{flags}', "
        f"{compiler_version(c.get('CMAKE_CXX_COMPILER', 'c++'))})",
        f"# run: {seconds:.1f} s wall on {os.uname().nodename}, {time.strftime('%Y-%m-%d')}",
        "# regenerate (when a physics change is intended):",
        "#   /usr/bin/python3 scripts/update_regression_reference.py",
        ",".join(["time"] + COLUMNS),
    ]
    lines += [",".join(row[k] for k in pick) for row in rows]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"wrote {os.path.relpath(args.out, ROOT)}: {len(rows)} rows up to t = {rows[-1][0]} s, "
          f"from {git('rev-parse', '--short', 'HEAD')}{' (dirty)' if dirty else ''}, {build}")


if __name__ == "__main__":
    main()
