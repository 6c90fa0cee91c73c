// blast::gas — the keys of the paper's detonation-gas model (model "porous-flow", paper §3),
// which gas_solver prints with --describe. Read by gas_solver/scene.cpp; what each key does
// is explained in docs/GAS.md. Numerical defaults come from the solver's own structs
// (params.hpp, detonation.hpp).
#include "gas_solver/schema.hpp"

#include "gas_solver/detonation.hpp"
#include "gas_solver/params.hpp"

namespace blast::gas {
namespace {

using config::ObjectSchema, config::Presence, config::Range, config::Required;
using nlohmann::json;

ObjectSchema rectangle_region() {
  ObjectSchema r("an axis-aligned rectangle");
  r.vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the rectangle")
      .vector("size", Required{}, 2, "m", Range::positive(), "side lengths in x and y");
  return r;
}

ObjectSchema circle_region() {
  ObjectSchema c("a circle");
  c.vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the circle")
      .number("radius", Required{}, "m", Range::positive(), "radius of the circle");
  return c;
}

/// Below this a region holds no explosive worth the name (light ANFO blends are about
/// 200 kg/m^3): a smaller density (1e-300, say) is a slip, not a charge.
constexpr double kMinLoadingDensity = 10.0;  // kg/m^3

ObjectSchema explosive_section() {
  ObjectSchema e("a charge: where it is, what it is, where and when it is initiated");
  e.variant("region", "type", {{"rectangle", rectangle_region()}, {"circle", circle_region()}},
            Presence::Required, "", "the region the explosive fills")
      .number("density", Charge{}.density, "kg/m^3", Range::closed(kMinLoadingDensity, 1e4),
              "loading density of the explosive (ANFO: 850, Table 1; light ANFO blends about "
              "200)")
      .number("vod", Charge{}.vod, "m/s", Range::positive(),
              "velocity of detonation: speed of the burn front from the initiation point")
      .number("heat", Charge{}.heat, "J/kg", Range::positive(),
              "heat of explosion Q_e released as internal energy when the front passes")
      .vector("initiation", json(Charge{}.initiation), 2, "m", Range::any(), "initiation point")
      .number("initiation_time", Charge{}.initiation_time, "s", Range::non_negative(),
              "time of initiation: no node of this charge burns before it");
  return e;
}

/// ANFO's detonation products (docs/PHYSICS.md §2): R from the products' 43.3 mol/kg, c_v for
/// gamma about 1.25. The defaults of every equation of state that takes them.
constexpr double kProductsGasConstant = 360.0;  // J/(kg K)
constexpr double kProductsCv = 1440.0;          // J/(kg K)

ObjectSchema eos_cook() {
  ObjectSchema c("the Cook co-volume law of eq. 33, rho in g/cm^3 inside (docs/PHYSICS.md §1.6)");
  c.number("gas_constant", kProductsGasConstant, "J/(kg K)", Range::positive(),
              "gas constant R of the products (ANFO: 360, docs/PHYSICS.md §2)")
      .number("cv", kProductsCv, "J/(kg K)", Range::positive(),
              "specific heat at constant volume of the products (docs/PHYSICS.md §2)");
  return c;
}

ObjectSchema eos_ideal() {
  ObjectSchema c("the ideal gas P = R rho T");
  c.number("gas_constant", kProductsGasConstant, "J/(kg K)", Range::positive(), "gas constant R")
      .number("cv", kProductsCv, "J/(kg K)", Range::positive(), "specific heat at constant volume");
  return c;
}

ObjectSchema eos_isothermal() {
  ObjectSchema c("an isothermal ideal gas P = R T0 rho (verification, docs/PHYSICS.md §4 G3/G4)");
  c.number("gas_constant", kProductsGasConstant, "J/(kg K)", Range::positive(), "gas constant R")
      .number("temperature", Params{}.ambient_temperature, "K", Range::positive(),
              "the fixed temperature T0 (default: the ambient temperature)");
  return c;
}

ObjectSchema explicit_integration() {
  ObjectSchema e("forward Euler sub-steps under the bound of docs/PHYSICS.md §3, recomputed each step");
  e.number("safety_factor", 0.9, "1", {0.0, 1.0, true, false},
              "sub-step = safety_factor times the stability bound (at most 1)")
      .integer("max_substeps", 1000000, Range::closed(1, 1e12),
               "sub-steps allowed per window before the run stops as too stiff");
  return e;
}

ObjectSchema implicit_integration() {
  ObjectSchema i("implicit on the mass, Newton with a Krylov solve of the 9-point system");
  i.string("scheme", "backward-euler", {"backward-euler", "tr-bdf2"},
           "backward Euler (first order), or TR-BDF2 (second order, L-stable, two implicit "
           "stages and an embedded error estimate; docs/GAS.md)")
      .number("max_step_factor", 0.0, "1", Range::non_negative(),
              "step at most this times the explicit bound; 0: no such bound (the step is set "
              "by step_tolerance)")
      .number("step_tolerance", 1e-4, "1", Range::positive(),
              "largest local error estimate of a step / max nodal mass: backward Euler's "
              "(h/2) max |H p(new) - H p(old)|, TR-BDF2's embedded one (docs/GAS.md); larger "
              "steps are taken again shorter")
      .number("newton_tolerance", 1e-10, "1", Range::positive(),
              "Newton stops when max |residual| / max nodal mass is below this")
      .integer("max_newton_iterations", 50, Range::closed(1, 10000),
               "Newton iterations per step before the run stops")
      .number("linear_tolerance", 1e-8, "1", Range::positive(),
              "relative residual of the conjugate-gradient solve");
  return i;
}

ObjectSchema step8_section() {
  ObjectSchema s("step 8: the nodal pressure from g(p) = p - P(rho(p), T(p)) = 0");
  s.string("solver", "newton", {"newton", "fixed-point"},
           "safeguarded Newton (default), or the paper's fixed-point iteration, which diverges "
           "at low porosity (docs/PHYSICS.md §1.4)")
      .number("tolerance", Step8Options{}.tolerance, "1", Range::positive(),
              "relative tolerance on g(p)")
      .integer("max_iterations", Step8Options{}.max_iterations, Range::closed(1, 100000), "iterations per node");
  return s;
}

ObjectSchema probe() {
  ObjectSchema p("a point where the pressure is recorded each window");
  p.string("name", Required{}, {}, "history column gas.probe_<name>")
      .vector("position", Required{}, 2, "m", Range::any(), "where (bilinear interpolation)");
  return p;
}

ObjectSchema no_solid() {
  ObjectSchema n("no prescribed solid: all gas (or the solid participant provides it)");
  return n;
}

ObjectSchema uniform_solid() {
  ObjectSchema u("a uniform porous medium");
  u.number("porosity", Required{}, "1", Range::closed(0.0, 1.0), "porosity everywhere");
  return u;
}

ObjectSchema block_with_hole() {
  ObjectSchema b("a rigid impermeable block (porosity 0) with a hole; gas outside the block");
  b.vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of block and hole")
      .vector("size", Required{}, 2, "m", Range::positive(), "block side lengths")
      .string("hole_shape", "square", {"square", "circle"}, "shape of the hole")
      .number("hole_size", Required{}, "m", Range::positive(),
              "side of the square hole, or diameter of the circular one");
  return b;
}

}  // namespace

ObjectSchema porous_flow_schema() {
  const Params defaults;
  ObjectSchema model("detonation gas flowing through the cracked rock as a porous medium "
                     "(gas_solver, paper §3)");
  model.object("explosive", explosive_section(), Presence::Optional)
      .variant("eos", "type",
               {{"cook", eos_cook()}, {"ideal", eos_ideal()}, {"isothermal", eos_isothermal()}},
               Presence::Defaulted, "cook", "equation of state of the detonation products")
      .number("permeability_max", defaults.permeability_max, "m^2/(Pa s)", Range::non_negative(),
              "K_max of eq. 16 (mu_g = 1 folded in; Table 1: 3e-8)")
      .number("viscosity", defaults.viscosity, "Pa s", Range::positive(),
              "dynamic viscosity mu of the gas: the cracks' permeability (solid.crack_flow, m^2) "
              "over mu is their mobility (docs/CRACK-FLOW.md §4: hot detonation products)")
      .boolean("crack_acoustic_limit", defaults.crack_acoustic_limit,
               "cap an element's crack mobility at (Vp/V) a / (rho c_e), where diffusion over one "
               "element would outrun sound (docs/CRACK-FLOW.md §3)")
      .string("element_porosity", "min", {"min", "mean"},
              "porosity of an element in eq. 16: smallest nodal (gas cannot leak into sealed "
              "rock, docs/PHYSICS.md §3) or mean nodal")
      .number("porosity_floor", defaults.porosity_floor, "1", {0.0, 1.0, true, false},
              "the pore volume of a node never falls below this times its volume")
      .number("solid_compressibility", kSolidCompressibility, "Pa", Range::non_negative(),
              "lambda of eq. 34, Vs(p) = Vs(0) exp(-p/lambda) (Table 1: 1.2e10); 0: rigid solid")
      .number("ambient_pressure", defaults.ambient_pressure, "Pa", Range::non_negative(),
              "pressure of the gas initially in the pores and outside an open boundary")
      .number("ambient_temperature", defaults.ambient_temperature, "K", Range::positive(),
              "temperature of the ambient gas")
      .string("boundary", "closed", {"closed", "open"},
              "outer boundary of the G-mesh: no flux, or held at ambient (escaped mass counted)")
      .string("work", "mid-point", {"mid-point", "first-order"},
              "pressure in the work dW = p dVp of step 8: (p_old + p_new)/2 (second order), "
              "or the paper's p_old (first order)")
      .string("energy_flux", "upwind", {"upwind", "element-mean"},
              "specific energy carried by the mass flux: each element's outflowing nodes' own "
              "(keeps U >= 0), or eq. 32's element mean (can drive U negative at a charge edge)")
      .string("h_matrix", "closed-form", {"closed-form", "gauss"},
              "element matrix: eq. 30 without the a² (docs/PHYSICS.md §1.1), or eq. 27 by 3x3 Gauss "
              "with density and permeability bilinear in the element")
      .variant("time_integration", "type",
               {{"explicit", explicit_integration()}, {"implicit", implicit_integration()}},
               Presence::Defaulted, "explicit", "how the gas advances inside a window")
      .object("step8", step8_section(), Presence::Defaulted)
      .array("charges", explosive_section(), 0,
             "several charges, each as gas.explosive, with its own initiation point and time; "
             "regions must not overlap (docs/CHARGES.md). Use either this or gas.explosive")
      .array("probes", probe(), 0, "points where the pressure is recorded each window")
      .variant("prescribed_solid", "type",
               {{"none", no_solid()}, {"uniform", uniform_solid()},
                {"block-with-hole", block_with_hole()}},
               Presence::Defaulted, "none",
               "solid volume per G-node when no solid participant runs (gas-only scenes)");
  return model;
}

config::Description description() {
  config::Description d =
      config::single_model("porous-flow", {"pressure"}, 0, porous_flow_schema());
  // implicit coupling: main.cpp copies the whole GasSolver at the window start and restores it
  // (the integrators keep nothing between steps; tests/unit/gas/test_checkpoint.cpp)
  d.at("porous-flow").checkpoint = true;
  return d;
}

}  // namespace blast::gas
