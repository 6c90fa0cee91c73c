#include "coupler/implicit.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>

namespace blast::coupler {
using coupling::Command;
using coupling::ParticipantState;

nlohmann::json IterationTotals::to_json(const std::string& accelerator) const {
  return {{"accelerator", accelerator},
          {"windows", windows},
          {"iterations", iterations},
          {"mean_per_window",
           windows ? static_cast<double>(iterations) / static_cast<double>(windows) : 0.0},
          {"max_in_window", max_in_window},
          {"windows_not_converged", not_converged}};
}

coupling::acceleration::Settings implicit_settings(const nlohmann::json& coupling) {
  const nlohmann::json& j = coupling.at("implicit");
  coupling::acceleration::Settings s;
  s.relative_tolerance = j.at("relative_tolerance").get<double>();
  s.absolute_tolerance = j.at("absolute_tolerance").get<double>();
  s.max_iterations = j.at("max_iterations").get<std::int64_t>();
  s.on_no_convergence = j.at("on_no_convergence").get<std::string>();
  s.accelerator = j.at("accelerator").get<std::string>();
  s.omega = j.at("omega").get<double>();
  s.reuse_windows = j.at("reuse_windows").get<std::int64_t>();
  s.qr_filter = j.at("qr_filter").get<double>();
  return s;
}

ImplicitWindows::ImplicitWindows(const coupling::acceleration::Settings& settings,
                                 const coupling::Segment& seg)
    : settings_(settings),
      seg_(seg),
      accelerator_(coupling::acceleration::make_accelerator(settings)) {
  for (std::uint32_t f = 0; f < seg.header().n_fields; ++f) {
    const coupling::FieldDescriptor& d = seg.field(f);
    const std::string writer = coupling::text_of(seg.control(d.writer).name);
    fields_.push_back({f, fmt::format("{}.{}", writer, coupling::text_of(d.name)), d.writer > 0});
    if (d.writer > 0) backward_values_ += d.count;
  }
  previous_.resize(fields_.size());
  in_.resize(backward_values_);
  out_.resize(backward_values_);
  next_.resize(backward_values_);
}

void ImplicitWindows::begin_window(std::uint64_t k) {
  // The guess x~_0: every field's window-end slot holds its window-start values (the slot
  // held those of the window before last: the slots alternate).
  for (const Field& f : fields_) {
    const auto start = seg_.slot(f.index, static_cast<int>(k % 2));
    const auto end = seg_.slot(f.index, static_cast<int>((k + 1) % 2));
    std::copy(start.begin(), start.end(), end.begin());
  }
  accelerator_->begin_window();
}

void ImplicitWindows::run_iteration(Supervisor& sup, std::uint64_t k, double t0, double t1,
                                    std::uint32_t flags, std::uint32_t iteration) {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const auto end = seg_.slot(fields_[i].index, static_cast<int>((k + 1) % 2));
    previous_[i].assign(end.begin(), end.end());
  }
  for (std::size_t p = 0; p < seg_.header().n_participants; ++p) {
    sup.command(p, Command::Advance, k, t0, t1, flags, iteration);
    sup.wait_for({p}, ParticipantState::WindowDone, k);
  }
}

bool ImplicitWindows::measure(std::uint64_t k,
                              std::vector<coupling::acceleration::FieldResidual>& residuals) {
  residuals.clear();
  bool all = true;
  std::size_t at = 0;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const auto end = seg_.slot(fields_[i].index, static_cast<int>((k + 1) % 2));
    residuals.push_back(coupling::acceleration::measure(previous_[i], end, settings_));
    all = all && residuals.back().converged;
    if (!fields_[i].backward) continue;
    std::copy(previous_[i].begin(), previous_[i].end(),
              in_.begin() + static_cast<std::ptrdiff_t>(at));
    std::copy(end.begin(), end.end(), out_.begin() + static_cast<std::ptrdiff_t>(at));
    at += end.size();
  }
  assert(at == backward_values_);
  return all || backward_values_ == 0;  // nothing sent back: one pass is the exact window
}

void ImplicitWindows::accelerate(std::uint64_t k) {
  accelerator_->next(in_, out_, next_);
  std::size_t at = 0;
  for (const Field& f : fields_) {
    if (!f.backward) continue;
    const auto end = seg_.slot(f.index, static_cast<int>((k + 1) % 2));
    std::copy_n(next_.begin() + static_cast<std::ptrdiff_t>(at), end.size(), end.begin());
    at += end.size();
  }
}

std::string ImplicitWindows::not_converged(
    std::uint64_t k, double t0, double t1,
    const std::vector<coupling::acceleration::FieldResidual>& r) const {
  std::string fields;
  for (std::size_t i = 0; i < fields_.size(); ++i)
    fields += fmt::format("{}{}: |change| {:.3e}, |values| {:.3e}, relative {:.3e}{}",
                          i ? "; " : "", fields_[i].label, r[i].change, r[i].norm, r[i].relative(),
                          r[i].converged ? " (converged)" : "");
  return fmt::format(
      "implicit coupling: window {} ({:.6e} .. {:.6e} s) has not converged in {} iterations "
      "(coupling.implicit.max_iterations; relative_tolerance {:.1e}, absolute_tolerance "
      "{:.1e}); residuals of the last iteration: {}. Raise coupling.implicit.max_iterations, "
      "shorten coupling.window, choose another coupling.implicit.accelerator, or set "
      "coupling.implicit.on_no_convergence to \"continue\"",
      k, t0, t1, settings_.max_iterations, settings_.relative_tolerance,
      settings_.absolute_tolerance, fields);
}

std::uint32_t ImplicitWindows::run(Supervisor& sup, std::uint64_t k, double t0, double t1,
                                   bool output, std::uint32_t first_flags) {
  begin_window(k);
  std::vector<coupling::acceleration::FieldResidual> residuals;
  const auto max = static_cast<std::uint32_t>(settings_.max_iterations);
  std::uint32_t it = 0;
  for (;; ++it) {
    const std::uint32_t flags = (output ? coupling::kWriteOutput : 0u) | coupling::kEndDataReady |
                                (it == 0 ? coupling::kWriteCheckpoint | first_flags
                                         : coupling::kReadCheckpoint);
    run_iteration(sup, k, t0, t1, flags, it);
    if (measure(k, residuals)) {
      accelerator_->end_window();
      break;
    }
    if (it + 1 == max) {
      const std::string why = not_converged(k, t0, t1, residuals);
      if (settings_.on_no_convergence == "stop") throw RunFailed(why);
      spdlog::warn("{}; going on with the last iterate (on_no_convergence \"continue\")", why);
      ++totals_.not_converged;
      break;
    }
    accelerate(k);
  }
  ++totals_.windows;
  totals_.iterations += it + 1;
  totals_.max_in_window = std::max(totals_.max_in_window, it + 1);
  return it + 1;
}

}  // namespace blast::coupler
