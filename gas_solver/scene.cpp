#include "gas_solver/scene.hpp"

#include "gas_solver/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace blast::gas {
namespace {

std::array<double, 2> vec2(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

}  // namespace

GasScene read_gas_scene(const nlohmann::json& gas, const grid::Grid& g) {
  GasScene sc{Params{}, make_eos(gas.at("eos")), std::nullopt, gas.at("time_integration"), {},
              gas.at("prescribed_solid")};
  Params& p = sc.params;
  p.permeability_max = gas.at("permeability_max").get<double>();
  p.element_porosity = gas.at("element_porosity") == "min" ? ElementPorosity::Min : ElementPorosity::Mean;
  p.porosity_floor = gas.at("porosity_floor").get<double>();
  const double lambda = gas.at("solid_compressibility").get<double>();
  p.inv_lambda = lambda > 0.0 ? 1.0 / lambda : 0.0;  // 0: rigid solid (eq. 34 off)
  p.ambient_pressure = gas.at("ambient_pressure").get<double>();
  p.ambient_temperature = gas.at("ambient_temperature").get<double>();
  p.open_boundary = gas.at("boundary") == "open";
  p.work = gas.at("work") == "mid-point" ? Work::MidPoint : Work::FirstOrder;
  p.energy_flux = gas.at("energy_flux") == "upwind" ? EnergyFlux::Upwind : EnergyFlux::ElementMean;
  p.h_form = gas.at("h_matrix") == "gauss" ? HForm::Gauss : HForm::ClosedForm;
  const auto& s8 = gas.at("step8");
  p.step8.solver = s8.at("solver") == "newton" ? Step8Solver::Newton : Step8Solver::FixedPoint;
  p.step8.tolerance = s8.at("tolerance").get<double>();
  p.step8.max_iterations = s8.at("max_iterations").get<int>();
  if (sc.time_integration.at("type") == "implicit" && p.h_form != HForm::ClosedForm)
    throw std::invalid_argument(
        "gas.h_matrix = \"gauss\" is only available with gas.time_integration.type = "
        "\"explicit\"; use \"closed-form\"");

  if (gas.contains("explosive")) {
    const auto& e = gas.at("explosive");
    Charge c;
    const auto& r = e.at("region");
    if (r.at("type") == "rectangle")
      c.region = Rectangle{vec2(r.at("centre")), vec2(r.at("size"))};
    else
      c.region = Circle{vec2(r.at("centre")), r.at("radius").get<double>()};
    c.density = e.at("density").get<double>();
    c.vod = e.at("vod").get<double>();
    c.heat = e.at("heat").get<double>();
    c.initiation = vec2(e.at("initiation"));
    c.initiation_time = e.at("initiation_time").get<double>();
    sc.charge = c;
  }
  for (std::size_t k = 0; k < gas.at("probes").size(); ++k) {
    const auto& pr = gas.at("probes")[k];
    Probe probe{pr.at("name").get<std::string>(), vec2(pr.at("position"))};
    if (!g.contains(probe.position[0], probe.position[1]))
      throw std::invalid_argument(fmt::format(
          "gas.probes[{}].position = [{}, {}] m lies outside the grid [{}, {}] x [{}, {}] m", k,
          probe.position[0], probe.position[1], g.x(0), g.x(g.nx), g.y(0), g.y(g.ny)));
    sc.probes.push_back(probe);
  }
  return sc;
}

std::vector<double> prescribed_solid_volume(const nlohmann::json& cfg, const grid::Grid& g) {
  const std::string type = cfg.at("type").get<std::string>();
  const std::vector<double> V = grid::node_volumes(g);
  std::vector<double> vs(g.node_count(), 0.0);
  if (type == "uniform") {
    const double phi = cfg.at("porosity").get<double>();
    for (std::size_t n = 0; n < vs.size(); ++n) vs[n] = (1.0 - phi) * V[n];
  } else if (type == "block-with-hole") {
    const auto c = vec2(cfg.at("centre"));
    const auto size = vec2(cfg.at("size"));
    const double h = cfg.at("hole_size").get<double>();
    if (h >= std::min(size[0], size[1]))
      throw std::invalid_argument(fmt::format(
          "gas.prescribed_solid.hole_size = {} m must be smaller than the block ({} x {} m)", h,
          size[0], size[1]));
    vs = node_integrals(g, Rectangle{c, size});
    const std::vector<double> hole = cfg.at("hole_shape") == "square"
                                         ? node_integrals(g, Rectangle{c, {h, h}})
                                         : node_integrals(g, Circle{c, 0.5 * h});
    for (std::size_t n = 0; n < vs.size(); ++n) vs[n] = std::clamp(vs[n] - hole[n], 0.0, V[n]);
  }
  return vs;
}

}  // namespace blast::gas
