// blast::coupler — on-disk restart sets (docs/COUPLING.md, "Restart").
//
// At every field output time (coupling.restart.enabled, when every participant declared
// Interface::restart) the coupler asks every participant for its state at the start of the
// next window. A set is the folder <results>/restart/window-<k>/ (k: the first window a
// resumed run runs):
//   <participant>.state   each participant's whole state (its own format, written by it)
//   coupler.json          the coupler's: window, time, scene hash, the histories.csv rows and
//                         bytes so far, the summary's and the implicit totals' accumulators,
//                         the adaptive windows' controller (coupler/window_control.hpp)
//   interface.bin         the segment's exchanged fields (both slots) and published scalars
// <results>/restart/latest names the last COMPLETE set: the coupler writes it (tmp, flushed,
// renamed) only after every participant reported restartWritten() for that set, then deletes
// every other set. A SIGKILL at any moment leaves the previous complete set usable.
// `coupler --restart <results folder>` resumes from `latest`.
#pragma once

#include "common/coupling/segment.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>

namespace blast::coupler::restart {

/// The coupler's own part of a set (coupler.json).
struct CouplerState {
  std::uint64_t window = 0;        ///< the first window a resumed run runs
  double time = 0.0;               ///< its start (s), bit for bit the window's
  std::uint64_t scene_hash = 0;    ///< fnv1a64 of scene.resolved.json's bytes
  std::uint64_t history_rows = 0;  ///< rows of histories.csv written before `window`
  std::uint64_t history_bytes = 0;
  nlohmann::json summary;          ///< RunSummary::state()
  nlohmann::json iterations;       ///< implicit coupling's totals; null otherwise
  nlohmann::json windows;          ///< adaptive windows' controller (WindowSequence); null: fixed

  nlohmann::json to_json() const;
  /// Throws std::runtime_error naming the key that is missing or of the wrong type.
  static CouplerState of(const nlohmann::json& j);
};

/// <results>/restart.
std::filesystem::path folder(const std::filesystem::path& results);

/// Writes the coupler's files of a new set for `state.window` and returns the set's folder
/// (an older incomplete set of the same window is replaced). Throws naming a file that
/// could not be written.
std::filesystem::path begin_set(const std::filesystem::path& results, const coupling::Segment& seg,
                                const CouplerState& state);

/// True when every participant reported restartWritten() for the set of window k and its
/// state file is there; otherwise a line that says who did not.
std::string missing_states(const coupling::Segment& seg, const std::filesystem::path& set,
                           std::uint64_t k);

/// Makes `set` the latest complete set (restart/latest, atomically) and deletes every other.
void commit_set(const std::filesystem::path& results, const std::filesystem::path& set);

/// The latest complete set of a results folder and its coupler.json, checked: `latest`
/// names a set of this folder, its coupler.json is whole and was written for `scene_hash`.
/// Throws std::runtime_error naming the file and what is wrong.
struct Latest {
  std::filesystem::path set;
  CouplerState state;
};
Latest read_latest(const std::filesystem::path& results, std::uint64_t scene_hash);

/// Fills the segment's fields (both slots) and the participants' published scalars from the
/// set's interface.bin, checked against this segment (fields, sizes, participants, scalars).
void restore_interface(const coupling::Segment& seg, const std::filesystem::path& set,
                       std::uint64_t scene_hash, std::uint64_t window);

}  // namespace blast::coupler::restart
