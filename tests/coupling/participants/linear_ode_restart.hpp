// The linear-ode test participant's on-disk restart state (docs/COUPLING.md, "Restart"):
// what a real solver's state file is, in small, so that the coupling tests check the
// coupler's side of restart without the solvers.
//
// File layout (little-endian, as written by this machine):
//   char[8] magic "BLODEST1", uint32 format version, uint32 reserved, uint64 scene hash,
//   double time, uint64 node count, int64 output counter, double values[node count],
//   uint64 fnv1a64 checksum of every byte before it.
// Every read is checked: a missing, short, long, foreign or corrupt file throws naming the
// file and what is wrong (the participant reports it with abort() and exits non-zero).
#pragma once

#include "common/coupling/segment.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace blast::testing {

struct LinearOdeState {
  std::uint64_t scene_hash = 0;
  double time = 0.0;
  std::int64_t outputs = 0;
  std::vector<double> u;
};

namespace restart_detail {

inline constexpr char kMagic[8] = {'B', 'L', 'O', 'D', 'E', 'S', 'T', '1'};
inline constexpr std::uint32_t kVersion = 1;
inline constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8 + 8;

template <class T>
void put(std::string& bytes, T v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
}
/// The value at `at` (the caller checked the size), then `at` past it.
template <class T>
T get(const std::string& bytes, std::size_t& at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

[[noreturn]] inline void refuse(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error(fmt::format("restart state '{}' is refused: {}", file.string(), what));
}

}  // namespace restart_detail

/// Writes `s` to `file` whole: as <file>.tmp, flushed to disk, then renamed into place.
inline void write_state(const std::filesystem::path& file, const LinearOdeState& s) {
  namespace d = restart_detail;
  std::string bytes(d::kMagic, 8);
  d::put(bytes, d::kVersion);
  d::put(bytes, std::uint32_t{0});
  d::put(bytes, s.scene_hash);
  d::put(bytes, s.time);
  d::put(bytes, std::uint64_t{s.u.size()});
  d::put(bytes, s.outputs);
  for (const double v : s.u) d::put(bytes, v);
  d::put(bytes, coupling::fnv1a64(bytes));
  const std::filesystem::path tmp = file.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(errno)));
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  ok = std::fflush(f) == 0 && ok;
  ok = ::fsync(::fileno(f)) == 0 && ok;
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(errno)));
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}': {}", tmp.string(), ec.message()));
}

/// Reads the state of `file`, checked against this run: its scene hash, its time and the
/// node count must be the run's, its checksum its contents'.
inline LinearOdeState read_state(const std::filesystem::path& file, std::uint64_t scene_hash,
                                 double time, std::size_t nodes) {
  namespace d = restart_detail;
  std::ifstream in(file, std::ios::binary);
  if (!in) d::refuse(file, fmt::format("cannot open it: {}", std::strerror(errno)));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < d::kHeaderBytes + 8)
    d::refuse(file, fmt::format("{} bytes, shorter than its header", bytes.size()));
  if (std::memcmp(bytes.data(), d::kMagic, 8) != 0) d::refuse(file, "not a linear-ode restart state (bad magic)");
  std::size_t at = 8;
  LinearOdeState s;
  const auto version = d::get<std::uint32_t>(bytes, at);
  (void)d::get<std::uint32_t>(bytes, at);
  s.scene_hash = d::get<std::uint64_t>(bytes, at);
  s.time = d::get<double>(bytes, at);
  const auto n = d::get<std::uint64_t>(bytes, at);
  s.outputs = d::get<std::int64_t>(bytes, at);
  if (version != d::kVersion) d::refuse(file, fmt::format("format version {}, this program reads {}", version, d::kVersion));
  if (n != nodes) d::refuse(file, fmt::format("{} nodes, this run has {}", n, nodes));
  if (bytes.size() != d::kHeaderBytes + n * sizeof(double) + 8)
    d::refuse(file, fmt::format("{} bytes, {} expected for {} nodes (truncated or padded)", bytes.size(),
                                d::kHeaderBytes + n * sizeof(double) + 8, n));
  std::size_t sum_at = bytes.size() - 8;
  if (d::get<std::uint64_t>(bytes, sum_at) != coupling::fnv1a64(std::string_view(bytes).substr(0, bytes.size() - 8)))
    d::refuse(file, "its checksum does not match its contents (corrupt)");
  if (s.scene_hash != scene_hash)
    d::refuse(file, fmt::format("written for scene hash {:016x}, this run's scene is {:016x}", s.scene_hash, scene_hash));
  if (s.time != time) d::refuse(file, fmt::format("its time is {:.17g} s, the run resumes at {:.17g} s", s.time, time));
  if (s.outputs < 0) d::refuse(file, fmt::format("output counter {}", s.outputs));
  s.u.resize(n);
  for (double& v : s.u) v = d::get<double>(bytes, at);
  return s;
}

}  // namespace blast::testing
