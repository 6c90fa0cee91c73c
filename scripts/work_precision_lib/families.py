"""The scenes of the work-precision report and the families of runs made of them.

A family varies one setting (the coupling window, the G-mesh spacing, the element size, a
safety factor, a tolerance) of one scheme or integrator: one line in the plots. Every point
names its reference: "exact" (a closed-form answer of the scene) or the id of the run taken as
converged (the finest of a sweep, said in the page).
"""
import copy
import json
import math
import subprocess
from dataclasses import dataclass, field

from . import verification

EXAMPLE2 = "configs/examples/example2-gmesh3.json"
GAS_ONLY = "configs/examples/gas-only-example2.json"
LAME = "configs/verification/solid-lame-dynamic.json"
POROUS = "configs/verification/gas-only-porous-rock.json"
G3 = "configs/verification/gas-g3-eigenmode.json"
G4 = "configs/verification/gas-g4-barenblatt.json"
S1 = "configs/verification/solid-s1-bar-wave.json"

COUPLED_END = 2.5e-4  # s: issue 13 measures Example 2 to 0.25 ms
PROBE_TIME = 2.0e-4   # s: the centre pressure is compared at 0.2 ms


@dataclass
class Point:
    id: str
    line: str          # the scheme or integrator: one line per plot
    param: str         # the setting the line varies
    value: float
    scene: dict
    reference: str     # "exact", the id of the reference run, or "richardson:coarse,fine"
    timeout_factor: float = 0.0  # > 0: the run is stopped after this times timeout_ref's wall
    timeout_ref: str = ""


@dataclass
class Scene:
    key: str
    title: str
    kind: str           # "coupled", "gas", "solid": which quantities are read
    points: list
    headline: str       # the quantity the plots and the headline use
    target: float       # the relative error the headline asks for
    notes: list = field(default_factory=list)
    exact: dict = field(default_factory=dict)
    compare: tuple = ()  # (slow, fast): the lines' first words whose cost to the target is compared


def load(path):
    with open(path) as f:
        return json.load(f)


def resolved(env, path):
    """The scene with every default filled in, as the coupler resolves it."""
    out = subprocess.run([env.coupler, "--print-config", path], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)


def setp(scene, path, value):
    """Sets scene[a][b][c] = value for path "a.b.c", creating objects on the way."""
    keys = path.split(".")
    node = scene
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value


def probe_time(end_time):
    """0.2 ms, or 0.8 of a shorter run (--quick)."""
    return min(PROBE_TIME, 0.8 * end_time)


def derive(base, pid, settings, end_time):
    s = copy.deepcopy(base)
    s["scene"]["name"] = "wp-" + pid
    s["scene"]["end_time"] = end_time
    s["scene"]["output"] = {"every": end_time}  # fields at the end only: what a QoI reads
    for path, value in settings.items():
        setp(s, path, value)
    return s


def windows(largest, count, factor=4.0):
    """largest, largest / factor, ...: count windows."""
    return [largest / factor ** k for k in range(count)]


def tag(x):
    return f"{x:.4g}".replace("+", "").replace(".", "p").replace("-", "m")


