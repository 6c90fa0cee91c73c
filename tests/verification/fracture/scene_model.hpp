// A solid model from an in-memory scene, resolved against the schema (defaults filled) and
// built by setup.cpp as solid_solver builds it.
#pragma once

#include "common/config/scene.hpp"
#include "solid_solver/setup.hpp"

#include <nlohmann/json.hpp>

namespace blast::solid::testing {

inline Model model_from_scene(const nlohmann::json& solid) {
  nlohmann::json scene = {
      {"scene", {{"name", "fracture-test"}, {"end_time", 1e-4}}},
      {"grid", {{"origin", {-1.0, -1.0}}, {"cell_size", 0.1}, {"cells", {20, 20}}}},
      {"coupling", {{"scheme", "serial-explicit"}, {"window", 1e-6}}},
      {"solid", solid}};
  const nlohmann::json r = config::resolve_scene(scene, "fracture-test");
  return build_model(r.at("solid"), 1.0);
}

}  // namespace blast::solid::testing
