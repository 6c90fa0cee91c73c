// The keys of the coupling runtime's test participant (model "linear-ode", linear_ode.hpp),
// which blast_test_linear_solid and blast_test_linear_gas print with --describe. Each
// executable plays one side: "solid" writes solid_volume (order 1), "gas" writes pressure
// (order 0), with that side's defaults.
#pragma once

#include "common/config/describe.hpp"

#include <string>

namespace blast::testing {

/// The description of the linear-ode executable of `side` ("solid" or "gas").
config::Description linear_ode_description(const std::string& side);

/// `EXE ... --describe`: prints linear_ode_description(side) and returns true.
bool describe_if_asked(int argc, const char* const* argv, const std::string& side);

}  // namespace blast::testing
