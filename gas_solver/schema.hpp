// blast::gas — the scene keys of gas_solver's model, declared beside the code that reads them
// (scene.cpp), and what `gas_solver --describe` prints (common/config/describe.hpp).
#pragma once

#include "common/config/describe.hpp"

namespace blast::gas {

/// The keys of model "porous-flow" (the paper's §3 detonation gas; docs/GAS.md).
config::ObjectSchema porous_flow_schema();

/// gas_solver's models: "porous-flow", writing "pressure", first in a serial window.
config::Description description();

}  // namespace blast::gas
