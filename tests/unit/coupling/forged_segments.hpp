// Forged and damaged coupling segments for the tests: a valid segment, then one field of its
// header, a control block or the field table set out of range, one case each.
#pragma once

#include "common/coupling/segment.hpp"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace blast::coupling::testing {

struct Forgery {
  std::string what;                     ///< the field and the value, for test messages
  std::function<void(Segment&)> apply;  ///< damages a valid segment in place
};

/// Two participants, two fields on a 4 x 3 grid: what the coupler would lay out.
inline SegmentLayout valid_layout() {
  SegmentLayout l;
  l.participants = {"gas", "solid"};
  l.grid = {4, 3, -1.0, -1.0, 0.5, 1.0};
  l.fields = {{"pressure", 0, l.grid.node_count()}, {"solid_volume", 1, l.grid.node_count()}};
  l.start_time = 0.0;
  l.end_time = 1e-3;
  l.scene_file = "/nonexistent/scene.resolved.json";
  return l;
}

/// One forgery per field out of range, in turn.
inline std::vector<Forgery> forgeries() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr auto huge32 = std::numeric_limits<std::uint32_t>::max();
  constexpr auto huge64 = std::numeric_limits<std::uint64_t>::max();
  using S = Segment;
  auto hdr = [](S& s) -> SegmentHeader& { return s.header(); };
  std::vector<Forgery> f = {
      {"magic", [=](S& s) { hdr(s).magic[0] = 'X'; }},
      {"protocol_version 0", [=](S& s) { hdr(s).protocol_version = 0; }},
      {"header_bytes", [=](S& s) { hdr(s).header_bytes += 64; }},
      {"control_bytes", [=](S& s) { hdr(s).control_bytes = 8; }},
      {"field_descriptor_bytes", [=](S& s) { hdr(s).field_descriptor_bytes = huge32; }},
      {"n_participants 0", [=](S& s) { hdr(s).n_participants = 0; }},
      {"n_participants 5", [=](S& s) { hdr(s).n_participants = 5; }},
      {"n_participants huge", [=](S& s) { hdr(s).n_participants = huge32; }},
      {"n_fields 9", [=](S& s) { hdr(s).n_fields = 9; }},
      {"n_fields huge", [=](S& s) { hdr(s).n_fields = huge32; }},
      {"total_bytes beyond the file", [=](S& s) { hdr(s).total_bytes += 4096; }},
      {"total_bytes huge", [=](S& s) { hdr(s).total_bytes = huge64; }},
      {"control_offset 0", [=](S& s) { hdr(s).control_offset = 0; }},
      {"control_offset unaligned", [=](S& s) { hdr(s).control_offset += 8; }},
      {"control_offset huge", [=](S& s) { hdr(s).control_offset = huge64 - 63; }},
      {"field_table_offset over the control blocks",
       [=](S& s) { hdr(s).field_table_offset = hdr(s).control_offset; }},
      {"field_table_offset huge", [=](S& s) { hdr(s).field_table_offset = huge64 - 63; }},
      {"grid.nx 0", [=](S& s) { hdr(s).grid.nx = 0; }},
      {"grid.nx -1", [=](S& s) { hdr(s).grid.nx = -1; }},
      {"grid.ny huge", [=](S& s) { hdr(s).grid.ny = std::numeric_limits<std::int64_t>::max(); }},
      {"grid nodes overflow", [=](S& s) { hdr(s).grid.nx = hdr(s).grid.ny = 3'000'000'000; }},
      {"grid.a 0", [=](S& s) { hdr(s).grid.a = 0.0; }},
      {"grid.a NaN", [=](S& s) { hdr(s).grid.a = nan; }},
      {"grid.a -1", [=](S& s) { hdr(s).grid.a = -1.0; }},
      {"grid.thickness 0", [=](S& s) { hdr(s).grid.thickness = 0.0; }},
      {"grid.x0 NaN", [=](S& s) { hdr(s).grid.x0 = nan; }},
      {"grid.y0 inf", [=](S& s) { hdr(s).grid.y0 = std::numeric_limits<double>::infinity(); }},
      {"start_time NaN", [=](S& s) { hdr(s).start_time = nan; }},
      {"end_time NaN", [=](S& s) { hdr(s).end_time = nan; }},
      {"end_time before start_time", [=](S& s) { hdr(s).end_time = -1.0; }},
      {"timeout 0", [=](S& s) { hdr(s).timeout_seconds = 0.0; }},
      {"timeout NaN", [=](S& s) { hdr(s).timeout_seconds = nan; }},
      {"creator_pid 0", [=](S& s) { hdr(s).creator_pid = 0; }},
      {"scene_file without NUL",
       [=](S& s) { std::memset(hdr(s).scene_file, 'x', sizeof hdr(s).scene_file); }},
      {"abort_message without NUL",
       [=](S& s) { std::memset(hdr(s).abort_message, 'x', sizeof hdr(s).abort_message); }},
      {"restart_set without NUL",
       [=](S& s) { std::memset(hdr(s).restart_set, 'x', sizeof hdr(s).restart_set); }},
      {"is_restart 2", [=](S& s) { hdr(s).is_restart = 2; }},
      {"is_restart without a restart set", [=](S& s) { hdr(s).is_restart = 1; }},
      {"restart_time NaN", [=](S& s) { hdr(s).restart_time = nan; }},
      {"restart_time before start_time", [=](S& s) { hdr(s).restart_time = -1.0; }},
      {"restart_time at end_time", [=](S& s) { hdr(s).restart_time = hdr(s).end_time; }},
      {"participant name without NUL",
       [](S& s) { std::memset(s.control(1).name, 'y', sizeof s.control(1).name); }},
      {"participant name empty", [](S& s) { s.control(0).name[0] = '\0'; }},
      {"field name without NUL",
       [](S& s) { std::memset(s.field(0).name, 'z', sizeof s.field(0).name); }},
      {"field writer 7", [](S& s) { s.field(1).writer = 7; }},
      {"field count one more than the nodes", [](S& s) { s.field(0).count += 1; }},
      {"field count huge", [=](S& s) { s.field(1).count = huge64 / 4; }},
      {"slot offset beyond the segment", [=](S& s) { s.field(0).slot_offset[1] = huge64 - 63; }},
      {"slot offset unaligned", [](S& s) { s.field(1).slot_offset[0] += 8; }},
      {"slot offset inside the header", [](S& s) { s.field(0).slot_offset[0] = 0; }},
  };
  return f;
}

}  // namespace blast::coupling::testing
