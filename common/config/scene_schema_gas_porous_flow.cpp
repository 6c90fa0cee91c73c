// blast::config — the `gas` section of the paper's detonation-gas model (gas_solver; §3).
#include "common/config/scene_schema_sections.hpp"

namespace blast::config {

ObjectSchema porous_flow_gas_model() {
  ObjectSchema model("detonation gas flowing through the cracked rock as a porous medium "
                     "(gas_solver, paper §3)");
  model.string("executable", "gas_solver", {},
               "program to run; a bare name is looked up beside the coupler");
  return model;
}

}  // namespace blast::config
