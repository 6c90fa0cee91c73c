#include "coupler/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::coupler {

using json = nlohmann::json;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::ptrdiff_t column(const std::vector<std::string>& cols, const std::string& name) {
  const auto it = std::find(cols.begin(), cols.end(), name);
  return it == cols.end() ? -1 : it - cols.begin();
}

}  // namespace

RunSummary::RunSummary(std::vector<std::string> columns) : columns_(std::move(columns)) {
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (ends_with(columns_[c], "_error")) error_columns_.push_back(c);
  max_abs_.assign(error_columns_.size(), 0.0);
  last_.assign(error_columns_.size(), 0.0);
  gas_work_ = column(columns_, "gas.work");
  solid_work_ = column(columns_, "solid.external_work");
}

void RunSummary::observe(const std::vector<double>& row) {
  assert(row.size() == columns_.size());
  for (std::size_t k = 0; k < error_columns_.size(); ++k) {
    const double v = row[error_columns_[k]];
    max_abs_[k] = std::max(max_abs_[k], std::abs(v));
    last_[k] = v;
  }
  last_row_ = row;
  if (gas_work_ >= 0) last_gas_work_ = row[static_cast<std::size_t>(gas_work_)];
  if (solid_work_ >= 0) last_solid_work_ = row[static_cast<std::size_t>(solid_work_)];
  any_ = true;
}

json RunSummary::to_json(double wall_seconds, const json& participants) const {
  json out;
  out["wall_seconds"] = wall_seconds;
  json comp = json::object();
  for (const auto& [role, p] : participants.items()) {
    const double cs = p.value("compute_seconds", 0.0);
    comp[role] = {{"compute_seconds", cs},
                  {"share_of_wall", wall_seconds > 0 ? cs / wall_seconds : 0.0},
                  {"steps", p.value("steps", std::uint64_t{0})}};
  }
  out["components"] = comp;
  json errors = json::object();
  for (std::size_t k = 0; k < error_columns_.size(); ++k)
    errors[columns_[error_columns_[k]]] = {{"max_abs", max_abs_[k]}, {"final", last_[k]}};
  out["balance_errors"] = errors;
  if (any_ && gas_work_ >= 0 && solid_work_ >= 0) {
    // The gas's work on the rock and the rock's external work are the same energy seen from
    // the two sides of the interface; they differ by the mapping and the time interpolation.
    const double scale = std::max(std::abs(last_gas_work_), std::abs(last_solid_work_));
    out["interface_work"] = {
        {"gas_work", last_gas_work_},
        {"solid_external_work", last_solid_work_},
        {"relative_mismatch",
         scale > 0 ? std::abs(last_gas_work_ - last_solid_work_) / scale : 0.0}};
  }
  if (any_ && column(columns_, "gas.energy_in") >= 0 &&
      column(columns_, "solid.kinetic_energy") >= 0) {
    // The terms of the budget; a term a participant does not publish counts as zero.
    static const char* const kOut[] = {
        "gas.internal_energy",     "gas.escaped_energy",  "gas.work_grains",
        "solid.kinetic_energy",    "solid.strain_energy", "solid.contact_energy",
        "solid.dissipated_energy", "solid.damping_work",  "solid.friction_work"};
    const double in = last_row_[static_cast<std::size_t>(column(columns_, "gas.energy_in"))];
    json terms = json::object();
    double stored = 0;
    for (const char* name : kOut) {
      const std::ptrdiff_t c = column(columns_, name);
      if (c < 0) continue;
      const double v = last_row_[static_cast<std::size_t>(c)];
      terms[name] = v;
      stored += v;
    }
    out["energy_budget"] = {{"in", {{"gas.energy_in", in}}},
                            {"out", terms},
                            {"relative_error", in > 0 ? (in - stored) / in : 0.0}};
  }
  return out;
}

std::vector<std::string> RunSummary::lines(double wall_seconds, const json& participants) const {
  const json s = to_json(wall_seconds, participants);
  std::vector<std::string> out;
  out.push_back(fmt::format("summary: {:.2f} s wall", wall_seconds));
  for (const auto& [role, c] : s["components"].items())
    out.push_back(fmt::format("  {:<6} {:9.3f} s computing ({:5.1f} % of wall), {} steps", role,
                              c["compute_seconds"].get<double>(),
                              100.0 * c["share_of_wall"].get<double>(),
                              c["steps"].get<std::uint64_t>()));
  for (const auto& [name, e] : s["balance_errors"].items())
    out.push_back(fmt::format("  {:<28} largest |.| {:10.3e}, at the end {:10.3e}", name,
                              e["max_abs"].get<double>(), e["final"].get<double>()));
  if (s.contains("interface_work"))
    out.push_back(fmt::format(
        "  interface work: gas did {:.6e} J, the solid received {:.6e} J (relative mismatch "
        "{:.3e})",
        s["interface_work"]["gas_work"].get<double>(),
        s["interface_work"]["solid_external_work"].get<double>(),
        s["interface_work"]["relative_mismatch"].get<double>()));
  if (s.contains("energy_budget")) {
    const json& b = s["energy_budget"];
    out.push_back(
        fmt::format("  energy budget: in {:.6e} J (initial gas + released charge); "
                    "relative error {:.3e}; at the end:",
                    b["in"]["gas.energy_in"].get<double>(), b["relative_error"].get<double>()));
    for (const auto& [name, v] : b["out"].items())
      out.push_back(fmt::format("    {:<26} {:.6e} J", name, v.get<double>()));
  }
  return out;
}

}  // namespace blast::coupler
