// blast::coupling — the plain-data layout of a run's shared-memory segment (docs/DESIGN.md §2).
//
//   offset 0            SegmentHeader           magic, version, block sizes, grid, abort flag
//   control_offset      ControlBlock[n]         one per participant: commands, replies, scalars
//   field_table_offset  FieldDescriptor[m]      name, writer, size and the two slot offsets
//   slot offsets        double[count] x 2 x m   double-buffered field slots, 64-byte aligned
//
// Everything here is trivially copyable data plus process-shared semaphores and lock-free
// atomics; no pointer is ever stored (each process maps the segment at its own address).
// Changing anything in this file changes the layout: bump kProtocolVersion.
#pragma once

#include "common/grid/grid.hpp"

#include <boost/interprocess/sync/interprocess_semaphore.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace blast::coupling {

inline constexpr char kMagic[8] = {'B', 'L', 'A', 'S', 'T', 'S', 'H', 'M'};
inline constexpr std::uint32_t kProtocolVersion = 4;
inline constexpr std::size_t kSlotAlignment = 64;
inline constexpr std::size_t kNameLength = 32;
inline constexpr std::size_t kMessageLength = 512;
inline constexpr std::size_t kMaxScalars = 64;
inline constexpr std::size_t kScalarNameLength = 48;
inline constexpr std::size_t kMaxParticipants = 4;
inline constexpr std::size_t kMaxFields = 8;
inline constexpr std::size_t kMaxFieldFiles = 4;
inline constexpr std::size_t kFileNameLength = 64;

/// What a published scalar means to the coupler's end-of-run summary (docs/COUPLING.md).
/// The coupler knows no physics: it adds up whatever the participants declare.
enum class ScalarRole : std::uint8_t {
  Diagnostic = 0,             ///< a column of histories.csv, nothing more
  BalanceError = 1,           ///< a relative balance error: its largest |.| and last value
  EnergyIn = 2,               ///< energy that entered the scene so far (J): the budget's inflow
  EnergyOut = 3,              ///< energy stored, dissipated or carried out so far (J)
  InterfaceWorkDone = 4,      ///< work done on the other participants across the interface (J)
  InterfaceWorkReceived = 5,  ///< work received from the other participants (J)
};
inline constexpr std::uint8_t kScalarRoleCount = 6;

static_assert(std::is_trivially_copyable_v<grid::Grid> && std::is_standard_layout_v<grid::Grid>);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
static_assert(std::atomic<std::uint32_t>::is_always_lock_free);
static_assert(std::atomic<std::int64_t>::is_always_lock_free);
static_assert(std::atomic<double>::is_always_lock_free);

/// Life cycle of a participant as seen in its control block.
enum class ParticipantState : std::uint32_t {
  Spawned = 0,      ///< control block laid out by the coupler; process not attached yet
  Attached = 1,     ///< process mapped the segment and checked its layout
  Initialized = 2,  ///< declared its fields and scalars; waits for the first command
  Running = 3,      ///< advancing window `window_index`
  WindowDone = 4,   ///< reached the end of window `window_index`; replies are valid
  Finalized = 5,    ///< left the coupling loop cleanly
  Failed = 6,       ///< stopped on an error; `message` says why
};

/// What the coupler asks of a participant when it posts `go`.
enum class Command : std::uint32_t {
  None = 0,
  Advance = 1,  ///< advance [window_start, window_end]
  Finish = 2,   ///< the run is over: leave the coupling loop
};

/// Bits of ControlBlock::flags for the window being commanded.
enum ActionFlag : std::uint32_t {
  kWriteCheckpoint = 1u << 0,  ///< save state before advancing (implicit coupling)
  kReadCheckpoint = 1u << 1,   ///< restore the saved state after advancing (repeat the window)
  kWriteOutput = 1u << 2,      ///< write fields at the window end (an output time)
  kEndDataReady = 1u << 3,     ///< the partner's window-end slot is already written (serial)
  kWriteRestart = 1u << 4,     ///< write the on-disk restart state at the window start
};

/// One participant's mailbox. Written by the coupler before it posts `go`, by the
/// participant before it posts the coupler's `wake`; semaphores order the accesses.
struct alignas(64) ControlBlock {
  char name[kNameLength];  ///< "solid", "gas": set by the coupler
  std::atomic<std::int64_t> pid;  ///< set by the participant when it attaches
  std::atomic<std::uint32_t> state;  ///< ParticipantState
  std::atomic<std::uint64_t> heartbeat;  ///< bumped by the participant on every API call
  /// Bumped only when the participant proves progress (the liveness rule of
  /// coupler/supervisor.cpp): an advance() that moves its simulated time, a start-up report
  /// (startupProgress), attaching. Getters never bump it.
  std::atomic<std::uint64_t> progress;
  // --- where the participant is inside the current window (updated by every advance()) ---
  std::atomic<double> sim_time;                   ///< its simulated time (s)
  std::atomic<std::uint64_t> substeps_so_far;     ///< sub-steps taken in the current window
  std::atomic<double> last_substep;               ///< the last sub-step's dt (s)
  char startup_stage[kScalarNameLength];          ///< the last startupProgress() text

