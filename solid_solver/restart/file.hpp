// blast::solid::restart — the solid's state file (docs/COUPLING.md, "Restart"): a fixed
// header, then the records of stream.hpp.
//
//   magic "BLSOLID" + NUL (8) | u32 version | u32 byte-order mark 0x01020304 |
//   u64 scene hash (fnv1a64 of the resolved scene, common/coupling/segment.hpp) | f64 time |
//   u64 nodes | u64 triangles | u64 record bytes | u64 XXH3-64 of the record bytes
//
// The checksum is xxHash's XXH3 (64 bits, seed 0): a state is 11 MB in the default scene,
// written at every output time, and FNV-1a (a multiply per byte, each waiting for the last)
// took 10 ms of each write on the solid's first thread, 0.2 s of the 1 ms run.
//
// Written whole: <file>.tmp, flushed and closed, then renamed onto <file>, so that a process
// killed at any moment leaves either the old file or the complete new one. Read back as a
// hostile file: a short, foreign (magic, byte order, version, scene) or corrupt (checksum)
// file is refused with restart::Error naming the file and what is wrong.
#pragma once

#include "solid_solver/restart/stream.hpp"

#include <cstdint>
#include <filesystem>

namespace blast::solid::restart {

/// Bumped whenever a record is added, removed or changes meaning.
inline constexpr std::uint32_t kVersion = 3;  // 2: contact.evaluations, witness stamps; 3: XXH3

struct Header {
  std::uint64_t scene_hash = 0;  ///< of the scene the state belongs to
  double time = 0;               ///< s, the state's time
  std::uint64_t nodes = 0;       ///< after the splits
  std::uint64_t triangles = 0;
};

/// Writes `h` and the records of `w` to `file` (tmp + rename). Throws restart::Error naming
/// the file when the disk refuses.
void write_file(const std::filesystem::path& file, const Header& h, const Writer& w);

/// Reads `file`, checks its header (the scene hash against `scene_hash`) and checksum, and
/// returns a Reader of its records; `h` receives the header.
Reader read_file(const std::filesystem::path& file, std::uint64_t scene_hash, Header& h);

}  // namespace blast::solid::restart
