#!/usr/bin/python3
"""scene.xdmf as a real XDMF reader sees it: VTK's vtkXdmfReader (ParaView's "XDMF Reader")
and vtkXdmf3Reader, from Debian's python3-paraview.

Usage: xdmf_reader_check.py [--fixture EXE] FOLDER
  --fixture EXE  first runs EXE FOLDER (tests/unit/io/xdmf_scene_fixture.cpp), which writes
                 gas.h5, solid.h5 and scene.xdmf there; without it FOLDER is a results folder.

Everything expected is read from the HDF5 files with h5py, never from the XDMF: the gas
grid from gas.h5's root attributes origin, cell_size and cells (node (i, j) at
origin + cell_size (i, j), index i + (nx+1) j, gas_solver/output.cpp), the solid mesh from
each step's coordinates. Checked for each reader at each output time: the time steps, the
blocks and their names, the bounds (to 1e-9 of the grid's size) in the plane z = 0, the
point and cell array names, and every node value against the HDF5 at the same point.

Exit 0 when all hold, 1 otherwise (each failure printed), 77 when the reader is not
installed (ctest's SKIP_RETURN_CODE): `bash scripts/install-deps.sh --with-reader`.
"""
import os
import subprocess
import sys

SKIP = 77
REL = 1e-9     # bounds and coordinates, relative to the gas grid's (or mesh's) size
SAME_TIME = 1e-12  # output times that agree to this, relative, are one (common/io/xdmf.cpp)

try:
    import numpy as np
    import h5py
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    from vtkmodules.vtkIOXdmf3 import vtkXdmf3Reader
    from vtkmodules.util.numpy_support import vtk_to_numpy
except ImportError as e:
    print(f"SKIPPED: no XDMF reader to check scene.xdmf with ({e}); it is Debian's "
          "python3-paraview, for /usr/bin/python3: bash scripts/install-deps.sh --with-reader")
    sys.exit(SKIP)

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def close(a, b, scale):
    return abs(a - b) <= REL * scale


def merged_times(files):
    times = []
    for f in files:
        for g in f["steps"].values():
            t = float(g.attrs["time"])
            if not any(abs(t - k) <= SAME_TIME * max(1.0, abs(t)) for k in times):
                times.append(t)
    return sorted(times)


def step_at(f, t):
    """The step group of an HDF5 file written at output time t, or None."""
    for g in f["steps"].values():
        if abs(float(g.attrs["time"]) - t) <= SAME_TIME * max(1.0, abs(t)):
            return g
    return None


def check_bounds(label, got, want, scale):
    ok = all(close(g, w, scale) for g, w in zip(got, want))
    check(ok, f"{label}: bounds {tuple(got)}, expected {tuple(want)} (x, y, z ranges)")


