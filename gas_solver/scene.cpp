#include "gas_solver/scene.hpp"

#include "gas_solver/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace blast::gas {
namespace {

std::array<double, 2> vec2(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

/// Two probes of one name would share one histories column (gas.probe_<name>): refused.
void check_probe_names(const std::vector<Probe>& probes) {
  for (std::size_t k = 0; k < probes.size(); ++k)
    for (std::size_t l = 0; l < k; ++l)
      if (probes[k].name == probes[l].name)
        throw std::invalid_argument(fmt::format(
            "gas.probes[{}].name and gas.probes[{}].name are both \"{}\": each probe gives the "
            "histories column gas.probe_<name>, so the names must differ; rename one",
            l, k, probes[k].name));
}

/// The node volumes V_n = a² t (steps 2-4 divide by them): finite and positive.
void check_node_volume(const grid::Grid& g) {
  const double v = g.a * g.a * g.thickness;
  if (!finite_positive(v))
    throw std::invalid_argument(fmt::format(
        "grid.cell_size = {} m and grid.thickness = {} m give a G-cell volume of {} m³, which "
        "is not a finite positive number: choose a cell size and thickness whose product "
        "a² t fits a double (e.g. cell sizes below 1e100 m)",
        g.a, g.thickness, v));
}

/// The charge at `path` (gas.explosive or gas.charges[k]) as the solver will see it.
/// Decisions (issue 12):
/// * a charge region with no G-node share inside the grid burns nothing: refused;
/// * an initiation point outside the charge but inside the grid is legitimate (a front
///   coming from outside the charge): accepted;
/// * an initiation point outside the grid is refused: no output shows it, and a front from
///   far away reaches the charge only after d / vod (often after the end of the run, so
///   nothing happens); put it on the grid and delay it with <path>.initiation_time.
/// The charge mass rho_e ∑ share, its energy Q_e m and the products' first state
/// (rho_e, T = Q_e / c_v) and sound speed must be finite and positive.
void check_charge(const Charge& c, const Eos& eos, const grid::Grid& g, const std::string& path) {
  const std::vector<double> share =
      std::visit([&](const auto& region) { return node_integrals(g, region); }, c.region);
  const double volume = std::accumulate(share.begin(), share.end(), 0.0);
  if (!(volume > 0.0))
    throw std::invalid_argument(fmt::format(
        "{0}.region has no G-node inside the grid [{1}, {2}] x [{3}, {4}] m: the charge "
        "lies outside the G-mesh and would burn nothing; move {0}.region.centre "
        "onto the grid or enlarge the grid",
        path, g.x(0), g.x(g.nx), g.y(0), g.y(g.ny)));
  if (!g.contains(c.initiation[0], c.initiation[1]))
    throw std::invalid_argument(fmt::format(
        "{0}.initiation = [{1}, {2}] m lies outside the grid [{3}, {4}] x [{5}, {6}] m: "
        "put the initiation point on the grid (its edge for a front coming from outside) and "
        "delay it with {0}.initiation_time",
        path, c.initiation[0], c.initiation[1], g.x(0), g.x(g.nx), g.y(0), g.y(g.ny)));
  const double mass = c.density * volume, energy = c.heat * mass;
  if (!finite_positive(mass) || !finite_positive(energy))
    throw std::invalid_argument(fmt::format(
        "{0}.density = {1} kg/m³ and {0}.heat = {2} J/kg give a charge mass "
        "of {3} kg and an energy of {4} J on the grid: both must be finite and positive; use "
        "physical values (ANFO: 850 kg/m³, 3.7e6 J/kg)",
        path, c.density, c.heat, mass, energy));
  const double cv = cv_of(eos);
  const double T = cv > 0.0 ? c.heat / cv : 1.0;  // isothermal: its own T, any here
  const EosPoint pt = std::visit(
      [&](const auto& law) { return law.evaluate(Density_kg_m3{c.density}, T); }, eos);
  if (!finite_positive(pt.p) || !finite_positive(pt.dp_drho) || !finite_positive(T))
    throw std::invalid_argument(fmt::format(
        "{0}.density = {1} kg/m³, {0}.heat = {2} J/kg and gas.eos give the "
        "products a temperature of {3} K, a pressure of {4} Pa and a squared sound speed of {5} "
        "m²/s²: all must be finite and positive; use physical values",
        path, c.density, c.heat, T, pt.p, pt.dp_drho));
}

/// Two charges that share an area would both put their explosive there: refused. Decks of
/// one hole are separate regions with the stemming between them (docs/CHARGES.md).
void check_charges_apart(const std::vector<Charge>& charges) {
  for (std::size_t k = 0; k < charges.size(); ++k)
    for (std::size_t l = 0; l < k; ++l)
      if (std::visit([](const auto& a, const auto& b) { return overlap(a, b); },
                     charges[l].region, charges[k].region))
        throw std::invalid_argument(fmt::format(
            "gas.charges[{}].region and gas.charges[{}].region overlap: the shared part would "
            "hold the explosive of both; make the regions disjoint (decks of one hole are two "
            "regions with the stemming between them, docs/CHARGES.md)",
            l, k));
}

/// One charge object (gas.explosive or an item of gas.charges), read as the schema
/// resolved it.
Charge read_charge(const nlohmann::json& e) {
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
  return c;
}

/// gas.explosive (the one-charge form) or gas.charges (several), never both.
std::vector<Charge> read_charges(const nlohmann::json& gas, const Eos& eos, const grid::Grid& g) {
  const nlohmann::json& list = gas.at("charges");
  if (gas.contains("explosive") && !list.empty())
    throw std::invalid_argument(fmt::format(
        "gas.explosive and gas.charges ({} charges) are both given: gas.explosive is the "
        "one-charge form of gas.charges; move gas.explosive into gas.charges or remove it",
        list.size()));
  std::vector<Charge> charges;
  if (gas.contains("explosive")) {
    charges.push_back(read_charge(gas.at("explosive")));
    check_charge(charges.back(), eos, g, "gas.explosive");
  }
  for (std::size_t k = 0; k < list.size(); ++k) {
    charges.push_back(read_charge(list[k]));
    check_charge(charges.back(), eos, g, fmt::format("gas.charges[{}]", k));
  }
  check_charges_apart(charges);
  return charges;
}

/// The ambient gas of step 1: its density and internal energy per node, finite (positive
/// where the ambient pressure is).
void check_ambient(const Params& p, const Eos& eos, const grid::Grid& g) {
  const double rho = p.ambient_pressure > 0.0
                         ? density_at(eos, p.ambient_pressure, p.ambient_temperature)
                         : 0.0;
  const double M = rho * g.a * g.a * g.thickness;
  const double U = std::visit(
      [&](const auto& law) { return law.internal_energy(p.ambient_temperature, M); }, eos);
  if (!std::isfinite(rho) || !std::isfinite(U) || U < 0.0 || (p.ambient_pressure > 0.0 && !(rho > 0.0)))
    throw std::invalid_argument(fmt::format(
        "gas.ambient_pressure = {} Pa and gas.ambient_temperature = {} K give an ambient "
        "density of {} kg/m³ and an internal energy of {} J per G-node: they must be finite "
        "(and positive with a positive pressure); use physical values",
        p.ambient_pressure, p.ambient_temperature, rho, U));
}

}  // namespace

GasScene read_gas_scene(const nlohmann::json& gas, const grid::Grid& g) {
  GasScene sc{Params{}, make_eos(gas.at("eos")), {}, gas.at("time_integration"), {},
              gas.at("prescribed_solid")};
  check_node_volume(g);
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

  check_ambient(p, sc.eos, g);
  sc.charges = read_charges(gas, sc.eos, g);
  for (std::size_t k = 0; k < gas.at("probes").size(); ++k) {
    const auto& pr = gas.at("probes")[k];
    Probe probe{pr.at("name").get<std::string>(), vec2(pr.at("position"))};
    if (!g.contains(probe.position[0], probe.position[1]))
      throw std::invalid_argument(fmt::format(
          "gas.probes[{}].position = [{}, {}] m lies outside the grid [{}, {}] x [{}, {}] m", k,
          probe.position[0], probe.position[1], g.x(0), g.x(g.nx), g.y(0), g.y(g.ny)));
    sc.probes.push_back(probe);
  }
  check_probe_names(sc.probes);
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
