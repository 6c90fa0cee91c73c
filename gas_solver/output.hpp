// blast::gas — gas.h5 (docs/DESIGN.md §7, layout of common/io/h5_file.hpp): root attributes kind
// "gas", origin[2], cell_size, cells[2]; per output step node fields of shape {ny+1, nx+1}
// in SI units with a "unit" attribute.
#pragma once

#include "gas_solver/solver.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>

namespace blast::gas {

class GasOutput {
 public:
  GasOutput(const std::filesystem::path& file, const grid::Grid& g);
  /// A resumed run (docs/COUPLING.md, "Restart"): `file` rewritten with the steps of times up
  /// to `resume_time` only (copied to <file>.resume, which then replaces it, so that a kill on
  /// the way leaves the old file), and the next steps appended to it.
  GasOutput(const std::filesystem::path& file, const grid::Grid& g, double resume_time);
  ~GasOutput();
  GasOutput(const GasOutput&) = delete;
  GasOutput& operator=(const GasOutput&) = delete;
  /// Writes one step: pressure, density, temperature, mass, internal_energy, porosity.
  void write(const GasSolver& gas, std::uint64_t cycle, double time);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blast::gas
