#include "coupler/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::coupler {

using coupling::ScalarRole;
using json = nlohmann::json;

RunSummary::RunSummary(std::vector<Column> columns) : columns_(std::move(columns)) {
  error_columns_ = columns_with(ScalarRole::BalanceError);
  max_abs_.assign(error_columns_.size(), 0.0);
  last_.assign(error_columns_.size(), 0.0);
}

std::vector<std::size_t> RunSummary::columns_with(ScalarRole role) const {
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < columns_.size(); ++c)
    if (columns_[c].role == role) out.push_back(c);
  return out;
}

double RunSummary::sum_last(const std::vector<std::size_t>& cols) const {
  double sum = 0.0;
  for (std::size_t c : cols) sum += last_row_[c];
  return sum;
}

void RunSummary::observe(const std::vector<double>& row) {
  assert(row.size() == columns_.size());
  for (std::size_t k = 0; k < error_columns_.size(); ++k) {
    const double v = row[error_columns_[k]];
    max_abs_[k] = std::max(max_abs_[k], std::abs(v));
    last_[k] = v;
  }
  last_row_ = row;
}

json RunSummary::interface_work() const {
  const auto done = columns_with(ScalarRole::InterfaceWorkDone);
  const auto received = columns_with(ScalarRole::InterfaceWorkReceived);
  if (last_row_.empty() || done.empty() || received.empty()) return nullptr;
  // The same energy seen from the two sides of the interface; they differ by the mapping
  // and the time interpolation of the exchanged fields.
  const double w_done = sum_last(done), w_received = sum_last(received);
  const double scale = std::max(std::abs(w_done), std::abs(w_received));
  json j = {{"done", w_done},
            {"received", w_received},
            {"relative_mismatch", scale > 0 ? std::abs(w_done - w_received) / scale : 0.0}};
  for (std::size_t c : done) j["done_by"][columns_[c].name] = last_row_[c];
  for (std::size_t c : received) j["received_by"][columns_[c].name] = last_row_[c];
  return j;
}

json RunSummary::energy_budget() const {
  const auto in_cols = columns_with(ScalarRole::EnergyIn);
  const auto out_cols = columns_with(ScalarRole::EnergyOut);
  if (last_row_.empty() || in_cols.empty() || out_cols.empty()) return nullptr;
  json in = json::object(), out = json::object();
  for (std::size_t c : in_cols) in[columns_[c].name] = last_row_[c];
  for (std::size_t c : out_cols) out[columns_[c].name] = last_row_[c];
  double stored = sum_last(out_cols);
  // Work done across the interface with no participant to receive it left the scene.
  if (columns_with(ScalarRole::InterfaceWorkReceived).empty())
    for (std::size_t c : columns_with(ScalarRole::InterfaceWorkDone)) {
      out[columns_[c].name] = last_row_[c];
      stored += last_row_[c];
    }
  const double total_in = sum_last(in_cols);
  return {{"in", in},
          {"out", out},
          {"in_total", total_in},
          {"relative_error", total_in > 0 ? (total_in - stored) / total_in : 0.0}};
}

json RunSummary::to_json(double wall_seconds, const json& participants) const {
  json out;
  out["wall_seconds"] = wall_seconds;
  json comp = json::object();
  for (const auto& [name, p] : participants.items()) {
    const double cs = p.value("compute_seconds", 0.0);
    comp[name] = {{"compute_seconds", cs},
                  {"share_of_wall", wall_seconds > 0 ? cs / wall_seconds : 0.0},
                  {"steps", p.value("steps", std::uint64_t{0})}};
  }
  out["components"] = comp;
  json errors = json::object();
  for (std::size_t k = 0; k < error_columns_.size(); ++k)
    errors[columns_[error_columns_[k]].name] = {{"max_abs", max_abs_[k]}, {"final", last_[k]}};
  out["balance_errors"] = errors;
  if (json w = interface_work(); !w.is_null()) out["interface_work"] = w;
  if (json b = energy_budget(); !b.is_null()) out["energy_budget"] = b;
  return out;
}

json RunSummary::state() const {
  return {{"columns", columns_.size()}, {"max_abs", max_abs_}, {"last", last_}, {"last_row", last_row_}};
}

void RunSummary::restore(const json& state) {
  auto doubles = [&](const char* key, std::size_t size) {
    const auto v = state.at(key).get<std::vector<double>>();
    if (v.size() != size)
      throw std::runtime_error(fmt::format("summary.{} has {} values, this run has {}", key,
                                           v.size(), size));
    return v;
  };
  if (state.at("columns").get<std::size_t>() != columns_.size())
    throw std::runtime_error(fmt::format("summary.columns is {}, this run has {} columns",
                                         state.at("columns").get<std::size_t>(), columns_.size()));
  max_abs_ = doubles("max_abs", error_columns_.size());
  last_ = doubles("last", error_columns_.size());
  const std::size_t rows = state.at("last_row").size();
  last_row_ = doubles("last_row", rows == 0 ? 0 : columns_.size());
}

std::vector<std::string> RunSummary::lines(double wall_seconds, const json& participants) const {
  const json s = to_json(wall_seconds, participants);
  std::vector<std::string> out;
  out.push_back(fmt::format("summary: {:.2f} s wall", wall_seconds));
  for (const auto& [name, c] : s["components"].items())
    out.push_back(fmt::format("  {:<6} {:9.3f} s computing ({:5.1f} % of wall), {} steps", name,
                              c["compute_seconds"].get<double>(),
                              100.0 * c["share_of_wall"].get<double>(),
                              c["steps"].get<std::uint64_t>()));
  for (const auto& [name, e] : s["balance_errors"].items())
    out.push_back(fmt::format("  {:<28} largest |.| {:10.3e}, at the end {:10.3e}", name,
                              e["max_abs"].get<double>(), e["final"].get<double>()));
  if (s.contains("interface_work"))
    out.push_back(fmt::format(
        "  interface work: done {:.6e} J, received {:.6e} J (relative mismatch {:.3e})",
        s["interface_work"]["done"].get<double>(), s["interface_work"]["received"].get<double>(),
        s["interface_work"]["relative_mismatch"].get<double>()));
  if (s.contains("energy_budget")) {
    const json& b = s["energy_budget"];
    out.push_back(fmt::format("  energy budget: in {:.6e} J; relative error {:.3e}; in and at the end:",
                              b["in_total"].get<double>(), b["relative_error"].get<double>()));
    for (const auto& [name, v] : b["in"].items())
      out.push_back(fmt::format("    in  {:<26} {:.6e} J", name, v.get<double>()));
    for (const auto& [name, v] : b["out"].items())
      out.push_back(fmt::format("    out {:<26} {:.6e} J", name, v.get<double>()));
  }
  return out;
}

}  // namespace blast::coupler
