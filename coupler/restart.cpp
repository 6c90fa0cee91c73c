#include "coupler/restart.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace blast::coupler::restart {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr char kSnapshotMagic[8] = {'B', 'L', 'C', 'P', 'L', 'I', 'F', '1'};
constexpr std::uint32_t kSnapshotVersion = 1;
constexpr int kCouplerFormat = 1;  ///< coupler.json's "format"

template <class T>
void put(std::string& bytes, const T& v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// Reads values from a file's bytes, never past their end.
struct Reader {
  const std::string& bytes;
  const fs::path& file;
  std::size_t at = 0;

  [[noreturn]] void refuse(const std::string& what) const {
    throw std::runtime_error(fmt::format("restart snapshot '{}' is refused: {}", file.string(), what));
  }
  void read(void* to, std::size_t n) {
    if (n > bytes.size() - at) refuse(fmt::format("it ends at byte {}, {} more expected", bytes.size(), n));
    std::memcpy(to, bytes.data() + at, n);
    at += n;
  }
  template <class T>
  T get() {
    T v;
    read(&v, sizeof v);
    return v;
  }
};

/// Writes `bytes` to `file` whole: <file>.tmp, flushed to disk, renamed into place.
void write_atomically(const fs::path& file, const std::string& bytes) {
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(errno)));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp.string(),
                                           n < 0 ? std::strerror(err) : "nothing written"));
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  if (::close(fd) != 0 || !synced)
    throw std::runtime_error(fmt::format("cannot write '{}': {}", tmp.string(), std::strerror(errno)));
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot write '{}': {}", file.string(), ec.message()));
}

/// A rename is durable once its folder is flushed.
void sync_folder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string set_name(std::uint64_t window) { return fmt::format("window-{:010}", window); }

/// The segment's exchanged fields (both slots) and each participant's published scalars.
std::string snapshot_of(const coupling::Segment& seg, std::uint64_t scene_hash, std::uint64_t window) {
  const coupling::SegmentHeader& h = seg.header();
  std::string bytes(kSnapshotMagic, sizeof kSnapshotMagic);
  put(bytes, kSnapshotVersion);
  put(bytes, h.n_participants);
  put(bytes, scene_hash);
  put(bytes, window);
  put(bytes, h.n_fields);
  put(bytes, std::uint32_t{0});
  put(bytes, std::uint64_t{h.grid.node_count()});
  for (std::uint32_t f = 0; f < h.n_fields; ++f) {
    bytes.append(seg.field(f).name, coupling::kNameLength);
    for (int s = 0; s < 2; ++s)
      for (const double v : seg.slot(f, s)) put(bytes, v);
  }
  for (std::uint32_t i = 0; i < h.n_participants; ++i) {
    const coupling::ControlBlock& c = seg.control(i);
    const std::uint32_t n = std::min<std::uint32_t>(c.n_scalars, coupling::kMaxScalars);
    bytes.append(c.name, coupling::kNameLength);
    put(bytes, n);
    put(bytes, std::uint32_t{0});
    for (std::uint32_t s = 0; s < n; ++s) put(bytes, c.scalar_values[s]);
  }
  put(bytes, coupling::fnv1a64(bytes));
  return bytes;
}

/// The fixed-size name at the reader's position, checked against `want`.
void expect_name(Reader& r, const char* what, std::string_view want) {
  char name[coupling::kNameLength];
  r.read(name, sizeof name);
  if (coupling::text_of(name) != want)
    r.refuse(fmt::format("{} '{}' where this run has '{}'", what, coupling::text_of(name), want));
}

void restore_fields(Reader& r, const coupling::Segment& seg) {
  const coupling::SegmentHeader& h = seg.header();
  if (const auto n = r.get<std::uint32_t>(); n != h.n_fields)
    r.refuse(fmt::format("{} fields, this run exchanges {}", n, h.n_fields));
  (void)r.get<std::uint32_t>();
  if (const auto count = r.get<std::uint64_t>(); count != h.grid.node_count())
    r.refuse(fmt::format("{} values per field, this run's grid has {} nodes", count, h.grid.node_count()));
  for (std::uint32_t f = 0; f < h.n_fields; ++f) {
    expect_name(r, "field", seg.field(f).name);
    for (int s = 0; s < 2; ++s) {
      const auto slot = seg.slot(f, s);
      r.read(slot.data(), slot.size_bytes());
    }
  }
}

void restore_scalars(Reader& r, const coupling::Segment& seg) {
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    coupling::ControlBlock& c = seg.control(i);
    expect_name(r, "participant", c.name);
    const auto n = r.get<std::uint32_t>();
    (void)r.get<std::uint32_t>();
    if (n != c.n_scalars || n > coupling::kMaxScalars)
      r.refuse(fmt::format("participant '{}' with {} scalars, it declares {} in this run",
                           coupling::text_of(c.name), n, c.n_scalars));
    r.read(c.scalar_values, n * sizeof(double));
  }
}

}  // namespace

json CouplerState::to_json() const {
  return {{"format", kCouplerFormat},
          {"window", window},
          {"time", time},
          {"scene_hash", fmt::format("{:016x}", scene_hash)},
          {"histories", {{"rows", history_rows}, {"bytes", history_bytes}}},
          {"summary", summary},
          {"iterations", iterations},
          {"windows", windows}};
}

