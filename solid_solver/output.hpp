// blast::solid — solid.h5 (layout of common/io/h5_file.hpp): per output step the current
// coordinates {nodes,2}, connectivity {cells,3}, displacement {nodes,2}, velocity {nodes,2}
// and Cauchy stress {cells,3} (xx, yy, xy); with fracture also crack_opening {cells} (m,
// w = h e of the crack band) and damage {cells} (w_max / w_c, in [0, 1]). Coordinates and
// connectivity are written at every step, so they follow node splitting. The only file
// that touches HDF5.
#pragma once

#include "solid_solver/fem/solid.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>

namespace blast::solid {

class Output {
 public:
  explicit Output(const std::filesystem::path& file);
  ~Output();
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  void write(const fem::Solid& s, double time);
  std::uint64_t cycles() const { return cycle_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t cycle_ = 0;
};

}  // namespace blast::solid
