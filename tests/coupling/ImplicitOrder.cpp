// Implicit coupling against the exact coupled answer of the linear test model
// (tests/coupling/participants/linear_ode.hpp), an oscillator of 1.5e4 rad/s at the last node:
// with every accelerator the converged windows are second order in the window (observed
// order within 0.2 of 2 over three halvings: both sides read the other's field linear in
// time inside the window), where serial-explicit is first order; and Aitken and IQN-ILS
// need fewer iterations than constant under-relaxation (the counts are printed).
#include "tests/coupling/coupled_run.hpp"
#include "tests/coupling/participants/linear_ode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace blast::testing {
namespace {

struct Result {
  double error = 0.0;       ///< largest end-time error over the first and last node
  double iterations = 0.0;  ///< run.json's implicit.iterations (0: explicit)
};

Result run(const nlohmann::json& base, const std::string& scheme, const std::string& accel,
           double w, int k) {
  nlohmann::json scene = base;
  scene["coupling"]["scheme"] = scheme;
  scene["coupling"]["window"] = w;
  scene["coupling"]["implicit"]["accelerator"] = accel;
  const auto dir = scratch_dir(scheme + "-" + accel + "-" + std::to_string(k));
  const auto r = run_coupler(write_scene(scene, dir), std::chrono::seconds(300));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const Histories h = read_histories(dir / "results" / "histories.csv");
  const double T = scene["scene"]["end_time"];
  EXPECT_DOUBLE_EQ(h.last("time"), T);
  const auto& s = scene["solid"];
  const auto& g = scene["gas"];
  Result out;
  for (const char* node : {"first", "last"}) {
    const double ks = std::string(node) == "first" ? 1.0 : 1.0 + s["node_spread"].get<double>();
    const double kg = std::string(node) == "first" ? 1.0 : 1.0 + g["node_spread"].get<double>();
    const auto z = coupled_exact(s["rate"].get<double>() * ks, s["gain"].get<double>() * ks,
                         g["gain"].get<double>() * kg, g["rate"].get<double>() * kg, s["initial"],
                         g["initial"], T);
    out.error = std::max(out.error, std::abs(h.last(std::string("solid.") + node) - z[0]));
    out.error = std::max(out.error, std::abs(h.last(std::string("gas.") + node) - z[1]));
  }
  std::ifstream in(dir / "results" / "run.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  if (scheme == "implicit") {
    out.iterations = report.at("implicit").at("iterations").get<double>();
    EXPECT_EQ(report.at("implicit").at("windows_not_converged"), 0);
    // histories.csv has each window's iterations, and they add up to the total.
    double sum = 0.0;
    for (double n : h.column("coupling.iterations")) sum += n;
    EXPECT_EQ(sum, out.iterations);
  }
  return out;
}

/// Errors over four windows (three halvings) and the observed orders between them.
std::vector<Result> expect_order(const std::string& scheme, const std::string& accel,
                                 double theory) {
  const nlohmann::json base = load_test_scene("ImplicitOrder");
  const double w0 = base["coupling"]["window"];
  std::vector<Result> results;
  for (int k = 0; k < 4; ++k) results.push_back(run(base, scheme, accel, w0 / std::pow(2.0, k), k));
  for (int k = 0; k < 3; ++k) {
    const double order = std::log2(results[k].error / results[k + 1].error);
    std::printf("%s %s: window %.3e, error %.3e -> %.3e, observed order %.3f, iterations %.0f\n",
                scheme.c_str(), accel.c_str(), w0 / std::pow(2.0, k), results[k].error,
                results[k + 1].error, order, results[k].iterations);
    EXPECT_NEAR(order, theory, 0.2) << scheme << " " << accel;
  }
  return results;
}

TEST(ImplicitOrder, ConstantRelaxationIsSecondOrderInTheWindow) {
  expect_order("implicit", "constant", 2.0);
}
TEST(ImplicitOrder, AitkenIsSecondOrderInTheWindow) {
  expect_order("implicit", "aitken", 2.0);
}
TEST(ImplicitOrder, IqnIlsIsSecondOrderInTheWindow) {
  expect_order("implicit", "iqn-ils", 2.0);
}
TEST(ImplicitOrder, SerialExplicitIsFirstOrderOnTheSameScene) {
  expect_order("serial-explicit", "constant", 1.0);
}

TEST(ImplicitOrder, AitkenAndIqnIlsNeedFewerIterationsThanConstantRelaxation) {
  const nlohmann::json base = load_test_scene("ImplicitOrder");
  const double w = base["coupling"]["window"];
  const double constant = run(base, "implicit", "constant", w, 10).iterations;
  const double aitken = run(base, "implicit", "aitken", w, 10).iterations;
  const double iqn = run(base, "implicit", "iqn-ils", w, 10).iterations;
  const double windows = base["scene"]["end_time"].get<double>() / w;
  std::printf("iterations over %.0f windows: constant %.0f, aitken %.0f, iqn-ils %.0f\n", windows,
              constant, aitken, iqn);
  EXPECT_LT(aitken, constant);
  EXPECT_LT(iqn, constant);
}

}  // namespace
}  // namespace blast::testing
