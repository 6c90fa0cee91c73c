// blast::config — the scene schema, assembled from its sections (scene_schema_*.cpp).
#include "common/config/scene.hpp"
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

namespace {

ObjectSchema make_scene_schema() {
  ObjectSchema schema("a blastsim scene (docs/DESIGN.md §8); SI units throughout");
  schema.object("scene", scene_section(), Presence::Required)
      .object("grid", grid_section(), Presence::Required)
      .object("coupling", coupling_section(), Presence::Required)
      .variant("solid", "model", solid_models(), Presence::Optional, "",
               "the solid participant; absent: no solid process (a gas-only run)")
      .variant("gas", "model", gas_models(), Presence::Optional, "",
               "the gas participant; absent: no gas process (a solid-only run)");
  return schema;
}

}  // namespace

const ObjectSchema& scene_schema() {
  static const ObjectSchema schema = make_scene_schema();
  return schema;
}

}  // namespace blast::config