# ---------------------------------------------------------------------------- coupled Example 2
def coupled_lines(env, quick, base, prefix, end, ref_window):
    """Lines along the window for each scheme; the reference is serial-explicit at ref_window."""
    lines = {
        "serial-explicit": ({"coupling.scheme": "serial-explicit"}, windows(4e-5, 5)),
        "parallel-explicit": ({"coupling.scheme": "parallel-explicit"}, windows(4e-5, 3)),
        "implicit aitken": ({"coupling.scheme": "implicit", "coupling.implicit.accelerator": "aitken"},
                            windows(4e-5, 3)),
        "implicit constant": ({"coupling.scheme": "implicit",
                               "coupling.implicit.accelerator": "constant"}, [4e-5]),
        "implicit iqn-ils": ({"coupling.scheme": "implicit",
                              "coupling.implicit.accelerator": "iqn-ils"}, [4e-5]),
    }
    if quick:
        lines = {k: (v[0], v[1][:2]) for k, v in lines.items()}
    fixed = {"coupling.window_control": "fixed"} if env.has_adaptive else {}  # shipped may be adaptive
    ref_id = f"{prefix}-ref"
    pts = [Point(ref_id, "reference", "window", ref_window,
                 derive(base, ref_id, dict(fixed, **{"coupling.window": ref_window}), end), "self")]
    for line, (settings, ws) in lines.items():
        settings = dict(settings, **fixed)
        for w in ws:
            pid = f"{prefix}-{line.replace(' ', '-')}-w{tag(w)}"
            pts.append(Point(pid, line, "window", w,
                             derive(base, pid, dict(settings, **{"coupling.window": w}), end), ref_id))
    if env.has_adaptive:
        tols = [2e-2, 5e-3, 1.25e-3] if not quick else [1e-2]
        for tol in tols:
            pid = f"{prefix}-adaptive-t{tag(tol)}"
            pts.append(Point(pid, "adaptive window", "tolerance", tol,
                             derive(base, pid, {"coupling.window_control": "adaptive",
                                                "coupling.adaptive.tolerance": tol}, end), ref_id))
    return pts


def resolution_lines(env, quick, base, prefix, end, window):
    """The G-mesh spacing, the element size and the safety factors at one small window."""
    pts = []
    common = {"coupling.window": window}
    if env.has_adaptive:
        common["coupling.window_control"] = "fixed"
    cells = [24, 48, 96] if not quick else [24, 48]
    for n in cells:
        pid = f"{prefix}-gmesh{n}"
        s = derive(base, pid, dict(common, **{"grid.cells": [n, n], "grid.cell_size": 2.0 / n}), end)
        pts.append(Point(pid, "G-mesh spacing", "G-cell (m)", 2.0 / n, s, f"{prefix}-gmesh{cells[-1]}"))
    sizes = [0.02, 0.01, 0.005] if not quick else [0.02, 0.01]
    for h in sizes:
        pid = f"{prefix}-element{tag(h)}"
        s = derive(base, pid, dict(common, **{"solid.mesh.element_size": h}), end)
        pts.append(Point(pid, "element size", "element size (m)", h, s,
                         f"{prefix}-element{tag(sizes[-1])}"))
    for f in (0.9, 0.45):
        pid = f"{prefix}-solidsafety{tag(f)}"
        s = derive(base, pid, dict(common, **{"solid.time_step_safety": f}), end)
        pts.append(Point(pid, "solid step safety", "solid.time_step_safety", f, s,
                         f"{prefix}-solidsafety{tag(0.45)}"))
    for f in (0.9, 0.45):
        pid = f"{prefix}-gassafety{tag(f)}"
        s = derive(base, pid, dict(common, **{"gas.time_integration.safety_factor": f}), end)
        pts.append(Point(pid, "gas step safety", "gas safety_factor", f, s,
                         f"{prefix}-gassafety{tag(0.45)}"))
    return pts


def coupled(env, quick):
    base = load(EXAMPLE2)
    end = COUPLED_END if not quick else 1e-4
    ref_window = 4e-5 / 4 ** 5 if not quick else 1.25e-6  # 3.9e-8 s: below 1e-7 (issue 13)
    pts = coupled_lines(env, quick, base, "ex2", end, ref_window)
    pts += resolution_lines(env, quick, base, "ex2", end, 2.5e-6)
    return Scene("coupled", "Coupled Example 2 (G-mesh 3, to 0.25 ms)", "coupled", pts,
                 "centre_p", 5e-3,
                 notes=["Example 2 of configs/examples/example2-gmesh3.json shortened to 0.25 ms, "
                        "fields written at the end only."])


