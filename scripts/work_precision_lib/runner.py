"""Runs the report's scenes through the coupler, measures wall and CPU time, reads the
quantities of interest. One record (JSON) per run, beside its results folder."""
import csv
import hashlib
import json
import math
import os
import platform
import resource
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass

from . import families, verification

try:
    import h5py
except ImportError:  # the field-file quantities are then left out, said in the page
    h5py = None


@dataclass
class Environment:
    coupler: str
    version: str
    has_adaptive: bool
    cpu: str
    cores: int
    flags: str

    @staticmethod
    def probe(coupler, bindir):
        version = subprocess.run([coupler, "--version"], capture_output=True, text=True).stdout.strip()
        return Environment(coupler, version, accepts_adaptive(coupler), cpu_model(), os.cpu_count() or 0,
                           build_flags(bindir))


def accepts_adaptive(coupler):
    scene = families.load(families.EXAMPLE2)
    families.setp(scene, "coupling.window_control", "adaptive")
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(scene, f)
    try:
        return subprocess.run([coupler, "--print-config", f.name], capture_output=True).returncode == 0
    finally:
        os.unlink(f.name)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def build_flags(bindir):
    cache = os.path.join(os.path.dirname(os.path.normpath(bindir)), "CMakeCache.txt")
    found = {}
    try:
        with open(cache) as f:
            for line in f:
                for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER", "CMAKE_CXX_FLAGS_RELEASE",
                            "CMAKE_CXX_FLAGS_DEV", "CMAKE_CXX_FLAGS"):
                    if line.startswith(key + ":"):
                        found[key] = line.split("=", 1)[1].strip()
    except OSError:
        return "unknown (no CMakeCache.txt beside the programs)"
    bt = found.get("CMAKE_BUILD_TYPE", "")
    return (f"{bt}: {found.get('CMAKE_CXX_FLAGS', '')} {found.get('CMAKE_CXX_FLAGS_' + bt.upper(), '')}"
            f" ({found.get('CMAKE_CXX_COMPILER', '')})").strip()


def children_cpu():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


def scene_hash(scene):
    """The scene without its name: two points of different lines may be the same run."""
    s = json.loads(json.dumps(scene))
    s["scene"].pop("name", None)
    return hashlib.sha256(json.dumps(s, sort_keys=True).encode()).hexdigest()[:16]


def run_one(point, env, out, timeout, why_stopped=None):
    folder = os.path.abspath(os.path.join(out, "runs", point.id))
    scene = json.loads(json.dumps(point.scene))
    scene["scene"]["output"]["folder"] = folder
    os.makedirs(os.path.join(out, "scenes"), exist_ok=True)
    path = os.path.join(out, "scenes", point.id + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    load0, cpu0, t0 = os.getloadavg()[0], children_cpu(), time.monotonic()
    os.makedirs(os.path.dirname(folder), exist_ok=True)
    with open(os.path.join(out, "runs", point.id + ".log"), "w") as log:
        # The report explores settings beyond the targets and judges them by its references:
        # a missed target is a point of the curve, not a failed run (docs/COUPLING.md §6).
        proc = subprocess.Popen([env.coupler, "--accept-missed-targets", path], stdout=log,
                                stderr=subprocess.STDOUT)
        try:
            rc = proc.wait(timeout=timeout)
            why = ""
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGTERM)  # the coupler stops its participants and writes run.json
            try:
                rc = proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()
                rc = proc.wait()
            why = why_stopped or f"stopped by the report after {timeout:.0f} s"
    wall, cpu = time.monotonic() - t0, children_cpu() - cpu0
    rec = {"id": point.id, "hash": scene_hash(point.scene), "version": env.version, "exit": rc,
           "wall": wall, "cpu": cpu, "load_before": load0, "load_after": os.getloadavg()[0]}
    rec.update(read_results(folder, point))
    if rc != 0 and rec["status"] == "completed":
        rec["status"] = "failed"
    if why:
        rec["status"], rec["message"] = "failed", why
    with open(os.path.join(out, "runs", point.id + ".record.json"), "w") as f:
        json.dump(rec, f, indent=1)
    return rec


