// blast::solid::fragments — fragments.csv (one row per fragment at an output time) and
// passing.csv (the passing curve with both fits), docs/DESIGN.md §7, columns in docs/FRAGMENTS.md.
#pragma once

#include "solid_solver/fragments/distribution.hpp"
#include "solid_solver/fragments/measure.hpp"

#include <filesystem>
#include <span>
#include <vector>

namespace blast::solid::fragments {

/// The header of fragments.csv, units in the column names.
inline constexpr const char* kFragmentsHeader =
    "t_s,id,triangles,size_m,area_m2,mass_kg,x_m,y_m,vx_m_per_s,vy_m_per_s";

/// Writes `fragments` at time `time` (s) to `path`, one row per fragment sorted by size
/// descending (ties by id), numbers in shortest round-trip form. With `append` the rows go
/// after those already in the file (the header only if it is new or empty), so one file can
/// hold several output times. Throws std::runtime_error naming the path if it cannot write.
void write_csv(const std::filesystem::path& path, double time, std::span<const Fragment> fragments,
               bool append = false);

/// The rows of a fragments.csv written by write_csv, with the time of each row.
struct FragmentsTable {
  std::vector<double> time;  ///< s, per row
  std::vector<Fragment> fragments;
};

/// Reads fragments.csv back. Throws std::runtime_error naming the path and line on a file
/// it cannot open, a wrong header or a malformed row.
FragmentsTable read_csv(const std::filesystem::path& path);

/// Writes the passing curve of `d` at time `time` (s): one row per size class ascending,
/// t_s,size_m,passing,plotting_position,rosin_rammler,swebrec (the last two the fitted P
/// there, 0 for a fit without meaning).
void write_passing_csv(const std::filesystem::path& path, double time, const Distribution& d);

}  // namespace blast::solid::fragments
