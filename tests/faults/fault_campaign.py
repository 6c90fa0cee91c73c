#!/usr/bin/python3
"""Fault campaign of the coupling runtime (issue 12): runs short scenes and injects one fault
per run at a random time (fixed seed), then checks that nothing hangs, leaks or lies.

    tests/faults/fault_campaign.py --bin build/dev/bin --faults 100 --seed 1

Scenes: the linear-ode pair, the linear-ode pair with the solid behind a wrapper shell script
(the real participant a child of the script, plus a background grandchild), the linear-ode
solid with the Python gas (tests/coupling/participants/linear_gas.py), and Example 2's gas
alone cut to a few dozen windows (the real gas_solver, HDF5 output).
Faults: SIGKILL and SIGSTOP of each participant and of the coupler, SIGHUP and SIGTERM of the
coupler, a full disk (RLIMIT_FSIZE, set in the child before exec of the coupler).

A SIGSTOPped coupler is sent SIGCONT after coupling.timeout + 1 s: by then its participants
have declared it hung and left, so it must end the run as failed within 2 s. A SIGSTOPped
participant is declared hung by the coupler after coupling.timeout.

Checks per fault: the run ends within coupling.timeout + 2 s of the fault (of the SIGCONT for a
stopped coupler); no segment of the run is left once the next coupler has started; no process
of the participants' groups (nor the wrapper's grandchild) is left; every HDF5 file opens and
every output time but the last is readable (h5py); run.json names this run's coupler_pid and
is not "completed" unless the fault came after the end; histories.csv has whole rows only.
Exit status 0 when every check passed."""
import argparse
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import time

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TIMEOUT = 1.0  # coupling.timeout of every scene (s)

FAULTS = ["kill-gas", "kill-solid", "kill-coupler", "stop-gas", "stop-solid", "stop-coupler",
          "hup", "term", "fsize"]


def linear_scene(end_time):
    return {
        "scene": {"name": "campaign", "end_time": end_time, "progress_interval": 0.5},
        "grid": {"origin": [0.0, 0.0], "cell_size": 0.1, "cells": [10, 10]},
        "solid": {"model": "linear-ode", "executable": "blast_test_linear_solid", "rate": 1.0,
                  "gain": 0.5, "initial": 1.0, "time_step": 3.0e-7},
        "gas": {"model": "linear-ode", "executable": "blast_test_linear_gas", "rate": 1.0,
                "gain": 0.5, "initial": 0.0, "time_step": 7.0e-6},
        "coupling": {"scheme": "serial-explicit", "window": 1.0e-5, "timeout": TIMEOUT},
    }


def write_wrapper(folder, real):
    script = os.path.join(folder, "solid-wrapper.sh")
    with open(script, "w") as f:
        f.write("#!/bin/sh\n"
                f"real='{real}'\n"
                'case "$*" in *--describe*) exec "$real" "$@";; esac\n'
                "sleep 1000 &\n"
                f"echo $! > '{folder}/grandchild.pid'\n"
                '"$real" "$@"\n')
    os.chmod(script, 0o755)
    return script


def scene_of(kind, folder, bindir):
    if kind == "example2":
        with open(os.path.join(SOURCE, "configs/examples/gas-only-example2.json")) as f:
            s = json.load(f)
        s["scene"]["end_time"] = 0.25
        s["scene"]["output"]["every"] = 1e-2
        s["scene"]["progress_interval"] = 0.2
        s["coupling"]["timeout"] = TIMEOUT
        s["coupling"]["startup_timeout"] = 10.0
    else:
        s = linear_scene(0.1)
        if kind == "wrapper":
            s["solid"]["executable"] = write_wrapper(folder,
                                                     os.path.join(bindir, "blast_test_linear_solid"))
        if kind == "python":
            s["gas"] = {"model": "linear-ode", "executable": "python3",
                        "arguments": [os.path.join(SOURCE, "tests/coupling/participants/linear_gas.py")],
                        "rate": 1.0, "gain": 0.5, "initial": 0.0, "time_step": 7.0e-6}
    s["scene"].setdefault("output", {})["folder"] = os.path.join(folder, "results")
    path = os.path.join(folder, "scene.json")
    with open(path, "w") as f:
        json.dump(s, f)
    return path


def pgid_members(pgids):
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] not in "ZX" and int(fields[2]) in pgids:
            found.append(int(entry))
    return found


def running(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] not in "ZX"
    except OSError:
        return False