  // --- command (coupler -> participant) ---
  std::uint32_t command;  ///< Command
  std::uint32_t flags;    ///< ActionFlag bits
  std::uint64_t window_index;
  std::uint32_t iteration;  ///< implicit coupling iteration inside the window, from 0
  std::uint32_t reserved0;
  double window_start;  ///< exact window bounds computed by the coupler (never accumulated)
  double window_end;

  // --- reply (participant -> coupler) ---
  double max_next_window;  ///< largest window the participant could take next (s)
  double compute_seconds;  ///< wall time spent computing since initialize
  std::uint64_t steps_total;  ///< sub-steps taken since initialize
  std::uint64_t steps_in_window;
  double min_step_in_window;  ///< smallest sub-step of the last window (s)
  std::uint32_t n_scalars;
  std::uint32_t reserved1;
  char scalar_names[kMaxScalars][kScalarNameLength];
  std::uint8_t scalar_roles[kMaxScalars];  ///< ScalarRole of each scalar
  double scalar_values[kMaxScalars];
  /// A BalanceError scalar's target: the largest |.| the participant says the run should keep
  /// to, judged in the end summary (docs/COUPLING.md §6); 0: none.
  double scalar_targets[kMaxScalars];
  std::uint32_t n_field_files;  ///< HDF5 files this participant writes (in the results folder)
  std::uint32_t reserved2;
  char field_files[kMaxFieldFiles][kFileNameLength];
  char message[kMessageLength];  ///< why the participant failed, if it did
  // --- on-disk restart (docs/COUPLING.md, "Restart") ---
  std::uint32_t restart_capable;  ///< 1: declared in initialize() that it writes restart states
  std::uint32_t reserved3;
  /// 1 + the window whose start state the participant wrote to its restartPath() (0: none):
  /// the coupler commits a set only when every participant's value names that set's window.
  std::uint64_t restart_written;

  boost::interprocess::interprocess_semaphore go{0};  ///< coupler -> participant: command ready
};

/// A field exchanged between participants: one value per G-node, double-buffered.
struct alignas(64) FieldDescriptor {
  char name[kNameLength];
  std::uint32_t writer;  ///< index of the participant that writes it
  std::uint32_t reserved;
  std::uint64_t count;  ///< number of doubles in one slot
  std::uint64_t slot_offset[2];  ///< byte offsets of the two slots from the segment start
};

struct alignas(64) SegmentHeader {
  char magic[8];
  std::uint32_t protocol_version;
  std::uint32_t header_bytes;  ///< sizeof(SegmentHeader)
  std::uint32_t control_bytes;  ///< sizeof(ControlBlock)
  std::uint32_t field_descriptor_bytes;  ///< sizeof(FieldDescriptor)
  std::uint32_t n_participants;
  std::uint32_t n_fields;
  std::uint64_t total_bytes;
  std::uint64_t control_offset;
  std::uint64_t field_table_offset;
  std::int64_t creator_pid;  ///< the coupler
  std::atomic<std::uint64_t> coupler_heartbeat;
  std::atomic<std::uint32_t> abort_flag;  ///< non-zero: every process stops
  std::uint32_t reserved;
  char abort_message[kMessageLength];
  grid::Grid grid;  ///< the interface grid (G-mesh), as the coupler read it from the scene
  double start_time;
  double end_time;
  double timeout_seconds;  ///< coupling.timeout: a peer silent for this long is hung
  std::uint64_t scene_hash;  ///< fnv1a64 of the resolved scene file's bytes; 0: not checked
  char scene_file[1024];  ///< the resolved scene (JSON) the participants may read
  /// On-disk restart (docs/COUPLING.md, "Restart"): the folder of the state set being written
  /// (a command with kWriteRestart) or, in a resumed run, the set it resumes from.
  char restart_set[1024];
  std::uint32_t is_restart;  ///< 1: this run resumes from restart_set (coupler --restart)
  std::uint32_t reserved4;
  double restart_time;  ///< the resumed set's time (s); start_time when is_restart is 0
  boost::interprocess::interprocess_semaphore wake{0};  ///< participants -> coupler
};

}  // namespace blast::coupling
