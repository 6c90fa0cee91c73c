#include "coupler/summary.hpp"

#include "coupler/window_control.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace blast::coupler {

using coupling::ScalarRole;
using json = nlohmann::json;

namespace {

/// One figure against its target; `data` false: nothing to judge yet (not a miss).
json judged(std::string label, double value, double target, bool data) {
  const bool holds = !data || std::abs(value) <= target;
  return {{"figure", std::move(label)},
          {"value", data ? json(value) : json(nullptr)},
          {"target", target},
          {"holds", holds},
          {"status", !data ? "no data" : holds ? "holds" : "missed"}};
}

/// 2 significant digits, the exponent without leading zeros: -5.9e-2.
std::string short_number(double v) {
  std::string s = fmt::format("{:.1e}", v);
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::size_t digits = e + 1;
  if (s[digits] == '+' || s[digits] == '-') ++digits;
  const std::size_t first = s.find_first_not_of('0', digits);
  s.erase(digits, (first == std::string::npos ? s.size() - 1 : first) - digits);
  if (s[e + 1] == '+') s.erase(e + 1, 1);
  return s;
}

}  // namespace

Targets Targets::of(const json& scene) {
  const json& cp = scene.at("coupling");
  Targets t;
  // A results folder of a coupler before coupling.targets existed: no targets.
  if (cp.contains("targets")) {
    t.energy_budget = cp.at("targets").at("energy_budget").get<double>();
    t.interface_mismatch = cp.at("targets").at("interface_mismatch").get<double>();
  }
  t.scheme = cp.at("scheme").get<std::string>();
  t.window_control = cp.value("window_control", std::string("fixed"));
  t.window = cp.at("window").get<double>();
  return t;
}

RunSummary::RunSummary(std::vector<Column> columns, Targets targets)
    : columns_(std::move(columns)), targets_(std::move(targets)) {
  error_columns_ = columns_with(ScalarRole::BalanceError);
  max_abs_.assign(error_columns_.size(), 0.0);
  last_.assign(error_columns_.size(), 0.0);
  lagging_ = lags();
  if (lagging_) received_columns_ = columns_with(ScalarRole::InterfaceWorkReceived);
}

bool RunSummary::lags() const {
  if (targets_.scheme == "implicit" || targets_.run_order.empty()) return false;
  const auto done = columns_with(ScalarRole::InterfaceWorkDone);
  const auto received = columns_with(ScalarRole::InterfaceWorkReceived);
  if (done.empty() || received.empty()) return false;
  if (targets_.scheme == "parallel-explicit") return true;  // all on window-start data
  // serial-explicit: lagging when every doer runs before every receiver
  const auto place = [&](std::size_t c) {
    const std::string who = columns_[c].name.substr(0, columns_[c].name.find('.'));
    const auto it = std::ranges::find(targets_.run_order, who);
    return static_cast<std::size_t>(it - targets_.run_order.begin());
  };
  std::size_t last_doer = 0, first_receiver = targets_.run_order.size();
  for (std::size_t c : done) last_doer = std::max(last_doer, place(c));
  for (std::size_t c : received) first_receiver = std::min(first_receiver, place(c));
  return last_doer < first_receiver;
}

void RunSummary::window_end(const std::vector<double>& row) {
  assert(row.size() == columns_.size());
  if (!lagging_) return;
  double received = 0.0;
  for (std::size_t c : received_columns_) received += row[c];
  received_before_ = received_now_;
  received_now_ = received;
}

double RunSummary::in_transit() const { return lagging_ ? received_now_ - received_before_ : 0.0; }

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
  // and the time interpolation of the exchanged fields. A lagging interface compares the
  // doers' work with the receivers' of a window earlier (docs/COUPLING.md §6).
  const double w_done = sum_last(done), w_received = sum_last(received);
  const double compared = w_received - in_transit();
  const double scale = std::max(std::abs(w_done), std::abs(compared));
  json j = {{"done", w_done},
            {"received", w_received},
            {"relative_mismatch", scale > 0 ? std::abs(w_done - compared) / scale : 0.0}};
  if (lagging_) j["in_transit"] = in_transit();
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
  // The receivers hold the last window's work that the doers have not yet given up.
  stored -= in_transit();
  json b = {{"in", in},
            {"out", out},
            {"in_total", total_in},
            {"relative_error", total_in > 0 ? (total_in - stored) / total_in : 0.0}};
  if (lagging_) b["in_transit"] = in_transit();
  return b;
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
  out["targets"] = targets();
  return out;
}

json RunSummary::state() const {
  return {{"columns", columns_.size()}, {"max_abs", max_abs_},        {"last", last_},
          {"last_row", last_row_},         {"received", received_now_}, {"received_before", received_before_}};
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
  received_now_ = state.value("received", 0.0);
  received_before_ = state.value("received_before", 0.0);
}

