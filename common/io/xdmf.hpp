// blast::io — scene.xdmf: one ParaView time series of the gas and the solid fields.
//
// The coupler writes it at the end of a run from what the participants wrote: a spatial
// collection of one block per field file, each a temporal collection of that file's steps,
// so that a reader names the blocks "gas" and "solid" at every time. The gas grid is a
// one-layer 3DCoRectMesh (from gas.h5's root attributes origin, cell_size, cells) and the
// solid mesh triangles with per-step XY coordinates and connectivity: both in the plane
// z = 0 as VTK's XDMF readers (ParaView's) place them, which
// tests/unit/io/xdmf_reader_check.py checks. Every other dataset of a step becomes an
// attribute, centred on nodes or cells according to its first dimension. The XDMF refers to
// the HDF5 files by relative path, so a results folder can be moved as a whole.
#pragma once

#include <filesystem>
#include <vector>

namespace blast::io {

/// Writes `xdmf` describing `h5_files` (those that exist; each kind "gas" or "solid").
/// Returns the number of distinct output times. Throws H5Error on an unreadable file.
std::size_t write_xdmf(const std::filesystem::path& xdmf,
                       const std::vector<std::filesystem::path>& h5_files);

}  // namespace blast::io