def read_results(folder, point):
    try:
        with open(os.path.join(folder, "run.json")) as f:
            run = json.load(f)
    except (OSError, ValueError) as e:
        return {"status": "failed", "message": f"no run.json: {e}", "q": {}}
    status = run.get("status", "failed")
    msg = run.get("message", "")
    q = {}
    try:
        h = read_histories(os.path.join(folder, "histories.csv"))
        q = QUANTITIES[point_kind(point)](folder, h, run)
    except (OSError, ValueError, KeyError, IndexError) as e:
        msg = (msg + "; " if msg else "") + f"quantities unreadable: {e}"
        status = "failed" if status == "completed" else status
    return {"status": status, "message": msg, "q": q}


KINDS = {"gas-": "gas", "flow-": "gas", "lame-": "solid", "g3-": "g3", "g4-": "g4", "s1-": "s1"}


def point_kind(point):
    """Which quantities a run is read for, from its id's prefix (families.py names them)."""
    for prefix, kind in KINDS.items():
        if point.id.startswith(prefix):
            return kind
    return "coupled"


def read_histories(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    cols = rows[0]
    return {c: [float(r[k]) for r in rows[1:]] for k, c in enumerate(cols)}


def at_time(h, name, t):
    """The column's value at time t, linear between the two rows around it (rows are window
    ends; an exact row is taken as it is)."""
    ts, vs = h["time"], h[name]
    for k, tk in enumerate(ts):
        if abs(tk - t) <= 1e-12 * max(t, 1e-300):
            return vs[k]
        if tk > t:
            if k == 0:
                return vs[0]
            w = (t - ts[k - 1]) / (tk - ts[k - 1])
            return (1 - w) * vs[k - 1] + w * vs[k]
    raise ValueError(f"{name}: the run ends at {ts[-1]} s, before {t} s")


def last_field(folder, file, name):
    with h5py.File(os.path.join(folder, file), "r") as f:
        steps = sorted(f["steps"].keys())
        g = f["steps"][steps[-1]]
        return {k: g[k][()] for k in g.keys()}, name


def gas_grid_nodes(run):
    g = run["scene"]["grid"]
    n = g["cells"][0] + 1
    xs = [g["origin"][0] + i * g["cell_size"] for i in range(n)]
    ys = [g["origin"][1] + j * g["cell_size"] for j in range(g["cells"][1] + 1)]
    return xs, ys


def hole_pressure(folder, run, inside):
    """Mean gas pressure over the G-nodes inside the hole at the last output time."""
    if h5py is None:
        return float("nan")
    fields, _ = last_field(folder, "gas.h5", "pressure")
    p = fields["pressure"].ravel()
    xs, ys = gas_grid_nodes(run)
    vals = [p[j * len(xs) + i] for j, y in enumerate(ys) for i, x in enumerate(xs) if inside(x, y)]
    return sum(vals) / len(vals) if vals else float("nan")


def balances(run):
    b = run.get("summary", {}).get("balance_errors", {})
    return {k: v.get("max_abs", float("nan")) for k, v in b.items()}


def coupled_quantities(folder, h, run):
    s = run["summary"]
    r = 0.165  # the hole's radius in Example 2
    t = families.probe_time(run["scene"]["scene"]["end_time"])
    q = {"centre_p": at_time(h, "gas.probe_centre", t), "wall_p": at_time(h, "gas.probe_hole_wall", t),
         "hole_p": hole_pressure(folder, run, lambda x, y: math.hypot(x, y) < r),
         "gas_work": h["gas.work"][-1], "solid_work": h["solid.external_work"][-1],
         "kinetic": h["solid.kinetic_energy_midstep"][-1],
         "mismatch": s["interface_work"]["relative_mismatch"],
         "budget": s.get("energy_budget", {}).get("relative_error", float("nan")),
         "fragments": h["solid.fragments"][-1], "windows": len(h["time"]),
         "iterations": sum(h["coupling.iterations"]) if "coupling.iterations" in h else len(h["time"])}
    q.update(balances(run))
    return q


def gas_quantities(folder, h, run):
    half = 0.165  # the square hole's half side
    q = {"centre_p": h["gas.probe_centre"][-1],
         "hole_p": hole_pressure(folder, run, lambda x, y: abs(x) < half and abs(y) < half),
         "peak": max(h["gas.peak_pressure"]), "escaped": h["gas.escaped_mass"][-1],
         "substeps": sum(h["gas.substeps"])}
    q.update(balances(run))
    return q


def solid_quantities(folder, h, run):
    if h5py is None:
        raise ValueError("h5py is missing: install python3-h5py")
    fields, _ = last_field(folder, "solid.h5", "displacement")
    x, u = fields["coordinates"], fields["displacement"]
    err2, n = 0.0, 0
    for (cx, cy), (ux, uy) in zip(x, u):
        X, Y = cx - ux, cy - uy  # coordinates are the deformed ones
        R = math.hypot(X, Y)
        ue = families.lame_u(R)
        err2 += (ux - ue * X / R) ** 2 + (uy - ue * Y / R) ** 2
        n += 1
    q = {"u_l2": math.sqrt(err2 / n) / families.lame_u(1.0), "nodes": n,
         "steps": h["solid.total_steps"][-1]}
    q.update(balances(run))
    return q


def gas_densities(folder):
    """(time, nodal density [j][i]) at each output time of gas.h5."""
    if h5py is None:
        raise ValueError("h5py is missing: install python3-h5py")
    with h5py.File(os.path.join(folder, "gas.h5"), "r") as f:
        return [(float(f["steps"][k].attrs["time"]), f["steps"][k]["density"][()])
                for k in sorted(f["steps"].keys())]


def g3_quantities(folder, h, run):
    (t0, rho0), (t1, rho1) = gas_densities(folder)[-2:]
    grid = run["scene"]["grid"]
    a0, a1 = verification.g3_amplitude(rho0, grid), verification.g3_amplitude(rho1, grid)
    q = {"decay": a1 / a0, "t0": t0, "t1": t1, "substeps": sum(h["gas.substeps"])}
    q.update(balances(run))
    return q


def g4_quantities(folder, h, run):
    t, rho = gas_densities(folder)[-1]
    q = {"l1": verification.g4_l1(rho, run["scene"]["grid"]), "t": t,
         "substeps": sum(h["gas.substeps"])}
    q.update(balances(run))
    return q


def s1_quantities(folder, h, run):
    if h5py is None:
        raise ValueError("h5py is missing: install python3-h5py")
    with h5py.File(os.path.join(folder, "solid.h5"), "r") as f:
        g = f["steps"][sorted(f["steps"].keys())[-1]]
        x, u, t = g["coordinates"][()], g["displacement"][()], float(g.attrs["time"])
    err2 = 0.0
    for (cx, cy), (ux, uy) in zip(x, u):
        err2 += (ux - verification.bar_u(cx - ux, t)) ** 2 + uy ** 2  # coordinates are deformed
    q = {"u_rms": math.sqrt(err2 / len(x)) / verification.bar_u(0.0, t), "nodes": len(x),
         "steps": h["solid.total_steps"][-1]}
    q.update(balances(run))
    return q


QUANTITIES = {"coupled": coupled_quantities, "gas": gas_quantities, "solid": solid_quantities,
              "g3": g3_quantities, "g4": g4_quantities, "s1": s1_quantities}


def reusable(path, point, env):
    try:
        with open(path) as f:
            rec = json.load(f)
    except (OSError, ValueError):
        return None
    return rec if rec.get("hash") == scene_hash(point.scene) and rec.get("version") == env.version else None


def point_timeout(point, records, timeout):
    """The run's time limit and the message of a run stopped at it."""
    ref = records.get(point.timeout_ref)
    if point.timeout_factor <= 0.0 or ref is None or ref["status"] != "completed":
        return timeout, None
    limit = min(timeout, point.timeout_factor * ref["wall"])
    return limit, (f"stopped by the report after {limit:.1f} s, {point.timeout_factor:g} x the "
                   f"wall time of {point.timeout_ref}")


def run_all(scenes, env, out, resume, timeout):
    records, made = {}, {}
    todo = [p for s in scenes for p in s.points]
    for k, point in enumerate(todo, 1):
        path = os.path.join(out, "runs", point.id + ".record.json")
        rec = reusable(path, point, env) if resume else None
        rec = rec or made.get(scene_hash(point.scene))  # the same scene in another line
        if rec is None:
            print(f"[{k}/{len(todo)}] {point.id} ...", flush=True)
            rec = run_one(point, env, out, *point_timeout(point, records, timeout))
            print(f"    {rec['status']}: {rec['wall']:.1f} s wall, {rec['cpu']:.1f} s CPU, "
                  f"load {rec['load_before']:.1f}", flush=True)
        records[point.id] = made[scene_hash(point.scene)] = rec
    return records
