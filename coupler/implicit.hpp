// blast::coupler — one window of implicit coupling (docs/COUPLING.md §13).
//
// The participants run the window serially, in their order, as in serial-explicit; then the
// window is repeated from their checkpoints until every exchanged field has converged.
// The fields written by the second and later participants (which earlier ones read: the
// "backward" fields) are the unknowns of the fixed point x = H(x); before each iteration the
// coupler writes the iterate x~_i into their window-end slots, so that every participant
// reads the others' window-end values (linear in time inside the window, readDataAt) and the
// scheme is second order in the window. The accelerator (common/coupling/acceleration/)
// computes x~_{i+1} from H(x~_i). The first participant's fields converge by their change
// between iterations. Iteration 0 guesses x~_0 = the window-start values.
#pragma once

#include "common/coupling/acceleration/accelerator.hpp"
#include "common/coupling/acceleration/convergence.hpp"
#include "common/coupling/segment.hpp"
#include "coupler/supervisor.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace blast::coupler {

/// Iterations of a whole run (run.json's "implicit", the summary's lines).
struct IterationTotals {
  std::uint64_t windows = 0;
  std::uint64_t iterations = 0;
  std::uint32_t max_in_window = 0;
  std::uint64_t not_converged = 0;  ///< windows that went on unconverged ("continue")
  nlohmann::json to_json(const std::string& accelerator) const;
};

/// coupling.implicit of a resolved scene's `coupling` section.
coupling::acceleration::Settings implicit_settings(const nlohmann::json& coupling);

class ImplicitWindows {
 public:
  /// `seg` lays the participants out in their serial order (control block i = place i).
  ImplicitWindows(const coupling::acceleration::Settings& settings, const coupling::Segment& seg);

  /// Runs window k, [t0, t1], until it converges; returns its iterations. Not converged in
  /// max_iterations: throws RunFailed naming the window and each field's residual
  /// (on_no_convergence "stop"), or warns and returns.
  /// `first_flags`: more ActionFlag bits for the first iteration (kWriteRestart).
  std::uint32_t run(Supervisor& sup, std::uint64_t k, double t0, double t1, bool output,
                    std::uint32_t first_flags = 0);

  const IterationTotals& totals() const { return totals_; }
  /// A resumed run (coupler/restart.hpp) goes on counting from the set's totals.
  void restore(const IterationTotals& totals) { totals_ = totals; }

 private:
  struct Field {
    std::size_t index;  ///< in the segment's field table
    std::string label;  ///< "<writer>.<field>"
    bool backward;      ///< written by a later participant than the first: accelerated
  };
  void begin_window(std::uint64_t k);
  void run_iteration(Supervisor& sup, std::uint64_t k, double t0, double t1, std::uint32_t flags,
                     std::uint32_t iteration);
  /// Each field's residual of the iteration just run; true when all have converged.
  bool measure(std::uint64_t k, std::vector<coupling::acceleration::FieldResidual>& residuals);
  /// The next iterate of the backward fields into their window-end slots.
  void accelerate(std::uint64_t k);
  std::string not_converged(std::uint64_t k, double t0, double t1,
                            const std::vector<coupling::acceleration::FieldResidual>& r) const;

  coupling::acceleration::Settings settings_;
  const coupling::Segment& seg_;
  std::unique_ptr<coupling::acceleration::Accelerator> accelerator_;
  std::vector<Field> fields_;
  std::size_t backward_values_ = 0;
  std::vector<double> in_, out_, next_;        ///< x~_i, H(x~_i), x~_{i+1} of the backward fields
  std::vector<std::vector<double>> previous_;  ///< each field's values of the last iteration
  IterationTotals totals_;
};

}  // namespace blast::coupler