def check_gas(label, ds, gas, step):
    origin, a = gas.attrs["origin"], float(gas.attrs["cell_size"])
    nx, ny = (int(round(c)) for c in gas.attrs["cells"])
    size = a * max(nx, ny)
    want = (origin[0], origin[0] + nx * a, origin[1], origin[1] + ny * a, 0.0, 0.0)
    check_bounds(f"{label} gas", ds.GetBounds(), want, size)
    if not check(ds.GetNumberOfPoints() == (nx + 1) * (ny + 1),
                 f"{label} gas: {ds.GetNumberOfPoints()} points, expected {(nx + 1) * (ny + 1)}"):
        return
    pts = np.array([ds.GetPoint(k) for k in range(ds.GetNumberOfPoints())])
    k = np.arange((nx + 1) * (ny + 1))
    xy = np.stack([origin[0] + a * (k % (nx + 1)), origin[1] + a * (k // (nx + 1)),
                   np.zeros(k.size)], axis=1)
    check(np.max(np.abs(pts - xy)) <= REL * size,
          f"{label} gas: node k is not at origin + cell_size (k mod (nx+1), k div (nx+1), 0)")
    names = sorted(ds.GetPointData().GetArrayName(i)
                   for i in range(ds.GetPointData().GetNumberOfArrays()))
    check(names == sorted(step.keys()), f"{label} gas: point arrays {names}, "
          f"expected {sorted(step.keys())}")
    for name in step.keys():
        arr = ds.GetPointData().GetArray(name)
        if arr is not None:
            check(np.array_equal(vtk_to_numpy(arr).ravel(), np.asarray(step[name]).ravel()),
                  f"{label} gas: {name} differs from gas.h5 {step.name}/{name} node by node")


def check_solid(label, ds, step):
    xy, conn = np.asarray(step["coordinates"]), np.asarray(step["connectivity"])
    nn, nt = xy.shape[0], conn.shape[0]
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    want = (lo[0], hi[0], lo[1], hi[1], 0.0, 0.0)
    check_bounds(f"{label} solid", ds.GetBounds(), want, float(np.max(hi - lo)))
    check(ds.GetNumberOfPoints() == nn and ds.GetNumberOfCells() == nt,
          f"{label} solid: {ds.GetNumberOfPoints()} nodes, {ds.GetNumberOfCells()} triangles, "
          f"expected {nn}, {nt}")
    fields = [n for n in step.keys() if n not in ("coordinates", "connectivity")]
    for centre, data, count in (("point", ds.GetPointData(), nn), ("cell", ds.GetCellData(), nt)):
        want_names = sorted(n for n in fields if step[n].shape[0] == count)
        names = sorted(data.GetArrayName(i) for i in range(data.GetNumberOfArrays()))
        check(names == want_names, f"{label} solid: {centre} arrays {names}, expected {want_names}")
        for name in want_names:
            arr = data.GetArray(name)
            if arr is not None:
                ref = np.asarray(step[name]).reshape(count, -1)
                got = vtk_to_numpy(arr).reshape(count, -1)
                # VTK may hold a 2-D vector as 3 components, the last one 0.
                same = got.shape[1] >= ref.shape[1] and np.array_equal(got[:, :ref.shape[1]], ref) \
                    and not np.any(got[:, ref.shape[1]:])
                check(same, f"{label} solid: {name} differs from solid.h5 {step.name}/{name}")


def blocks(output):
    """(name, dataset) of each leaf block of the reader's multiblock output."""
    out = []
    for b in range(output.GetNumberOfBlocks()):
        md = output.GetMetaData(b) if output.HasMetaData(b) else None
        name = md.Get(output.NAME()) if md is not None and md.Has(output.NAME()) else None
        child = output.GetBlock(b)
        if child is not None and child.IsA("vtkMultiBlockDataSet"):
            out += blocks(child)
        else:
            out.append((name, child))
    return out


def check_reader(reader_class, xdmf, gas, solid, names_checked):
    label = reader_class.__name__
    reader = reader_class()
    reader.SetFileName(xdmf)
    reader.UpdateInformation()
    info = reader.GetOutputInformation(0)
    times = sorted(info.Get(SDDP.TIME_STEPS())) if info.Has(SDDP.TIME_STEPS()) else []
    want_times = merged_times([f for f in (gas, solid) if f is not None])
    check(len(times) == len(want_times) and all(abs(a - b) <= SAME_TIME * max(1.0, abs(b))
                                                for a, b in zip(times, want_times)),
          f"{label}: time steps {times}, expected {want_times}")
    for t in want_times:
        reader.UpdateTimeStep(t)
        found = [(n, d) for n, d in blocks(reader.GetOutputDataObject(0)) if d is not None]
        at = f"{label} t={t:.17g}"
        gas_step = step_at(gas, t) if gas is not None else None
        solid_step = step_at(solid, t) if solid is not None else None
        images = [d for _, d in found if d.IsA("vtkImageData")]
        meshes = [d for _, d in found if d.IsA("vtkUnstructuredGrid")]
        check(len(images) == (gas_step is not None) and len(meshes) == (solid_step is not None),
              f"{at}: blocks {[(n, d.GetClassName()) for n, d in found]}, expected "
              f"{'a gas image ' if gas_step is not None else ''}"
              f"{'a solid mesh' if solid_step is not None else ''}")
        if names_checked:
            want = sorted(n for n, s in (("gas", gas_step), ("solid", solid_step)) if s is not None)
            check(sorted(str(n) for n, _ in found) == want,
                  f"{at}: block names {[n for n, _ in found]}, expected {want}")
        if images and gas_step is not None:
            check_gas(at, images[0], gas, gas_step)
        if meshes and solid_step is not None:
            check_solid(at, meshes[0], solid_step)


def main(argv):
    args = argv[1:]
    if len(args) == 3 and args[0] == "--fixture":
        subprocess.run([args[1], args[2]], check=True)
        args = args[2:]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    folder = os.path.abspath(args[0])  # vtkXdmf3Reader misplaces the HDF5 files of a relative one
    xdmf = os.path.join(folder, "scene.xdmf")
    paths = {k: os.path.join(folder, k + ".h5") for k in ("gas", "solid")}
    files = {k: h5py.File(p, "r") if os.path.exists(p) else None for k, p in paths.items()}
    if not check(os.path.exists(xdmf), f"{xdmf} is missing"):
        print("\n".join(failures))
        return 1
    # ParaView's "XDMF Reader": block names are checked too. vtkXdmf3Reader names the blocks
    # of a time series of collections by position (gas, gas[1], ...) or not at all.
    check_reader(vtkXdmfReader, xdmf, files["gas"], files["solid"], names_checked=True)
    check_reader(vtkXdmf3Reader, xdmf, files["gas"], files["solid"], names_checked=False)
    for f in failures:
        print("FAILED:", f)
    print(f"{xdmf}: {'ok' if not failures else f'{len(failures)} failures'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
