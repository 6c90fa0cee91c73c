// blast::solid — the scene keys of solid_solver's model, declared beside the code that reads
// them (setup.cpp), and what `solid_solver --describe` prints (common/config/describe.hpp).
#pragma once

#include "common/config/describe.hpp"

namespace blast::solid {

/// The keys of model "fdem" (the combined finite/discrete element rock; docs/SOLID.md).
config::ObjectSchema fdem_schema();

/// solid_solver's models: "fdem", writing "solid_volume", second in a serial window.
config::Description description();

}  // namespace blast::solid
