#!/usr/bin/env python3
"""The gas half of the linear test model (linear_ode.hpp) in Python, through ctypes and the C
interface blast_participant.h: what a third-party gas solver in Python does. Parameters are
the defaults of the scene's linear-ode gas, so a run with it must reproduce the C++ one.

The library is found through the environment variable BLAST_PARTICIPANT_LIBRARY (the path of
libblast_participant.so)."""
import ctypes
import math
import os
import sys

RATE, GAIN, SPREAD, STEP = 1500.0, 800.0, 0.5, 7.0e-7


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


def load_library():
    lib = ctypes.CDLL(os.environ["BLAST_PARTICIPANT_LIBRARY"])
    P, D, S, I = ctypes.c_void_p, ctypes.c_double, ctypes.c_size_t, ctypes.c_int
    strings = ctypes.POINTER(ctypes.c_char_p)
    doubles = ctypes.POINTER(ctypes.c_double)
    signatures = {
        "blast_participant_create": (P, [I, strings]),
        "blast_participant_destroy": (None, [P]),
        "blast_participant_last_error": (ctypes.c_char_p, [P]),
        "blast_participant_node_count": (S, [P]),
        "blast_participant_initialize": (I, [P, strings, S, strings, S, strings, S]),
        "blast_participant_is_coupling_ongoing": (I, [P]),
        "blast_participant_max_time_step_size": (D, [P]),
        "blast_participant_time": (D, [P]),
        "blast_participant_window_start": (D, [P]),
        "blast_participant_read_data_at": (I, [P, ctypes.c_char_p, D, doubles, S]),
        "blast_participant_write_data": (doubles, [P, ctypes.c_char_p]),
        "blast_participant_write_scalar": (I, [P, ctypes.c_char_p, D]),
        "blast_participant_advance": (I, [P, D]),
        "blast_participant_finalize": (I, [P]),
    }
    for name, (restype, argtypes) in signatures.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib


def c_strings(items):
    return (ctypes.c_char_p * len(items))(*[s.encode() for s in items])


def main():
    lib = load_library()
    # 1. Attach.
    argv = c_strings(sys.argv)
    p = lib.blast_participant_create(len(sys.argv), argv)
    if not p:
        return 1

    def check(status, what):
        if status != 0:
            print(f"gas (Python): {what}: {lib.blast_participant_last_error(p).decode()}",
                  file=sys.stderr)
            sys.exit(1)

    n = lib.blast_participant_node_count(p)
    y = [0.0] * n
    f0, f1 = (ctypes.c_double * n)(), (ctypes.c_double * n)()
    # 2. Initial data, then declare fields and scalars.
    w = lib.blast_participant_write_data(p, b"pressure")
    for i in range(n):
        w[i] = y[i]
    scalars = ["first", "last", "mean"]
    check(lib.blast_participant_initialize(p, c_strings(["pressure"]), 1,
                                           c_strings(["solid_volume"]), 1,
                                           c_strings(scalars), len(scalars)), "initialize")
    # 3. The coupling loop.
    while lib.blast_participant_is_coupling_ongoing(p):
        dt = min(STEP, lib.blast_participant_max_time_step_size(p))
        tau0 = lib.blast_participant_time(p) - lib.blast_participant_window_start(p)
        check(lib.blast_participant_read_data_at(p, b"solid_volume", tau0, f0, n), "read")
        check(lib.blast_participant_read_data_at(p, b"solid_volume", tau0 + dt, f1, n), "read")
        for i in range(n):
            s = 1.0 + SPREAD * i / (n - 1) if n > 1 else 1.0
            y[i] = exact_step(y[i], RATE * s, GAIN * s, f0[i], f1[i], dt)
        w = lib.blast_participant_write_data(p, b"pressure")
        for i in range(n):
            w[i] = y[i]
        lib.blast_participant_write_scalar(p, b"first", y[0])
        lib.blast_participant_write_scalar(p, b"last", y[-1])
        lib.blast_participant_write_scalar(p, b"mean", sum(y) / n)
        check(lib.blast_participant_advance(p, dt), "advance")
    # 4. Done.
    check(lib.blast_participant_finalize(p), "finalize")
    lib.blast_participant_destroy(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
