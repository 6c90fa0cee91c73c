#!/usr/bin/env python3
"""The default scene as a whole, at 1 and 2 threads (docs/SOLID.md, "Threads").

Runs the coupler of each given build's bin/ folder on the default scene
(configs/examples/example2-gmesh3.json, 1 ms) and on the solid-only borehole block
(configs/verification/borehole-block.json, 0.5 ms) with OMP_NUM_THREADS=1 and =2 (both
participants; OMP_WAIT_POLICY=PASSIVE, as the coupler sets it), the runs of one scene
alternated build by build and thread count by thread count, and prints for each run the wall
and CPU time (the coupler and its participants), the solid's and the gas's computing time
(the coupler's summary), the solid's triangle-steps per second of computing, and per build
and scene the 1-thread / 2-thread wall ratio, with the load average before and after; with
--phases also the solid's wall time per phase and per step (BLAST_SOLID_PHASES, printed by
solid_solver/main.cpp; fem::PhaseTimes in solid_solver/fem/solid.hpp) of each run. --wait
gives the OpenMP wait policies to compare (each a run of its own: passive =
OMP_WAIT_POLICY=PASSIVE, what the coupler set before; spin<N> = GOMP_SPINCOUNT=N without a
policy, a spin of about N / 1e5 ms, then sleep; coupler = the coupler's own default):

    /usr/bin/python3 scripts/bench_default.py build/release/bin [other/bin ...] \
        [--scenes default,borehole] [--end 0.0003] [--repeat 1] [--phases] \
        [--wait coupler,passive,spin20000]

The machines are shared: compare figures of one run of this script only, and read a ratio
against the load average it prints (a loaded 2-core machine gives 2 threads no second core).
"""
import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENES = {
    "default": ROOT / "configs/examples/example2-gmesh3.json",
    "borehole": ROOT / "configs/verification/borehole-block.json",
}


def load_average():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def scene_file(name, end, folder):
    """The scene, with scene.end_time replaced by `end` when given (a shorter run)."""
    if end is None:
        return SCENES[name]
    scene = json.loads(SCENES[name].read_text())
    scene["scene"]["end_time"] = end
    path = Path(folder) / f"{name}.json"
    path.write_text(json.dumps(scene))
    return path


def wait_environment(wait):
    """The environment entries of a --wait name (None: the variable left out)."""
    if wait == "coupler":
        return {"OMP_WAIT_POLICY": None, "GOMP_SPINCOUNT": None}
    if wait == "passive":
        return {"OMP_WAIT_POLICY": "PASSIVE", "GOMP_SPINCOUNT": None}
    m = re.fullmatch(r"spin(\d+)", wait)
    if not m:
        sys.exit(f"bench_default: --wait {wait}: give coupler, passive or spin<N> (N spins)")
    return {"OMP_WAIT_POLICY": None, "GOMP_SPINCOUNT": m.group(1)}


def parse(log, results):
    """Solid and gas computing seconds and steps from the coupler's summary; the triangles
    and the per-phase seconds from the solid's log."""
    out = {}
    for who in ("solid", "gas"):
        m = re.search(rf"\]\s+{who}\s+([\d.]+) s computing .*?, (\d+) steps", log)
        if m:
            out[who], out[who + "_steps"] = float(m.group(1)), int(m.group(2))
    solid_log = Path(results) / "logs" / "solid.log"
    if solid_log.exists():
        text = solid_log.read_text()
        m = re.search(r"(\d+) triangles", text)
        if m:
            out["triangles"] = int(m.group(1))
        out["phases"] = {k: float(v) for k, v in
                         re.findall(r"solid: phase (\w+)\s+([\d.]+) s", text)}
    return out


