// blast::coupling::Participant — what a solver calls to take part in a blastsim run.
//
// A participant is a separate process that the coupler starts with
//     <executable> --blast-segment NAME --blast-participant ROLE
// ("solid" or "gas"). It links blast_common (or only the C header blast_participant.h) and
// nothing else of blastsim. Its life cycle follows preCICE's Participant:
//
//   1. Participant p(argc, argv);          attach to the segment; check magic/version/layout
//   2. p.grid(), p.sceneFile(), p.hasData(name)        learn the interface grid and the run
//   3. fill p.writeData(name) with the values at the start time (initial data)   [each write]
//   4. p.initialize({writes, reads, scalars});   declare fields and scalars; blocks until the
//                                                 coupler sends the first window
//   5. while (p.isCouplingOngoing()) {
//        if (p.requiresWritingCheckpoint()) save();           (implicit coupling: see below)
//        double dt = std::min(own_stable_dt, p.maxTimeStepSize());
//        read:   p.readData(name)        partner's values at the window start
//                p.readDataAt(name, tau, out)   ... at window start + tau (linear in time
//                                        when the partner has already finished the window,
//                                        i.e. the second participant of serial-explicit;
//                                        else the window-start values)
//        step(dt);
//        write:  p.writeData(name)       span to fill with the values at the window end;
//                                        fill it at least on the last sub-step of the window
//        p.writeScalar(name, value)      diagnostics for histories.csv (once per window)
//        p.advance(dt);                  blocks at the window end until the next command
//        if (p.requiresReadingCheckpoint()) restore();        (implicit coupling: see below)
//        if (p.requiresOutput()) write fields at p.time();
//      }
//   6. p.finalize();
//
// Checkpoints (coupling.scheme "implicit", docs/COUPLING.md §13). A window is repeated until
// the exchanged fields converge. The coupler asks for a checkpoint in the first iteration of
// every window: requiresWritingCheckpoint() is true at the top of the loop, before the first
// sub-step; save everything the window changes (state, own time-step controller, output
// counters, the scalars). After the advance() that ends an iteration which did not converge,
// requiresReadingCheckpoint() is true: restore exactly that state (time() is back at
// windowStart() already; the window is run again from the same bits, so a repeated window
// with the same input gives the same output). Both are false in the explicit schemes and
// from the first sub-step on. The library checks the call order: in an implicit window, an
// advance() whose window needs a checkpoint saved (or restored) without the participant
// having asked requiresWritingCheckpoint() (requiresReadingCheckpoint()) since the command
// is a ProtocolError naming the window. A program that cannot checkpoint says so in its
// --describe (no "checkpoint": true), and the coupler refuses implicit coupling with it.
// requiresOutput() is true only after the iteration that completed the window.
//
// On-disk restart (docs/COUPLING.md, "Restart"). A participant that can write its whole state
// to a file and resume from it says so in initialize() (Interface::restart). At field output
// times the coupler then asks for a restart state: requiresWritingRestart() is true at the
// top of the loop (where requiresWritingCheckpoint() is asked, before the first sub-step of
// the window after the output); write the state at time() whole to restartPath() (as
// <file>.tmp, flushed, renamed) and call restartWritten() before the next advance(). An
// advance() in such a window without restartWritten() is a ProtocolError naming the window.
// In a run resumed with `coupler --restart <results folder>`, isRestart() is true: after
// initialize() (time() is already the state's time) and before the first advance(), read the
// state from restartPath() and drop the outputs of later times from the participant's own
// files before it writes again. A participant that never asks isRestart() in a resumed run
// fails at its first advance() (ProtocolError), so that no run silently restarts from zero.
//
// Errors: a failure of the run (the coupler or a peer died, hung or aborted) throws
// `Aborted`; misuse or an incompatible segment throws `ProtocolError`. Catch both in main,
// print the message and exit non-zero; if the solver itself fails, call
// `p.abort(message)` first so that the coupler can report why. A participant that is
// destroyed without finalize() is reported as failed, so every process stops promptly.
//
// Liveness (enforced in coupler/supervisor.cpp): while it runs a window, a participant
// proves progress only by advance() calls that move its simulated time — getters do not
// count — so one sub-step must never take `coupling.timeout` seconds. While it waits for a
// command it is alive as long as its process is. Before initialize() it proves progress by
// startupProgress() reports, at most `coupling.startup_timeout` seconds apart (attaching
// counts as the first); one library call that can take longer (meshing a large geometry)
// needs a larger coupling.startup_timeout in the scene. While waiting, a participant checks
// every 100 ms that the coupler is alive and that no process has aborted the run.
// A misuse of the library (ProtocolError) is written into the control block before it is
// thrown, so the coupler reports it even when the participant exits without abort().
//
// Threading: one thread per participant calls the API. Spans stay valid until the next
// advance(); they point straight into shared memory (no staging copy).
#pragma once

