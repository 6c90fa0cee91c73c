#include "solid_solver/restart/file.hpp"

#include <fmt/format.h>
#include <xxhash.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include <unistd.h>

namespace blast::solid::restart {

namespace {

constexpr std::array<char, 8> kMagic{'B', 'L', 'S', 'O', 'L', 'I', 'D', '\0'};
constexpr std::uint32_t kByteOrder = 0x01020304;

/// The header as it lies in the file.
struct Raw {
  std::array<char, 8> magic;
  std::uint32_t version;
  std::uint32_t byte_order;
  std::uint64_t scene_hash;
  double time;
  std::uint64_t nodes, triangles;
  std::uint64_t bytes;
  std::uint64_t checksum;
};
static_assert(sizeof(Raw) == 64, "the header has no padding");

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open the solid's restart state", file.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw Error(fmt::format("{}: cannot read the solid's restart state", file.string()));
  return bytes;
}

/// Refuses a header that is not this program's, this version's and this scene's.
void check_header(const std::string& name, const Raw& raw, std::size_t size,
                  std::uint64_t scene_hash) {
  auto refuse = [&name](const std::string& what) {
    throw Error(fmt::format("{}: header: {}", name, what));
  };
  if (raw.magic != kMagic) refuse("not a solid restart state (its first 8 bytes differ)");
  if (raw.byte_order != kByteOrder)
    refuse(fmt::format("written on a machine of another byte order (mark {:#x})", raw.byte_order));
  if (raw.version != kVersion)
    refuse(fmt::format("format version {}, this solid_solver reads version {}", raw.version,
                       kVersion));
  if (raw.scene_hash != scene_hash)
    refuse(fmt::format("written for another scene (scene hash {:#018x}, this run's {:#018x})",
                       raw.scene_hash, scene_hash));
  if (raw.bytes != size - sizeof(Raw))
    refuse(
        fmt::format("announces {} bytes of records, the file holds {} (truncated or "
                    "appended to)",
                    raw.bytes, size - sizeof(Raw)));
}

}  // namespace

void write_file(const std::filesystem::path& file, const Header& h, const Writer& w) {
  const std::string& body = w.bytes();
  const Raw raw{kMagic,
                kVersion,
                kByteOrder,
                h.scene_hash,
                h.time,
                h.nodes,
                h.triangles,
                static_cast<std::uint64_t>(body.size()),
                XXH3_64bits(body.data(), body.size())};
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  std::FILE* out = std::fopen(tmp.c_str(), "wb");
  bool ok = out != nullptr && std::fwrite(&raw, sizeof raw, 1, out) == 1 &&
            std::fwrite(body.data(), 1, body.size(), out) == body.size() && std::fflush(out) == 0 &&
            ::fsync(::fileno(out)) == 0;
  if (out != nullptr) ok = std::fclose(out) == 0 && ok;
  if (!ok)
    throw Error(
        fmt::format("{}: cannot write the solid's restart state (disk full?)", tmp.string()));
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot rename {} onto it: {}", file.string(), tmp.string(), ec.message()));
}

Reader read_file(const std::filesystem::path& file, std::uint64_t scene_hash, Header& h) {
  std::string bytes = read_all(file);
  const std::string name = file.string();
  if (bytes.size() < sizeof(Raw))
    throw Error(fmt::format("{}: header: the file has {} bytes, the header alone {} (truncated)",
                            name, bytes.size(), sizeof(Raw)));
  Raw raw;
  std::memcpy(&raw, bytes.data(), sizeof raw);
  check_header(name, raw, bytes.size(), scene_hash);
  if (XXH3_64bits(bytes.data() + sizeof(Raw), bytes.size() - sizeof(Raw)) != raw.checksum)
    throw Error(
        fmt::format("{}: records: the checksum differs from the header's (corrupt file)", name));
  h = {raw.scene_hash, raw.time, raw.nodes, raw.triangles};
  const std::size_t size = bytes.size();
  return Reader(name, std::move(bytes), sizeof(Raw), size);
}

}  // namespace blast::solid::restart