def real_child(wrapper):
    """The wrapper script's child that runs the participant (not its background sleep)."""
    try:
        for c in open(f"/proc/{wrapper}/task/{wrapper}/children").read().split():
            if open(f"/proc/{c}/comm").read().startswith("blast_test"):
                return int(c)
    except OSError:
        pass
    return wrapper


def wait_for_pids(log, roles, limit):
    deadline = time.monotonic() + limit
    pids = {}
    while time.monotonic() < deadline and len(pids) < len(roles):
        text = open(log).read()
        for role in roles:
            key = f"started participant '{role}' (pid "
            if key in text:
                pids[role] = int(text.split(key, 1)[1].split(")", 1)[0])
        time.sleep(0.01)
    text = open(log).read()
    segment = text.split("coupling segment /dev/shm/", 1)[1].split()[0] if "coupling segment /dev/shm/" in text else None
    return pids, segment


def whole_rows(path):
    if not os.path.exists(path):
        return True  # a run stopped before the handshake writes none
    text = open(path).read()
    if not text or not text.endswith("\n"):
        return False
    lines = text.splitlines()
    n = lines[0].count(",")
    return all(l.count(",") == n for l in lines[1:])


def h5_damaged(folder):
    import h5py
    damaged = []
    for name in os.listdir(folder):
        if not name.endswith(".h5"):
            continue
        path = os.path.join(folder, name)
        try:
            with h5py.File(path, "r") as f:
                steps = sorted(f["steps"]) if "steps" in f else []
                for step in steps[:-1]:  # the last may have been cut by the fault
                    for ds in f["steps"][step].values():
                        if isinstance(ds, h5py.Dataset):
                            ds[()]
        except Exception as e:  # noqa: BLE001 - any failure to read is damage
            damaged.append(f"{name}: {e}")
    return damaged