#include "common/coupling/layout.hpp"
#include "common/coupling/segment.hpp"

#include <filesystem>
#include <memory>
#include <utility>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace blast::coupling {

/// The run was stopped by another process (or the coupler vanished). Exit non-zero.
class Aborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One per-window scalar: its name (histories.csv column `<participant>.<name>`) and what it
/// means to the end-of-run summary.
struct Scalar {
  Scalar(std::string n, ScalarRole r = ScalarRole::Diagnostic, double t = 0.0)
      : name(std::move(n)), role(r), target(t) {}
  Scalar(const char* n, ScalarRole r = ScalarRole::Diagnostic, double t = 0.0)
      : name(n), role(r), target(t) {}
  std::string name;  ///< 1 to 47 characters
  ScalarRole role;
  /// BalanceError only: the largest |.| this participant's model should keep to, which the
  /// coupler's end summary judges (docs/COUPLING.md §6); 0: none. Finite and >= 0.
  double target;
};

/// What a participant writes and reads, the scalars it publishes each window and the field
/// files it writes.
struct Interface {
  std::vector<std::string> writes;   ///< fields it writes, e.g. {"pressure"}
  std::vector<std::string> reads;    ///< fields it reads, e.g. {"solid_volume"}
  std::vector<Scalar> scalars;       ///< its per-window scalars (<= 64)
  /// HDF5 files it writes into the results folder (bare names, <= 4, <= 63 characters,
  /// ending in .h5); the coupler lists them in scene.xdmf. Empty: no field output.
  std::vector<std::string> field_files;
  /// True: this participant writes restart states when asked and resumes from them (see the
  /// top of this file). False: the coupler writes no restart sets in this run, and refuses to
  /// resume one with this participant.
  bool restart = false;
};

