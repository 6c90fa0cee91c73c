#include "common/io/state_file.hpp"

#include "common/coupling/segment.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace blast::io {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMagic = 8;
constexpr std::size_t kHeader = kMagic + 4 + 4 + 8 + 8;
constexpr char kTrailer[4] = {'E', 'N', 'D', '\0'};
constexpr std::size_t kTrailerSize = sizeof(kTrailer) + 8;
constexpr std::size_t kMaxName = 256;  ///< longer record names are a corrupt file

enum Type : std::uint8_t { kF64 = 1, kI64 = 2, kU64 = 3, kU8 = 4 };

std::string_view type_name(std::uint8_t t) {
  switch (t) {
    case kF64: return "f64";
    case kI64: return "i64";
    case kU64: return "u64";
    case kU8: return "u8";
    default: return "unknown";
  }
}

template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::string padded_magic(std::string_view magic) {
  std::string m(magic.substr(0, kMagic));
  m.resize(kMagic, '\0');
  return m;
}

/// Writes all of `bytes` to `fd`; false on an error (errno says which).
bool write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

StateWriter::StateWriter(const StateHeader& header) {
  bytes_ = padded_magic(header.magic);
  append(bytes_, header.version);
  append(bytes_, std::uint32_t{0});
  append(bytes_, header.scene_hash);
  append(bytes_, header.time);
}

template <class T>
void StateWriter::record(std::string_view name, std::uint8_t type, std::span<const T> values) {
  append(bytes_, static_cast<std::uint32_t>(name.size()));
  bytes_.append(name);
  append(bytes_, type);
  append(bytes_, static_cast<std::uint64_t>(values.size()));
  bytes_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

void StateWriter::put(std::string_view name, std::span<const double> v) { record(name, kF64, v); }
void StateWriter::put(std::string_view name, std::span<const std::int64_t> v) {
  record(name, kI64, v);
}
void StateWriter::put(std::string_view name, std::span<const std::uint64_t> v) {
  record(name, kU64, v);
}
void StateWriter::put(std::string_view name, std::span<const std::uint8_t> v) {
  record(name, kU8, v);
}

void StateWriter::commit(const fs::path& file) {
  std::string out = bytes_;
  out.append(kTrailer, sizeof(kTrailer));
  append(out, coupling::fnv1a64(bytes_));
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const bool ok = fd >= 0 && write_all(fd, out) && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0) ::close(fd);
  if (!ok || std::rename(tmp.c_str(), file.c_str()) != 0)
    throw StateFileError(fmt::format("cannot write the state file '{}': {}", file.string(),
                                     std::strerror(ok ? errno : err)));
}

StateReader::StateReader(const fs::path& file, const StateHeader& expect) : path_(file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("file", fmt::format("cannot open it ({})", std::strerror(errno)));
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) fail("file", "cannot read it");
  if (bytes_.size() < kHeader + kTrailerSize)
    fail("header", fmt::format("the file has {} bytes, fewer than a header and a trailer ({})",
                               bytes_.size(), kHeader + kTrailerSize));
  end_ = bytes_.size() - kTrailerSize;
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes_.data() + end_ + sizeof(kTrailer), sizeof(sum));
  if (std::memcmp(bytes_.data() + end_, kTrailer, sizeof(kTrailer)) != 0 ||
      sum != coupling::fnv1a64(std::string_view(bytes_).substr(0, end_)))
    fail("checksum", "the file is truncated or corrupt (its trailer or checksum does not match)");
  if (bytes_.compare(0, kMagic, padded_magic(expect.magic)) != 0)
    fail("magic", fmt::format("not a '{}' state file", expect.magic));
  pos_ = kMagic;
  std::uint32_t version = 0, reserved = 0;
  std::uint64_t hash = 0;
  take(&version, sizeof(version), "version");
  take(&reserved, sizeof(reserved), "version");
  if (version != expect.version || reserved != 0)
    fail("version", fmt::format("format version {}, this program reads version {}", version,
                                expect.version));
  take(&hash, sizeof(hash), "scene_hash");
  if (hash != expect.scene_hash)
    fail("scene_hash", fmt::format("written for another scene (hash {:016x}, this run's {:016x})",
                                   hash, expect.scene_hash));
  take(&time_, sizeof(time_), "time");
}

void StateReader::fail(std::string_view field, std::string_view what) const {
  throw StateFileError(fmt::format("state file '{}': {}: {}", path_.string(), field, what));
}

void StateReader::take(void* dst, std::size_t n, std::string_view field) {
  if (n > end_ - pos_)
    fail(field, fmt::format("needs {} bytes, {} are left", n, end_ - pos_));
  std::memcpy(dst, bytes_.data() + pos_, n);
  pos_ += n;
}

template <class T>
void StateReader::record(std::string_view name, std::uint8_t type, std::vector<T>& out,
                         const std::size_t* expected) {
  std::uint32_t length = 0;
  take(&length, sizeof(length), name);
  if (length > kMaxName || length > end_ - pos_)
    fail(name, fmt::format("a record name of {} bytes: corrupt file", length));
  const std::string_view found(bytes_.data() + pos_, length);
  if (found != name) fail(name, fmt::format("expected this record, found '{}'", found));
  pos_ += length;
  std::uint8_t t = 0;
  std::uint64_t count = 0;
  take(&t, sizeof(t), name);
  take(&count, sizeof(count), name);
  if (t != type)
    fail(name, fmt::format("values of type {}, expected {}", type_name(t), type_name(type)));
  if (expected && count != *expected)
    fail(name, fmt::format("{} values, this scene needs {}", count, *expected));
  if (count > (end_ - pos_) / sizeof(T))
    fail(name, fmt::format("{} values announced, {} bytes left", count, end_ - pos_));
  out.resize(static_cast<std::size_t>(count));
  take(out.data(), out.size() * sizeof(T), name);
}

void StateReader::get(std::string_view name, std::vector<double>& out, std::size_t expected) {
  record(name, kF64, out, &expected);
}
void StateReader::get(std::string_view name, std::vector<std::int64_t>& out,
                      std::size_t expected) {
  record(name, kI64, out, &expected);
}
void StateReader::get(std::string_view name, std::vector<std::uint64_t>& out,
                      std::size_t expected) {
  record(name, kU64, out, &expected);
}
void StateReader::get(std::string_view name, std::vector<std::uint8_t>& out,
                      std::size_t expected) {
  record(name, kU8, out, &expected);
}

std::vector<double> StateReader::get_any(std::string_view name) {
  std::vector<double> out;
  record(name, kF64, out, nullptr);
  return out;
}

double StateReader::get_double(std::string_view name) {
  std::vector<double> v;
  get(name, v, 1);
  return v[0];
}

std::int64_t StateReader::get_int(std::string_view name) {
  std::vector<std::int64_t> v;
  get(name, v, 1);
  return v[0];
}

bool StateReader::get_flag(std::string_view name) {
  std::vector<std::uint8_t> v;
  get(name, v, 1);
  if (v[0] > 1) fail(name, fmt::format("a flag of value {}, not 0 or 1", v[0]));
  return v[0] == 1;
}

void StateReader::finish() const {
  if (pos_ != end_) fail("end", fmt::format("{} bytes after the last record", end_ - pos_));
}

}  // namespace blast::io
