// The implicit gas step's Newton where gas floods nearly empty pores
// (gas_solver/integrators/implicit.hpp; docs/GAS.md, "Implicit against explicit (issue 13, item
// 4)"). The scene: configs/verification/gas-only-porous-rock.json's gas (Example 2's charge in a
// rigid rock of porosity 0.1, K_max 3e-6, open boundary) on 24 x 24 G-cells, windows of 1e-5 s
// to 0.2 ms, step_tolerance 1e-2: the products enter the rock after 0.1 ms.
//
// The bound. Newton converges quadratically where its matrix is the Jacobian: with the residual r
// in units of the largest mass and a contraction constant of 1 there, r_k <= r_0^(2^k), so a
// solve from r_0 < 1 meets the tolerance tol after ceil(log2(log tol / log r_0)) iterations; two
// more are allowed for the iterations before that regime (a cut or halved correction). Every
// Newton solve of the run that converged must keep to it. Before (the Picard matrix, the element
// densities frozen at the iterate, measured with this scene): 50 of the 62 converged solves
// exceeded it, up to 13 iterations against 6 (contraction 0.25-0.3 per iteration, linear); at
// 96 cells up to 26. The same for TR-BDF2 (each of its two stage solves), which also conserves
// mass and energy to round-off and, restarted from a copy of the solver mid-run (a checkpoint:
// the integrator starts afresh), gives the uninterrupted run's bits.
#include "gas_solver/integrators/implicit.hpp"
#include "gas_solver/scene.hpp"
#include "gas_solver/schema.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

namespace blast::gas {
namespace {

constexpr double kWindow = 1e-5, kEnd = 2e-4, kTolerance = 1e-10;

/// The gas section of configs/verification/gas-only-porous-rock.json, implicit at 1e-2.
nlohmann::json porous_rock_gas() {
  return nlohmann::json::parse(R"({
    "explosive": {
      "region": { "type": "rectangle", "centre": [0.0, 0.0], "size": [0.33, 0.33] },
      "density": 85, "vod": 1725, "heat": 3.7e6, "initiation": [0.0, 0.0]
    },
    "eos": { "type": "cook", "gas_constant": 360, "cv": 1440 },
    "permeability_max": 3e-6,
    "solid_compressibility": 0,
    "boundary": "open",
    "time_integration": { "type": "implicit", "step_tolerance": 1e-2,
                          "newton_tolerance": 1e-10 },
    "probes": [ { "name": "centre", "position": [0.0, 0.0] } ],
    "prescribed_solid": { "type": "uniform", "porosity": 0.1 }
  })");
}

/// One Newton solve: its first residual and how many iterations it took to converge (-1: not).
struct Solve {
  double r0 = 0.0;
  int iterations = -1;
};

/// The quadratic-convergence bound of the header.
int quadratic_bound(double r0) {
  return static_cast<int>(std::ceil(std::log2(std::log(kTolerance) / std::log(r0)))) + 2;
}

struct Flooding {
  grid::Grid g;
  GasScene scene;
  GasSolver gas;
  explicit Flooding(grid::Grid grid)
      : g(grid),
        scene(read_gas_scene(porous_flow_schema().resolve(porous_rock_gas(), "gas"), g)),
        gas(g, scene.params, scene.eos, scene.charges) {
    gas.initialise(prescribed_solid_volume(scene.prescribed_solid, g), 0.0);
  }
};

grid::Grid grid24() {
  grid::Grid g;
  g.nx = g.ny = 24;
  g.a = 2.0 / 24.0;
  g.x0 = g.y0 = -1.0;
  return g;
}

ImplicitOptions flooding_options(ImplicitScheme scheme) {
  ImplicitOptions o;
  o.scheme = scheme;
  o.step_tolerance = 1e-2;
  o.newton_tolerance = kTolerance;
  return o;
}

/// Windows first .. last (of kWindow) with `im`.
void run_windows(ImplicitIntegrator& im, GasSolver& gas, int first, int last) {
  for (int w = first; w <= last; ++w) im.advance(gas, static_cast<double>(w) * kWindow - gas.t);
}

void check_quadratic_bound(ImplicitScheme scheme) {
  Flooding f(grid24());
  GasSolver& gas = f.gas;
  ImplicitIntegrator im(flooding_options(scheme));
  std::vector<Solve> solves;
  im.set_trace([&](const NewtonTrace& t) {
    if (t.iteration == 0) solves.push_back({t.residual, t.residual <= kTolerance ? 0 : -1});
    else if (t.residual <= kTolerance) solves.back().iterations = t.iteration;
  });
  run_windows(im, gas, 1, static_cast<int>(std::lround(kEnd / kWindow)));
  EXPECT_NEAR(gas.t, kEnd, 1e-15);
  int checked = 0, worst = 0;
  for (const Solve& s : solves) {
    if (s.iterations < 0 || !(s.r0 < 1.0) || s.r0 <= kTolerance) continue;
    ++checked;
    worst = std::max(worst, s.iterations);
    EXPECT_LE(s.iterations, quadratic_bound(s.r0)) << "first residual " << s.r0;
  }
  std::cout << "[ figures ] " << solves.size() << " Newton solves, " << checked
            << " converged from r0 < 1, the most iterations " << worst << "; "
            << im.rejected_steps() << " steps taken again shorter\n";
  EXPECT_GT(checked, 40);  // the flooding's steps are there
  for (const double m : gas.s.M) EXPECT_GE(m, 0.0);
  EXPECT_LT(std::abs(gas.diagnostics().mass_error), 1e-12);
  EXPECT_LT(std::abs(gas.diagnostics().energy_error), 1e-12);
}

TEST(ImplicitFlooding, EveryConvergedNewtonSolveKeepsToTheQuadraticBound) {
  check_quadratic_bound(ImplicitScheme::BackwardEuler);
}

TEST(ImplicitFlooding, TrBdf2StageSolvesKeepToTheQuadraticBound) {
  check_quadratic_bound(ImplicitScheme::TrBdf2);
}

TEST(ImplicitFlooding, TrBdf2RestartedFromACopyOfTheSolverGivesTheSameBits) {
  Flooding f(grid24());
  ImplicitIntegrator im(flooding_options(ImplicitScheme::TrBdf2));
  run_windows(im, f.gas, 1, 12);  // past 0.1 ms: the products are entering the rock
  GasSolver copy = f.gas;
  ImplicitIntegrator fresh(flooding_options(ImplicitScheme::TrBdf2));
  run_windows(im, f.gas, 13, 16);
  run_windows(fresh, copy, 13, 16);
  EXPECT_GT(f.gas.counters.substeps, 0);
  EXPECT_EQ(f.gas.s.M, copy.s.M);
  EXPECT_EQ(f.gas.s.U, copy.s.U);
  EXPECT_EQ(f.gas.s.p, copy.s.p);
}

}  // namespace
}  // namespace blast::gas
