// blast::config — the `coupling` section: how the coupler drives the participants.
#include "common/config/scene_schema_sections.hpp"
#include "common/config/messages.hpp"
#include "common/coupling/acceleration/accelerator.hpp"
#include "common/coupling/time_windows.hpp"

#include <fmt/format.h>

#include <cmath>

namespace blast::config {

namespace {

/// coupling.implicit: convergence and acceleration of the iterations of one window
/// (docs/COUPLING.md §13); the defaults are acceleration::Settings{}'s.
ObjectSchema implicit_section() {
  const coupling::acceleration::Settings d{};
  ObjectSchema implicit("implicit coupling (scheme \"implicit\"): when a window has converged "
                        "and how the next iterate is computed");
  implicit
      .number("relative_tolerance", d.relative_tolerance, "1", Range::positive(),
              "a field has converged when the 2-norm of its change over an iteration is at most "
              "this times the 2-norm of its new values (or at most absolute_tolerance)")
      .number("absolute_tolerance", d.absolute_tolerance, "field unit", Range::non_negative(),
              "the floor of the convergence test: a change of at most this 2-norm has converged")
      .integer("max_iterations", d.max_iterations, Range::closed(1, 1000),
               "iterations of one window at most")
      .string("on_no_convergence", d.on_no_convergence, {"stop", "continue"},
              "a window not converged in max_iterations: stop the run (exit 1) or warn and go "
              "on with the last iterate")
      .string("accelerator", d.accelerator, coupling::acceleration::accelerator_names(),
              "the next iterate of the fields later participants send back to earlier ones: "
              "constant under-relaxation, Aitken's dynamic relaxation, or interface "
              "quasi-Newton (IQN-ILS)")
      .number("omega", d.omega, "1", Range{0.0, 1.0, true, false},
              "relaxation factor: of every iteration (constant), of each window's first "
              "(aitken, iqn-ils)")
      .integer("reuse_windows", d.reuse_windows, Range::closed(0, 100),
               "iqn-ils: the differences of the last this many converged windows are reused")
      .number("qr_filter", d.qr_filter, "1", Range{0.0, 1.0, true, true},
              "iqn-ils: a difference column whose part orthogonal to the newer ones is below "
              "this fraction of its norm is dropped");
  return implicit;
}

/// coupling.restart: the on-disk restart states (docs/COUPLING.md, "Restart").
ObjectSchema restart_section() {
  ObjectSchema restart("on-disk restart: states written at the field output times, from which "
                       "`coupler --restart <results folder>` resumes a killed run");
  restart.boolean("enabled", true,
                  "at every field output time (scene.output.every) ask every participant for "
                  "its restart state and keep the last complete set in <results>/restart/ "
                  "(written only when every participant can restart); false: none");
  return restart;
}

/// coupling.adaptive: windows chosen by the interface-work estimate (docs/COUPLING.md §15);
/// the defaults are coupling::AdaptiveSettings{}'s.
ObjectSchema adaptive_section() {
  const coupling::AdaptiveSettings d{};
  ObjectSchema adaptive("adaptive windows (window_control \"adaptive\"): the interface-work "
                        "mismatch aimed at and the bounds of the window length");
  adaptive
      .number("tolerance", d.tolerance, "1", Range{0.0, 1.0, true, false},
              "the relative interface-work mismatch of one window that the controller keeps "
              "the windows below (about the run's relative mismatch, "
              "summary.interface_work.relative_mismatch)")
      .number("min_window", d.min_window, "s", Range::positive(),
              "the shortest window the controller takes (a window may be shorter only to land "
              "on an output time or the end time)")
      .number("max_window", d.max_window, "s", Range::positive(),
              "the longest window the controller takes")
      .number("growth", d.growth, "1", Range{1.0, 100.0, false, false},
              "a window is at most this times the one before")
      .number("shrink", d.shrink, "1", Range{0.0, 1.0, true, false},
              "a window is at least this times the one before (unless min_window binds)")
      .number("safety", d.safety, "1", Range{0.0, 1.0, true, false},
              "the controller aims at safety^p * tolerance (p: the estimate's order)")
      .number("repeat_above", d.repeat_above, "1", Range{1.0, 1e6, false, false},
              "a window whose estimate exceeds repeat_above * tolerance is run again, shorter, "
              "from the participants' checkpoints (when the estimate is known at the window's "
              "end and every participant checkpoints; docs/COUPLING.md §15)")
      .boolean("participant_limits", false,
               "also keep every window within the max_next_window each participant publishes "
               "(setMaxNextWindow); the shipped gas publishes its own stable step there, which "
               "would keep the windows from sub-cycling it");
  return adaptive;
}

/// coupling.targets: the bounds of the coupler's own figures that its end summary judges
/// (docs/COUPLING.md §6); the participants declare their balance errors' targets
/// themselves.
ObjectSchema targets_section() {
  ObjectSchema targets("the bounds the end summary holds the coupler's own figures to; a "
                       "missed one is named on the coupler's last line and gives exit status 3 "
                       "(0 with --accept-missed-targets)");
  targets
      .number("energy_budget", 0.02, "1", Range::non_negative(),
              "|summary.energy_budget.relative_error| at most this (docs/EXAMPLES.md, the "
              "scene's energy budget); 0: no target")
      .number("interface_mismatch", 0.01, "1", Range::non_negative(),
              "summary.interface_work.relative_mismatch at most this (what the adaptive "
              "windows' default tolerance meets on Example 2, docs/COUPLING.md §15); 0: no "
              "target");
  return targets;
}

}  // namespace

void check_adaptive_windows(const nlohmann::json& scene) {
  const nlohmann::json& cp = scene.at("coupling");
  if (cp.at("window_control").get<std::string>() != "adaptive") return;
  const nlohmann::json& a = cp.at("adaptive");
  const double lo = a.at("min_window").get<double>(), hi = a.at("max_window").get<double>();
  const double w = cp.at("window").get<double>();
  for (const char* key : {"min_window", "max_window"})
    if (!std::isfinite(a.at(key).get<double>()))
      throw ConfigError(std::string("coupling.adaptive.") + key,
                        fmt::format("coupling.adaptive.{} = {} is not a finite length: give a "
                                    "number of seconds, e.g. 1e-6",
                                    key, detail::format_value(a.at(key))));
  if (lo > hi)
    throw ConfigError("coupling.adaptive.min_window",
                      fmt::format("coupling.adaptive.min_window ({} s) exceeds "
                                  "coupling.adaptive.max_window ({} s): make min_window at most "
                                  "max_window",
                                  detail::format_number(lo), detail::format_number(hi)));
  if (w < lo || w > hi)
    throw ConfigError("coupling.window",
                      fmt::format("coupling.window ({} s) is the first window of "
                                  "window_control \"adaptive\" and must lie within "
                                  "[coupling.adaptive.min_window, coupling.adaptive.max_window] "
                                  "= [{} s, {} s]: choose a first window within, or widen the "
                                  "bounds",
                                  detail::format_number(w), detail::format_number(lo),
                                  detail::format_number(hi)));
  const double span =
      scene.at("scene").at("end_time").get<double>() - scene.at("scene").at("start_time").get<double>();
  if (span / lo > 1e8)
    throw ConfigError("coupling.adaptive.min_window",
                      fmt::format("coupling.adaptive.min_window ({} s) would allow {:.3g} windows "
                                  "in the {} s of the scene; at most 1e8 are allowed: use a "
                                  "longer min_window",
                                  detail::format_number(lo), span / lo,
                                  detail::format_number(span)));
}

ObjectSchema coupling_section() {
  ObjectSchema coupling("how the coupler advances the participants, window by window");
  coupling
      .string("scheme", "serial-explicit", {"serial-explicit", "parallel-explicit", "implicit"},
              "how the participants take turns in a window: one after the other, each using the "
              "earlier ones' new values (serial-explicit), all at once from the last exchange "
              "(parallel-explicit), or serially and repeated from checkpoints until the fields "
              "converge (implicit, see coupling.implicit)")
      .number("window", Required{}, "s", Range::positive(), "length of a coupling time window")
      .string("window_control", "fixed", {"fixed", "adaptive"},
              "windows of one length (coupling.window), or lengths chosen window by window to "
              "keep the interface-work mismatch below coupling.adaptive.tolerance, the first "
              "one coupling.window")
      .object("adaptive", adaptive_section(), Presence::Defaulted)
      .number("timeout", 30.0, "s", Range::positive(),
              "a participant that shows no progress for this long is declared hung")
      .number("startup_timeout", 30.0, "s", Range::positive(),
              "time a participant has to attach and initialize")
      .object("implicit", implicit_section(), Presence::Defaulted)
      .object("restart", restart_section(), Presence::Defaulted)
      .object("targets", targets_section(), Presence::Defaulted);
  return coupling;
}

}  // namespace blast::config
