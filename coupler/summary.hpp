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
};

class RunSummary {
 public:
  explicit RunSummary(std::vector<Column> columns);
  /// Every history row, as written to histories.csv (the columns of the constructor).
  void observe(const std::vector<double>& row);
  /// `participants`: name -> {compute_seconds, steps, ...} (run.json's "participants").
  nlohmann::json to_json(double wall_seconds, const nlohmann::json& participants) const;
  /// The summary as a few log lines.
  std::vector<std::string> lines(double wall_seconds, const nlohmann::json& participants) const;
  /// What the summary has accumulated (its largest errors, the last row), for a restart set
  /// (coupler/restart.hpp); restore() takes it back, checked against this run's columns.
  nlohmann::json state() const;
  /// Throws std::runtime_error naming what does not fit.
  void restore(const nlohmann::json& state);

 private:
  std::vector<std::size_t> columns_with(coupling::ScalarRole role) const;
  double sum_last(const std::vector<std::size_t>& cols) const;
  nlohmann::json interface_work() const;
  nlohmann::json energy_budget() const;

  std::vector<Column> columns_;
  std::vector<std::size_t> error_columns_;
  std::vector<double> max_abs_, last_;
  std::vector<double> last_row_;
};

}  // namespace blast::coupler
