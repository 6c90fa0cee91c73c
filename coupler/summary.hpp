// blast::coupler — the end-of-run summary: wall time per component and the balance errors the
// participants published (every scalar whose name ends in "_error"), largest over the run and
// at the end; for a coupled gas–solid run also the interface energy check: the work the gas
// did (gas.work) against the external work the solid received (solid.external_work), and
// the energy budget of the whole scene: what came in (gas.energy_in: the gas's initial
// internal energy and the chemical energy released) against where it is at the end (gas
// internal energy, energy carried out of the G-mesh, work compressing the grains (eq. 34),
// the rock's kinetic, strain, contact energies, the energy dissipated by cracking, damping
// and friction). Its relative error includes the interface mismatch.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace blast::coupler {

class RunSummary {
 public:
  explicit RunSummary(std::vector<std::string> columns);
  /// Every history row, as written to histories.csv (the columns of the constructor).
  void observe(const std::vector<double>& row);
  /// `participants`: role -> {compute_seconds, steps, ...} (run.json's "participants").
  nlohmann::json to_json(double wall_seconds, const nlohmann::json& participants) const;
  /// The summary as a few log lines.
  std::vector<std::string> lines(double wall_seconds, const nlohmann::json& participants) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::size_t> error_columns_;
  std::vector<double> max_abs_, last_;
  std::ptrdiff_t gas_work_ = -1, solid_work_ = -1;
  double last_gas_work_ = 0, last_solid_work_ = 0;
  std::vector<double> last_row_;
  bool any_ = false;
};

}  // namespace blast::coupler
