// blast::coupler — the sequence of coupling windows: fixed (coupling.window) or adaptive,
// chosen window by window from the interface-work estimate (docs/COUPLING.md §15).
//
// The coupler knows no physics: the estimate uses only the participants' cumulative
// InterfaceWorkDone and InterfaceWorkReceived scalars (common/coupling/layout.hpp). After each
// window their increments give r = |dW_done - dW_received| / scale, aligned for the lag of a
// serial-explicit scheme whose first participant does the work (it sees the later ones'
// window-end fields only in the next window); the controller
// (common/coupling/time_windows.hpp) turns r into the next window's length. Windows land
// exactly on the field output times, the history times and scene.end_time.
#pragma once

#include "common/coupling/segment.hpp"
#include "common/coupling/time_windows.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace blast::coupler {

/// The interface-work estimate of one window (docs/COUPLING.md §15).
class InterfaceWorkEstimate {
 public:
  /// `lag`: windows by which the InterfaceWorkDone increments trail the received ones (0 or 1).
  explicit InterfaceWorkEstimate(int lag) : lag_(lag) {}

  struct Measured {
    std::uint64_t window;  ///< the window the estimate is of (k - lag)
    double estimate;       ///< r of that window (>= 0)
  };
  /// After window k of length `length` (s): the sums of the participants' scalars `done`,
  /// `received` and EnergyIn (`energy_in`, 0 when none is declared) at its end. Returns the
  /// estimate of window k - lag (none for k < lag).
  std::optional<Measured> observe(std::uint64_t k, double length, double done, double received,
                                  double energy_in = 0.0);
  /// A window's work below this fraction of the energy that entered the scene is measured
  /// against that fraction (docs/COUPLING.md §15).
  static constexpr double kEnergyFloor = 1e-4;
  /// The work the received side did in the last window over its length (W/s): what a lagged
  /// scheme has not matched yet at a window's end.
  double unmatched_rate() const { return length_ > 0 ? std::abs(received_inc_) / length_ : 0.0; }
  /// The larger |cumulative| of the two sums at the last window's end (J).
  double total() const { return std::max(std::abs(done_), std::abs(received_)); }
  int lag() const { return lag_; }
  /// Whether the last window's work was below the energy floor (none yet: a quiet phase).
  bool quiet() const { return quiet_; }

  nlohmann::json state() const;
  void restore(const nlohmann::json& j);

 private:
  int lag_;
  double done_ = 0.0, received_ = 0.0;  ///< the sums at the last window's end
  double received_inc_ = 0.0;           ///< the received increment of the last window
  double length_ = 0.0;                 ///< the last window's length (s)
  double absolute_ = 0.0;               ///< sum over the windows of max(|dW_done|, |dW_received|)
  double elapsed_ = 0.0;                ///< the windows' lengths so far (s)
  bool quiet_ = true;                   ///< the last window's work was below the floor
};

/// The windows of a run, one after the other.
class WindowSequence {
 public:
  /// From the resolved scene: fixed or adaptive (coupling.window_control).
  explicit WindowSequence(const nlohmann::json& scene);

  bool adaptive() const { return controller_.has_value(); }
  /// Fixed: the count of windows; adaptive: 0 (not known before the run).
  std::uint64_t planned() const { return adaptive() ? 0 : fixed_.count(); }

  /// After the handshake (adaptive): which scalars are interface work, and the lag of the
  /// estimate; `checkpoints`: every participant saves and restores its state, so that a
  /// window far over the tolerance can be repeated (lag 0 only). Throws RunFailed when no
  /// participant declares InterfaceWorkDone or none InterfaceWorkReceived.
  void attach(const coupling::Segment& seg, bool checkpoints = false);
  /// A resumed run: the sequence as the restart set holds it (state(): window k from t0).
  void resume(std::uint64_t k, double t0, const nlohmann::json& state);

  bool more() const;
  std::uint64_t index() const { return k_; }
  double begin() const { return t0_; }
  double end() const { return t1_; }
  bool last() const { return t1_ == end_time_; }

  /// Whether windows may be repeated in this run (docs/COUPLING.md §15, "Repeated windows"):
  /// the first attempt of every window then asks the participants for a checkpoint.
  bool repeats() const { return repeats_; }
  /// The attempts of the current window so far that were refused (0: its first run).
  std::uint32_t attempt() const { return attempt_; }
  /// Whether the current window's first attempt asks the participants for a checkpoint: a
  /// window after a quiet one (an onset may come) or after one above the tolerance.
  bool checkpoint() const { return repeats_ && checkpoint_; }

  /// After the current window ran: its estimate; then either the next window (true) or, the
  /// estimate being above repeat_above * tolerance, the same window again from the same
  /// start, shorter (false: run it again from the participants' checkpoints).
  bool completed(const coupling::Segment& seg);
  /// The estimate that completed() measured (0: none yet, or fixed windows).
  double last_estimate() const { return last_estimate_; }

  /// What a restart set needs to go on bit for bit from the current window (null: fixed).
  nlohmann::json state() const;
  /// run.json's summary.windows (adaptive): count, smallest, largest, largest estimate, pinned.
  nlohmann::json summary() const;
  std::vector<std::string> lines() const;

 private:
  double next_end(const coupling::Segment* seg) const;
  /// Whether the window just measured (estimate r, length `length`) is run again; if so its
  /// new end is set and the estimate's state put back.
  bool refuse(double r, double length, double proposal, const InterfaceWorkEstimate& before,
              const coupling::Segment& seg);
  double sum_of(const coupling::Segment& seg, coupling::ScalarRole role) const;

  coupling::TimeWindows fixed_;
  std::optional<coupling::WindowController> controller_;
  std::optional<InterfaceWorkEstimate> estimate_;
  std::string scheme_;
  bool participant_limits_ = false;  ///< coupling.adaptive.participant_limits
  bool repeats_ = false;             ///< windows far over the tolerance are repeated
  std::uint32_t attempt_ = 0;        ///< refused attempts of the current window
  double attempt_estimate_ = 0.0;    ///< the estimate of the last refused attempt
  bool checkpoint_ = true;           ///< the current window is checkpointed (can be repeated)
  double start_, end_time_, output_every_, history_every_;
  std::uint64_t k_ = 0;
  double t0_ = 0.0, t1_ = 0.0;
  double desired_ = 0.0;           ///< the length the controller asks for the current window
  double previous_length_ = 0.0;   ///< the window before: length and what was asked for it
  double previous_desired_ = 0.0;
  double last_estimate_ = 0.0;
  // Over the run (summary, warnings).
  std::uint64_t windows_ = 0, pinned_ = 0, repeated_ = 0;
  double smallest_ = 0.0, largest_ = 0.0, largest_estimate_ = 0.0;
};

}  // namespace blast::coupler
