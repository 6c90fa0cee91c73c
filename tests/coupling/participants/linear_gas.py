#!/usr/bin/env python3
"""The gas half of the linear test model (tests/coupling/participants/linear_ode.hpp) in
Python, on the binding common/coupling/python/blastsim_participant.py: what a third-party gas
solver in Python does (docs/COUPLING.md). A scene runs it with

    "gas": {"executable": "python3",
            "arguments": ["tests/coupling/participants/linear_gas.py"], "rate": 1500}

(blastsim_participant must be importable: beside this file, or on PYTHONPATH, e.g.
build/<preset>/lib where a build copies it beside the library). It answers --describe, so the
coupler checks its keys and fills in their defaults; with "describe": false in its section
it reads the same keys from the unchecked "options" object instead. It must reproduce the
C++ participant of the same model window by window (tests/coupling/CInterface.cpp), and
publishes the same budget of its ODE as linear_gas.c."""
import ctypes
import math
import sys

import blastsim_participant as bp

# The --describe document: one model, the keys of its scene section with their defaults.
DESCRIPTION = {
    "blastsim_describe": 1,
    "models": {
        "linear-ode": {
            "doc": "per G-node n the linear ODE dy/dt = gain_n x - rate_n y, x being the solid "
                   "field; rate_n = rate (1 + node_spread n/(N-1)), gain_n likewise (Python)",
            "writes": ["pressure"],
            "order": 0,
            "keys": {"doc": "the linear-ode gas in Python", "keys": [
                {"key": "rate", "kind": "number", "doc": "decay rate", "default": 1500.0,
                 "unit": "1/s", "range": {"min": 0, "max": None}},
                {"key": "gain", "kind": "number", "doc": "gain on the solid field",
                 "default": 800.0, "unit": "1/s"},
                {"key": "initial", "kind": "number", "doc": "initial value", "default": 0.0},
                {"key": "node_spread", "kind": "number", "doc": "growth of rate_n along the nodes",
                 "default": 0.5, "range": {"min": 0, "max": 10}},
                {"key": "time_step", "kind": "number", "doc": "own sub-step", "default": 7e-6,
                 "unit": "s", "range": {"min": 0, "max": None, "min_exclusive": True}},
            ]},
        }
    },
}
DEFAULTS = {k["key"]: k["default"] for k in DESCRIPTION["models"]["linear-ode"]["keys"]["keys"]}


def exact_step(u0, r, g, f0, f1, h):
    """Exact solution of u' = -r u + g f(t) over [0, h], f linear from f0 to f1."""
    rh = r * h
    if rh < 1e-4:
        phi1 = h * (1.0 - rh / 2.0 + rh * rh / 6.0 - rh * rh * rh / 24.0)
        phi2 = h * (0.5 - rh / 6.0 + rh * rh / 24.0 - rh * rh * rh / 120.0)
    else:
        phi1 = -math.expm1(-rh) / r
        phi2 = (h - phi1) / rh
    return u0 * math.exp(-rh) + g * (f0 * phi1 + (f1 - f0) * phi2)


def read_model(p):
    """The model's keys: checked and completed by the coupler (describe true), or as given
    in the section's "options" (describe false), with this file's defaults."""
    prefix = "" if p.option_bool("describe", True) else "options."
    return {key: p.option_double(prefix + key, default) for key, default in DEFAULTS.items()}


def run(p):
    m = read_model(p)
    n = p.node_count
    y = [m["initial"]] * n
    f0, f1 = (ctypes.c_double * n)(), (ctypes.c_double * n)()  # reused every sub-step
    source, decayed = sum(y), 0.0
    # 2. Initial data, then declare fields and scalars.
    w = p.write_data("pressure")
    w[:] = y
    p.declare_scalar("source", bp.ENERGY_IN)
    p.declare_scalar("held", bp.ENERGY_OUT)
    p.declare_scalar("decayed", bp.ENERGY_OUT)
    p.declare_scalar("balance_error", bp.BALANCE_ERROR)
    p.declare_target("balance_error", 1e-6)  # as linear_gas.c
    p.initialize(writes=["pressure"], reads=["solid_volume"], scalars=["first", "last", "mean"])
    # 3. The coupling loop.
    while p.is_coupling_ongoing():
        dt = min(m["time_step"], p.max_time_step_size())
        tau0 = p.time - p.window_start
        p.read_data_at("solid_volume", tau0, f0)
        p.read_data_at("solid_volume", tau0 + dt, f1)
        held = 0.0
        for i in range(n):
            s = 1.0 + m["node_spread"] * i / (n - 1) if n > 1 else 1.0
            r, g, u0 = m["rate"] * s, m["gain"] * s, y[i]
            y[i] = exact_step(u0, r, g, f0[i], f1[i], dt)
            source += g * 0.5 * (f0[i] + f1[i]) * dt
            decayed += r * 0.5 * (u0 + y[i]) * dt
            held += y[i]
        p.write_data("pressure")[:] = y  # every value, every window
        p.write_scalar("first", y[0])
        p.write_scalar("last", y[-1])
        p.write_scalar("mean", held / n)
        p.write_scalar("source", source)
        p.write_scalar("held", held)
        p.write_scalar("decayed", decayed)
        p.write_scalar("balance_error", (source - held - decayed) / max(abs(source), 1e-300))
        p.advance(dt)
    # 4. Done.
    p.finalize()


def main():
    if bp.describe_if_asked(DESCRIPTION):
        return 0
    try:
        with bp.Participant() as p:  # 1. Attach (the --blast-* options of sys.argv).
            run(p)
    except bp.BlastError as e:
        print(f"gas (Python): {e.message}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
