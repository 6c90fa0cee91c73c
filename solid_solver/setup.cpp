#include "solid_solver/setup.hpp"

#include "solid_solver/fragments/label.hpp"
#include "solid_solver/material/law.hpp"
#include "solid_solver/mesh/gmsh_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace blast::solid {

using nlohmann::json;

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::array<double, 2> vec2(const json& j) { return {j.at(0).get<double>(), j.at(1).get<double>()}; }

/// MemAvailable of /proc/meminfo in bytes; +inf where it cannot be read (not Linux).
double mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024.0;
  return std::numeric_limits<double>::infinity();
}

/// The Lamé constants of solid.material: finite and positive (young near the edge of its
/// range overflows them, sooner as poisson nears 0.5 in plane strain).
void check_lame(const material::Lame& l, const json& mat) {
  if (std::isfinite(l.lambda) && finite_positive(l.mu) && finite_positive(l.lambda + 2 * l.mu))
    return;
  throw std::invalid_argument(fmt::format(
      "solid.material.young = {} Pa, solid.material.poisson = {} and solid.material.plane = "
      "\"{}\" give the Lamé constants lambda = {} Pa, mu = {} Pa: they must be finite (mu > "
      "0); lower solid.material.young (rock: 1e9 to 1e11 Pa) or solid.material.poisson",
      mat.at("young").get<double>(), mat.at("poisson").get<double>(),
      mat.at("plane").get<std::string>(), l.lambda, l.mu));
}

}  // namespace

double geometry_area(const json& geometry) {
  const std::string type = geometry.at("type").get<std::string>();
  if (type == "rectangle" || type == "block_with_hole" || type == "block_with_holes") {
    const auto size = vec2(geometry.at("size"));
    double area = size[0] * size[1];
    const json holes = type == "block_with_hole"    ? json::array({geometry.at("hole")})
                       : type == "block_with_holes" ? geometry.at("holes")
                                                    : json::array();
    for (const json& hole : holes) {
      const double h = hole.at("size").get<double>();
      area -= hole.at("shape") == "circle" ? std::numbers::pi * h * h / 4 : h * h;
    }
    return area;
  }
  if (type == "walled_chamber") {
    const auto in = vec2(geometry.at("inner_size"));
    const double w = geometry.at("wall").get<double>();
    return (in[0] + 2 * w) * (in[1] + 2 * w) - in[0] * in[1];
  }
  if (type == "quarter_ring") {
    const double a = geometry.at("inner_radius").get<double>();
    const double b = geometry.at("outer_radius").get<double>();
    return std::numbers::pi * (b * b - a * a) / 4;
  }
  return 0.0;  // msh: the user's mesh, counted when read
}

double estimate_triangles(const json& geometry, double element_size) {
  // Gmsh's triangles are near-equilateral of side element_size: sqrt(3)/4 h² each.
  return geometry_area(geometry) / (std::sqrt(3.0) / 4.0 * element_size * element_size);
}

void check_mesh_estimate(const json& geometry, double element_size, double available) {
  if (geometry.at("type") == "msh") return;
  const double n = estimate_triangles(geometry, element_size);
  const double bytes = n * kBytesPerTriangle;
  if (std::isfinite(n) && n >= 1.0 && bytes <= available) return;
  throw std::invalid_argument(fmt::format(
      "solid.mesh.element_size = {} m on solid.geometry (type '{}', area {:.6g} m²) needs "
      "about {:.3g} triangles, about {:.3g} bytes at {} bytes each{}: choose an element size "
      "that gives between 1 triangle and what the memory holds (MemAvailable {:.3g} bytes)",
      element_size, geometry.at("type").get<std::string>(), geometry_area(geometry), n, bytes,
      kBytesPerTriangle, n < 1.0 ? ", fewer than one" : ", more than MemAvailable of /proc/meminfo",
      available));
}

void check_derived(const Model& m, const json& cfg) {
  const json& mat = cfg.at("material");
  const fem::Solid& s = *m.solid;
  if (s.mesh().triangles() == 0)
    throw std::invalid_argument("solid.geometry and solid.mesh.element_size gave a mesh of no "
                                "triangle: choose a smaller solid.mesh.element_size");
  const double dt = s.cfl_time_step();
  if (!finite_positive(dt))
    throw std::invalid_argument(fmt::format(
        "solid.material.young = {} Pa, solid.material.poisson = {}, solid.material.density = "
        "{} kg/m³ and solid.mesh.element_size = {} m give a CFL time step of {} s (the smallest "
        "altitude over the P-wave speed): it must be finite and positive; use values well "
        "inside their ranges",
        mat.at("young").get<double>(), mat.at("poisson").get<double>(),
        mat.at("density").get<double>(), cfg.at("mesh").at("element_size").get<double>(), dt));
  const double penalty = cfg.at("contact").at("penalty_factor").get<double>() * m.young;
  if (!finite_positive(penalty))
    throw std::invalid_argument(fmt::format(
        "solid.contact.penalty_factor = {} times solid.material.young = {} Pa gives a contact "
        "stiffness of {} Pa: it must be finite and positive; lower one of them",
        cfg.at("contact").at("penalty_factor").get<double>(), m.young, penalty));
}

void check_overlaps_grid(const fem::Solid& s, const grid::Grid& g) {
  const auto [x0, x1] = std::ranges::minmax(s.x);
  const auto [y0, y1] = std::ranges::minmax(s.y);
  // A coupled solid that overlaps no G-cell reads no pressure and writes no solid volume:
  // the run would exchange nothing. Refused (a solid-only scene has no gas to miss).
  if (x1 > g.x(0) && x0 < g.x(g.nx) && y1 > g.y(0) && y0 < g.y(g.ny)) return;
  throw std::invalid_argument(fmt::format(
      "the solid mesh of solid.geometry spans [{}, {}] x [{}, {}] m and overlaps no G-cell of "
      "the grid [{}, {}] x [{}, {}] m (grid.origin, grid.cells, grid.cell_size): the gas and "
      "the solid would exchange nothing; move solid.geometry (its centre) onto the grid",
      x0, x1, y0, y1, g.x(0), g.x(g.nx), g.y(0), g.y(g.ny)));
}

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
  check_lame(lame, mat);
  const material::Law law = material::make_law(mat.at("model").get<std::string>(), lame);

  check_mesh_estimate(cfg.at("geometry"), cfg.at("mesh").at("element_size").get<double>(),
                      mem_available());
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
  m.erosion = {.erode = cfg.at("erosion").at("model").get<std::string>() == "time_step",
               .time_step_ratio = cfg.at("erosion").at("time_step_ratio").get<double>(),
               .max_substeps = cfg.at("max_substeps").get<std::int64_t>()};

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
  check_derived(m, cfg);
  attach_contact(m, cfg.at("contact"));
  return m;
}

}  // namespace blast::solid