CouplerState CouplerState::of(const json& j) {
  if (j.at("format").get<int>() != kCouplerFormat)
    throw std::runtime_error(fmt::format("format {}, this coupler reads {}", j.at("format").dump(), kCouplerFormat));
  CouplerState s;
  s.window = j.at("window").get<std::uint64_t>();
  s.time = j.at("time").get<double>();
  const std::string hash = j.at("scene_hash").get<std::string>();
  std::size_t used = 0;
  s.scene_hash = std::stoull(hash, &used, 16);
  if (used != hash.size() || hash.size() != 16) throw std::runtime_error("scene_hash is not 16 hex digits");
  s.history_rows = j.at("histories").at("rows").get<std::uint64_t>();
  s.history_bytes = j.at("histories").at("bytes").get<std::uint64_t>();
  s.summary = j.at("summary");
  s.iterations = j.at("iterations");
  s.windows = j.value("windows", nlohmann::json(nullptr));  // absent in a set of an older coupler: fixed windows
  return s;
}

fs::path folder(const fs::path& results) { return results / "restart"; }

fs::path begin_set(const fs::path& results, const coupling::Segment& seg, const CouplerState& state) {
  const fs::path set = folder(results) / set_name(state.window);
  std::error_code ec;
  fs::remove_all(set, ec);  // an incomplete set of the same window, from a killed run
  fs::create_directories(set, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create '{}': {}", set.string(), ec.message()));
  write_atomically(set / "interface.bin", snapshot_of(seg, state.scene_hash, state.window));
  write_atomically(set / "coupler.json", state.to_json().dump(2) + "\n");
  return set;
}

std::string missing_states(const coupling::Segment& seg, const fs::path& set, std::uint64_t k) {
  std::string missing;
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const coupling::ControlBlock& c = seg.control(i);
    const std::string name = coupling::text_of(c.name);
    if (c.restart_written != k + 1)
      missing += fmt::format("{}'{}' did not report restartWritten()", missing.empty() ? "" : "; ", name);
    else if (!fs::is_regular_file(set / (name + ".state")))
      missing += fmt::format("{}'{}' wrote no {}", missing.empty() ? "" : "; ", name,
                             (set / (name + ".state")).string());
  }
  return missing;
}

void commit_set(const fs::path& results, const fs::path& set) {
  sync_folder(set);
  const fs::path dir = folder(results);
  write_atomically(dir / "latest", set.filename().string() + "\n");
  sync_folder(dir);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const fs::path p = entry.path();
    if (p.filename() == set.filename() || p.filename() == "latest") continue;
    fs::remove_all(p, ec);
    if (ec) spdlog::warn("cannot delete the old restart set {}: {}", p.string(), ec.message());
  }
}

Latest read_latest(const fs::path& results, std::uint64_t scene_hash) {
  const fs::path latest = folder(results) / "latest";
  if (!fs::exists(latest))
    throw std::runtime_error(fmt::format(
        "'{}' does not exist: the run wrote no complete restart set (coupling.restart.enabled "
        "false, a participant without restart support, or killed before its first output time "
        "after the start; scene.output.every)",
        latest.string()));
  std::string name = read_bytes(latest);
  if (!name.empty() && name.back() == '\n') name.pop_back();
  if (!std::regex_match(name, std::regex("window-[0-9]{10}")))
    throw std::runtime_error(fmt::format("'{}' names '{}', not a restart set (window-NNNNNNNNNN)",
                                         latest.string(), name.substr(0, 64)));
  const fs::path set = folder(results) / name;
  const fs::path file = set / "coupler.json";
  Latest out{set, {}};
  try {
    out.state = CouplerState::of(json::parse(read_bytes(file)));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("restart set file '{}' is refused: {}", file.string(), e.what()));
  }
  if (out.state.scene_hash != scene_hash)
    throw std::runtime_error(fmt::format(
        "restart set file '{}' was written for scene hash {:016x}, but {} hashes to {:016x}: the "
        "resolved scene changed after the run; resume only the scene that ran",
        file.string(), out.state.scene_hash, (results / "scene.resolved.json").string(), scene_hash));
  if (fmt::format("window-{:010}", out.state.window) != name)
    throw std::runtime_error(fmt::format("restart set file '{}' is of window {}, its folder '{}'",
                                         file.string(), out.state.window, name));
  return out;
}

void restore_interface(const coupling::Segment& seg, const fs::path& set, std::uint64_t scene_hash,
                       std::uint64_t window) {
  const fs::path file = set / "interface.bin";
  const std::string bytes = read_bytes(file);
  Reader r{bytes, file};
  if (bytes.size() < sizeof kSnapshotMagic + 8) r.refuse(fmt::format("{} bytes, shorter than its header", bytes.size()));
  std::size_t sum_at = bytes.size() - 8;
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + sum_at, sizeof sum);
  if (sum != coupling::fnv1a64(std::string_view(bytes).substr(0, sum_at)))
    r.refuse("its checksum does not match its contents (corrupt or truncated)");
  char magic[sizeof kSnapshotMagic];
  r.read(magic, sizeof magic);
  if (std::memcmp(magic, kSnapshotMagic, sizeof magic) != 0) r.refuse("not a blastsim restart snapshot (bad magic)");
  if (const auto v = r.get<std::uint32_t>(); v != kSnapshotVersion)
    r.refuse(fmt::format("format version {}, this coupler reads {}", v, kSnapshotVersion));
  if (const auto n = r.get<std::uint32_t>(); n != seg.header().n_participants)
    r.refuse(fmt::format("{} participants, this run has {}", n, seg.header().n_participants));
  if (const auto h = r.get<std::uint64_t>(); h != scene_hash)
    r.refuse(fmt::format("written for scene hash {:016x}, this run's is {:016x}", h, scene_hash));
  if (const auto w = r.get<std::uint64_t>(); w != window)
    r.refuse(fmt::format("of window {}, the set's coupler.json says {}", w, window));
  restore_fields(r, seg);
  restore_scalars(r, seg);
  if (r.at != sum_at) r.refuse(fmt::format("{} bytes left over after its contents", sum_at - r.at));
}

}  // namespace blast::coupler::restart
