// blast::solid — the keys of the FE/DE rock model (model "fdem"; docs/DESIGN.md §6), which
// solid_solver prints with --describe. docs/SOLID.md explains the choices; setup.cpp reads
// exactly these keys. The fracture and contact defaults come from their own structs.
#include "solid_solver/schema.hpp"

#include "solid_solver/contact/contact.hpp"
#include "solid_solver/fem/erosion.hpp"
#include "solid_solver/fracture/fracture.hpp"

namespace blast::solid {

namespace {

using config::ObjectSchema, config::Presence, config::Range, config::Required;
using nlohmann::json;

ObjectSchema rectangle() {
  ObjectSchema g("a rectangular block");
  g.vector("size", json::array({1.0, 1.0}), 2, "m", Range::positive(), "width and height")
      .vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the block");
  return g;
}

ObjectSchema hole() {
  ObjectSchema hole("the hole (borehole) through the block");
  hole.string("shape", "square", {"square", "circle"}, "square hole or circular borehole")
      .number("size", 0.33, "m", Range::positive(), "side of the square or diameter of the circle")
      .vector("offset", json::array({0.0, 0.0}), 2, "m", Range::any(),
              "position of the hole's centre relative to the block's centre");
  return hole;
}

ObjectSchema block_with_hole() {
  ObjectSchema g = rectangle();
  g.object("hole", hole(), Presence::Defaulted);
  return g;
}

ObjectSchema block_with_holes() {
  ObjectSchema g = rectangle();
  g.array("holes", hole(), 1,
          "the holes (a bench of boreholes, docs/CHARGES.md), each inside the block and apart "
          "from the others; every hole's wall is a hole wall (solid.wetted.hole)");
  return g;
}

ObjectSchema walled_chamber() {
  ObjectSchema g("a rectangular cavity (the charge chamber) inside walls of constant thickness");
  g.vector("inner_size", json::array({1.0, 0.1}), 2, "m", Range::positive(),
           "length and width of the cavity")
      .number("wall", 0.02, "m", Range::positive(), "wall thickness")
      .vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the cavity")
      .string("open_end", "none", {"none", "right"},
              "closed chamber, or a tube open at its right end");
  return g;
}

ObjectSchema quarter_ring() {
  ObjectSchema g("a quarter of a thick cylinder about the origin, in the first quadrant (the "
                 "Lamé quarter model; use rollers on left and bottom)");
  g.number("inner_radius", 0.1, "m", Range::positive(), "inner radius a")
      .number("outer_radius", 0.2, "m", Range::positive(), "outer radius b (> a)");
  return g;
}

ObjectSchema msh_file() {
  ObjectSchema g("a user's Gmsh mesh of 3-node triangles in the plane z = 0; boundary edges off "
                 "the bounding box count as hole walls");
  g.string("file", Required{}, {},
           ".msh file; relative paths are taken from the directory the coupler was started in");
  return g;
}

ObjectSchema mesh_section() {
  ObjectSchema m("how the geometry is meshed");
  m.number("element_size", 0.05, "m", Range::positive(), "target element size for Gmsh")
      .string("order", "morton", {"morton", "none"},
              "renumber nodes and triangles along a Morton curve for memory locality");
  return m;
}

ObjectSchema material_section() {
  ObjectSchema m("the rock's elastic law (fracture parameters come with the fracture model)");
  m.string("model", "stvenant-kirchhoff", {"stvenant-kirchhoff", "neo-hookean"},
           "hyperelastic law of the total-Lagrangian triangles")
      .string("plane", "strain", {"strain", "stress"}, "plane strain or plane stress")
      .number("young", 28e9, "Pa", Range::positive(), "Young's modulus E (paper Table 1)")
      .number("poisson", 0.1, "1", Range{-0.99, 0.5, false, true}, "Poisson's ratio nu")
      .number("density", 4200.0, "kg/m^3", Range::positive(), "mass density rho");
  return m;
}

ObjectSchema boundary_section() {
  ObjectSchema b("conditions on the sides of the mesh's bounding box: free, fixed (both "
                 "components) or roller (the normal component fixed)");
  for (const char* side : {"left", "right", "bottom", "top"})
    b.string(side, "free", {"free", "fixed", "roller"},
             std::string("condition on the nodes of the ") + side + " side");
  return b;
}

ObjectSchema wetted_section() {
  ObjectSchema w("which boundary edges the gas (or the prescribed pressure) acts on");
  w.boolean("hole", true, "hole walls (borehole, chamber cavity)");
  for (const char* side : {"left", "right", "bottom", "top"})
    w.boolean(side, false, std::string("the ") + side + " side of the bounding box");
  w.boolean("other", false, "other outer edges (arcs of a ring, edges of a user's mesh)");
  return w;
}

ObjectSchema prescribed_pressure() {
  ObjectSchema p("pressure on the wetted edges when the scene has no gas section: rises "
                 "linearly to peak over rise_time, then decays as exp(-(t - rise_time)/decay_time)");
  p.number("peak", 0.0, "Pa", Range::non_negative(), "peak pressure; 0: no pressure")
      .number("rise_time", 0.0, "s", Range::non_negative(), "time to reach the peak; 0: at once")
      .number("decay_time", 0.0, "s", Range::non_negative(),
              "e-folding time of the decay after the peak; 0: stays at the peak");
  return p;
}

ObjectSchema initial_velocity() {
  ObjectSchema v("velocity at the start: uniform + radial (X - centre)/|X - centre|");
  v.vector("uniform", json::array({0.0, 0.0}), 2, "m/s", Range::any(), "uniform part")
      .number("radial", 0.0, "m/s", Range::any(), "outward radial speed about centre")
      .vector("centre", json::array({0.0, 0.0}), 2, "m", Range::any(), "centre of the radial part");
  return v;
}

ObjectSchema fracture_section() {
  const fracture::Params defaults;
  ObjectSchema f("Rankine strain softening with a crack band, and crack insertion by node "
                 "splitting (paper §4; docs/PHYSICS.md §1.2; docs/SOLID.md)");
  f.string("model", "none", {"none", "rankine"},
           "none: the rock never cracks (no crack checks are made); rankine: a crack starts "
           "where the major principal stress reaches tensile_strength")
      .number("tensile_strength", defaults.tensile_strength, "Pa", Range::positive(),
              "f_t; the paper's Table 1 gives none (docs/PHYSICS.md §1.2): a few MPa to ~10 MPa fit "
              "the rock; elements must be smaller than 2 E G_f / f_t^2")
      .number("fracture_energy", defaults.fracture_energy, "N/m", Range::positive(),
              "G_f, dissipated per unit crack area (paper Table 1), spread over the element's "
              "width across the crack (crack band)")
      .number("split_at", defaults.split_at, "1", Range{0.0, 1.0, true, false},
              "the element's edges are split when its crack opening reaches this fraction of "
              "the opening at which the stress vanishes, 2 G_f / f_t")
      .boolean("wet_cracks", defaults.wet_cracks,
               "crack faces become wetted when they join a wetted boundary (gas can reach them)");
  return f;
}

ObjectSchema wall() {
  ObjectSchema w("a rigid wall: the half-plane on the side opposite to the normal is solid");
  w.vector("point", Required{}, 2, "m", Range::any(), "a point on the wall's line")
      .vector("normal", Required{}, 2, "1", Range::any(),
              "normal pointing into the free space where the rock may be (need not be unit)");
  return w;
}

ObjectSchema contact_section() {
  ObjectSchema c("contact between fragments and with rigid walls: binned search, penalty "
                 "(potential) normal forces, optional Coulomb friction (docs/DESIGN.md §6)");
  c.string("model", "auto", {"auto", "on", "off"},
           "auto: on when the rock can crack or walls are given; a single intact body never "
           "searches for contact")
      .number("penalty_factor", 10.0, "1", Range::positive(),
              "penalty p = penalty_factor * E; the time step shrinks by sqrt(E / (E + p)) "
              "(docs/PHYSICS.md §3)")
      .number("friction", contact::Parameters{}.friction, "1", Range::non_negative(), "Coulomb friction coefficient mu")
      .array("walls", wall(), 0, "rigid walls (none by default)");
  return c;
}

ObjectSchema erosion_section() {
  const fem::ErosionParams defaults;
  ObjectSchema e("triangles that collapse under an extreme load (a dense charge, a soft rock): "
                 "eroded, or the run stops (docs/STRESS.md)");
  e.string("model", defaults.erode ? "time_step" : "off", {"time_step", "off"},
           "time_step: a triangle whose altitude (its own stable step) or area falls below "
           "time_step_ratio times the initial smallest one stops carrying force and bounding "
           "the step; its strain energy goes to solid.eroded_energy. off: the run stops there "
           "with a message")
      .number("time_step_ratio", defaults.time_step_ratio, "1", {0.0, 1.0, true, true},
              "the limit on the triangle's altitude over the initial smallest altitude (= its "
              "stable step over the initial one) and on its area ratio J");
  return e;
}

}  // namespace

ObjectSchema fdem_schema() {
  ObjectSchema model("the combined finite/discrete element rock model (solid_solver)");
  std::map<std::string, ObjectSchema> geometries;
  geometries.emplace("rectangle", rectangle());
  geometries.emplace("block_with_hole", block_with_hole());
  geometries.emplace("block_with_holes", block_with_holes());
  geometries.emplace("walled_chamber", walled_chamber());
  geometries.emplace("quarter_ring", quarter_ring());
  geometries.emplace("msh", msh_file());
  model.variant("geometry", "type", std::move(geometries), Presence::Defaulted, "block_with_hole",
               "the rock's shape, meshed by Gmsh, or a user's mesh")
      .object("mesh", mesh_section(), Presence::Defaulted)
      .object("material", material_section(), Presence::Defaulted)
      .object("boundary", boundary_section(), Presence::Defaulted)
      .object("wetted", wetted_section(), Presence::Defaulted)
      .string("gas_load", "all_faces", {"all_faces", "wetted"},
              "which edges carry the gas pressure in a coupled run. all_faces: every boundary "
              "edge of the rock, crack faces included, with the G-grid pressure integrated "
              "exactly along it; this is the work-conjugate of the solid-volume mapping, so "
              "the rock receives the work the gas does (docs/PHYSICS.md §7). wetted: "
              "only the solid.wetted sides and, with fracture.wet_cracks, the crack faces "
              "joined to them. A solid-only scene's prescribed pressure acts on solid.wetted")
      .boolean("crack_flow", false,
               "write the open cracks' cubic-law line moments per G-cell for the gas (needs "
               "fracture; solid.writes must then list crack_permeability_xx, _yy, _xy, _px, "
               "_py, _ss: docs/CRACK-FLOW.md §1)")
      .object("initial_velocity", initial_velocity(), Presence::Defaulted)
      .object("prescribed_pressure", prescribed_pressure(), Presence::Defaulted)
      .number("ambient_pressure", 101325.0, "Pa", Range::non_negative(),
              "pressure of the surroundings, which acts on the whole boundary and is in "
              "equilibrium: the wetted edges carry the gas pressure minus this")
      .object("fracture", fracture_section(), Presence::Defaulted)
      .object("contact", contact_section(), Presence::Defaulted)
      .number("damping", 0.0, "1/s", Range::non_negative(),
              "mass-proportional damping alpha (force -alpha m v); 0: undamped")
      .number("time_step_safety", 0.9, "1", Range{0.0, 1.0, true, false},
              "the time step is this times the CFL bound h_min / c_p")
      .object("erosion", erosion_section(), Presence::Defaulted)
      .integer("max_substeps", fem::ErosionParams{}.max_substeps,
               Range::closed(1, 1e12),
               "sub-steps allowed in one coupling window before the run stops (a collapsing "
               "step)");
  return model;
}

config::Description description() {
  config::Description d = config::single_model("fdem", {"solid_volume"}, 1, fdem_schema());
  // implicit coupling: solid_solver/main.cpp keeps the whole state of the window start in the
  // records of the restart state (solid_solver/restart/) and loads it back
  d.at("fdem").checkpoint = true;
  return d;
}

}  // namespace blast::solid
