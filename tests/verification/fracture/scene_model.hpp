// A solid model from an in-memory scene, resolved against the schema (defaults filled) and
// built by solid_solver/setup.cpp as solid_solver builds it.
#pragma once

#include "common/config/scene.hpp"
#include "solid_solver/schema.hpp"
#include "solid_solver/setup.hpp"

#include <nlohmann/json.hpp>

namespace blast::solid::testing {

inline Model model_from_scene(nlohmann::json solid) {
  solid["executable"] = "solid_solver";
  nlohmann::json scene = {
      {"scene", {{"name", "fracture-test"}, {"end_time", 1e-4}}},
      {"grid", {{"origin", {-1.0, -1.0}}, {"cell_size", 0.1}, {"cells", {20, 20}}}},
      {"coupling", {{"scheme", "serial-explicit"}, {"window", 1e-6}}},
      {"solid", solid}};
  const config::InProcessDescriber describer({{"solid_solver", description()}});
  const nlohmann::json r = config::resolve_scene(scene, "fracture-test", describer);
  return build_model(r.at("solid"), 1.0);
}

/// The hole plate of hole_plate.cpp and fdem_contact.cpp: a 0.4 m block with a 0.05 m circular
/// hole whose wall carries a pressure rising to 50 MPa over 50 us; f_t 5 MPa, G_f 10 N/m.
inline nlohmann::json hole_plate_solid() {
  return {{"model", "fdem"},
          {"geometry",
           {{"type", "block_with_hole"},
            {"size", {0.4, 0.4}},
            {"hole", {{"shape", "circle"}, {"size", 0.05}}}}},
          {"mesh", {{"element_size", 0.006}}},
          {"material", {{"young", 28e9}, {"poisson", 0.1}, {"density", 4200}}},
          {"wetted", {{"hole", true}}},
          {"prescribed_pressure", {{"peak", 5e7}, {"rise_time", 5e-5}}},
          {"fracture", {{"model", "rankine"}, {"tensile_strength", 5e6}, {"fracture_energy", 10}}}};
}

}  // namespace blast::solid::testing