def permeable(env, quick):
    base = load(EXAMPLE2)
    setp(base, "gas.permeability_max", 1e-4)
    end = COUPLED_END if not quick else 1e-4
    ref_window = 4e-5 / 4 ** 5 if not quick else 1.25e-6
    pts = [p for p in coupled_lines(env, quick, base, "perm", end, ref_window)
           if p.line in ("reference", "serial-explicit", "adaptive window")]
    return Scene("permeable", "Example 2 at K_max = 1e-4 m² (to 0.25 ms)", "coupled", pts,
                 "centre_p", 5e-3,
                 notes=["Example 2 with gas.permeability_max = 1e-4 (the case of issue 13, "
                        "item 3): the gas flows through the rock within a window."])


# ---------------------------------------------------------------------------------- gas only
def cook_pressure(rho, T, R, cv):
    """Eq. 33 (docs/PHYSICS.md §2): p = rho R T / (1 - rho' exp(-0.4 rho')), rho' in g/cm³."""
    r = rho / 1000.0
    return rho * R * T / (1.0 - r * math.exp(-0.4 * r))


def constant_volume_pressure(scene):
    """The hole's pressure once the charge has burnt and mixed with the ambient gas that was in
    the hole before: the unburnt explosive holds its pores at gas.porosity_floor (docs/GAS.md),
    so the hole of volume V held rho_a phi_floor V of ambient gas. Mass M = rho_e V + rho_a
    phi_floor V, energy U = rho_e V Q + rho_a phi_floor V cv T_a, and the Cook EOS at M / V and
    T = U / (cv M). The rock is taken as sealed (its pores hold 1e-3 of its volume and K = 3e-8
    m² lets almost nothing in by 0.2 ms)."""
    g = scene["gas"]
    R, cv = g["eos"]["gas_constant"], g["eos"]["cv"]
    pa, Ta = g["ambient_pressure"], g["ambient_temperature"]
    lo, hi = 1e-6, 100.0  # ambient density by bisection on the Cook EOS
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cook_pressure(mid, Ta, R, cv) < pa else (lo, mid)
    rho_a = 0.5 * (lo + hi)
    e = g["explosive"]
    ambient = rho_a * g["porosity_floor"]
    rho = e["density"] + ambient
    T = (e["density"] * e["heat"] + ambient * cv * Ta) / (cv * rho)
    return cook_pressure(rho, T, R, cv)


def gas(env, quick):
    base = load(GAS_ONLY)
    end = PROBE_TIME
    cells = [12, 24, 48, 96, 192] if not quick else [24, 48]
    pts = []
    integrators = {
        "explicit": {"gas.time_integration": {"type": "explicit", "safety_factor": 0.9}},
        "implicit": {"gas.time_integration": {"type": "implicit"}},
    }
    for line, settings in integrators.items():
        for n in cells:
            pid = f"gas-{line}-{n}"
            s = derive(base, pid, dict(settings, **{"grid.cells": [n, n], "grid.cell_size": 2.0 / n}),
                       end)
            pts.append(Point(pid, line, "G-cell (m)", 2.0 / n, s, "exact"))
    n = cells[-1]
    for f in ([0.45, 0.225] if not quick else [0.45]):
        pid = f"gas-explicit-{n}-safety{tag(f)}"
        s = derive(base, pid, {"grid.cells": [n, n], "grid.cell_size": 2.0 / n,
                               "gas.time_integration": {"type": "explicit", "safety_factor": f}}, end)
        pts.append(Point(pid, f"explicit {n}² safety", "safety_factor", f, s, "exact"))
    for tol in ([1e-2, 1e-3, 1e-5, 1e-6] if not quick else [1e-3]):
        pid = f"gas-implicit-{n}-tol{tag(tol)}"
        s = derive(base, pid, {"grid.cells": [n, n], "grid.cell_size": 2.0 / n,
                               "gas.time_integration": {"type": "implicit", "step_tolerance": tol}},
                   end)
        pts.append(Point(pid, f"implicit {n}² step tolerance", "step_tolerance", tol, s, "exact"))
    p_cv = constant_volume_pressure(resolved(env, GAS_ONLY))
    return Scene("gas", "Gas only: Example 2's charge in rigid rock (to 0.2 ms)", "gas", pts,
                 "centre_p", 1e-2, exact={"centre_p": p_cv, "hole_p": p_cv},
                 notes=[f"Exact: the constant-volume explosion pressure with the ambient gas that "
                        f"filled the hole, {p_cv:.6e} Pa (scripts/work_precision_lib/families.py, "
                        f"constant_volume_pressure). In a sealed hole a node's pressure is the "
                        f"EOS at the charge's density from the moment it burns, so this measures "
                        f"the burn and step 8 more than the flow: every integrator is within "
                        f"about 1e-6 of it. The wall and CPU times include the coupler's start-up "
                        f"and the output, which dominate below 96² cells."])


