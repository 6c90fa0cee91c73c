// blast::solid — solid.h5 (layout of common/io/h5_file.hpp): per output step the current
// coordinates {nodes,2}, connectivity {cells,3}, displacement {nodes,2}, velocity {nodes,2}
// and Cauchy stress {cells,3} (xx, yy, xy); with fracture also crack_opening {cells} (m,
// w = h e of the crack band) and damage {cells} (w_max / w_c, in [0, 1]). Coordinates and
// connectivity are written at every step, so they follow node splitting. The only file
// that touches HDF5.
#pragma once

#include "solid_solver/fem/solid.hpp"
#include "solid_solver/fragments/distribution.hpp"
#include "solid_solver/fragments/label.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace blast::solid {

namespace restart {
class Writer;
class Reader;
}  // namespace restart

class Output {
 public:
  /// A fresh run: creates (truncates) `file`.
  explicit Output(const std::filesystem::path& file);
  /// A resumed run (docs/COUPLING.md, "Restart"): opens `file`, drops its steps from the
  /// cycle saved in `r` on (the outputs after the state's time) and writes the next there.
  Output(const std::filesystem::path& file, restart::Reader& r);
  /// The restart state: the cycle of the next output.
  void save(restart::Writer& w) const;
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

/// The fragment outputs of a run (docs/FRAGMENTS.md), in the results folder:
/// fragments.csv (appended, one block of rows per output time), passing.csv (the latest
/// passing curve with both fits) and, at the end, fragments.json (fragments::to_json with
/// the time). The labels are recomputed only when the mesh changed (Solid::mesh_version).
class FragmentOutput {
 public:
  explicit FragmentOutput(std::filesystem::path folder);
  /// A resumed run: the labels and counters saved in `r`; fragments.csv is cut back to its
  /// length then and passing.csv restored, so the outputs after the state's time are gone.
  FragmentOutput(std::filesystem::path folder, restart::Reader& r);
  /// The restart state: the labels, the counters, the length of fragments.csv and the
  /// contents of passing.csv (both as they are now).
  void save(restart::Writer& w) const;
  /// The number of fragments now (labels reused while the mesh has not changed).
  std::int32_t count(const fem::Solid& s);
  /// Appends the fragments at `time` to fragments.csv and rewrites passing.csv.
  void write(const fem::Solid& s, double time);
  /// The last output plus fragments.json; returns fragments::summary for the log.
  std::string finish(const fem::Solid& s, double time);

 private:
  std::filesystem::path folder_;
  fragments::Labels labels_;
  std::uint64_t version_ = ~std::uint64_t{0};
  bool first_ = true;
  fragments::Distribution write_files(const fem::Solid& s, double time);
};

}  // namespace blast::solid