def run(bin_dir, scene, threads, folder, wait):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), BLAST_SOLID_PHASES="1")
    for k, v in wait_environment(wait).items():
        env.pop(k, None)
        if v is not None:
            env[k] = v
    results = Path(folder) / f"r-{abs(hash((bin_dir, str(scene), threads, wait)))}"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run([str(Path(bin_dir) / "coupler"), str(scene), "--results", str(results)],
                       env=env, capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        sys.exit(f"bench_default: {bin_dir} on {scene} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    r = parse(p.stdout + p.stderr, results)
    r.update(wall=wall, cpu=cpu)
    return r


PHASES = ("nodal", "forces", "load", "contact", "split", "bounds", "erosion", "window_end",
          "output", "setup", "coupling", "restart", "other")


def print_phases(name, label, threads, r):
    """The solid's wall seconds per phase of one run (BLAST_SOLID_PHASES)."""
    ph = r.get("phases", {})
    if not ph:
        print(f"{name:<9} {label:<34} {threads:>3} (no phase times: a build before them)")
        return
    cells = " ".join(f"{ph.get(k, 0.0):7.2f}" for k in PHASES)
    print(f"{name:<9} {label:<34} {threads:>3} {cells} {sum(ph.values()):7.2f}")


def report(name, a, runs, cases):
    head = f"{'scene':<9} {'build / wait':<34} {'thr':>3} {'wall s':>8} {'CPU s':>8} " \
           f"{'solid s':>8} {'gas s':>7} {'tri-steps/s':>12}"
    print(head)
    chosen = {}
    for b, wait in cases:
        label = f"{b[-24:]} {wait}"
        walls = {}
        for threads in (1, 2):
            rs = sorted(runs[(b, wait, threads)], key=lambda r: r["wall"])
            r = chosen[(b, wait, threads)] = rs[len(rs) // 2]
            walls[threads] = r["wall"]
            rate = r.get("triangles", 0) * r.get("solid_steps", 0) / max(r.get("solid", 0), 1e-9)
            print(f"{name:<9} {label:<34} {threads:>3} {r['wall']:8.2f} {r['cpu']:8.2f} "
                  f"{r.get('solid', float('nan')):8.2f} {r.get('gas', 0.0):7.2f} {rate:12.3g}")
        print(f"{name:<9} {label:<34} 1-thread / 2-thread wall: {walls[1] / walls[2]:.2f}x")
    if a.phases:
        print(f"{'scene':<9} {'build / wait (phase wall s)':<34} {'thr':>3} "
              + " ".join(f"{k[:7]:>7}" for k in PHASES) + f" {'total':>7}")
        for b, wait in cases:
            for threads in (1, 2):
                print_phases(name, f"{b[-24:]} {wait}", threads, chosen[(b, wait, threads)])
    sys.stdout.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bins", nargs="+", help="bin/ folders holding coupler, gas_solver, solid_solver")
    ap.add_argument("--scenes", default="default,borehole")
    ap.add_argument("--end", type=float, default=None, help="end time (s) in place of the scenes'")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each case (the median is kept)")
    ap.add_argument("--phases", action="store_true", help="the solid's time per phase too")
    ap.add_argument("--wait", default="coupler",
                    help="OpenMP wait policies, comma-separated: coupler, passive, spin<N>")
    a = ap.parse_args()
    print(f"bench_default: load average {load_average()} at the start, {os.cpu_count()} cores")
    cases = [(b, w) for b in a.bins for w in a.wait.split(",")]
    with tempfile.TemporaryDirectory(prefix="bench_default.") as folder:
        for name in a.scenes.split(","):
            scene = scene_file(name, a.end, folder)
            runs = {}
            for _ in range(a.repeat):
                for b, wait in cases:
                    for threads in (1, 2):
                        runs.setdefault((b, wait, threads), []).append(
                            run(b, scene, threads, folder, wait))
            report(name, a, runs, cases)
            print(f"bench_default: load average {load_average()} after {name}")
    print(f"bench_default: load average {load_average()} at the end")


if __name__ == "__main__":
    main()
