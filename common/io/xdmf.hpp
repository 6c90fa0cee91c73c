// blast::io — scene.xdmf: one ParaView time series of the gas and the solid fields.
//
// The coupler writes it at the end of a run from what the participants wrote: for every
// output time, a spatial collection holding the gas grid (a 2DCoRectMesh from gas.h5's root
// attributes origin, cell_size, cells) and the solid mesh (triangles with per-step
// coordinates and connectivity). Every other dataset of a step becomes an attribute, centred
// on nodes or cells according to its first dimension. The XDMF refers to the HDF5 files by
// relative path, so a results folder can be moved as a whole.
#pragma once

#include <filesystem>
#include <vector>

namespace blast::io {

/// Writes `xdmf` describing `h5_files` (those that exist; each kind "gas" or "solid").
/// Returns the number of time steps written. Throws H5Error on an unreadable file.
std::size_t write_xdmf(const std::filesystem::path& xdmf,
                       const std::vector<std::filesystem::path>& h5_files);

}  // namespace blast::io
