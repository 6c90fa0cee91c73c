// blast::config — the `solid` section of the FE/DE rock model (solid_solver; DESIGN.md §6).
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

ObjectSchema fdem_solid_model() {
  ObjectSchema model("the combined finite/discrete element rock model (solid_solver)");
  model.string("executable", "solid_solver", {},
               "program to run; a bare name is looked up beside the coupler");
  return model;
}

}  // namespace blast::config
