#include "solid_solver/restart/stream.hpp"

#include <fmt/format.h>

#include <cassert>
#include <cmath>

namespace blast::solid::restart {

namespace {

/// Longest record name (bytes): names are short identifiers such as "solid.x".
constexpr std::size_t kMaxName = 255;

const char* type_name(std::uint8_t code) {
  switch (code) {
    case 1:
      return "f64";
    case 2:
      return "i32";
    case 3:
      return "i64";
    case 4:
      return "u64";
    case 5:
      return "u8";
    default:
      return "unknown";
  }
}

[[maybe_unused]] std::size_t type_size(std::uint8_t code) {  // in asserts only
  switch (code) {
    case 1:
    case 3:
    case 4:
      return 8;
    case 2:
      return 4;
    case 5:
      return 1;
    default:
      return 0;
  }
}

}  // namespace

void Writer::head(std::string_view name, std::uint8_t type, std::size_t count) {
  assert(!name.empty() && name.size() <= kMaxName);
  const auto len = static_cast<std::uint16_t>(name.size());
  const auto n = static_cast<std::uint64_t>(count);
  bytes_.append(reinterpret_cast<const char*>(&len), sizeof len);
  bytes_.append(name);
  bytes_.push_back(static_cast<char>(type));
  bytes_.append(reinterpret_cast<const char*>(&n), sizeof n);
}

Reader::Reader(std::string file, std::string bytes, std::size_t begin, std::size_t end)
    : file_(std::move(file)), bytes_(std::move(bytes)), pos_(begin), end_(end) {
  assert(begin <= end && end <= bytes_.size());
}

void Reader::fail(std::string_view record, std::string_view what) const {
  throw Error(fmt::format("{}: {}: {}", file_, record, what));
}

void Reader::take(void* out, std::size_t n, std::string_view record) {
  if (end_ - pos_ < n)
    fail(record, fmt::format("the state ends {} bytes into the record (truncated)", end_ - pos_));
  std::memcpy(out, bytes_.data() + pos_, n);
  pos_ += n;
}

std::size_t Reader::head(std::string_view name, std::uint8_t type, std::size_t size) {
  std::uint16_t len = 0;
  take(&len, sizeof len, name);
  if (len == 0 || len > kMaxName || end_ - pos_ < len)
    fail(name, fmt::format("expected here, found a record name of {} bytes (corrupt or "
                           "truncated state)",
                           len));
  const std::string_view found(bytes_.data() + pos_, len);
  if (found != name)
    fail(name, fmt::format("expected here, found record '{}' (a state of another version or "
                           "model)",
                           found));
  pos_ += len;
  std::uint8_t code = 0;
  std::uint64_t count = 0;
  take(&code, sizeof code, name);
  if (code != type)
    fail(name, fmt::format("holds {} values, expected {}", type_name(code), type_name(type)));
  take(&count, sizeof count, name);
  assert(type_size(type) == size);
  if (count > (end_ - pos_) / size)
    fail(name, fmt::format("says {} values of {} bytes, only {} bytes are left (truncated)", count,
                           size, end_ - pos_));
  return static_cast<std::size_t>(count);
}

std::vector<std::int32_t> Reader::indices(std::string_view name, std::size_t bound) {
  std::vector<std::int32_t> v = array_any<std::int32_t>(name);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] < 0 || static_cast<std::size_t>(v[k]) >= bound)
      fail(name, fmt::format("value {} at {} is outside [0, {})", v[k], k, bound));
  return v;
}

std::vector<std::int32_t> Reader::indices(std::string_view name, std::size_t bound,
                                          std::size_t count) {
  std::vector<std::int32_t> v = indices(name, bound);
  check(v.size() == count, name,
        fmt::format("holds {} values, the model needs {}", v.size(), count));
  return v;
}

std::vector<std::uint8_t> Reader::codes(std::string_view name, std::size_t count, unsigned bound) {
  std::vector<std::uint8_t> v = array<std::uint8_t>(name, count);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (v[k] >= bound) fail(name, fmt::format("value {} at {} is not below {}", v[k], k, bound));
  return v;
}

bool Reader::flag(std::string_view name) {
  return codes(name, 1, 2)[0] != 0;
}

std::size_t Reader::size(std::string_view name) {
  return static_cast<std::size_t>(scalar<std::uint64_t>(name));
}

double Reader::finite(std::string_view name) {
  const double v = scalar<double>(name);
  check(std::isfinite(v), name, fmt::format("is {}, not a finite number", v));
  return v;
}

void Reader::finish() const {
  if (pos_ != end_)
    fail("end",
         fmt::format("{} bytes follow the last record (a state of another version)", end_ - pos_));
}

}  // namespace blast::solid::restart