json RunSummary::targets() const {
  json figures = json::array();
  if (targets_.energy_budget > 0)
    if (const json b = energy_budget(); !b.is_null())
      // No energy in yet: a budget of nothing is not a miss.
      figures.push_back(judged("energy budget", b["relative_error"].get<double>(),
                               targets_.energy_budget, b["in_total"].get<double>() > 0));
  if (targets_.interface_mismatch > 0)
    if (const json w = interface_work(); !w.is_null()) {
      // The floor of the adaptive windows' estimate (docs/COUPLING.md §15): work below
      // kEnergyFloor of the energy in has not begun (nor has any with no energy in yet), and
      // its mismatch is noise.
      const double d = w["done"].get<double>(), r = w["received"].get<double>();
      const auto in_cols = columns_with(ScalarRole::EnergyIn);
      const double energy_in = std::abs(sum_last(in_cols));
      const bool begun = std::max(std::abs(d), std::abs(r)) >
                             InterfaceWorkEstimate::kEnergyFloor * energy_in &&
                         (in_cols.empty() || energy_in > 0);
      figures.push_back(judged("interface mismatch", w["relative_mismatch"].get<double>(),
                               targets_.interface_mismatch, begun));
    }
  for (std::size_t k = 0; k < error_columns_.size(); ++k) {
    const Column& c = columns_[error_columns_[k]];
    if (c.target > 0)
      figures.push_back(judged(c.name, max_abs_[k], c.target, !last_row_.empty()));
  }
  json missed = json::array();
  for (const json& f : figures)
    if (!f["holds"].get<bool>()) missed.push_back(f["figure"]);
  return {{"figures", figures}, {"missed", missed}, {"all_hold", missed.empty()}};
}

bool RunSummary::missed() const { return !targets()["all_hold"].get<bool>(); }

std::string RunSummary::advice(const json& verdict) const {
  std::vector<std::string> out;
  std::vector<std::string> participants;
  bool interface = false;
  for (const json& f : verdict["figures"]) {
    if (f["holds"].get<bool>()) continue;
    const std::string name = f["figure"].get<std::string>();
    if (name == "energy budget" || name == "interface mismatch") {
      interface = true;
    } else {
      const std::string who = name.substr(0, name.find('.'));
      if (std::ranges::find(participants, who) == participants.end()) participants.push_back(who);
    }
  }
  for (const std::string& who : participants)
    out.push_back(fmt::format("'{}' does not keep its own balance: its log (logs/{}.log) and its "
                              "documentation say what to change",
                              who, who));
  if (interface) {
    if (targets_.window_control == "adaptive")
      out.push_back("the interface work of the two sides disagrees: a smaller "
                    "coupling.adaptive.tolerance");
    else if (targets_.scheme == "implicit")
      out.push_back(fmt::format("the interface work of the two sides disagrees at {} s windows: "
                                "a smaller coupling.window or coupling.implicit.relative_tolerance",
                                short_number(targets_.window)));
    else
      out.push_back(fmt::format(
          "the interface lags by a window ({} at fixed {} s windows): coupling.window_control "
          "\"adaptive\" or a smaller coupling.window",
          targets_.scheme, short_number(targets_.window)));
  }
  std::string text;
  for (const std::string& s : out) text += (text.empty() ? "" : "; ") + s;
  return text;
}

std::string RunSummary::verdict() const {
  const json t = targets();
  const json& figures = t["figures"];
  if (figures.empty()) return "targets: none declared";
  std::string idle, missed;
  for (const json& f : figures) {
    const std::string name = f["figure"].get<std::string>();
    if (f["status"] == "no data") idle += (idle.empty() ? "" : ", ") + name;
    if (!f["holds"].get<bool>())
      missed += fmt::format("{}{} {} (target {})", missed.empty() ? "" : ", ", name,
                            short_number(f["value"].get<double>()),
                            short_number(f["target"].get<double>()));
  }
  if (missed.empty())
    return fmt::format("targets: all {} hold{}", figures.size(),
                       idle.empty() ? "" : fmt::format(" (no data yet: {})", idle));
  return fmt::format("targets missed: {}: {}", missed, advice(t));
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
  for (const json& f : s["targets"]["figures"])
    out.push_back(fmt::format("  target {:<28} {:>10} (at most {:.3g} in |.|): {}",
                              f["figure"].get<std::string>(),
                              f["value"].is_null() ? "-" : fmt::format("{:.3e}", f["value"].get<double>()),
                              f["target"].get<double>(), f["status"].get<std::string>()));
  return out;
}

}  // namespace blast::coupler
