// blast::solid::restart — the solid's restart state as a stream of named records (the
// on-disk restart of docs/COUPLING.md, "Restart", and the in-memory checkpoint of implicit
// coupling). Each class writes its own data (`save(Writer&) const`) and reads it back
// (`load(Reader&)`) in the same fixed order; this file is the one place that knows how a
// scalar or an array becomes bytes.
//
// A record is   u16 name length | name | u8 type code | u64 count | count values
// in the writing machine's byte order (the header of solid_solver/restart/file.hpp says which). The
// Reader treats its bytes as hostile: it names the record it expects and refuses another
// name, another type, a count that is not the one expected or that runs past the end, and
// indices outside their range, with restart::Error naming the file and the record.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace blast::solid::restart {

/// A state that cannot be used: "<file>: <record>: <what is wrong>".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The type code of a record's values (one per C++ type that the state holds).
template <class T>
constexpr std::uint8_t type_code() {
  if constexpr (std::is_same_v<T, double>)
    return 1;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return 2;
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return 3;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return 4;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return 5;
  else
    static_assert(sizeof(T) == 0, "restart: no record type for this C++ type");
}

class Writer {
 public:
  Writer() = default;
  /// Writes into `buffer`, emptied but with its memory kept: the checkpoint that implicit
  /// coupling and the adaptive windows take at a window start reuses the last one's.
  explicit Writer(std::string buffer) : bytes_(std::move(buffer)) { bytes_.clear(); }
  template <class T>
  void array(std::string_view name, std::span<const T> values) {
    head(name, type_code<T>(), values.size());
    if (!values.empty())
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
  }
  template <class T>
  void array(std::string_view name, const std::vector<T>& values) {
    array(name, std::span<const T>(values));
  }
  template <class T>
  void scalar(std::string_view name, T value) {
    array(name, std::span<const T>(&value, 1));
  }
  void flag(std::string_view name, bool value) { scalar<std::uint8_t>(name, value ? 1 : 0); }
  void size(std::string_view name, std::size_t value) {
    scalar<std::uint64_t>(name, static_cast<std::uint64_t>(value));
  }
  const std::string& bytes() const { return bytes_; }
  /// The records, moved out (the Writer is empty after).
  std::string release() && { return std::move(bytes_); }

 private:
  void head(std::string_view name, std::uint8_t type, std::size_t count);
  std::string bytes_;
};

class Reader {
 public:
  /// Reads the records in `bytes` [begin, end); `file` names them in messages.
  Reader(std::string file, std::string bytes, std::size_t begin, std::size_t end);

  /// The next record, `name`, with `count` values of type T.
  template <class T>
  std::vector<T> array(std::string_view name, std::size_t count) {
    std::vector<T> out = array_any<T>(name);
    if (out.size() != count)
      fail(name, "holds " + std::to_string(out.size()) + " values, the model needs " +
                     std::to_string(count));
    return out;
  }
  /// The next record, `name`, with any number of values of type T (no more than are left).
  template <class T>
  std::vector<T> array_any(std::string_view name) {
    const std::size_t n = head(name, type_code<T>(), sizeof(T));
    std::vector<T> out(n);
    if (n > 0) std::memcpy(out.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return out;
  }
  /// An array of node or triangle indices, each in [0, bound).
  std::vector<std::int32_t> indices(std::string_view name, std::size_t bound);
  std::vector<std::int32_t> indices(std::string_view name, std::size_t bound, std::size_t count);
  /// An array of flags or small codes, each below `bound`.
  std::vector<std::uint8_t> codes(std::string_view name, std::size_t count, unsigned bound);
  template <class T>
  T scalar(std::string_view name) {
    return array<T>(name, 1)[0];
  }
  bool flag(std::string_view name);
  std::size_t size(std::string_view name);
  /// A finite double.
  double finite(std::string_view name);

  /// Refuses the state unless `ok`: "<file>: <record>: <what>".
  void check(bool ok, std::string_view record, std::string_view what) const {
    if (!ok) fail(record, what);
  }
  [[noreturn]] void fail(std::string_view record, std::string_view what) const;
  /// Every record was read: bytes left over are refused.
  void finish() const;
  const std::string& file() const { return file_; }

 private:
  /// Checks the next record's name and type and that `count` values of `size` bytes follow;
  /// leaves pos_ at the first value and returns the count.
  std::size_t head(std::string_view name, std::uint8_t type, std::size_t size);
  void take(void* out, std::size_t n, std::string_view record);

  std::string file_;
  std::string bytes_;
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace blast::solid::restart
