// The explicit coupling schemes against the exact coupled answer of the linear test model:
// the error at the end time is first order in the window (observed order within 0.2 of 1
// over three halvings), for serial-explicit and parallel-explicit alike.
#include "tests/coupling/coupled_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace blast::testing {
namespace {

/// Exact solution of z' = A z, A = [[-a, b], [c, -d]], at time t from z0 = (x0, y0).
std::array<double, 2> exact(double a, double b, double c, double d, double x0, double y0,
                            double t) {
  const double m = -(a + d) / 2.0;                   // half the trace
  const double s = std::sqrt((a - d) * (a - d) / 4.0 + b * c);  // real for these parameters
  const double ch = std::cosh(s * t), sh_s = std::sinh(s * t) / s;
  // exp(A t) = e^{m t} [cosh(s t) I + sinh(s t)/s (A - m I)]
  const double e = std::exp(m * t);
  const double x = e * (ch * x0 + sh_s * ((-a - m) * x0 + b * y0));
  const double y = e * (ch * y0 + sh_s * (c * x0 + (-d - m) * y0));
  return {x, y};
}

/// Runs the scene with window `w` and returns the largest end-time error over the first and
/// last node of both fields (their coefficients differ by the node spread).
double end_error(const nlohmann::json& base, const std::string& scheme, double w, int run) {
  nlohmann::json scene = base;
  scene["coupling"]["scheme"] = scheme;
  scene["coupling"]["window"] = w;
  const auto dir = scratch_dir(scheme + "-" + std::to_string(run));
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(120));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const Histories h = read_histories(dir / "results" / "histories.csv");
  const auto& s = scene["solid"];
  const auto& g = scene["gas"];
  const double T = scene["scene"]["end_time"];
  EXPECT_DOUBLE_EQ(h.last("time"), T);
  double worst = 0.0;
  for (const char* node : {"first", "last"}) {
    const double k = std::string(node) == "first" ? 1.0 : 1.0 + s["node_spread"].get<double>();
    const double kg = std::string(node) == "first" ? 1.0 : 1.0 + g["node_spread"].get<double>();
    const auto z = exact(s["rate"].get<double>() * k, s["gain"].get<double>() * k,
                         g["gain"].get<double>() * kg, g["rate"].get<double>() * kg,
                         s["initial"], g["initial"], T);
    worst = std::max(worst, std::abs(h.last(std::string("solid.") + node) - z[0]));
    worst = std::max(worst, std::abs(h.last(std::string("gas.") + node) - z[1]));
  }
  return worst;
}

void expect_first_order(const std::string& scheme) {
  const nlohmann::json base = load_test_scene("SchemeOrder");
  const double w0 = base["coupling"]["window"];
  std::vector<double> errors;
  for (int k = 0; k < 4; ++k) errors.push_back(end_error(base, scheme, w0 / std::pow(2.0, k), k));
  for (int k = 0; k < 3; ++k) {
    const double order = std::log2(errors[k] / errors[k + 1]);
    ::testing::Test::RecordProperty("order_" + std::to_string(k), std::to_string(order));
    std::printf("%s: window %.3e -> %.3e, error %.3e -> %.3e, observed order %.3f\n",
                scheme.c_str(), w0 / std::pow(2.0, k), w0 / std::pow(2.0, k + 1), errors[k],
                errors[k + 1], order);
    EXPECT_NEAR(order, 1.0, 0.2) << scheme << ": errors " << errors[k] << " -> " << errors[k + 1];
  }
  EXPECT_LT(errors.back(), 1e-2);  // and small in absolute terms (states are O(1))
}

TEST(SchemeOrder, SerialExplicitIsFirstOrderInTheWindow) { expect_first_order("serial-explicit"); }

TEST(SchemeOrder, ParallelExplicitIsFirstOrderInTheWindow) {
  expect_first_order("parallel-explicit");
}

}  // namespace
}  // namespace blast::testing
