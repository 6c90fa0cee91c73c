// blast::io — the HDF5 field files of a run (solid.h5, gas.h5; docs/DESIGN.md §7).
//
// Layout, the same for every participant, so that the coupler can describe every file in
// one scene.xdmf without knowing the solver:
//
//   /                      attributes: blastsim (version), kind ("gas" | "solid"), and any
//                          the solver adds (the gas grid: origin[2], cell_size, cells[2])
//   /steps/000000/         one group per output step, attributes cycle (int) and time (s)
//       <name>             datasets, row-major, of shape
//                            {nodes}  or {nodes, k}       per-node field (k components)
//                            {cells}  or {cells, k}       per-cell field
//                          The solid also writes per step coordinates {nodes, 2} and
//                          connectivity {cells, 3} (int64), since cracking changes its mesh.
//                          The gas writes node fields of shape {ny+1, nx+1}.
//
// Every dataset and attribute is written in SI units; a dataset's attribute "unit" says which.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace blast::io {

class H5Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output step as found in a file.
struct StepInfo {
  std::string group;  ///< "/steps/000012"
  std::uint64_t cycle = 0;
  double time = 0.0;
};

class H5File {
 public:
  /// Creates (truncates) `file` for writing, with root attributes blastsim and kind.
  static H5File create(const std::filesystem::path& file, std::string_view kind);
  /// Opens an existing file read-only.
  static H5File open_read(const std::filesystem::path& file);
  /// Deletes the output steps of cycle >= `cycle` (the outputs of later times than a restart
  /// state's); returns how many. Their space stays in the file until it is repacked.
  std::size_t drop_steps_from(std::uint64_t cycle);
  /// Opens an existing file to write more steps into (a resumed run, docs/COUPLING.md "Restart").
  static H5File open_append(const std::filesystem::path& file);

  H5File(H5File&&) noexcept;
  H5File& operator=(H5File&&) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  const std::filesystem::path& path() const { return path_; }

  // --- writing --------------------------------------------------------------------------
  /// Starts output step `cycle` at `time`: creates /steps/<cycle, 6 digits>; returns its path.
  std::string begin_step(std::uint64_t cycle, double time);
  /// Writes a dataset at `path` (absolute, e.g. "/steps/000003/pressure"); `shape` row-major,
  /// its product equal to data.size(). `unit` is stored as the attribute "unit".
  void write(const std::string& path, std::span<const double> data,
             const std::vector<std::uint64_t>& shape, std::string_view unit = "");
  void write(const std::string& path, std::span<const std::int64_t> data,
             const std::vector<std::uint64_t>& shape, std::string_view unit = "");
  /// Attributes on the root group (or any existing group/dataset `object`).
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name,
                 std::span<const double> values);
  void attribute(const std::string& object, const std::string& name, std::string_view value);
  /// Writes everything of this file to disk (call it after each output time, so that a
  /// killed run leaves the file readable up to its last complete one); throws H5Error
  /// naming the file if the disk refuses (full, RLIMIT_FSIZE).
  void flush();

  // --- reading (tests, scene.xdmf) --------------------------------------------------------
  std::vector<StepInfo> steps() const;          ///< in cycle order
  std::vector<std::string> datasets(const std::string& group) const;  ///< names, sorted
  bool exists(const std::string& path) const;
  std::vector<std::uint64_t> shape(const std::string& path) const;
  std::vector<double> read_doubles(const std::string& path) const;
  std::vector<std::int64_t> read_ints(const std::string& path) const;
  double attribute_double(const std::string& object, const std::string& name) const;
  std::vector<double> attribute_doubles(const std::string& object, const std::string& name) const;
  std::string attribute_string(const std::string& object, const std::string& name) const;

 private:
  H5File(std::filesystem::path path, std::int64_t id);
  std::filesystem::path path_;
  std::int64_t id_ = -1;  ///< hid_t
};

}  // namespace blast::io
