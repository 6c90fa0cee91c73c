// blast::io — a participant's on-disk restart state (docs/COUPLING.md, "Restart"): one binary
// file of named records, written whole (to <file>.tmp, flushed, fsync'd, renamed), read back
// as a hostile file: every length, name, type and count is checked before it is used, and a
// short, corrupt or foreign file is refused with StateFileError naming the file and the field.
//
// Layout (the writing machine's byte order; little-endian on every machine blastsim builds on):
//   header   magic[8]  u32 version  u32 0  u64 scene_hash  f64 time
//   records  u32 name_length  name  u8 type (1 f64, 2 i64, 3 u64, 4 u8)  u64 count  data
//   trailer  "END\0"  u64 fnv1a64 of every byte before the trailer
// A participant writes its records in one fixed order and reads them back in that order: the
// reader names the record it expected when another one is found.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace blast::io {

/// A state file that cannot be used: the message names the file and what is wrong.
class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The header every state file starts with.
struct StateHeader {
  std::string magic;            ///< at most 8 characters, says whose state it is
  std::uint32_t version = 0;    ///< the writer's format version
  std::uint64_t scene_hash = 0; ///< fnv1a64 of the scene file (common/coupling/segment.hpp)
  double time = 0.0;            ///< s, the state's time
};

class StateWriter {
 public:
  explicit StateWriter(const StateHeader& header);
  void put(std::string_view name, std::span<const double> values);
  void put(std::string_view name, std::span<const std::int64_t> values);
  void put(std::string_view name, std::span<const std::uint64_t> values);
  void put(std::string_view name, std::span<const std::uint8_t> values);
  void put(std::string_view name, double value) { put(name, std::span<const double>(&value, 1)); }
  void put_int(std::string_view name, std::int64_t value) {
    put(name, std::span<const std::int64_t>(&value, 1));
  }
  void put_flag(std::string_view name, bool value) {
    const std::uint8_t v = value ? 1 : 0;
    put(name, std::span<const std::uint8_t>(&v, 1));
  }
  /// Writes everything to `file` whole: <file>.tmp, flushed and fsync'd, then renamed, so that
  /// a process killed at any moment leaves either no `file` or a complete one. Throws
  /// StateFileError naming the file if the disk refuses.
  void commit(const std::filesystem::path& file);

 private:
  template <class T>
  void record(std::string_view name, std::uint8_t type, std::span<const T> values);
  std::string bytes_;
};

class StateReader {
 public:
  /// Reads `file` and checks its trailer (checksum), then its header against `expect`
  /// (magic, version, scene hash; the time is the file's, time() says it).
  StateReader(const std::filesystem::path& file, const StateHeader& expect);
  double time() const { return time_; }
  const std::filesystem::path& path() const { return path_; }

  /// The next record, which must be `name` with `expected` values of the type asked for.
  void get(std::string_view name, std::vector<double>& out, std::size_t expected);
  void get(std::string_view name, std::vector<std::int64_t>& out, std::size_t expected);
  void get(std::string_view name, std::vector<std::uint64_t>& out, std::size_t expected);
  void get(std::string_view name, std::vector<std::uint8_t>& out, std::size_t expected);
  /// The next record as a vector of doubles of any length (the caller checks it).
  std::vector<double> get_any(std::string_view name);
  double get_double(std::string_view name);
  std::int64_t get_int(std::string_view name);
  bool get_flag(std::string_view name);
  /// Every record was read: bytes left before the trailer are refused.
  void finish() const;

  /// StateFileError "<file>: <field>: <what>".
  [[noreturn]] void fail(std::string_view field, std::string_view what) const;

 private:
  template <class T>
  void record(std::string_view name, std::uint8_t type, std::vector<T>& out,
              const std::size_t* expected);
  void take(void* dst, std::size_t n, std::string_view field);
  std::filesystem::path path_;
  std::string bytes_;
  std::size_t pos_ = 0, end_ = 0;  ///< the records lie in [pos_, end_)
  double time_ = 0.0;
};

}  // namespace blast::io
