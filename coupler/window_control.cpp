#include "coupler/window_control.hpp"

#include "coupler/supervisor.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace blast::coupler {
using json = nlohmann::json;

namespace {

/// An increment of a cumulative scalar carries the round-off of the cumulative value: a
/// mismatch of a few ulps of the sums is none.
constexpr double kRoundOffUlps = 8.0;

coupling::AdaptiveSettings adaptive_settings(const json& coupling) {
  const json& a = coupling.at("adaptive");
  coupling::AdaptiveSettings s;
  s.tolerance = a.at("tolerance").get<double>();
  s.min_window = a.at("min_window").get<double>();
  s.max_window = a.at("max_window").get<double>();
  s.growth = a.at("growth").get<double>();
  s.shrink = a.at("shrink").get<double>();
  s.safety = a.at("safety").get<double>();
  // A scene resolved before the key existed (coupler --restart of its folder) repeats as today.
  s.repeat_above = a.value("repeat_above", s.repeat_above);
  return s;
}

/// The order of the estimate in the window (docs/COUPLING.md §15): 1 for the explicit
/// schemes, 2 for converged implicit windows (both sides linear in time inside the window).
int estimate_order(const std::string& scheme) { return scheme == "implicit" ? 2 : 1; }

}  // namespace

std::optional<InterfaceWorkEstimate::Measured> InterfaceWorkEstimate::observe(
    std::uint64_t k, double length, double done, double received, double energy_in) {
  const double d = done - done_, q = received - received_;
  const double roundoff = kRoundOffUlps * std::numeric_limits<double>::epsilon() *
                          (std::abs(done) + std::abs(received));
  absolute_ += std::max(std::abs(d), std::abs(q));
  quiet_ = std::max(std::abs(d), std::abs(q)) <= std::max(roundoff, kEnergyFloor * std::abs(energy_in));
  elapsed_ += length;
  // r = |dW_done - dW_received| / max(|dW_done|, |dW_received|, the run's mean work over a
  // window of this length, kEnergyFloor * the energy in): the floors keep a window whose work
  // passes through 0, or is not there yet, measured against the work the run does and the
  // energy it holds, not against round-off.
  const auto ratio = [&](double done_inc, double received_inc, double window) {
    const double mismatch = std::abs(done_inc - received_inc);
    if (mismatch <= roundoff) return 0.0;
    const double mean = elapsed_ > 0 ? absolute_ / elapsed_ * window : 0.0;
    const double scale = std::max(
        {std::abs(done_inc), std::abs(received_inc), mean, kEnergyFloor * std::abs(energy_in)});
    return scale > 0 ? mismatch / scale : 0.0;
  };
  std::optional<Measured> out;
  if (lag_ == 0)
    out = Measured{k, ratio(d, q, length)};
  else if (k > 0)
    out = Measured{k - 1, ratio(d, received_inc_, length_)};
  done_ = done;
  received_ = received;
  received_inc_ = q;
  length_ = length;
  return out;
}

json InterfaceWorkEstimate::state() const {
  return {{"lag", lag_},           {"done", done_},         {"received", received_},
          {"received_inc", received_inc_}, {"length", length_}, {"absolute", absolute_},
          {"elapsed", elapsed_}, {"quiet", quiet_}};
}

void InterfaceWorkEstimate::restore(const json& j) {
  if (j.at("lag").get<int>() != lag_)
    throw std::runtime_error(fmt::format("the estimate's lag is {}, this run's {}",
                                         j.at("lag").get<int>(), lag_));
  done_ = j.at("done").get<double>();
  received_ = j.at("received").get<double>();
  received_inc_ = j.at("received_inc").get<double>();
  length_ = j.at("length").get<double>();
  absolute_ = j.at("absolute").get<double>();
  elapsed_ = j.at("elapsed").get<double>();
  quiet_ = j.value("quiet", true);  // a set written before repeats existed
}

WindowSequence::WindowSequence(const json& scene)
    : fixed_(scene.at("scene").at("start_time").get<double>(),
             scene.at("scene").at("end_time").get<double>(),
             scene.at("coupling").at("window").get<double>()),
      scheme_(scene.at("coupling").at("scheme").get<std::string>()),
      start_(scene.at("scene").at("start_time").get<double>()),
      end_time_(scene.at("scene").at("end_time").get<double>()),
      output_every_(scene.at("scene").at("output").at("every").get<double>()),
      history_every_(scene.at("scene").at("output").at("history_every").get<double>()) {
  const json& cp = scene.at("coupling");
  t0_ = fixed_.begin(0);
  t1_ = fixed_.end(0);
  // A scene resolved by an older coupler (coupler --restart of its folder) has fixed windows.
  if (cp.value("window_control", std::string("fixed")) != "adaptive") return;
  controller_.emplace(adaptive_settings(cp), estimate_order(scheme_));
  participant_limits_ = cp.at("adaptive").at("participant_limits").get<bool>();
  desired_ = cp.at("window").get<double>();
}