def one_fault(i, fault, kind, rng, bindir, work, env):
    folder = os.path.join(work, f"{i:04d}-{fault}-{kind}")
    shutil.rmtree(folder, ignore_errors=True)  # a --work folder of an earlier campaign
    os.makedirs(folder)
    scene = scene_of(kind, folder, bindir)
    log = os.path.join(folder, "coupler.log")

    def limits():
        if fault == "fsize":
            resource.setrlimit(resource.RLIMIT_FSIZE, (40000, 40000))

    with open(log, "w") as out:
        coupler = subprocess.Popen([os.path.join(bindir, "coupler"), scene], stdout=out,
                                   stderr=subprocess.STDOUT, preexec_fn=limits, env=env)
    roles = ["gas"] if kind == "example2" else ["gas", "solid"]
    pids, segment = wait_for_pids(log, roles, 20.0)
    groups = set(pids.values())  # each participant the coupler started leads its own group
    # Inject in the windows: once the first progress line is out (the Python gas starts slowly).
    deadline = time.monotonic() + 20.0
    while "| window " not in open(log).read() and coupler.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    if kind == "wrapper" and "solid" in pids:  # the real participant, the script's child
        pids["solid"] = real_child(pids["solid"])
    time.sleep(rng.uniform(0.05, 1.5))  # a random window
    after_end = coupler.poll() is not None
    t_fault = time.monotonic()
    target = {"kill-gas": pids.get("gas"), "kill-solid": pids.get("solid"),
              "stop-gas": pids.get("gas"), "stop-solid": pids.get("solid")}.get(fault)
    sig = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP}.get(fault.split("-")[0])
    try:
        if fault in ("kill-gas", "kill-solid", "stop-gas", "stop-solid") and target:
            os.kill(target, sig)
        elif fault == "kill-coupler":
            coupler.kill()
        elif fault == "stop-coupler":
            coupler.send_signal(signal.SIGSTOP)
            time.sleep(TIMEOUT + 1.0)
            coupler.send_signal(signal.SIGCONT)
            t_fault = time.monotonic()
        elif fault == "hup":
            coupler.send_signal(signal.SIGHUP)
        elif fault == "term":
            coupler.send_signal(signal.SIGTERM)
    except ProcessLookupError:
        after_end = True
    bound = TIMEOUT + 2.0
    if fault == "fsize":
        bound = 60.0  # the fault hits when a file reaches the limit, not now
    try:
        coupler.wait(timeout=bound)
        ended = True
    except subprocess.TimeoutExpired:
        ended = False
        coupler.kill()
        coupler.wait()
    detection = time.monotonic() - t_fault
    if fault == "kill-coupler":  # detected when the participants are gone
        while any(running(p) for p in pids.values()) and time.monotonic() - t_fault < bound:
            time.sleep(0.01)
        detection = time.monotonic() - t_fault
        ended = not any(running(p) for p in pids.values())
    time.sleep(0.3)  # the group's SIGKILL is asynchronous
    left = pgid_members(groups) + [p for p in pids.values() if running(p)]
    gc = os.path.join(folder, "grandchild.pid")
    if os.path.exists(gc):
        g = int(open(gc).read() or 0)
        if g and running(g):
            left.append(g)
    left = sorted(set(left))
    results = os.path.join(folder, "results")
    wrong = []
    try:
        run = json.load(open(os.path.join(results, "run.json")))
        if run.get("coupler_pid") != coupler.pid:
            wrong.append(f"coupler_pid {run.get('coupler_pid')} is not {coupler.pid}")
        status = run.get("status")
        want = {"kill-coupler": "running", "hup": "interrupted", "term": "interrupted"}.get(fault)
        if not after_end and status == "completed" and fault != "fsize":
            wrong.append("status completed")
        if not after_end and want and status != want:
            wrong.append(f"status {status}, expected {want}")
    except (OSError, ValueError) as e:
        wrong.append(f"run.json: {e}")
    if not whole_rows(os.path.join(results, "histories.csv")):
        wrong.append("histories.csv has a cut row")
    damaged = h5_damaged(results) if os.path.isdir(results) else []
    return {"fault": fault, "kind": kind, "ended": ended, "detection": detection,
            "left": left, "segment": segment, "damaged": damaged, "wrong": wrong,
            "after_end": after_end, "folder": folder}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(SOURCE, "build/dev/bin"))
    ap.add_argument("--faults", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default=f"/tmp/blastsim-fault-campaign-{os.getpid()}")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(os.path.dirname(os.path.abspath(args.bin)), "lib")
    env["BLAST_SEGMENT_NAMESPACE"] = f"campaign{os.getpid()}"
    os.makedirs(args.work, exist_ok=True)
    outcomes, pending_segments, leftover_segments = [], [], []
    for i in range(args.faults):
        fault = FAULTS[i % len(FAULTS)]
        kind = rng.choice(["linear", "wrapper", "python", "example2"])
        if fault == "fsize":
            kind = "example2"
        if fault in ("kill-solid", "stop-solid") and kind == "example2":
            kind = "linear"
        o = one_fault(i, fault, kind, rng, args.bin, args.work, env)
        # Segments of earlier runs must be gone now that a coupler has started since.
        leftover_segments += [s for s in pending_segments if os.path.exists("/dev/shm/" + s)]
        pending_segments = [o["segment"]] if o["segment"] else []
        outcomes.append(o)
        flag = "" if o["ended"] and not o["left"] and not o["damaged"] and not o["wrong"] else "  <-- " + json.dumps({k: o[k] for k in ("ended", "left", "damaged", "wrong", "folder")})
        print(f"{i:4d} {fault:13s} {kind:9s} {o['detection']:6.2f} s{flag}", flush=True)
    # The last run's segment: gone once one more coupler has started.
    if pending_segments:
        one_fault(args.faults, "term", "linear", rng, args.bin, args.work, env)
        leftover_segments += [s for s in pending_segments if os.path.exists("/dev/shm/" + s)]
    print("\n| fault | count | after the end | detected | mean detection (s) | max detection (s) "
          "| leftover processes | damaged files | wrong run.json |")
    print("|---|---|---|---|---|---|---|---|---|")
    bad = bool(leftover_segments)
    for fault in FAULTS:
        group = [o for o in outcomes if o["fault"] == fault]
        if not group:
            continue
        det = [o["detection"] for o in group if o["ended"]]
        left = sum(len(o["left"]) for o in group)
        damaged = sum(len(o["damaged"]) for o in group)
        wrong = sum(1 for o in group if o["wrong"])
        ended = sum(1 for o in group if o["ended"])
        bad = bad or left or damaged or wrong or ended < len(group)
        late = sum(1 for o in group if o["after_end"])
        print(f"| {fault} | {len(group)} | {late} | {ended} | {sum(det) / max(len(det), 1):.2f} | "
              f"{max(det, default=0):.2f} | {left} | {damaged} | {wrong} |")
    print(f"\nleftover segments after the next coupler start: {len(leftover_segments)} {leftover_segments}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
