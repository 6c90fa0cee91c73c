// blast::coupling — one run's shared-memory segment: creation, attachment, clean-up.
//
// The coupler creates the segment (`Segment::create`): a POSIX shared-memory object of mode
// 0600 named `blastsim-<uid>-<coupler pid>-<nonce>`, laid out as layout.hpp describes. A
// participant attaches to it by name (`Segment::attach`) and refuses it, with a message that
// says which, if its magic, protocol version or block sizes differ from its own.
#pragma once

#include "common/coupling/layout.hpp"

#include <boost/interprocess/mapped_region.hpp>

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace blast::coupling {

/// The segment is not one this process can use (wrong magic, version or layout), or the
/// API was used out of order. Not recoverable: the process reports it and exits non-zero.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What an attaching process expects of the segment. Defaults: this build's layout.
struct LayoutExpectation {
  std::uint32_t protocol_version = kProtocolVersion;
  std::uint32_t header_bytes = sizeof(SegmentHeader);
  std::uint32_t control_bytes = sizeof(ControlBlock);
  std::uint32_t field_descriptor_bytes = sizeof(FieldDescriptor);
};

/// What the coupler lays out.
struct SegmentLayout {
  struct Field {
    std::string name;
    std::uint32_t writer;  ///< index into `participants`
    std::size_t count;     ///< doubles per slot
  };
  std::vector<std::string> participants;
  std::vector<Field> fields;
  grid::Grid grid{};
  double start_time = 0.0;
  double end_time = 0.0;
  double timeout_seconds = 30.0;
  std::string scene_file;
  std::uint64_t scene_hash = 0;  ///< fnv1a64 of scene_file's bytes (0: participants do not check)
  /// A resumed run (coupler --restart): the folder of the state set it resumes from and that
  /// set's time. Empty: a fresh run.
  std::string restart_set;
  double restart_time = 0.0;
};

/// The 64-bit FNV-1a hash of `bytes`: how a participant checks that the scene file it reads
/// is the one the coupler resolved (not a stale copy, not another run's).
inline std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

class Segment {
 public:
  /// Creates and lays out a new segment with a unique name (coupler side).
  static Segment create(const SegmentLayout& layout);
  /// Maps an existing segment and checks its header against `expect` (participant side),
  /// then every count, offset, size, name, time and grid value in it, so that nothing a
  /// forged or damaged segment holds can make this process read outside the mapping or
  /// compute with nonsense: ProtocolError names the field and its value.
  static Segment attach(const std::string& name, const LayoutExpectation& expect = {});

  Segment(Segment&&) noexcept;
  Segment& operator=(Segment&&) noexcept;
  Segment(const Segment&) = delete;
  Segment& operator=(const Segment&) = delete;
  ~Segment();  ///< unmaps; the creator also removes the segment unless `release()`d

  const std::string& name() const { return name_; }
  SegmentHeader& header() const;
  ControlBlock& control(std::size_t participant) const;
  FieldDescriptor& field(std::size_t index) const;
  /// Index of the participant / field of that name, or -1.
  int find_participant(std::string_view name) const;
  int find_field(std::string_view name) const;
  /// Slot `s` (0 or 1) of field `index`: `field(index).count` doubles, 64-byte aligned.
  std::span<double> slot(std::size_t index, int s) const;

  /// Removes the segment's name (idempotent). Mapped views stay valid until unmapped.
  void remove();

  /// The name prefix of this user's segments: "blastsim-<uid>-", or
  /// "blastsim-<uid>-<ns>-" when the environment sets BLAST_SEGMENT_NAMESPACE=<ns>
  /// (a letter, then letters and digits).
  static std::string prefix();
  /// Removes this user's segments of this namespace whose creator process is dead; returns
  /// their names.
  static std::vector<std::string> remove_stale();
  /// True if a segment of that name exists.
  static bool exists(const std::string& name);

 private:
  Segment(std::string name, boost::interprocess::mapped_region region, bool owner);
  std::byte* base() const;

  std::string name_;
  boost::interprocess::mapped_region region_;
  bool owner_ = false;
};

/// True if process `pid` exists (it may belong to another user).
bool process_alive(std::int64_t pid);

/// The text of a fixed char array that another process wrote: up to its first NUL, never
/// past its end (a forged array without a NUL must not be read beyond).
template <std::size_t N>
std::string text_of(const char (&src)[N]) {
  std::size_t n = 0;
  while (n < N && src[n] != '\0') ++n;
  return std::string(src, n);
}

/// Copies `text` into a fixed char array, truncating and always terminating.
template <std::size_t N>
void copy_text(char (&dest)[N], std::string_view text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  text.copy(dest, n);
  dest[n] = '\0';
}

}  // namespace blast::coupling
