#!/usr/bin/python3
"""Plots of a blastsim run, as PNG files in <results>/plots/.

Usage:  /usr/bin/python3 scripts/plot_results.py RESULTS_FOLDER [--times 3e-4 6e-4 1e-3]

Needs Debian's python3-matplotlib and python3-h5py (scripts/install-deps.sh installs them).
Reads what the run wrote (docs/OUTPUTS in README.md): histories.csv, run.json, gas.h5,
solid.h5. Each figure is made only when its data exist, so a gas-only or solid-only run
gets the figures that make sense for it.

  pressure.png   gas pressure at the probes and the peak over the G-mesh (the paper's Fig. 6)
  velocity.png   the rock's mean velocity (momentum / mass) and peak speed (Fig. 8)
  energy.png     gas mass, escaped mass; work done by the gas; the energy budget
  cracks_<t>.png the crack pattern (free edges of the deformed mesh, cracked elements
                 shaded) over the gas-pressure contour at the requested times (Figs. 12-14)
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # the histories can still be plotted
    h5py = None


def read_histories(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        return {}
    cols = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {c: data[:, k] for k, c in enumerate(cols)}


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def plot_pressure(h, out, title):
    probes = [c for c in h if c.startswith("gas.probe_")]
    if "gas.peak_pressure" not in h and not probes:
        return
    fig, ax = plt.subplots(figsize=(7, 4.2))
    t = h["time"] * 1e3
    if "gas.peak_pressure" in h:
        ax.plot(t, h["gas.peak_pressure"] / 1e6, "k-", lw=1.6, label="peak over the G-mesh")
    for c in probes:
        ax.plot(t, h[c] / 1e6, lw=1.2, label="probe " + c[len("gas.probe_"):])
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("gas pressure (MPa)")
    ax.set_title(f"{title}: gas pressure history")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out, "pressure.png")


def plot_velocity(h, run, out, title):
    if "solid.momentum_x" not in h:
        return
    mass = run.get("summary", {}).get("solid_mass") if run else None
    if "solid.mean_velocity_x" in h:
        vx, vy = h["solid.mean_velocity_x"], h["solid.mean_velocity_y"]
        label = "mean velocity (momentum / mass)"
    elif mass:
        vx, vy = h["solid.momentum_x"] / mass, h["solid.momentum_y"] / mass
        label = "mean velocity (momentum / mass)"
    else:
        vx, vy = h["solid.momentum_x"], h["solid.momentum_y"]
        label = "momentum (kg m/s)"
    fig, ax = plt.subplots(figsize=(7, 4.2))
    t = h["time"] * 1e3
    ax.plot(t, vx, label=label + ", x")
    ax.plot(t, vy, label=label + ", y")
    if "solid.max_speed" in h:
        ax.plot(t, h["solid.max_speed"], "k--", lw=1, label="largest nodal speed")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("m/s" if "velocity" in label else "kg m/s")
    ax.set_title(f"{title}: velocity of the rock")
    ax.grid(alpha=0.3)
    ax.legend()
    save(fig, out, "velocity.png")


def plot_energy(h, out, title):
    if "gas.mass" not in h and "solid.kinetic_energy" not in h:
        return
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    t = h["time"] * 1e3
    ax = axes[0]
    if "gas.mass" in h:
        ax.plot(t, h["gas.mass"], label="gas mass in the G-mesh")
        if "gas.released_mass" in h:
            ax.plot(t, h["gas.released_mass"], "--", label="released by the burn")
        if "gas.escaped_mass" in h:
            ax.plot(t, h["gas.escaped_mass"], label="escaped through the boundary")
        ax.set_ylabel("kg")
        ax.set_title("gas mass")
        ax.legend()
    else:
        ax.set_visible(False)
    ax.set_xlabel("time (ms)")
    ax.grid(alpha=0.3)
    ax = axes[1]
    terms = [("gas.internal_energy", "gas internal energy"),
             ("gas.work", "work done by the gas"),
             ("solid.external_work", "work received by the rock"),
             ("solid.kinetic_energy", "rock kinetic"),
             ("solid.strain_energy", "rock strain"),
             ("solid.dissipated_energy", "dissipated by cracking"),
             ("solid.contact_energy", "contact"),
             ("solid.damping_work", "damping")]
    for c, label in terms:
        if c in h and np.any(h[c] != 0):
            ax.plot(t, h[c] / 1e6, label=label)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("MJ")
    ax.set_title("energy budget")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(title)
    save(fig, out, "energy.png")


def steps_of(f):
    steps = []
    for name, g in f["steps"].items():
        steps.append((float(g.attrs["time"]), name))
    return sorted(steps)


def nearest(steps, t):
    return min(steps, key=lambda s: abs(s[0] - t))


def free_edges(conn):
    """Edges used by exactly one triangle: the outer boundary, the hole walls and the faces
    of the cracks once nodes are split."""
    e = np.sort(np.concatenate([conn[:, [0, 1]], conn[:, [1, 2]], conn[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(e, axis=0, return_counts=True)
    return uniq[count == 1]


def plot_cracks(folder, out, times, title):
    if h5py is None:
        print("python3-h5py is missing: no crack plots", file=sys.stderr)
        return
    gas_file, solid_file = os.path.join(folder, "gas.h5"), os.path.join(folder, "solid.h5")
    if not os.path.exists(solid_file):
        return
    gas = h5py.File(gas_file, "r") if os.path.exists(gas_file) else None
    solid = h5py.File(solid_file, "r")
    s_steps = steps_of(solid)
    g_steps = steps_of(gas) if gas is not None else []
    for t in times:
        ts, sname = nearest(s_steps, t)
        fig, ax = plt.subplots(figsize=(6.4, 5.6))
        if gas is not None:
            tg, gname = nearest(g_steps, ts)
            p = gas["steps"][gname]["pressure"][...]
            ox, oy = gas.attrs["origin"]
            a = gas.attrs["cell_size"]
            ny, nx = p.shape
            X, Y = np.meshgrid(ox + a * np.arange(nx), oy + a * np.arange(ny))
            cs = ax.contourf(X, Y, p / 1e6, levels=20, cmap="viridis")
            fig.colorbar(cs, ax=ax, label="gas pressure (MPa)")
        g = solid["steps"][sname]
        xy = g["coordinates"][...]
        conn = g["connectivity"][...].astype(np.int64)
        shade = None
        for name in ("crack_opening", "damage"):
            if name in g:
                shade = g[name][...].ravel()
                break
        if shade is not None and np.any(shade > 0):
            cracked = shade > 0
            ax.tripcolor(xy[:, 0], xy[:, 1], conn[cracked], facecolors=np.ones(cracked.sum()),
                         cmap="Reds", vmin=0, vmax=1.5, alpha=0.6, edgecolors="none")
        for i, j in free_edges(conn):
            ax.plot(xy[[i, j], 0], xy[[i, j], 1], "w-", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlim(xy[:, 0].min() - 0.05, xy[:, 0].max() + 0.05)
        ax.set_ylim(xy[:, 1].min() - 0.05, xy[:, 1].max() + 0.05)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{title}: cracks and gas pressure at t = {ts * 1e3:.2f} ms")
        save(fig, out, f"cracks_{ts * 1e3:.2f}ms.png")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="a run's results folder (results/<scene name>)")
    ap.add_argument("--times", type=float, nargs="*", default=[3e-4, 6e-4, 1e-3],
                    help="times (s) of the crack-pattern plots (nearest output time)")
    args = ap.parse_args()
    folder = args.results
    hist = os.path.join(folder, "histories.csv")
    if not os.path.exists(hist):
        sys.exit(f"plot_results.py: {hist} does not exist: is '{folder}' a results folder?")
    run = {}
    if os.path.exists(os.path.join(folder, "run.json")):
        with open(os.path.join(folder, "run.json")) as f:
            run = json.load(f)
    title = run.get("scene", {}).get("scene", {}).get("name", os.path.basename(folder))
    out = os.path.join(folder, "plots")
    os.makedirs(out, exist_ok=True)
    h = read_histories(hist)
    if not h:
        sys.exit(f"plot_results.py: {hist} has no rows")
    # A run that failed still leaves its histories up to the failure: say so on every plot's
    # console line rather than let a truncated history pass for a whole one.
    status = run.get("status", "unknown (no run.json)")
    if status != "completed":
        print(f"plot_results.py: warning: the run's status is '{status}' "
              f"({run.get('message', '')}); its histories end at t = {h['time'][-1]:.6g} s",
              file=sys.stderr)
        title += f" [run {status} at t = {h['time'][-1]:.3g} s]"
    plot_pressure(h, out, title)
    plot_velocity(h, run, out, title)
    plot_energy(h, out, title)
    plot_cracks(folder, out, args.times, title)


if __name__ == "__main__":
    main()