double WindowSequence::sum_of(const coupling::Segment& seg, coupling::ScalarRole role) const {
  double sum = 0.0;
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    const std::uint32_t n = std::min<std::uint32_t>(cb.n_scalars, coupling::kMaxScalars);
    for (std::uint32_t s = 0; s < n; ++s)
      if (cb.scalar_roles[s] == static_cast<std::uint8_t>(role)) sum += cb.scalar_values[s];
  }
  return sum;
}

void WindowSequence::attach(const coupling::Segment& seg, bool checkpoints) {
  if (!adaptive()) return;
  // The first participant (in the serial order) that declares each kind of work.
  std::optional<std::uint32_t> done, received;
  for (std::uint32_t i = 0; i < seg.header().n_participants; ++i) {
    const auto& cb = seg.control(i);
    for (std::uint32_t s = 0; s < std::min<std::uint32_t>(cb.n_scalars, coupling::kMaxScalars); ++s) {
      const auto role = static_cast<coupling::ScalarRole>(cb.scalar_roles[s]);
      if (role == coupling::ScalarRole::InterfaceWorkDone && !done) done = i;
      if (role == coupling::ScalarRole::InterfaceWorkReceived && !received) received = i;
    }
  }
  if (!done || !received)
    throw RunFailed(
        "coupling.window_control = \"adaptive\" chooses the windows from the interface work, "
        "but no participant declares an InterfaceWorkDone scalar or none an "
        "InterfaceWorkReceived one (docs/COUPLING.md §6): declare them, or set "
        "coupling.window_control to \"fixed\"");
  // The participant doing the work reads the other's field: in serial-explicit it sees the
  // window's change only in the next window when it runs first; in parallel-explicit always.
  const int lag = scheme_ == "implicit" ? 0 : scheme_ == "parallel-explicit" ? 1 : *done < *received;
  estimate_.emplace(lag);
  // A window is repeated from the checkpoints of its start: its estimate must be known at its
  // end (lag 0), and the implicit scheme's iterations use the checkpoints already.
  repeats_ = checkpoints && lag == 0 && scheme_ != "implicit";
  if (!repeats_)
    spdlog::info("adaptive windows: a window above the tolerance is accepted, not repeated ({})",
                 lag > 0 ? "its estimate is known only after the next window: run the participant "
                           "that declares InterfaceWorkReceived first to repeat windows"
                 : scheme_ == "implicit" ? "implicit coupling"
                                         : "a participant does not checkpoint");
  if (k_ == 0 && t0_ == start_) t1_ = next_end(&seg);
}

double WindowSequence::next_end(const coupling::Segment* seg) const {
  double w = desired_;
  // What the participants say they could take next (0 or not finite: no bound).
  for (std::uint32_t i = 0; participant_limits_ && seg && i < seg->header().n_participants; ++i) {
    const double m = seg->control(i).max_next_window;
    if (m > 0 && std::isfinite(m)) w = std::min(w, m);
  }
  const double target = std::min(coupling::next_event(t0_, start_, output_every_, end_time_),
                                 coupling::next_event(t0_, start_, history_every_, end_time_));
  // A lagged scheme ends the run with the last window's received work unmatched: the window
  // that lands on the end time keeps it within the tolerance of the work so far.
  if (estimate_ && estimate_->lag() > 0 && coupling::land_window(t0_, w, target) == end_time_) {
    const double rate = estimate_->unmatched_rate();
    const auto& s = controller_->settings();
    if (rate > 0) w = std::min(w, std::max(s.tolerance * estimate_->total() / rate, s.min_window));
  }
  return coupling::land_window(t0_, w, target);
}

bool WindowSequence::more() const {
  return adaptive() ? t0_ < end_time_ : k_ < fixed_.count();
}

bool WindowSequence::refuse(double r, double length, double proposal,
                            const InterfaceWorkEstimate& before, const coupling::Segment& seg) {
  const coupling::AdaptiveSettings& s = controller_->settings();
  if (!repeats_ || !checkpoint_ || r <= s.repeat_above * s.tolerance ||
      length <= s.min_window * (1.0 + 1e-9))
    return false;
  // A repeat that did not at least halve the estimate (the window shrank by 0.4 or more, the
  // estimate is first order in it) shows a mismatch that is not the window's: keep it.
  if (attempt_ > 0 && r > 0.5 * attempt_estimate_) return false;
  *estimate_ = before;
  ++attempt_;
  ++repeated_;
  attempt_estimate_ = r;
  desired_ = proposal;
  t1_ = next_end(&seg);
  assert(t1_ - t0_ < length);
  return true;
}

