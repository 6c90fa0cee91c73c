// Example 1 (paper §5.1, Fig. 6): the ANFO chamber open at its right end. The shipped scene
// (configs/examples/example1-chamber.json) is run as it is, only its field outputs reduced to
// the first and last state. The paper's figure is a shape: "it almost instantly reaches a
// peak ... and then gradually reduces to atmospheric pressure". The test asserts that shape
// at the probe in the middle of the chamber, and the peak against the constant-volume
// explosion pressure of the charge, computed here from the Cook law (eq. 33, docs/PHYSICS.md §1.6)
// independently of the gas solver. What the run measures is in docs/EXAMPLES.md.
#include "tests/support/scene_run.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace blast::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ChamberRun {
  json scene;
  Histories h;
  double seconds = 0;
};

const ChamberRun& example1() {
  static const ChamberRun run = [] {
    const SceneRun r =
        run_scene(fs::path(BLAST_SOURCE_DIR) / "configs/examples/example1-chamber.json",
                  "example1-chamber", [](json& s) {
                    // fields at the start and the end only
                    s["scene"]["output"]["every"] = s["scene"]["end_time"];
                  });
    return ChamberRun{r.scene, read_histories(r.results / "histories.csv"), r.process.seconds};
  }();
  return run;
}

/// Eq. 33, written out here (not the solver's): P = R rho T / (1 - rho exp(-0.4 rho)), rho in
/// g/cm³ inside the co-volume term (docs/PHYSICS.md §1.6).
double cook_pressure(double R, double rho_kg_m3, double T) {
  const double r = rho_kg_m3 * 1e-3;
  return R * rho_kg_m3 * T / (1.0 - r * std::exp(-0.4 * r));
}

/// Constant-volume explosion pressure: the charge (density rho_e, heat Q_e) burnt in its own
/// volume together with the ambient gas the pores hold at the start (p_a, T_a, its density
/// from eq. 33 by fixed point), T = U / (c_v M).
double constant_volume_pressure(const json& gas) {
  const double R = gas["eos"].value("gas_constant", 360.0), cv = gas["eos"].value("cv", 1440.0);
  const double rho_e = gas["explosive"]["density"].get<double>();
  const double Q = gas["explosive"]["heat"].get<double>();
  const double pa = gas.value("ambient_pressure", 101325.0);
  const double Ta = gas.value("ambient_temperature", 293.15);
  double rho_a = pa / (R * Ta);
  for (int k = 0; k < 50; ++k) rho_a = pa / cook_pressure(R, rho_a, Ta) * rho_a;
  const double rho = rho_e + rho_a;
  const double T = (rho_e * Q + rho_a * cv * Ta) / (cv * rho);
  return cook_pressure(R, rho, T);
}

TEST(Example1Chamber, ConstantVolumePressureOfTheCharge) {
  // docs/PHYSICS.md §1.5: about 0.28-0.33 GPa at 240 kg/m³, Q_e 3.7 MJ/kg, R 360, c_v 1440.
  json gas = {{"eos", {{"gas_constant", 360.0}, {"cv", 1440.0}}},
              {"explosive", {{"density", 240.0}, {"heat", 3.7e6}}}};
  const double p = constant_volume_pressure(gas);
  EXPECT_GT(p, 0.28e9);
  EXPECT_LT(p, 0.29e9);
}

TEST(Example1Chamber, RisesAtOnceToAboutTheExplosionPressureThenDecaysToAmbient) {
  const ChamberRun& run = example1();
  ASSERT_GT(run.h.rows.size(), 10u);
  const json& gas = run.scene["gas"];
  const std::vector<double> t = run.h.column("time");
  const std::vector<double> p = run.h.column("gas.probe_middle");
  ASSERT_EQ(t.size(), p.size());
  const double end = run.scene["scene"]["end_time"].get<double>();
  EXPECT_NEAR(t.back(), end, 1e-9);

  // The burn front (programmed burn, |x - x_init| / VOD) reaches the middle probe at t_front.
  json probe;
  for (const json& q : gas["probes"])
    if (q["name"] == "middle") probe = q;
  ASSERT_FALSE(probe.is_null());
  const double dx =
      probe["position"][0].get<double>() - gas["explosive"]["initiation"][0].get<double>();
  const double dy =
      probe["position"][1].get<double>() - gas["explosive"]["initiation"][1].get<double>();
  const double t_front = std::hypot(dx, dy) / gas["explosive"]["vod"].get<double>();

  const std::size_t ipk =
      static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
  const double peak = p[ipk], t_peak = t[ipk];
  const double p_cv = constant_volume_pressure(gas);
  std::printf(
      "middle: peak %.1f MPa at %.4f ms (front at %.4f ms), constant-volume %.1f MPa, "
      "%.2f MPa at %.2f ms (%.2f %% of the peak); run %.1f s\n",
      peak * 1e-6, t_peak * 1e3, t_front * 1e3, p_cv * 1e-6, p.back() * 1e-6, t.back() * 1e3,
      100 * p.back() / peak, run.seconds);

  // 1. A near-instant rise: the peak comes when the front passes, within 0.2 ms after it
  //    (the front crosses the whole 0.30 m chamber in 0.17 ms). Not before the front is one
  //    G-cell away: the pressure there comes from the charge burning at the probe.
  const double a = run.scene["grid"]["cell_size"].get<double>();
  EXPECT_GE(t_peak, t_front - a / gas["explosive"]["vod"].get<double>());
  EXPECT_LE(t_peak, t_front + 2e-4);

  // 2. The peak is the explosion pressure of the charge, within the band the porous-flow model
  //    allows. At least half of it: when the front reaches the middle half the charge has
  //    burnt and almost none has left (it takes ~0.2 ms to reach the open end), so even
  //    spread over the whole chamber its gas is at >= 0.5 p_cv. At most 1.3 p_cv: gas that has
  //    flowed ahead of the front piles up where the front then releases more (29 % over with
  //    Table 1's K = 3e-8; with the scene's K = 1e-6 the gas spreads instead, measured 0.67).
  EXPECT_GT(peak, 0.5 * p_cv);
  EXPECT_LT(peak, 1.3 * p_cv);

  // 3. Then a decay towards ambient: below 3 % of the peak at the end (5 ms; measured 1.75 %,
  //    falling as 1/t), and falling from 0.5 ms on (the burn ends at 0.17 ms, and the gas
  //    has drained to the open end by then): no value rises above an earlier one by more
  //    than 0.5 % of the peak (measured: none rises at all after 0.2 ms).
  EXPECT_LT(p.back(), 0.03 * peak);
  double lowest = peak;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 5e-4) continue;
    EXPECT_LE(p[k], lowest + 0.005 * peak) << "rise at t = " << t[k];
    lowest = std::min(lowest, p[k]);
  }

  // The charge has vented: almost all the released gas left through the open boundary.
  const double released = run.h.column("gas.released_mass").back();
  const json& size = gas["explosive"]["region"]["size"];
  EXPECT_NEAR(released,
              gas["explosive"]["density"].get<double>() * size[0].get<double>() *
                  size[1].get<double>() * run.scene["grid"]["thickness"].get<double>(),
              1e-9);
  EXPECT_GT(run.h.column("gas.escaped_mass").back(), 0.9 * released);
}

}  // namespace
}  // namespace blast::testing
