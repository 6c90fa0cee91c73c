#!/usr/bin/env python3
"""The default scene as a whole, at 1 and 2 threads (docs/SOLID.md, "Threads").

Runs the coupler of each given build's bin/ folder on the default scene
(configs/examples/example2-gmesh3.json, 1 ms) and on the solid-only borehole block
(configs/verification/borehole-block.json, 0.5 ms) with OMP_NUM_THREADS=1 and =2 (both
participants; OMP_WAIT_POLICY=PASSIVE, as the coupler sets it), the runs of one scene
alternated build by build and thread count by thread count, and prints for each run the wall
and CPU time (the coupler and its participants), the solid's and the gas's computing time
(the coupler's summary), the solid's triangle-steps per second of computing, and per build
and scene the 1-thread / 2-thread wall ratio, with the load average before and after:

    /usr/bin/python3 scripts/bench_default.py build/release/bin [other/bin ...] \
        [--scenes default,borehole] [--end 0.0003] [--repeat 1]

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


def parse(log, results):
    """Solid and gas computing seconds and steps from the coupler's summary; the triangles
    from the solid's log."""
    out = {}
    for who in ("solid", "gas"):
        m = re.search(rf"\]\s+{who}\s+([\d.]+) s computing .*?, (\d+) steps", log)
        if m:
            out[who], out[who + "_steps"] = float(m.group(1)), int(m.group(2))
    solid_log = Path(results) / "logs" / "solid.log"
    if solid_log.exists():
        m = re.search(r"(\d+) triangles", solid_log.read_text())
        if m:
            out["triangles"] = int(m.group(1))
    return out


def run(bin_dir, scene, threads, folder):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="PASSIVE")
    results = Path(folder) / f"r-{abs(hash((bin_dir, str(scene), threads)))}"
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bins", nargs="+", help="bin/ folders holding coupler, gas_solver, solid_solver")
    ap.add_argument("--scenes", default="default,borehole")
    ap.add_argument("--end", type=float, default=None, help="end time (s) in place of the scenes'")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each case (the median is kept)")
    a = ap.parse_args()
    print(f"bench_default: load average {load_average()} at the start, {os.cpu_count()} cores")
    head = f"{'scene':<9} {'build':<28} {'thr':>3} {'wall s':>8} {'CPU s':>8} {'solid s':>8} " \
           f"{'gas s':>7} {'tri-steps/s':>12}"
    with tempfile.TemporaryDirectory(prefix="bench_default.") as folder:
        for name in a.scenes.split(","):
            scene = scene_file(name, a.end, folder)
            runs = {}
            for _ in range(a.repeat):
                for b in a.bins:
                    for threads in (1, 2):
                        runs.setdefault((b, threads), []).append(run(b, scene, threads, folder))
            print(head)
            for b in a.bins:
                walls = {}
                for threads in (1, 2):
                    rs = sorted(runs[(b, threads)], key=lambda r: r["wall"])
                    r = rs[len(rs) // 2]
                    walls[threads] = r["wall"]
                    rate = r.get("triangles", 0) * r.get("solid_steps", 0) / max(r.get("solid", 0), 1e-9)
                    print(f"{name:<9} {b[-28:]:<28} {threads:>3} {r['wall']:8.2f} {r['cpu']:8.2f} "
                          f"{r.get('solid', float('nan')):8.2f} {r.get('gas', 0.0):7.2f} {rate:12.3g}")
                print(f"{name:<9} {b[-28:]:<28} 1-thread / 2-thread wall: {walls[1] / walls[2]:.2f}x")
            sys.stdout.flush()
    print(f"bench_default: load average {load_average()} at the end")


if __name__ == "__main__":
    main()
