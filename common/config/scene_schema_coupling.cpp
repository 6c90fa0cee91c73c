// blast::config — the `coupling` section: how the coupler drives the participants.
#include "common/config/scene_schema_sections.hpp"
#include "common/coupling/acceleration/accelerator.hpp"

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

}  // namespace

ObjectSchema coupling_section() {
  ObjectSchema coupling("how the coupler advances the participants, window by window");
  coupling
      .string("scheme", "serial-explicit", {"serial-explicit", "parallel-explicit", "implicit"},
              "how the participants take turns in a window: one after the other, each using the "
              "earlier ones' new values (serial-explicit), all at once from the last exchange "
              "(parallel-explicit), or serially and repeated from checkpoints until the fields "
              "converge (implicit, see coupling.implicit)")
      .number("window", Required{}, "s", Range::positive(), "length of a coupling time window")
      .number("timeout", 30.0, "s", Range::positive(),
              "a participant that shows no progress for this long is declared hung")
      .number("startup_timeout", 30.0, "s", Range::positive(),
              "time a participant has to attach and initialize")
      .object("implicit", implicit_section(), Presence::Defaulted)
      .object("restart", restart_section(), Presence::Defaulted);
  return coupling;
}

}  // namespace blast::config