# -------------------------------------------------------------------------------- solid only
def lame_u(r, a=1.0, b=2.0, E=1e9, nu=0.25, p=1e3):
    """S3 (docs/PHYSICS.md §4): the plane-strain Lamé radial displacement."""
    return (1 + nu) * p * a * a / (E * (b * b - a * a)) * ((1 - 2 * nu) * r + b * b / r)


def solid(env, quick):
    base = load(LAME)
    cs = math.sqrt(1e9 / (2 * 1.25) / 1000.0)
    damping = 2.0 * cs / 2.0  # twice the lowest frequency c_s / b, as tests/verification/solid/s3_lame.cpp
    end = 40.0 / damping      # forty relaxation times
    sizes = [0.2, 0.1, 0.05, 0.025] if not quick else [0.2, 0.1]
    pts = []
    for f in ([0.9, 0.45] if not quick else [0.9]):
        for h in sizes:
            pid = f"lame-{tag(f)}-h{tag(h)}"
            s = derive(base, pid, {"solid.mesh.element_size": h, "solid.damping": damping,
                                   "solid.time_step_safety": f, "coupling.window": end / 100}, end)
            pts.append(Point(pid, f"central differences, safety {f}", "element size (m)", h, s, "exact"))
    return Scene("solid", "Solid only: S3, the Lamé cylinder, static by dynamic relaxation", "solid",
                 pts, "u_l2", 1e-2, exact={"u_l2": 0.0},
                 notes=["configs/verification/solid-lame-dynamic.json with mass-proportional "
                        f"damping {damping:.1f} 1/s over 40 relaxation times ({end * 1e3:.1f} ms); "
                        "error: RMS over the nodes of |u - u_Lamé| / u_Lamé(a)."])


