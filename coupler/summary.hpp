// blast::coupler — the end-of-run summary (docs/DESIGN.md §7, docs/COUPLING.md).
//
// The coupler knows no physics: each participant declares, with every scalar it publishes,
// what the scalar means (coupling::ScalarRole), and the summary adds up what was declared:
//   * every BalanceError scalar: its largest |.| over the run and its last value;
//   * the interface-work check: the work the participants say they did on the others across
//     the interface (InterfaceWorkDone) against the work the others say they received
//     (InterfaceWorkReceived), from the last row; reported when both kinds are declared;
//   * the energy budget: what entered the scene (the EnergyIn scalars) against where it is at
//     the end (the EnergyOut scalars: energy stored, dissipated or carried out). Work done
//     across the interface that no participant declares to receive left the scene (a
//     prescribed, rigid partner): it counts as out. The budget's relative error includes the
//     interface mismatch.
//   * a lagging interface (docs/COUPLING.md §6, "A lagging interface"): when the participants
//     that do the work run before those that receive it (serial-explicit in that order, or
//     parallel-explicit), the doers book a window's work one window later, from the
//     receivers' window-end fields. The receivers' work of the last window is then in transit:
//     the interface check compares the doers' work with what the receivers had received a
//     window earlier, and the budget does not count the in-transit work as stored.
//   * the targets (docs/COUPLING.md §6): each figure that has one (a BalanceError
//     scalar's as its participant declared it, the energy budget's and the interface
//     mismatch's from coupling.targets) holds, is missed, or has no data yet (no energy in,
//     work below the energy floor); the coupler's last log line says which.
#pragma once

#include "common/coupling/layout.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace blast::coupler {

/// One column of histories.csv and what it means to the summary.
struct Column {
  std::string name;  ///< "time", "window" or "<participant>.<scalar>"
  coupling::ScalarRole role = coupling::ScalarRole::Diagnostic;
  /// BalanceError: the largest |.| its participant declares the run should keep to (0: none).
  double target = 0.0;
};

/// The coupler's own targets (coupling.targets; their defaults are the schema's,
/// common/config/scene_schema_coupling.cpp) and what the advice on a missed one needs to know
/// of the coupling.
struct Targets {
  double energy_budget = 0.0;       ///< |energy_budget.relative_error| at most this; 0: none
  double interface_mismatch = 0.0;  ///< interface_work.relative_mismatch at most this; 0: none
  std::string scheme;               ///< coupling.scheme
  std::string window_control;       ///< coupling.window_control
  double window = 0.0;              ///< coupling.window (s)
  /// The participants in the order they run in a serial-explicit window (the segment's
  /// order); with the scheme it tells whether the interface lags (empty: it does not).
  std::vector<std::string> run_order;
  /// From the resolved scene (coupling.targets, scheme, window_control, window).
  static Targets of(const nlohmann::json& scene);
};

class RunSummary {
 public:
  explicit RunSummary(std::vector<Column> columns, Targets targets = {});
  /// Every history row, as written to histories.csv (the columns of the constructor).
  void observe(const std::vector<double>& row);
  /// Every completed window's row (history row or not): what a lagging interface compares.
  void window_end(const std::vector<double>& row);
  /// Whether the work's doers book it a window after its receivers (see above).
  bool lagging() const { return lagging_; }
  /// `participants`: name -> {compute_seconds, steps, ...} (run.json's "participants").
  nlohmann::json to_json(double wall_seconds, const nlohmann::json& participants) const;
  /// The summary as a few log lines.
  std::vector<std::string> lines(double wall_seconds, const nlohmann::json& participants) const;
  /// run.json's summary.targets: per figure with a target its value, target and whether it
  /// holds ("status": "holds", "missed" or "no data"), and the names of the missed ones.
  nlohmann::json targets() const;
  /// Whether some figure misses its target.
  bool missed() const;
  /// The coupler's last log line: "targets: all N hold" or "targets missed: ...: <advice>".
  std::string verdict() const;
  /// What the summary has accumulated (its largest errors, the last row), for a restart set
  /// (coupler/restart.hpp); restore() takes it back, checked against this run's columns.
  nlohmann::json state() const;
  /// Throws std::runtime_error naming what does not fit.
  void restore(const nlohmann::json& state);

 private:
  std::vector<std::size_t> columns_with(coupling::ScalarRole role) const;
  double sum_last(const std::vector<std::size_t>& cols) const;
  bool lags() const;
  /// The receivers' work of the last window, not yet booked by the doers (0 unless lagging).
  double in_transit() const;
  nlohmann::json interface_work() const;
  nlohmann::json energy_budget() const;
  std::string advice(const nlohmann::json& verdict) const;

  std::vector<Column> columns_;
  Targets targets_;
  std::vector<std::size_t> error_columns_;
  std::vector<double> max_abs_, last_;
  std::vector<double> last_row_;
  bool lagging_ = false;
  std::vector<std::size_t> received_columns_;  ///< InterfaceWorkReceived's, when lagging
  /// The receivers' summed work at the last two window ends (window_end).
  double received_now_ = 0.0, received_before_ = 0.0;
};

}  // namespace blast::coupler