bool WindowSequence::completed(const coupling::Segment& seg) {
  if (!adaptive()) {
    ++k_;
    if (k_ < fixed_.count()) {
      t0_ = fixed_.begin(k_);
      t1_ = fixed_.end(k_);
    }
    return true;
  }
  const double length = t1_ - t0_;
  const InterfaceWorkEstimate before = *estimate_;
  const auto m = estimate_->observe(k_, length, sum_of(seg, coupling::ScalarRole::InterfaceWorkDone),
                                    sum_of(seg, coupling::ScalarRole::InterfaceWorkReceived),
                                    sum_of(seg, coupling::ScalarRole::EnergyIn));
  double next = desired_;
  if (m) {
    const bool lagged = estimate_->lag() > 0;  // m is of the window before this one
    const double measured = lagged ? previous_length_ : length;
    const double asked = lagged ? previous_desired_ : desired_;
    const auto p = controller_->next(measured, m->estimate, asked);
    if (refuse(m->estimate, length, p.window, before, seg)) return false;
    next = p.window;
    last_estimate_ = m->estimate;
    largest_estimate_ = std::max(largest_estimate_, m->estimate);
    if (p.pinned && pinned_++ == 0)
      spdlog::warn("adaptive windows: window {} (t = {:.6e} s) had an interface-work estimate of "
                   "{:.3e} (coupling.adaptive.tolerance {:.3e}), for which the controller asks for "
                   "a window below min_window {:.3e} s: it is pinned at min_window (the summary's "
                   "windows.pinned counts such windows)",
                   m->window, t0_, m->estimate, controller_->settings().tolerance,
                   controller_->settings().min_window);
  }
  smallest_ = windows_ ? std::min(smallest_, length) : length;
  largest_ = std::max(largest_, length);
  ++windows_;
  ++k_;
  attempt_ = 0;
  // A checkpoint costs the participants a copy of their state (the shipped solid: about 0.1 s
  // on Example 2): only a window that may be repeated asks for one, the first after a quiet
  // window (an onset may come) or after a window above the tolerance.
  checkpoint_ = estimate_->quiet() || last_estimate_ > controller_->settings().tolerance;
  previous_length_ = length;
  previous_desired_ = desired_;
  desired_ = next;
  t0_ = t1_;
  if (more()) t1_ = next_end(&seg);
  return true;
}

json WindowSequence::state() const {
  if (!adaptive()) return nullptr;
  return {{"window", k_},
          {"begin", t0_},
          {"end", t1_},
          {"desired", desired_},
          {"previous_length", previous_length_},
          {"previous_desired", previous_desired_},
          {"last_estimate", last_estimate_},
          {"estimate", estimate_ ? estimate_->state() : json(nullptr)},
          {"windows", windows_},
          {"pinned", pinned_},
          {"repeated", repeated_},
          {"checkpoint", checkpoint_},
          {"smallest", smallest_},
          {"largest", largest_},
          {"largest_estimate", largest_estimate_}};
}

void WindowSequence::resume(std::uint64_t k, double t0, const json& state) {
  if (!adaptive()) {
    k_ = k;
    t0_ = fixed_.begin(k);
    t1_ = fixed_.end(k);
    return;
  }
  if (state.is_null() || state.at("window").get<std::uint64_t>() != k ||
      state.at("begin").get<double>() != t0)
    throw std::runtime_error(fmt::format(
        "its adaptive windows (\"windows\") are not those of window {} from t = {:.17g} s",
        k, t0));
  k_ = k;
  t0_ = t0;
  t1_ = state.at("end").get<double>();
  desired_ = state.at("desired").get<double>();
  previous_length_ = state.at("previous_length").get<double>();
  previous_desired_ = state.at("previous_desired").get<double>();
  last_estimate_ = state.at("last_estimate").get<double>();
  estimate_->restore(state.at("estimate"));
  windows_ = state.at("windows").get<std::uint64_t>();
  pinned_ = state.at("pinned").get<std::uint64_t>();
  repeated_ = state.value("repeated", std::uint64_t{0});  // a set written before repeats existed
  checkpoint_ = state.value("checkpoint", true);
  smallest_ = state.at("smallest").get<double>();
  largest_ = state.at("largest").get<double>();
  largest_estimate_ = state.at("largest_estimate").get<double>();
  if (!(t1_ > t0_ && t1_ <= end_time_))
    throw std::runtime_error(fmt::format("window {} ends at {:.17g} s, not within ({:.17g}, {:.17g}] s",
                                         k, t1_, t0_, end_time_));
}

json WindowSequence::summary() const {
  if (!adaptive()) return nullptr;
  return {{"control", "adaptive"},
          {"tolerance", controller_->settings().tolerance},
          {"order", controller_->order()},
          {"count", windows_},
          {"smallest", smallest_},
          {"largest", largest_},
          {"largest_estimate", largest_estimate_},
          {"pinned", pinned_},
          {"repeated", repeated_}};
}

std::vector<std::string> WindowSequence::lines() const {
  if (!adaptive()) return {};
  std::vector<std::string> out{fmt::format(
      "adaptive windows: {} windows of {:.3e} to {:.3e} s; largest interface-work estimate "
      "{:.3e} (coupling.adaptive.tolerance {:.3e}); {} attempts above {} x the tolerance "
      "repeated shorter{}",
      windows_, smallest_, largest_, largest_estimate_, controller_->settings().tolerance,
      repeated_, controller_->settings().repeat_above, repeats_ ? "" : " (repeats off)")};
  if (pinned_)
    out.push_back(fmt::format(
        "warning: the window controller was pinned at coupling.adaptive.min_window ({:.3e} s) "
        "in {} windows, whose estimate stayed above the tolerance: lower min_window or raise "
        "the tolerance",
        controller_->settings().min_window, pinned_));
  return out;
}

}  // namespace blast::coupler