class Participant {
 public:
  /// Reads `--blast-segment NAME --blast-participant ROLE` from the command line (other
  /// arguments are left for the solver) and attaches. Throws ProtocolError if either is
  /// missing or the segment is incompatible.
  Participant(int argc, const char* const* argv, const LayoutExpectation& expect = {});
  Participant(const std::string& segment, const std::string& role,
              const LayoutExpectation& expect = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // --- about the run ----------------------------------------------------------------------
  const std::string& name() const;        ///< the role: "solid", "gas"
  const grid::Grid& grid() const;         ///< the interface grid (G-mesh)
  std::size_t nodeCount() const;          ///< (nx+1)(ny+1)
  std::string sceneFile() const;          ///< the resolved scene (JSON) of this run
  bool hasData(std::string_view field) const;  ///< does this run exchange that field?

  // --- life cycle ---------------------------------------------------------------------------
  /// Declares fields and scalars, reports ready and waits for the first command. Every
  /// `writes` entry must be a field this role writes; every `reads` entry a field of this
  /// run (check with hasData()).
  void initialize(const Interface& iface);
  bool isCouplingOngoing() const;
  /// What is left of the current window: the largest dt that advance() accepts.
  double maxTimeStepSize() const;
  /// Advances the participant's clock by dt. At the window end it publishes the written
  /// fields and scalars and blocks until the coupler's next command. Precondition:
  /// 0 < dt <= maxTimeStepSize() (a sub-step within 1e-9 of a window length of the end lands
  /// on it exactly).
  void advance(double dt);
  void finalize();
  /// Start-up progress (before initialize()): "meshing", "mapping set-up"... Each report
  /// restarts the coupler's coupling.startup_timeout; `what` (<= 47 characters) is shown if
  /// the participant is declared hung.
  void startupProgress(std::string_view what);
  /// Reports a failure of this participant; the coupler stops the run and prints `message`.
  void abort(std::string_view message);

  // --- time ---------------------------------------------------------------------------------
  double time() const;            ///< current simulated time (s)
  double windowStart() const;
  double windowEnd() const;
  std::uint64_t windowIndex() const;
  /// Implicit coupling: save the state now (the first iteration of a window, before its first
  /// sub-step). Asking is required in an implicit window (see the top of this file).
  bool requiresWritingCheckpoint() const;
  /// Implicit coupling: the window is repeated; restore the state saved at its start (right
  /// after the advance() that ended the previous iteration, before the next sub-step).
  bool requiresReadingCheckpoint() const;
  /// The iteration of the current window (implicit coupling), from 0; always 0 otherwise.
  std::uint32_t iteration() const;
  /// True right after an advance() that completed a window whose end is an output time
  /// (time() is then that window end); false after any other advance().
  bool requiresOutput() const;
  /// Tells the coupler the largest window this participant could take next (s).
  void setMaxNextWindow(double seconds);

  // --- on-disk restart (docs/COUPLING.md, "Restart"; the top of this file) --------------------
  /// True at the top of the loop (where requiresWritingCheckpoint() is asked) when the coupler
  /// wants this participant's restart state at time(): write it whole to restartPath() (the
  /// library gives a fresh path per state set) and call restartWritten() before the next
  /// advance().
  bool requiresWritingRestart() const;
  /// `<set folder>/<role>.state`: where to write the state asked for, or, when isRestart(),
  /// where to read the state to resume from. ProtocolError when there is neither.
  std::filesystem::path restartPath() const;
  /// The state asked for by requiresWritingRestart() is complete on disk (renamed into place).
  void restartWritten();
  /// True in a run resumed with `coupler --restart <results folder>`: after initialize() (and
  /// before the loop) read the state from restartPath(); time() is already that state's time,
  /// and the outputs of later times must be dropped from the participant's own files
  /// (solid.h5 / gas.h5 / the fragment CSVs) before it writes again.
  bool isRestart() const;
  /// The fnv1a64 hash of the run's resolved scene file (segment.hpp): what a restart state's
  /// header records, so that a state of another scene is refused when read.
  std::uint64_t sceneHash() const;

  // --- data ---------------------------------------------------------------------------------
  /// Partner's values at the window start; nodeCount() doubles, node index i + (nx+1) j.
  std::span<const double> readData(std::string_view field) const;
  /// True when the partner's values at the window end are already there (second
  /// participant of the serial-explicit scheme).
  bool isEndDataAvailable() const;
  /// Partner's values at the window end. Precondition: isEndDataAvailable().
  std::span<const double> readDataEnd(std::string_view field) const;
  /// Partner's values at windowStart() + tau, 0 <= tau <= window length: linear in time
  /// when isEndDataAvailable(), else the window-start values. `out` has nodeCount() doubles.
  void readDataAt(std::string_view field, double tau, std::span<double> out) const;
  /// The slot for this participant's values at the window end (before initialize(): at the
  /// start time). nodeCount() doubles, written in place.
  std::span<double> writeData(std::string_view field);
  /// Sets one of the scalars declared in initialize(); published at the window end.
  void writeScalar(std::string_view name, double value);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blast::coupling
