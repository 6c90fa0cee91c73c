#include "solid_solver/setup.hpp"

#include "solid_solver/fragments/label.hpp"
#include "solid_solver/material/law.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <cmath>

namespace blast::solid {

using nlohmann::json;

std::size_t apply_boundary(fem::Solid& s, const json& boundary) {
  std::size_t constrained = 0;
  std::vector<std::uint8_t> any(s.nodes(), 0);
  for (mesh::Side side :
       {mesh::Side::left, mesh::Side::right, mesh::Side::bottom, mesh::Side::top}) {
    const std::string kind = boundary.at(std::string(mesh::side_name(side))).get<std::string>();
    if (kind == "free") continue;
    const bool vertical = side == mesh::Side::left || side == mesh::Side::right;
    // roller: the normal component is fixed; fixed: both.
    const bool cx = kind == "fixed" || vertical;
    const bool cy = kind == "fixed" || !vertical;
    const std::vector<std::uint8_t> on = mesh::nodes_on_side(s.mesh(), side);
    for (std::size_t n = 0; n < s.nodes(); ++n)
      if (on[n]) {
        s.constrain(n, cx, cy);
        any[n] = 1;
      }
  }
  for (auto a : any) constrained += a;
  return constrained;
}

void attach_contact(Model& m, const json& cfg) {
  const std::string model = cfg.at("model").get<std::string>();
  std::vector<contact::Wall> walls;
  for (const json& w : cfg.at("walls"))
    walls.push_back({.px = w.at("point")[0].get<double>(),
                     .py = w.at("point")[1].get<double>(),
                     .nx = w.at("normal")[0].get<double>(),
                     .ny = w.at("normal")[1].get<double>()});
  const bool on =
      model == "on" || (model == "auto" && (m.fracture() != nullptr || !walls.empty()));
  if (!on) return;
  const contact::Parameters params{
      .penalty = cfg.at("penalty_factor").get<double>() * m.young,  // p = factor × E
      .friction = cfg.at("friction").get<double>()};
  const bool have_walls = !walls.empty();
  // "A single intact body never searches for contact": only pieces or walls start it.
  const bool pieces = fragments::label(m.solid->mesh().tri, m.solid->nodes()).count > 1;
  m.solid->set_contact(std::make_unique<contact::Contact>(params, std::move(walls)), m.young,
                       pieces || have_walls);
}

void attach_load(Model& m, std::unique_ptr<loads::EdgeLoad> load) {
  loads::EdgeLoad* edge_load = m.solid->set_load(std::move(load));
  // Not owned by the fracture model: the Solid owns both and destroys the fracture first.
  if (m.fracture() != nullptr) m.fracture()->set_load(edge_load);
}

Model build_model(const json& cfg, double thickness, bool gas) {
  const json& mat = cfg.at("material");
  const auto plane = mat.at("plane").get<std::string>() == "stress" ? material::Plane::stress
                                                                    : material::Plane::strain;
  const material::Lame lame =
      material::lame(mat.at("young").get<double>(), mat.at("poisson").get<double>(), plane);
  const material::Law law = material::make_law(mat.at("model").get<std::string>(), lame);

  mesh::GeneratedMesh gen =
      mesh::make_mesh(cfg.at("geometry"), cfg.at("mesh").at("element_size").get<double>(),
                      cfg.at("mesh").at("order").get<std::string>() == "morton");

  Model m;
  m.boundary = mesh::boundary_edges(gen.mesh, gen.is_hole);
  std::array<bool, mesh::kSides>& wet = m.wet;
  const json& w = cfg.at("wetted");
  // In a coupled run with solid.gas_load all_faces every boundary edge inside the G-grid
  // carries the gas's gauge pressure: the exact conjugate of the mapping, so the gas's work is
  // the rock's (solid_solver/loads/grid_traction.hpp; docs/PHYSICS.md §7). Else the scene's
  // sides.
  const bool all_faces = gas && cfg.at("gas_load").get<std::string>() == "all_faces";
  for (std::size_t side = 0; side < mesh::kMeshSides; ++side)  // crack faces: fracture's rule
    wet[side] = all_faces ||
                w.at(std::string(mesh::side_name(static_cast<mesh::Side>(side)))).get<bool>();
  m.wetted = loads::wetted_edges(m.boundary, wet);
  m.solid = std::make_unique<fem::Solid>(std::move(gen.mesh), law, mat.at("density").get<double>(),
                                         thickness);
  fem::Solid& solid = *m.solid;
  solid.damping = cfg.at("damping").get<double>();
  m.safety = cfg.at("time_step_safety").get<double>();

  const json& iv = cfg.at("initial_velocity");
  const double ux = iv.at("uniform")[0].get<double>(), uy = iv.at("uniform")[1].get<double>();
  const double vr = iv.at("radial").get<double>();
  const double cx = iv.at("centre")[0].get<double>(), cy = iv.at("centre")[1].get<double>();
  for (std::size_t n = 0; n < solid.nodes(); ++n) {
    const double dx = solid.x[n] - cx, dy = solid.y[n] - cy, r = std::hypot(dx, dy);
    solid.vx[n] = ux + (r > 0 ? vr * dx / r : 0.0);
    solid.vy[n] = uy + (r > 0 ? vr * dy / r : 0.0);
  }
  apply_boundary(solid, cfg.at("boundary"));  // after the velocity: constrained components stay 0

  const json& pp = cfg.at("prescribed_pressure");
  m.prescribed = {.peak = pp.at("peak").get<double>(),
                  .rise = pp.at("rise_time").get<double>(),
                  .decay = pp.at("decay_time").get<double>()};

  const json& fr = cfg.at("fracture");
  if (fr.at("model").get<std::string>() == "rankine") {
    const fracture::Params fp{.tensile_strength = fr.at("tensile_strength").get<double>(),
                              .fracture_energy = fr.at("fracture_energy").get<double>(),
                              .split_at = fr.at("split_at").get<double>(),
                              .wet_cracks = fr.at("wet_cracks").get<bool>(),
                              .young = mat.at("young").get<double>(),
                              .wet_all_cracks = all_faces};
    solid.adopt_fracture(std::make_unique<fracture::Fracture>(solid, fp, m.boundary, wet));
  }
  m.ambient = cfg.at("ambient_pressure").get<double>();
  m.young = mat.at("young").get<double>();
  attach_contact(m, cfg.at("contact"));
  return m;
}

}  // namespace blast::solid
