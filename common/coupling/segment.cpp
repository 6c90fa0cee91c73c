#include "common/coupling/segment.hpp"

#include <boost/interprocess/permissions.hpp>
#include <boost/interprocess/shared_memory_object.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <new>
#include <random>

#include <sys/statvfs.h>
#include <sys/types.h>
#include <unistd.h>

namespace blast::coupling {
namespace bip = boost::interprocess;

namespace {

constexpr std::size_t align_up(std::size_t n) {
  return (n + kSlotAlignment - 1) / kSlotAlignment * kSlotAlignment;
}

std::string unique_name() {
  std::random_device rd;
  const std::uint64_t nonce = (std::uint64_t{rd()} << 32) ^ rd();
  return fmt::format("{}{}-{:016x}", Segment::prefix(), ::getpid(), nonce);
}

struct Offsets {
  std::size_t control = 0;
  std::size_t field_table = 0;
  std::vector<std::size_t> slots;  // two per field
  std::size_t total = 0;
};

Offsets compute_offsets(const SegmentLayout& layout) {
  Offsets o;
  o.control = align_up(sizeof(SegmentHeader));
  o.field_table = align_up(o.control + layout.participants.size() * sizeof(ControlBlock));
  std::size_t at = align_up(o.field_table + layout.fields.size() * sizeof(FieldDescriptor));
  for (const auto& f : layout.fields) {
    for (int s = 0; s < 2; ++s) {
      o.slots.push_back(at);
      at = align_up(at + std::max<std::size_t>(f.count, 1) * sizeof(double));
    }
  }
  o.total = at;
  return o;
}

void check_layout_request(const SegmentLayout& layout) {
  if (layout.participants.empty() || layout.participants.size() > kMaxParticipants)
    throw ProtocolError(fmt::format("a segment holds 1 to {} participants, asked for {}",
                                    kMaxParticipants, layout.participants.size()));
  if (layout.fields.size() > kMaxFields)
    throw ProtocolError(fmt::format("a segment holds at most {} fields, asked for {}",
                                    kMaxFields, layout.fields.size()));
  if (layout.restart_set.size() >= sizeof(SegmentHeader::restart_set))
    throw ProtocolError(fmt::format(
        "the restart set's path has {} characters, at most {} fit in the segment: choose a "
        "shorter results folder",
        layout.restart_set.size(), sizeof(SegmentHeader::restart_set) - 1));
  if (layout.scene_file.size() >= sizeof(SegmentHeader::scene_file))
    throw ProtocolError(fmt::format(
        "the resolved scene's path has {} characters, at most {} fit in the segment: choose a "
        "shorter results folder (--results or scene.output.folder)",
        layout.scene_file.size(), sizeof(SegmentHeader::scene_file) - 1));
  for (const auto& f : layout.fields)
    if (f.writer >= layout.participants.size())
      throw ProtocolError(fmt::format("field '{}' has no writer participant {}", f.name, f.writer));
}

/// A block of `count` items of `size` bytes at `offset` lies inside a segment of `total`.
bool inside(std::uint64_t offset, std::uint64_t count, std::uint64_t size, std::uint64_t total) {
  if (offset > total || (size != 0 && count > (total - offset) / size)) return false;
  return offset + count * size <= total;
}

template <std::size_t N>
bool terminated(const char (&text)[N]) {
  return std::memchr(text, '\0', N) != nullptr;
}

/// Everything of a mapped segment's header, control blocks and field table that another
/// process wrote, checked before any of it is used (the sizes of the blocks are checked by
/// the caller).
void validate_contents(const Segment& seg, std::size_t mapped) {
  const SegmentHeader& h = seg.header();
  const std::string& name = seg.name();
  auto refuse = [&](const std::string& what) {
    throw ProtocolError(fmt::format("segment '{}' is damaged or forged: {}", name, what));
  };
  if (h.total_bytes > mapped)
    throw ProtocolError(fmt::format("segment '{}' is truncated: {} bytes mapped, {} declared",
                                    name, mapped, h.total_bytes));
  if (h.n_participants < 1 || h.n_participants > kMaxParticipants)
    refuse(fmt::format("n_participants = {} (1 to {})", h.n_participants, kMaxParticipants));
  if (h.n_fields > kMaxFields) refuse(fmt::format("n_fields = {} (at most {})", h.n_fields, kMaxFields));
  if (h.control_offset % kSlotAlignment != 0 || h.control_offset < sizeof(SegmentHeader) ||
      !inside(h.control_offset, h.n_participants, sizeof(ControlBlock), h.total_bytes))
    refuse(fmt::format("control_offset = {} for {} participants in {} bytes", h.control_offset,
                       h.n_participants, h.total_bytes));
  if (h.field_table_offset % kSlotAlignment != 0 ||
      h.field_table_offset < h.control_offset + h.n_participants * sizeof(ControlBlock) ||
      !inside(h.field_table_offset, h.n_fields, sizeof(FieldDescriptor), h.total_bytes))
    refuse(fmt::format("field_table_offset = {} for {} fields in {} bytes", h.field_table_offset,
                       h.n_fields, h.total_bytes));
  const grid::Grid& g = h.grid;
  if (g.nx < 1 || g.ny < 1 || g.nx > 100'000'000 || g.ny > 100'000'000 ||
      (g.nx + 1) > 100'000'000 / (g.ny + 1))
    refuse(fmt::format("grid of {} x {} cells", g.nx, g.ny));
  if (!std::isfinite(g.x0) || !std::isfinite(g.y0) || !(g.a > 0) || !std::isfinite(g.a) ||
      !(g.thickness > 0) || !std::isfinite(g.thickness))
    refuse(fmt::format("grid origin ({}, {}), cell size {}, thickness {}", g.x0, g.y0, g.a,
                       g.thickness));
  if (!std::isfinite(h.start_time) || !std::isfinite(h.end_time) || !(h.end_time > h.start_time))
    refuse(fmt::format("time span [{}, {}] s", h.start_time, h.end_time));
  if (!(h.timeout_seconds > 0) || !std::isfinite(h.timeout_seconds))
    refuse(fmt::format("timeout {} s", h.timeout_seconds));
  if (h.creator_pid <= 0) refuse(fmt::format("creator pid {}", h.creator_pid));
  if (!terminated(h.scene_file) || !terminated(h.abort_message) || !terminated(h.restart_set))
    refuse("a text of the header has no end (no NUL)");
  if (h.is_restart > 1) refuse(fmt::format("is_restart = {} (0 or 1)", h.is_restart));
  if (h.is_restart == 1 && h.restart_set[0] == '\0') refuse("a resumed run without a restart set");
  if (!std::isfinite(h.restart_time) || h.restart_time < h.start_time ||
      !(h.restart_time < h.end_time))
    refuse(fmt::format("restart time {} s outside [{}, {}) s", h.restart_time, h.start_time,
                       h.end_time));
  for (std::uint32_t i = 0; i < h.n_participants; ++i) {
    const ControlBlock& c = seg.control(i);
    if (!terminated(c.name) || c.name[0] == '\0') refuse(fmt::format("participant {} has no name", i));
  }
  for (std::uint32_t i = 0; i < h.n_fields; ++i) {
    const FieldDescriptor& f = seg.field(i);
    if (!terminated(f.name) || f.name[0] == '\0') refuse(fmt::format("field {} has no name", i));
    if (f.writer >= h.n_participants)
      refuse(fmt::format("field '{}' has writer {} of {} participants", f.name, f.writer,
                         h.n_participants));
    if (f.count != g.node_count())
      refuse(fmt::format("field '{}' has {} values for {} grid nodes", f.name, f.count, g.node_count()));
    for (const std::uint64_t at : f.slot_offset)
      if (at % kSlotAlignment != 0 || at < h.field_table_offset ||
          !inside(at, std::max<std::uint64_t>(f.count, 1), sizeof(double), h.total_bytes))
        refuse(fmt::format("field '{}' has a slot at offset {} for {} values in {} bytes", f.name,
                           at, f.count, h.total_bytes));
  }
}

}  // namespace

bool process_alive(std::int64_t pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string Segment::prefix() {
  // A namespace (letters and digits) keeps groups of runs apart: runs in one namespace never
  // take another's segments for stale. Tests of stale-segment removal use their own, so
  // that couplers of other tests running at the same time cannot clean up before them.
  const char* ns = std::getenv("BLAST_SEGMENT_NAMESPACE");
  std::string space = ns ? ns : "";
  // Starting with a letter, it can never be read as another run's pid.
  const bool valid = !space.empty() && std::isalpha(static_cast<unsigned char>(space[0])) &&
                     std::all_of(space.begin(), space.end(),
                                 [](unsigned char c) { return std::isalnum(c) != 0; });
  if (space.empty() || !valid) return fmt::format("blastsim-{}-", ::getuid());
  return fmt::format("blastsim-{}-{}-", ::getuid(), space);
}

Segment::Segment(std::string name, bip::mapped_region region, bool owner)
    : name_(std::move(name)), region_(std::move(region)), owner_(owner) {}

Segment::Segment(Segment&& other) noexcept
    : name_(std::move(other.name_)), region_(std::move(other.region_)), owner_(other.owner_) {
  other.owner_ = false;
}

Segment& Segment::operator=(Segment&& other) noexcept {
  if (this != &other) {
    if (owner_) remove();
    name_ = std::move(other.name_);
    region_ = std::move(other.region_);
    owner_ = other.owner_;
    other.owner_ = false;
  }
  return *this;
}

Segment::~Segment() {
  if (owner_) remove();
}

std::byte* Segment::base() const { return static_cast<std::byte*>(region_.get_address()); }

SegmentHeader& Segment::header() const { return *reinterpret_cast<SegmentHeader*>(base()); }

ControlBlock& Segment::control(std::size_t participant) const {
  assert(participant < header().n_participants);
  return reinterpret_cast<ControlBlock*>(base() + header().control_offset)[participant];
}

FieldDescriptor& Segment::field(std::size_t index) const {
  assert(index < header().n_fields);
  return reinterpret_cast<FieldDescriptor*>(base() + header().field_table_offset)[index];
}

std::span<double> Segment::slot(std::size_t index, int s) const {
  assert(s == 0 || s == 1);
  const FieldDescriptor& f = field(index);
  return {reinterpret_cast<double*>(base() + f.slot_offset[s]), f.count};
}

int Segment::find_participant(std::string_view name) const {
  for (std::uint32_t i = 0; i < header().n_participants; ++i)
    if (name == control(i).name) return static_cast<int>(i);
  return -1;
}

int Segment::find_field(std::string_view name) const {
  for (std::uint32_t i = 0; i < header().n_fields; ++i)
    if (name == field(i).name) return static_cast<int>(i);
  return -1;
}

namespace {

/// tmpfs grants pages only when touched: a segment larger than /dev/shm's free space would
/// die of SIGBUS later, so refuse it up front.
void check_shared_memory_room(std::size_t bytes) {
  struct statvfs fs {};
  if (::statvfs("/dev/shm", &fs) != 0) return;
  const auto free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  if (static_cast<double>(bytes) > free_bytes)
    throw ProtocolError(fmt::format(
        "the coupling segment needs {:.1f} MB of shared memory but /dev/shm has {:.1f} MB free: "
        "use a coarser grid (fewer grid.cells) or free /dev/shm",
        static_cast<double>(bytes) / 1e6, free_bytes / 1e6));
}

}  // namespace

Segment Segment::create(const SegmentLayout& layout) {
  check_layout_request(layout);
  const Offsets off = compute_offsets(layout);
  check_shared_memory_room(off.total);
  const std::string name = unique_name();

  bip::permissions owner_only;
  owner_only.set_permissions(0600);
  bip::shared_memory_object shm(bip::create_only, name.c_str(), bip::read_write, owner_only);
  shm.truncate(static_cast<bip::offset_t>(off.total));
  Segment seg(name, bip::mapped_region(shm, bip::read_write), /*owner=*/true);

  std::byte* base = seg.base();
  std::memset(base, 0, off.total);
  auto* h = new (base) SegmentHeader{};
  std::memcpy(h->magic, kMagic, sizeof kMagic);
  h->protocol_version = kProtocolVersion;
  h->header_bytes = sizeof(SegmentHeader);
  h->control_bytes = sizeof(ControlBlock);
  h->field_descriptor_bytes = sizeof(FieldDescriptor);
  h->n_participants = static_cast<std::uint32_t>(layout.participants.size());
  h->n_fields = static_cast<std::uint32_t>(layout.fields.size());
  h->total_bytes = off.total;
  h->control_offset = off.control;
  h->field_table_offset = off.field_table;
  h->creator_pid = ::getpid();
  h->grid = layout.grid;
  h->start_time = layout.start_time;
  h->end_time = layout.end_time;
  h->timeout_seconds = layout.timeout_seconds;
  copy_text(h->scene_file, layout.scene_file);
  h->scene_hash = layout.scene_hash;
  h->is_restart = layout.restart_set.empty() ? 0 : 1;
  copy_text(h->restart_set, layout.restart_set);
  h->restart_time = layout.restart_set.empty() ? layout.start_time : layout.restart_time;

  for (std::size_t i = 0; i < layout.participants.size(); ++i) {
    auto* c = new (base + off.control + i * sizeof(ControlBlock)) ControlBlock{};
    copy_text(c->name, layout.participants[i]);
    c->state = static_cast<std::uint32_t>(ParticipantState::Spawned);
  }
  for (std::size_t i = 0; i < layout.fields.size(); ++i) {
    auto* f = new (base + off.field_table + i * sizeof(FieldDescriptor)) FieldDescriptor{};
    copy_text(f->name, layout.fields[i].name);
    f->writer = layout.fields[i].writer;
    f->count = layout.fields[i].count;
    f->slot_offset[0] = off.slots[2 * i];
    f->slot_offset[1] = off.slots[2 * i + 1];
  }
  return seg;
}

Segment Segment::attach(const std::string& name, const LayoutExpectation& expect) {
  bip::mapped_region region;
  try {
    bip::shared_memory_object shm(bip::open_only, name.c_str(), bip::read_write);
    region = bip::mapped_region(shm, bip::read_write);
  } catch (const bip::interprocess_exception& e) {
    throw ProtocolError(fmt::format("cannot open coupling segment '{}': {}", name, e.what()));
  }
  Segment seg(name, std::move(region), /*owner=*/false);
  if (seg.region_.get_size() < sizeof(SegmentHeader))
    throw ProtocolError(fmt::format("segment '{}' is {} bytes, too small for a blastsim header",
                                    name, seg.region_.get_size()));
  const SegmentHeader& h = seg.header();
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    throw ProtocolError(fmt::format("segment '{}' is not a blastsim coupling segment (bad magic)",
                                    name));
  if (h.protocol_version != expect.protocol_version)
    throw ProtocolError(fmt::format(
        "protocol version mismatch: the coupler speaks protocol version {}, this participant "
        "speaks version {}; rebuild the participant against this blastsim",
        h.protocol_version, expect.protocol_version));
  auto check_size = [&](const char* what, std::uint32_t got, std::uint32_t want) {
    if (got != want)
      throw ProtocolError(fmt::format(
          "layout mismatch: the segment's {} is {} bytes, this participant expects {}; "
          "rebuild the participant against this blastsim",
          what, got, want));
  };
  check_size("header", h.header_bytes, expect.header_bytes);
  check_size("control block", h.control_bytes, expect.control_bytes);
  check_size("field descriptor", h.field_descriptor_bytes, expect.field_descriptor_bytes);
  validate_contents(seg, seg.region_.get_size());
  return seg;
}

void Segment::remove() {
  if (!name_.empty()) bip::shared_memory_object::remove(name_.c_str());
}

bool Segment::exists(const std::string& name) {
  return std::filesystem::exists(std::filesystem::path("/dev/shm") / name);
}

std::vector<std::string> Segment::remove_stale() {
  std::vector<std::string> removed;
  const std::string pre = prefix();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(pre, 0) != 0) continue;
    const std::string rest = name.substr(pre.size());
    const auto dash = rest.find('-');
    if (dash == std::string::npos) continue;
    const std::string digits = rest.substr(0, dash);
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(),
                                       [](unsigned char c) { return std::isdigit(c) != 0; }))
      continue;  // another namespace's segment, or not one of ours
    const std::int64_t pid = std::stoll(digits);
    if (process_alive(pid)) continue;
    if (bip::shared_memory_object::remove(name.c_str())) removed.push_back(name);
  }
  return removed;
}

}  // namespace blast::coupling