# ------------------------------------------------- gas only, the flow matters (issue 13 item 4)
def flow(env, quick):
    """Explicit at two safety factors (the reference: their Richardson extrapolation, first
    order in the step), implicit TR-BDF2 at two step tolerances and backward Euler at its best
    setting of the last report, each implicit run stopped at the explicit default's wall time:
    past it, it cannot be the faster one."""
    base = load(POROUS)
    n, end = (192, PROBE_TIME) if not quick else (24, 1.2e-4)
    grid = {"grid.cells": [n, n], "grid.cell_size": 2.0 / n}
    pts = []
    ids = [f"flow-explicit-{n}-s{tag(f)}" for f in (0.9, 0.45)]
    ref = "richardson:" + ",".join(ids)
    for pid, f in zip(ids, (0.9, 0.45)):
        s = derive(base, pid, dict(grid, **{"gas.time_integration": {"type": "explicit",
                                                                     "safety_factor": f}}), end)
        pts.append(Point(pid, f"explicit {n}²", "safety_factor", f, s, ref))
    # TR-BDF2 at 1e-2 and 1e-3: at 96² both are within 0.2 % of the reference, a floor that the
    # tolerance no longer moves (docs/GAS.md, "Implicit against explicit"), so the pair shows the
    # cost of a tenth of the tolerance; Newton to 1e-6 of the largest mass, 1e4 below the step's
    # error (the update is conservative whatever the Newton's residual); backward Euler at 3e-3,
    # the last report's setting below 1 %, for the ratio of the two schemes in one run
    lines = [("tr-bdf2", "TR-BDF2", tol, {"newton_tolerance": 1e-6})
             for tol in ([1e-2, 1e-3] if not quick else [1e-2])]
    lines += [("backward-euler", "backward Euler", 3e-3, {})] if not quick else []
    for scheme, name, tol, extra in lines:
        pid = f"flow-implicit-{scheme}-{n}-tol{tag(tol)}"
        ti = dict({"type": "implicit", "scheme": scheme, "step_tolerance": tol}, **extra)
        s = derive(base, pid, dict(grid, **{"gas.time_integration": ti}), end)
        pts.append(Point(pid, f"implicit {name} {n}²", "step_tolerance", tol, s, ref, 1.0, ids[0]))
    return Scene("flow", f"Gas only, the flow matters: Example 2's charge in a porous rock, "
                 f"{n}² G-cells (to {end * 1e3:.2g} ms)", "flow", pts, "centre_p", 1e-2,
                 compare=("explicit", "implicit"),
                 notes=[f"{POROUS}: Example 2's charge (its 850 kg/m³ of products per pore volume) "
                        f"in a rigid rock of porosity 0.1 and K_max = 3e-6 (the permeable example's), "
                        f"open boundary: the products flood the rock once the front reaches the "
                        f"charge's edge (0.1 ms), and the centre pressure at 0.2 ms is the flow's. "
                        f"Reference: the explicit runs "
                        f"at safety 0.9 and 0.45 extrapolated (Richardson, first order in the step); "
                        f"an implicit run is stopped at the wall time of the explicit one at 0.9. "
                        f"Implicit: TR-BDF2 (gas.time_integration.scheme = \"tr-bdf2\", second "
                        f"order) and backward Euler (the default scheme)."])


# ---------------------------------------------------------------------- G3, G4, S1 as scenes
def laid(base, pid, settings, end, density):
    """derive, with the per-node charges that lay density(x, y) on the run's own grid."""
    s = derive(base, pid, settings, end)
    s["gas"]["charges"] = verification.charges_for(s["grid"], density)
    return s


def g3(env, quick):
    base = load(G3)
    end = base["scene"]["end_time"]
    cells = [8, 16, 32, 64] if not quick else [8, 16]
    pts = []
    lines = {"explicit": {"type": "explicit", "safety_factor": 0.9},
             "implicit, step_tolerance 1e-8": {"type": "implicit", "step_tolerance": 1e-8}}
    for k, (line, ti) in enumerate(lines.items()):
        for n in cells:
            pid = f"g3-{'ei'[k]}-{n}"
            s = laid(base, pid, {"grid.cells": [n, n], "grid.cell_size": 1.0 / n,
                                 "gas.time_integration": ti,
                                 "scene.output": {"every": 0.5 * end}}, end, verification.g3_density)
            pts.append(Point(pid, line, "G-cell (m)", 1.0 / n, s, "exact"))
    n = cells[-1]
    for tol in ([1e-6, 1e-7, 1e-8, 1e-9] if not quick else [1e-6]):
        pid = f"g3-i-{n}-tol{tag(tol)}"
        s = laid(base, pid, {"grid.cells": [n, n], "grid.cell_size": 1.0 / n,
                             "gas.time_integration": {"type": "implicit", "step_tolerance": tol},
                             "scene.output": {"every": 0.5 * end}}, end, verification.g3_density)
        pts.append(Point(pid, f"implicit {n}²", "step_tolerance", tol, s, "exact"))
    exact = verification.g3_exact_ratio(base, 0.5 * end, end)
    return Scene("g3", "Gas only: G3, the decay of a discrete eigenmode", "g3", pts, "decay", 1e-3,
                 exact={"decay": exact},
                 notes=[f"{G3} (docs/PHYSICS.md §4, G3): the mode cos(πx) cos(πy) of amplitude 1e-3 "
                        f"on 100 kg/m³, laid by one charge per G-node "
                        f"(scripts/work_precision_lib/verification.py); the error is that of the "
                        f"mode's decay from T/2 to T = {end:.3g} s, a(T)/a(T/2), against the "
                        f"continuous exp(-D 2π² T/2) = {exact:.6f} of the linearised equation "
                        f"(space O(a²), time O(dt); the nonlinearity enters at O(1e-6)). The "
                        f"implicit step_tolerance is relative to the largest nodal mass, 1e3 times "
                        f"the mode's: the default 1e-4 gives a 10 % error."])


