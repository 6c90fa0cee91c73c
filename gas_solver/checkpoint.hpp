// blast::gas — the gas participant's on-disk restart state (docs/COUPLING.md, "Restart";
// the file layout of common/io/state_file.hpp): everything a GasSolver and main.cpp's coupling
// loop keep from one window to the next, so that a run resumed from it is bit for bit the
// uninterrupted one. Saved: every array of State (nodal fields, the unburnt explosive, the
// element coefficients, the work arrays and the cracks' mobility), the burns released so far,
// the balance, the window counters, the solver's once-per-run log state, the solver's time
// and the output cycle. Not saved, because the scene defines them (the scene hash in the
// header ties the file to one scene): the grid, Params, the equation of state, the charges'
// burn list, the open boundary, the integrator's options (the integrators keep nothing from
// one step to the next).
#pragma once

#include "gas_solver/solver.hpp"

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace blast::gas {

/// What main.cpp's coupling loop keeps between windows beside the solver.
struct LoopCounters {
  std::uint64_t output_cycle = 0;  ///< gas.h5 output cycles written after the first
};

/// The header's magic and format version of a gas state file.
inline constexpr std::string_view kStateMagic = "BLSTGAS";
inline constexpr std::uint32_t kStateVersion = 1;

/// Writes the state of `solver` (at solver.t), the integrator's name and `loop` to `file`
/// whole (io::StateWriter::commit). Throws io::StateFileError naming the file if the disk
/// refuses.
void save_state(const std::filesystem::path& file, const GasSolver& solver,
                std::string_view integrator, const LoopCounters& loop, std::uint64_t scene_hash);

/// Reads `file` into `solver`, which was built from the same scene (the constructor, without
/// initialise()), and returns the loop's counters. A short, corrupt or foreign file, another
/// scene, grid or integrator is refused with io::StateFileError naming the file and the record;
/// `solver` is then unusable.
LoopCounters load_state(const std::filesystem::path& file, GasSolver& solver,
                        std::string_view integrator, std::uint64_t scene_hash);

}  // namespace blast::gas