def g4(env, quick):
    base = load(G4)
    end = verification.g4_end_time(base)
    lines = {"explicit": ({"type": "explicit", "safety_factor": 0.9}, [16, 32, 64, 128]),
             "implicit": ({"type": "implicit"}, [16, 32])}
    pts = []
    for line, (ti, cells) in lines.items():
        for n in (cells if not quick else cells[:1]):
            pid = f"g4-{line}-{n}"
            s = laid(base, pid, {"grid.cells": [n, n], "grid.cell_size": 2.0 / n,
                                 "gas.time_integration": ti, "coupling.window": end / 10,
                                 "coupling.timeout": 10.0}, end,
                     lambda x, y: verification.barenblatt(math.hypot(x, y), verification.G4_TAU0))
            pts.append(Point(pid, line, "G-cell (m)", 2.0 / n, s, "exact"))
    return Scene("g4", "Gas only: G4, the Barenblatt solution", "g4", pts, "l1", 1e-2,
                 exact={"l1": 0.0},
                 notes=[f"{G4} (docs/PHYSICS.md §4, G4): an isothermal gas spreading into vacuum "
                        f"from the Barenblatt profile of M = {verification.G4_MASS:.0f} kg/m at "
                        f"τ0 = {verification.G4_TAU0:g}, laid by one charge per G-node (nodes "
                        f"below {verification.MIN_DENSITY:g} kg/m³, the least a charge may have, "
                        f"left empty), to τ1 = {verification.G4_TAU1:g} ({end:.4g} s); error: "
                        f"Σ V |ρ - ρ_B| / M. coupling.timeout is 10 s here, so that a run whose "
                        f"gas stops progressing fails in 10 s."])


def s1(env, quick):
    base = load(S1)
    end = base["scene"]["end_time"]
    pts = []
    for f, sizes in ((0.9, [0.02, 0.01, 0.005, 0.0025]), (0.45, [0.02, 0.01, 0.005])):
        for h in (sizes if not quick else sizes[:2]):
            pid = f"s1-{tag(f)}-h{tag(h)}"
            s = derive(base, pid, {"solid.mesh.element_size": h, "solid.time_step_safety": f}, end)
            pts.append(Point(pid, f"central differences, safety {f}", "element size (m)", h, s,
                             "exact"))
        if quick:
            break
    return Scene("s1", "Solid only: S1, a wave along a bar", "s1", pts, "u_rms", 1e-3,
                 exact={"u_rms": 0.0},
                 notes=[f"{S1} (docs/PHYSICS.md §4, S1): ν = 0, rollers top and bottom; a scene "
                        f"cannot start from a displaced pulse, so the left end is loaded by a "
                        f"pressure rising linearly to 1 kPa over 0.2 ms and then held, whose wave "
                        f"u(X, t) = (1/(ρc)) ∫ p ds over [0, t - X/c] has kinks at its front and at "
                        f"the end of the rise (orders below 2 are the kinks'). Error at 0.6 ms: "
                        f"RMS over the nodes of |u - u_exact| / u_exact(0)."])


SCENES = {"coupled": coupled, "permeable": permeable, "gas": gas, "flow": flow, "g3": g3, "g4": g4,
          "solid": solid, "s1": s1}
